# Yield and SPC: the pure computation against hand-worked figures (test_*.cpp, label unit), and
# `tumblerig yield` / `spc` on stores filled through SQL, on SQLite and on the throwaway PostgreSQL
# cluster with the same test bodies, checked against SQL written independently in the test and run
# by the sqlite3 and psql command-line clients (store_commands.cpp, label store).
tr_test(test_quality tr_quality)

add_executable(test_quality_store store_commands.cpp)
target_link_libraries(test_quality_store PRIVATE tr_store nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(test_quality_store PRIVATE TUMBLERIG_BINARY="$<TARGET_FILE:tumblerig>")
add_dependencies(test_quality_store tumblerig)
tr_pg_test(test_quality_store)
