#pragma once
// The throwaway PostgreSQL cluster (tests/pg/pg_cluster.sh) as the C++ tests use it.
//   PgCluster::shared()          the ctest fixture's cluster (FIXTURES_REQUIRED pg_cluster, which
//                                sets TUMBLERIG_PG_STATE); run outside ctest, the binary starts one
//                                of its own, stopped at exit, so that it still tests PostgreSQL
//   PgCluster::start_private(d)  a cluster of the caller's own, for a test that stops and restarts
//                                the database mid-test (store-and-forward) without taking the
//                                shared one away from tests running beside it (ctest -j2)
//   createdb(name)               a fresh database of that name (dropped first): its URI
//   pause() / resume()           the database goes down / comes back, same socket and port
//   psql(uri, sql)               an independent SQL client (tab-separated rows, no headers)
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#ifndef TUMBLERIG_PG_CLUSTER_SH
#error "define TUMBLERIG_PG_CLUSTER_SH (tests/pg/CMakeLists.txt: tr_pg_test)"
#endif

namespace tr_test {

class PgCluster {
 public:
  // The fixture's cluster, or (outside ctest) one started for this process.
  static PgCluster& shared() {
    static std::unique_ptr<PgCluster> c = [] {
      if (const char* s = std::getenv("TUMBLERIG_PG_STATE"); s && *s) {
        return std::unique_ptr<PgCluster>(new PgCluster(s, false));
      }
      const auto dir = std::filesystem::temp_directory_path() / ("tumblerig-pg-own-" + std::to_string(::getpid()));
      return start_private(dir / "state");
    }();
    return *c;
  }

  // A cluster of the caller's own; stopped and removed when the object goes.
  static std::unique_ptr<PgCluster> start_private(const std::filesystem::path& state) {
    std::filesystem::create_directories(state.parent_path());
    control("start " + q(state.string()));
    return std::unique_ptr<PgCluster>(new PgCluster(state.string(), true));
  }

  ~PgCluster() {
    if (owned_) {
      try {
        control("stop " + q(state_));
      } catch (...) {  // a destructor does not throw; the folder under /tmp is all that is left
      }
    }
  }
  PgCluster(const PgCluster&) = delete;
  PgCluster& operator=(const PgCluster&) = delete;

  // Database names: lower-case [a-z0-9_]. Tests name theirs after themselves, so that two test
  // processes sharing the fixture's cluster never share a database.
  std::string createdb(const std::string& name) const {
    std::string out = control("createdb " + q(state_) + " " + q(name));
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    return out;
  }
  std::string uri(const std::string& db) const {
    return "postgresql:///" + db + "?host=" + value("sockdir") + "&port=" + value("port") + "&user=postgres";
  }
  std::string conninfo(const std::string& db) const {
    return "dbname=" + db + " host=" + value("sockdir") + " port=" + value("port") + " user=postgres";
  }
  void pause() const { control("pause " + q(state_)); }
  void resume() const { control("resume " + q(state_)); }

  // psql's output of `sql` on `db_uri`: rows as lines, fields tab-separated; throws on an error.
  std::string psql(const std::string& db_uri, const std::string& sql) const {
    return run(q(value("bindir") + "/psql") + " -X -q -A -t -F '\t' -v ON_ERROR_STOP=1 " + q(db_uri) + " -c " + q(sql));
  }

  const std::string& state_file() const { return state_; }
  std::string value(const std::string& key) const {
    const auto it = kv_.find(key);
    if (it == kv_.end()) throw std::runtime_error("pg cluster state " + state_ + " has no " + key);
    return it->second;
  }

  static std::string q(const std::string& s) {  // one shell word
    std::string r = "'";
    for (char c : s) r += (c == '\'') ? std::string("'\\''") : std::string(1, c);
    return r + "'";
  }

 private:
  PgCluster(std::string state, bool owned) : state_(std::move(state)), owned_(owned) {
    std::ifstream f(state_);
    if (!f) throw std::runtime_error("no pg cluster state file " + state_ + " (did the fixture pg_cluster_start run?)");
    std::string line;
    while (std::getline(f, line)) {
      const auto eq = line.find('=');
      if (eq == std::string::npos) continue;
      std::string v = line.substr(eq + 1);
      if (v.size() >= 2 && v.front() == '\'' && v.back() == '\'') v = v.substr(1, v.size() - 2);
      kv_[line.substr(0, eq)] = v;
    }
  }

  static std::string control(const std::string& args) {
    return run(q(TUMBLERIG_PG_CLUSTER_SH) + " " + args);
  }

  static std::string run(const std::string& cmd) {
    std::string out;
    FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
    if (!p) throw std::runtime_error("cannot run: " + cmd);
    std::array<char, 4096> buf{};
    size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
    const int st = ::pclose(p);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) throw std::runtime_error("failed: " + cmd + "\n" + out);
    return out;
  }

  std::string state_;
  bool owned_;
  std::map<std::string, std::string> kv_;
};

}  // namespace tr_test
