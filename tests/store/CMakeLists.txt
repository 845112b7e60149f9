# The results store on SQLite (a temporary file) and on PostgreSQL (a database of the throwaway
# cluster, tests/pg; or the libpq locator in TUMBLERIG_TEST_PG): the same test bodies for both.
add_executable(test_store test_store.cpp)
target_link_libraries(test_store PRIVATE tr_store GTest::gtest GTest::gtest_main)
tr_pg_test(test_store)
