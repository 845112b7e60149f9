#include "store/store.hpp"

#include <ctime>
#include <regex>

#include <soci/soci.h>
#include <soci/sqlite3/soci-sqlite3.h>

#include "store/migrations.hpp"

// The PostgreSQL backend's factory, as soci/postgresql/soci-postgresql.h declares it. That header
// pulls in <libpq-fe.h> for the backend's internals, which the store never touches; declaring the one
// function keeps libpq-dev out of the build (Debian's libpq-dev is not multiarch: its :armhf package
// would remove the host's in scripts/cross-test.sh). libsoci_postgresql links libpq5 itself.
extern "C" soci::backend_factory const* factory_postgresql();

namespace tr::store {

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// SOCI's SQLite backend reads "key=value ..." (db, timeout in seconds); a value with a space or a
// quote is written in double quotes.
std::string sqlite_connect_string(const std::string& path) {
  std::string quoted = "\"";
  for (char c : path) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  quoted += '"';
  // timeout: another station's (or `db sync`'s) write holds the file's lock for milliseconds;
  // waiting up to 30 s for it beats failing the upload and queueing the run.
  return "db=" + quoted + " timeout=30";
}

}  // namespace

Locator parse_locator(std::string_view text) {
  Locator loc;
  loc.text = std::string(text);
  static const std::regex uri(R"(^postgres(ql)?://.*)");
  static const std::regex keywords(R"(^\s*[A-Za-z_]+\s*=.*)");
  if (std::regex_match(loc.text, uri) || std::regex_match(loc.text, keywords))
    loc.backend = Backend::postgresql;
  if (loc.text.empty()) throw StoreError("store: empty database locator (a SQLite path or a postgresql:// URI)");
  return loc;
}

std::string redacted(const Locator& loc) {
  if (loc.backend == Backend::sqlite) return loc.text;
  // URI: postgresql://user:SECRET@host/db; keyword string: password=SECRET or password='SE CRET'.
  static const std::regex uri_pw(R"(^(postgres(?:ql)?://[^:/@]*:)[^@]*@)");
  static const std::regex kw_pw(R"((password\s*=\s*)('(?:[^'\\]|\\.)*'|\S+))");
  std::string s = std::regex_replace(loc.text, uri_pw, "$1***@");
  return std::regex_replace(s, kw_pw, "$1***");
}

Store::Store(Locator loc, std::unique_ptr<soci::session> sql) : loc_(std::move(loc)), sql_(std::move(sql)) {}
Store::~Store() = default;

std::unique_ptr<Store> Store::open(std::string_view locator) {
  Locator loc = parse_locator(locator);
  auto sql = std::make_unique<soci::session>();
  try {
    if (loc.backend == Backend::sqlite) {
      sql->open(*soci::factory_sqlite3(), sqlite_connect_string(loc.text));
      // Per connection in SQLite: without it REFERENCES is decoration.
      *sql << "PRAGMA foreign_keys = ON";
    } else {
      sql->open(*factory_postgresql(), loc.text);
      // Notices ("relation already exists, skipping") would go to stderr through libpq.
      *sql << "SET client_min_messages = WARNING";
    }
  } catch (const std::exception& e) {
    throw StoreError("store " + redacted(loc) + ": cannot open: " + e.what());
  }
  std::unique_ptr<Store> store(new Store(std::move(loc), std::move(sql)));
  store->migrate();
  return store;
}

int Store::schema_version() {
  int v = 0;
  soci::indicator ind = soci::i_null;
  *sql_ << "SELECT MAX(version) FROM schema_migrations", soci::into(v, ind);
  return ind == soci::i_ok ? v : 0;
}

void Store::migrate() {
  soci::session& sql = *sql_;
  const bool pg = loc_.backend == Backend::postgresql;
  try {
    // One station migrates at a time; the others wait, then find the work done. SQLite: BEGIN
    // IMMEDIATE takes the write lock before the version is read. PostgreSQL: a transaction-scoped
    // advisory lock (CREATE TABLE IF NOT EXISTS alone races on the catalogue's unique index).
    sql << (pg ? "BEGIN" : "BEGIN IMMEDIATE");
    try {
      if (pg) sql << "SELECT pg_advisory_xact_lock(7215011)";  // any constant: this is tumblerig's
      sql << "CREATE TABLE IF NOT EXISTS schema_migrations (version INTEGER PRIMARY KEY, applied_utc TEXT NOT NULL)";
      const int have = schema_version();
      if (have > kSchemaVersion)
        throw StoreError("store " + redacted(loc_) + ": schema version " + std::to_string(have) +
                         " is newer than this tumblerig's (" + std::to_string(kSchemaVersion) +
                         "): upgrade tumblerig before writing to it");
      // All missing migrations in the one transaction: a failure leaves the version it found.
      for (const Migration& m : migrations(loc_.backend)) {
        if (m.version <= have) continue;
        for (const std::string& stmt : m.statements) sql << stmt;
        const std::string now = utc_now();
        sql << "INSERT INTO schema_migrations (version, applied_utc) VALUES (:v, :t)", soci::use(m.version),
            soci::use(now);
      }
      sql << "COMMIT";
    } catch (...) {
      try {
        sql << "ROLLBACK";
      } catch (...) {
      }
      throw;
    }
  } catch (const StoreError&) {
    throw;
  } catch (const std::exception& e) {
    throw StoreError("store " + redacted(loc_) + ": cannot migrate the schema: " + e.what());
  }
}

}  // namespace tr::store
