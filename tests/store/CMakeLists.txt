# The results store on SQLite (a temporary file) and, when TUMBLERIG_TEST_PG is set to a libpq
# locator, on PostgreSQL: the same test bodies for both backends.
tr_test(test_store tr_store)
