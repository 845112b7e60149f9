// tumblerig_store_bench: the results store's speed figures for the README (issue 11, "Speed"):
//   - `yield` and `spc` (queries + computation, and the whole command) over N stored DUT tests
//     (default 100 000, with the default screening's 24 checks and 48 stops each);
//   - the cost of writing one run's rows (8 DUTs) against the default screening's cycle (~301 s).
// On SQLite (a file in a temporary folder) and on PostgreSQL: a throwaway cluster of its own
// (tests/pg/pg_cluster.sh --durable: PostgreSQL's default fsync and commit settings), or --pg LOC.
//   tumblerig_store_bench [--tests N] [--no-stops] [--pg LOC | --no-pg] [--keep DIR]
// A benchmark, not a test: it prints figures and fails only when something does not work.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <soci/soci.h>
#include <sys/wait.h>
#include <unistd.h>

#include "quality/spc.hpp"
#include "quality/store_query.hpp"
#include "quality/yield.hpp"
#include "store/store.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kDefaultCycleS = 301.3;  // eol_8dut's rig time per run (README "Screening power")
constexpr int kDutsPerRun = 8;

// The default screening's checks per DUT (tests/e2e/golden/default_report.json): name, segment.
const std::vector<std::pair<std::string, std::string>> kChecks = {
    {"g_norm_std", "Z"},       {"g_norm_std", "Y"},       {"g_norm_corrected_std", "Z"},
    {"g_norm_corrected_std", "Y"}, {"bias_x", ""},        {"bias_y", ""},
    {"bias_z", ""},            {"sensitivity_x", ""},     {"sensitivity_y", ""},
    {"sensitivity_z", ""},     {"cross_axis_xy", ""},     {"cross_axis_xz", ""},
    {"noise_density_x", ""},   {"noise_density_y", ""},   {"noise_density_z", ""},
    {"self_test_x", ""},       {"self_test_y", ""},       {"self_test_z", ""},
    {"stuck_x", ""},           {"stuck_y", ""},           {"stuck_z", ""},
    {"saturation_x", ""},      {"saturation_y", ""},      {"saturation_z", ""}};
