# The throwaway PostgreSQL cluster of the test suite (pg_cluster.sh): the ctest fixture `pg_cluster`
# starts one for the whole ctest run and removes it afterwards. A test that talks to PostgreSQL
# says FIXTURES_REQUIRED pg_cluster and reads the cluster's state file named by the environment
# variable TUMBLERIG_PG_STATE (pg_cluster.hpp does both for C++ tests: tr_pg_test below).
set(TR_PG_CLUSTER_SH ${CMAKE_CURRENT_SOURCE_DIR}/pg_cluster.sh CACHE INTERNAL "")
set(TR_PG_STATE ${CMAKE_CURRENT_BINARY_DIR}/pg_cluster.state CACHE INTERNAL "")

add_test(NAME pg_cluster_start COMMAND ${TR_PG_CLUSTER_SH} start ${TR_PG_STATE})
set_tests_properties(pg_cluster_start PROPERTIES FIXTURES_SETUP pg_cluster LABELS store TIMEOUT 120)
add_test(NAME pg_cluster_stop COMMAND ${TR_PG_CLUSTER_SH} stop ${TR_PG_STATE})
set_tests_properties(pg_cluster_stop PROPERTIES FIXTURES_CLEANUP pg_cluster LABELS store TIMEOUT 120)

# tr_pg_test(<target>): the target's gtest cases need the cluster (label `store`); call after
# add_executable and target_link_libraries. Outside ctest, the binary starts a cluster of its own.
function(tr_pg_test target)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE TUMBLERIG_PG_CLUSTER_SH="${TR_PG_CLUSTER_SH}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS store FIXTURES_REQUIRED pg_cluster
                                  ENVIRONMENT TUMBLERIG_PG_STATE=${TR_PG_STATE})
endfunction()

# The harness itself: a database per test, SQL through psql, a private cluster stopped and started.
add_executable(test_pg_cluster test_pg_cluster.cpp)
target_link_libraries(test_pg_cluster PRIVATE GTest::gtest GTest::gtest_main)
tr_pg_test(test_pg_cluster)
