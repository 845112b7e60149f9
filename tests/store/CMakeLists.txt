# The results store on SQLite (a temporary file) and on PostgreSQL (a database of the throwaway
# cluster, tests/pg; or the libpq locator in TUMBLERIG_TEST_PG): the same test bodies for both.
add_executable(test_store test_store.cpp)
target_link_libraries(test_store PRIVATE tr_store tr_quality GTest::gtest GTest::gtest_main)
tr_pg_test(test_store)

# Two stations into one PostgreSQL database, and PostgreSQL stopped mid-shift: the real binary.
add_executable(test_store_stations test_store_stations.cpp)
target_link_libraries(test_store_stations PRIVATE tr_store nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(test_store_stations PRIVATE TUMBLERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       TUMBLERIG_BINARY="$<TARGET_FILE:tumblerig>"
                                                       TUMBLERIG_LAUNCHER="${CMAKE_CROSSCOMPILING_EMULATOR}")
add_dependencies(test_store_stations tumblerig)
tr_pg_test(test_store_stations)