constexpr int kStopsPerSegment = 24;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string utc(long long seconds) {  // seconds after 2026-01-01T00:00:00Z
  const std::time_t t = 1767225600 + seconds;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

uint64_t mix(uint64_t x) {  // splitmix64: deterministic values without a generator's state
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
double unit(uint64_t k) { return static_cast<double>(mix(k) >> 11) / 9007199254740992.0; }

// One DUT test of the synthetic line: 2 stations, 8 sockets, ~95 % first-pass, retests of fails.
struct Synth {
  long long id;
  std::string serial, station, started, outcome, model, lot;
  int socket, attempt;
};

Synth synth(long long i) {  // i = 0..N-1; every run is 8 consecutive i, 150 s apart per station
  Synth s;
  s.id = i + 1;
  const long long run = i / kDutsPerRun;
  s.socket = static_cast<int>(i % kDutsPerRun) + 1;
  s.station = run % 2 ? "B" : "A";
  s.started = utc(run * 160);
  // 5 % of DUT tests are retests of the serial tested 40 runs earlier on the same socket.
  const bool retest = unit(i * 3 + 1) < 0.05 && i >= 40 * kDutsPerRun;
  const long long serial_of = retest ? i - 40 * kDutsPerRun : i;
  char sn[24];
  std::snprintf(sn, sizeof sn, "SN%08lld", serial_of);
  s.serial = sn;
  s.attempt = retest ? 2 : 1;
  const double u = unit(i * 3 + 2);
  s.outcome = u < 0.92 ? "PASS" : u < 0.985 ? "FAIL" : u < 0.995 ? "ERROR" : "ABORTED";
  s.model = (serial_of / 1000) % 2 ? "lsm9ds1" : "mpu9250";
  s.lot = "L" + std::to_string(serial_of / 5000);
  return s;
}

// Multi-row INSERTs of literal rows (the same SQL text on both backends): the fill takes seconds,
// not the minutes of one round trip per row.
class BatchInsert {
 public:
  BatchInsert(soci::session& sql, std::string head) : sql_(sql), head_(std::move(head)) {}
  ~BatchInsert() { flush(); }
  void add(const std::string& values) {
    buf_ += (n_ ? "," : "") + std::string("(") + values + ")";
    if (++n_ == 500) flush();
  }
  void flush() {
    if (n_ == 0) return;
    sql_ << head_ + " VALUES " + buf_;
    buf_.clear();
    n_ = 0;
  }

 private:
  soci::session& sql_;
  std::string head_, buf_;
  int n_ = 0;
};

std::string q(const std::string& s) { return "'" + s + "'"; }

void fill(tr::store::Store& store, long long n, bool stops) {
  soci::session& sql = store.session();
  const double t0 = now_s();
  const long long runs = (n + kDutsPerRun - 1) / kDutsPerRun;
  for (long long r0 = 0; r0 < runs; r0 += 500) {
    soci::transaction tx(sql);
    {
      BatchInsert ins(sql, "INSERT INTO runs (id, run_key, station, recipe_name, recipe_sha256, tool_version, lot, "
                           "started_utc, finished_utc, outcome)");
      for (long long r = r0; r < std::min(runs, r0 + 500); ++r) {
        const Synth s = synth(r * kDutsPerRun);
        ins.add(std::to_string(r + 1) + "," + q(s.station + "/" + s.started + "/run" + std::to_string(r)) + "," +
                q(s.station) + ",'eol_8dut','0123abcd','0.1.0'," + q(s.lot) + "," + q(s.started) + "," +
                q(s.started) + ",'PASS'");
      }
    }
    BatchInsert duts(sql, "INSERT INTO dut_tests (id, run_id, serial, model, device_id, station, socket_label, "
                          "socket_number, lot, attempt, started_utc, finished_utc, outcome, marginal, record_sha256)");
    BatchInsert meas(sql, "INSERT INTO measurements (dut_test_id, check_name, segment, value, limit_low, limit_high, "
                          "comparison, units, u, passed, marginal)");
    BatchInsert stop(sql, "INSERT INTO stops (dut_test_id, segment, angle_deg, g_norm_mps2)");
    for (long long i = r0 * kDutsPerRun; i < std::min(n, (r0 + 500) * kDutsPerRun); ++i) {
      const Synth s = synth(i);
      duts.add(std::to_string(s.id) + "," + std::to_string(i / kDutsPerRun + 1) + "," + q(s.serial) + "," +
               q(s.model) + ",'dut" + std::to_string(s.socket) + "'," + q(s.station) + ",'S" + std::to_string(s.socket) +
               "'," + std::to_string(s.socket) + "," + q(s.lot) + "," + std::to_string(s.attempt) + "," + q(s.started) +
               "," + q(s.started) + "," + q(s.outcome) + ",0,'sha'");
    }
    duts.flush();  // before the rows that reference them
    for (long long i = r0 * kDutsPerRun; i < std::min(n, (r0 + 500) * kDutsPerRun); ++i) {
      const Synth s = synth(i);
      const bool fail = s.outcome == "FAIL";
      const size_t failing = mix(i) % kChecks.size();
      for (size_t c = 0; c < kChecks.size(); ++c) {
        const double v = 0.1 * (unit(i * 31 + c) - 0.5) + 0.01 * unit(c);
        const bool passed = !(fail && c == failing);
        meas.add(std::to_string(s.id) + "," + q(kChecks[c].first) + "," + q(kChecks[c].second) + "," + num(v) +
                 ",-0.1,0.1,'in','m/s^2',0.001," + (passed ? "1" : "0") + ",0");
      }
      if (stops) {
        for (const char* seg : {"Z", "Y"})
          for (int k = 0; k < kStopsPerSegment; ++k)
            stop.add(std::to_string(s.id) + "," + q(seg) + "," + num(15.0 * k) + "," + num(9.80665 + 0.01 * unit(i + k)));
      }
    }
    meas.flush();
    stop.flush();
    tx.commit();
  }
  if (store.backend() == tr::store::Backend::postgresql) {
    // The rows above carry their ids: the sequences go past them for the inserts that follow.
    sql << "SELECT setval(pg_get_serial_sequence('runs', 'id'), (SELECT MAX(id) FROM runs))";
    sql << "SELECT setval(pg_get_serial_sequence('dut_tests', 'id'), (SELECT MAX(id) FROM dut_tests))";
    sql << "ANALYZE";
  } else {
    sql << "ANALYZE";
  }
  std::printf("  filled %lld DUT tests (%zu checks%s each) in %.1f s\n", n, kChecks.size(),
              stops ? ", 48 stops" : "", now_s() - t0);
}

// One run's rows as the run's DB sink writes them: one transaction, INSERT ... ON CONFLICT DO
// NOTHING on the unique keys, then the ids looked up (store-schema.md, "Idempotent upload").
void write_one_run(tr::store::Store& store, long long run_no) {
  soci::session& sql = store.session();
  const std::string started = utc(10'000'000 + run_no * 160), station = "C";
  const std::string key = station + "/" + started + "/bench" + std::to_string(run_no);
  soci::transaction tx(sql);
  sql << "INSERT INTO runs (run_key, station, recipe_name, recipe_sha256, tool_version, started_utc, finished_utc, "
         "outcome) VALUES (:k, :s, 'eol_8dut', '0123abcd', '0.1.0', :t, :t2, 'PASS') ON CONFLICT DO NOTHING",
      soci::use(key), soci::use(station), soci::use(started), soci::use(started);
  long long run_id = 0;
  sql << "SELECT id FROM runs WHERE run_key = :k", soci::use(key), soci::into(run_id);
  for (int d = 1; d <= kDutsPerRun; ++d) {
    const std::string serial = "BENCH" + std::to_string(run_no * kDutsPerRun + d), label = "S" + std::to_string(d);
    sql << "INSERT INTO dut_tests (run_id, serial, model, device_id, station, socket_label, socket_number, attempt, "
           "started_utc, finished_utc, outcome, marginal, record_sha256) VALUES (:r, :sn, 'mpu9250', 'dut', :st, :lab, "
           ":num, 1, :t, :t2, 'PASS', 0, 'sha') ON CONFLICT DO NOTHING",
        soci::use(run_id), soci::use(serial), soci::use(station), soci::use(label), soci::use(d), soci::use(started),
        soci::use(started);
    long long dut_id = 0;
    sql << "SELECT id FROM dut_tests WHERE serial = :sn AND station = :st AND socket_number = :num AND started_utc = :t",
        soci::use(serial), soci::use(station), soci::use(d), soci::use(started), soci::into(dut_id);
    // The measurements and stops as bulk statements (one prepared statement, the rows as vectors).
    std::vector<long long> ids(kChecks.size(), dut_id);
    std::vector<std::string> names, segs;
    std::vector<double> values;
    for (size_t c = 0; c < kChecks.size(); ++c) {
      names.push_back(kChecks[c].first);
      segs.push_back(kChecks[c].second);
      values.push_back(0.01 * static_cast<double>(c));
    }
    sql << "INSERT INTO measurements (dut_test_id, check_name, segment, value, limit_low, limit_high, comparison, "
           "units, u, passed, marginal) VALUES (:d, :c, :s, :v, -0.1, 0.1, 'in', 'm/s^2', 0.001, 1, 0) "
           "ON CONFLICT DO NOTHING",
        soci::use(ids), soci::use(names), soci::use(segs), soci::use(values);
    std::vector<long long> sid(2 * kStopsPerSegment, dut_id);
    std::vector<std::string> sseg;
    std::vector<double> angle, g;
    for (const char* seg : {"Z", "Y"})
      for (int k = 0; k < kStopsPerSegment; ++k) {
        sseg.push_back(seg);
        angle.push_back(15.0 * k);
        g.push_back(9.80665);
      }
    sql << "INSERT INTO stops (dut_test_id, segment, angle_deg, g_norm_mps2) VALUES (:d, :s, :a, :g) "
           "ON CONFLICT DO NOTHING",
        soci::use(sid), soci::use(sseg), soci::use(angle), soci::use(g);
  }
  tx.commit();
}

struct Timing {
  double median, max;
};
Timing time_it(int reps, const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now_s();
    f();
    t.push_back(now_s() - t0);
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t.back()};
}

int shell(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string sh_q(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

void bench(const std::string& name, const std::string& locator, long long n, bool stops) {
  std::printf("\n%s (%s)\n", name.c_str(), locator.c_str());
  auto store = tr::store::Store::open(locator);
  fill(*store, n, stops);
  soci::session& sql = store->session();
  const int reps = 5;
  tr::quality::YieldSummary summary;
  const Timing y = time_it(reps, [&] { summary = tr::quality::summarize_yield(tr::quality::fetch_yield_rows(sql, {})); });
  std::printf("  yield, all %lld tests (query + computation): median %.3f s, max %.3f s  [tested %lld, FPY %.4f, "
              "LPY %.4f, %zu checks in the Pareto]\n",
              static_cast<long long>(summary.total.tests), y.median, y.max, static_cast<long long>(summary.total.tested),
              summary.total.fpy, summary.total.lpy, summary.pareto.size());
  tr::quality::Filters st;
  st.station = "A";
  st.since = utc((n / kDutsPerRun) * 160 - 86400);  // the last day
  const Timing ys = time_it(reps, [&] { summary = tr::quality::summarize_yield(tr::quality::fetch_yield_rows(sql, st)); });
  std::printf("  yield --station A --since <the last day> (%lld tests): median %.3f s, max %.3f s\n",
              static_cast<long long>(summary.total.tests), ys.median, ys.max);
  for (long long last : {100LL, 1000LL, 10000LL}) {
    size_t got = 0;
    const Timing s = time_it(reps, [&] {
      const auto series = tr::quality::fetch_spc_series(sql, "bias_x", "", last, {});
      std::vector<double> v;
      for (const auto& p : series.points) v.push_back(p.value);
      got = tr::quality::compute_spc(v, series.limits).n;
    });
    std::printf("  spc bias_x --last %lld (%zu points): median %.4f s, max %.4f s\n", last, got, s.median, s.max);
  }
  const std::string bin = TUMBLERIG_BINARY;
  const Timing cy = time_it(reps, [&] {
    if (shell(bin + " yield --json --db " + sh_q(locator) + " >/dev/null") != 0) throw std::runtime_error("yield failed");
  });
  const Timing cs = time_it(reps, [&] {
    if (shell(bin + " spc bias_x --json --db " + sh_q(locator) + " >/dev/null") != 0) throw std::runtime_error("spc failed");
  });
  std::printf("  the commands, process start to exit: tumblerig yield --json %.3f s (max %.3f), tumblerig spc "
              "bias_x --json %.3f s (max %.3f)\n",
              cy.median, cy.max, cs.median, cs.max);
  long long run_no = 0;
  const Timing w = time_it(21, [&] { write_one_run(*store, run_no++); });
  std::printf("  one run's rows (1 run, 8 DUT tests, %zu measurements, %d stops; one transaction): median %.1f ms, "
              "max %.1f ms = %.4f %% of the default screening's %.1f s cycle\n",
              kDutsPerRun * kChecks.size(), kDutsPerRun * 2 * kStopsPerSegment, 1e3 * w.median, 1e3 * w.max,
              100 * w.median / kDefaultCycleS, kDefaultCycleS);
}

}  // namespace

int main(int argc, char** argv) {
  long long n = 100000;
  bool stops = true, pg = true;
  std::string pg_loc, keep;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--tests" && i + 1 < argc) {
      n = std::stoll(argv[++i]);
    } else if (a == "--no-stops") {
      stops = false;
    } else if (a == "--no-pg") {
      pg = false;
    } else if (a == "--pg" && i + 1 < argc) {
      pg_loc = argv[++i];
    } else if (a == "--keep" && i + 1 < argc) {
      keep = argv[++i];
    } else {
      std::fprintf(stderr, "usage: tumblerig_store_bench [--tests N] [--no-stops] [--pg LOC | --no-pg] [--keep DIR]\n");
      return 2;
    }
  }
  const fs::path dir = keep.empty() ? fs::temp_directory_path() / ("tumblerig-store-bench-" + std::to_string(::getpid()))
                                    : fs::path(keep);
  fs::create_directories(dir);
  const std::string state = (dir / "pg.state").string();
  const std::string cluster = std::string(TUMBLERIG_SOURCE_DIR) + "/tests/pg/pg_cluster.sh";
  int rc = 0;
  bool started = false;
  try {
    std::printf("tumblerig_store_bench: %lld DUT tests per store\n", n);
    const fs::path db = dir / "bench.db";
    fs::remove(db);
    fs::remove(dir / "bench.db-journal");
    bench("SQLite", db.string(), n, stops);
    if (pg) {
      if (pg_loc.empty()) {
        if (shell(sh_q(cluster) + " start " + sh_q(state) + " --durable") != 0)
          throw std::runtime_error("could not start the throwaway PostgreSQL cluster");
        started = true;
        std::string out;
        FILE* p = ::popen((sh_q(cluster) + " createdb " + sh_q(state) + " bench").c_str(), "r");
        char buf[512];
        while (p && std::fgets(buf, sizeof buf, p)) out += buf;
        if (p) ::pclose(p);
        while (!out.empty() && out.back() == '\n') out.pop_back();
        pg_loc = out;
      }
      bench("PostgreSQL", pg_loc, n, stops);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tumblerig_store_bench: %s\n", e.what());
    rc = 1;
  }
  if (started) shell(sh_q(cluster) + " stop " + sh_q(state));
  if (keep.empty()) fs::remove_all(dir);
  return rc;
}
