# The results store (issue 11 item 3): SQLite or PostgreSQL through SOCI 4.0, the agreed schema as
# migration 1, and the upload of one run's rows. Debian's libsoci-dev ships neither a CMake config
# nor a pkg-config file, so the libraries and headers are found by name.
find_path(SOCI_INCLUDE_DIR soci/soci.h REQUIRED)
find_library(SOCI_CORE_LIBRARY soci_core REQUIRED)
find_library(SOCI_SQLITE3_LIBRARY soci_sqlite3 REQUIRED)
find_library(SOCI_POSTGRESQL_LIBRARY soci_postgresql REQUIRED)
# soci/sqlite3/soci-sqlite3.h includes <sqlite3.h> (libsqlite3-dev). The PostgreSQL backend's header
# is not used (store.cpp says why): no libpq-dev, whose :armhf package would replace the host's.
find_package(SQLite3 REQUIRED)

tr_library(tr_store)
target_include_directories(tr_store SYSTEM PUBLIC ${SOCI_INCLUDE_DIR})
target_link_libraries(tr_store PUBLIC ${SOCI_CORE_LIBRARY}
                      PRIVATE ${SOCI_SQLITE3_LIBRARY} ${SOCI_POSTGRESQL_LIBRARY} SQLite::SQLite3)
