#pragma once
// The results store (issue 11 item 3): one database for a station (SQLite, one file) or a line of
// stations (PostgreSQL), the same schema and the same code on both through SOCI 4.0. Opening a
// store applies the migrations it lacks (schema_migrations), so every caller — the run's DB sink,
// `db sync`, `yield`, `spc`, the tests — sees the current schema (docs: /work/notes/store-schema.md,
// README "Results store").
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace soci {
class session;
}

namespace tr::store {

// Any failure to reach, migrate or write the store; what() is one line naming the locator.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Backend { sqlite, postgresql };

// Where the store is: a `postgresql://` (or `postgres://`) URI or a libpq keyword string
// ("host=/tmp port=5433 dbname=line") is PostgreSQL; anything else is a SQLite file path (a path
// whose first word is followed by '=' reads as a keyword string: write it as ./a=b.db).
struct Locator {
  Backend backend = Backend::sqlite;
  std::string text;  // as given: the SQLite path or the libpq connection string
};
Locator parse_locator(std::string_view text);
// For messages and report.json: a PostgreSQL locator with its password replaced by "***".
std::string redacted(const Locator& loc);

// The schema this build writes and reads (migration 1 = the agreed schema).
inline constexpr int kSchemaVersion = 2;

class Store {
 public:
  // Connects and applies the missing migrations, each in one transaction (serialised between
  // stations: SQLite BEGIN IMMEDIATE, PostgreSQL an advisory lock). A SQLite file is created when
  // its folder exists; throws StoreError when the database cannot be reached, or its schema is
  // newer than kSchemaVersion (a newer tumblerig migrated it: this one must not write to it).
  static std::unique_ptr<Store> open(std::string_view locator);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const Locator& locator() const { return loc_; }
  Backend backend() const { return loc_.backend; }
  int schema_version();  // the highest applied migration
  soci::session& session() { return *sql_; }

 private:
  Store(Locator loc, std::unique_ptr<soci::session> sql);
  void migrate();

  Locator loc_;
  std::unique_ptr<soci::session> sql_;
};

}  // namespace tr::store

namespace tr::store {

// A write transaction: BEGIN IMMEDIATE on SQLite (the file's write lock taken up front, so two
// writers wait on busy_timeout instead of deadlocking on a lock upgrade), BEGIN on PostgreSQL.
// Rolled back unless commit() was called.
class WriteTransaction {
 public:
  explicit WriteTransaction(Store& s);
  ~WriteTransaction();
  void commit();
  WriteTransaction(const WriteTransaction&) = delete;
  WriteTransaction& operator=(const WriteTransaction&) = delete;

 private:
  soci::session& sql_;
  bool open_ = true;
};

}  // namespace tr::store
