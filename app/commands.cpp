#include "app/commands.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include <unistd.h>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "app/serials.hpp"
#include "config/canonical_json.hpp"
#include "config/recipe_parser.hpp"
#include "config/sha256.hpp"
#include "config/rig_config_parser.hpp"
#include "sequencer/abort_signal.hpp"
#include "sequencer/capture_log.hpp"
#include "sequencer/exit_codes.hpp"
#include "sequencer/junit.hpp"
#include "sequencer/recorded_analysis.hpp"
#include "sequencer/report.hpp"
#include "sequencer/report_html.hpp"
#include "sequencer/run_folder.hpp"
#include "sequencer/screening.hpp"
#include "sequencer/utc_time.hpp"
#include "station/build_station.hpp"
#include "store/db_sink.hpp"
#include "store/queue.hpp"
#include "store/retest.hpp"

namespace tr::app {

namespace fs = std::filesystem;
using sequencer::kExitInvalidInput;

namespace {

struct Inputs {
  config::Recipe recipe;
  config::RigConfig rig;
};

// All input checks happen here, before anything is opened or moved.
Inputs load_inputs(const Options& o) {
  Inputs in{config::load_recipe(o.recipe), o.rig.empty() ? config::default_sim_rig() : config::load_rig_config(o.rig)};
  config::check_rig_against_recipe(in.rig, in.recipe);
  return in;
}

// Who screens which lot with exactly which inputs: the hashes of the canonical recipe and rig
// config (config/canonical_json.hpp), read again here so the hash is of what was checked.
sequencer::RunIdentity run_identity(const Options& o, const Inputs& in) {
  sequencer::RunIdentity id;
  id.operator_name = o.operator_name;
  id.lot = o.lot;
  id.part_number = in.recipe.dut.part_number.value_or("");
  id.recipe_sha256 = config::sha256_hex(config::canonical_json_file(o.recipe));
  id.rig_file = in.rig.source;
  if (!o.rig.empty()) id.rig_sha256 = config::sha256_hex(config::canonical_json_file(o.rig));
  return id;
}

// --operator and --lot go into every record as given: one line of printable text.
std::string label_problem(const std::string& option, const std::string& v) {
  if (v.size() > 128) return option + ": at most 128 characters";
  for (unsigned char c : v)
    if (c < 0x20 || c == 0x7f) return option + ": control characters are not allowed";
  return "";
}

// A new folder under ./runs/, created exclusively (sequencer/run_folder.hpp): two runs started in
// the same second get two folders.
std::string new_run_dir(const std::string& recipe_name) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return sequencer::create_new_folder("runs/" + std::string(stamp) + "-" + (recipe_name.empty() ? "run" : recipe_name));
}

// The output folder: --out, else a new folder under ./runs/. "" when it exists and the outputs
// can be written there without touching an earlier run's (with --overwrite those are moved aside
// first), else what is wrong; checked before anything moves.
std::string make_output_dir(const Options& o, const std::string& default_name, const std::vector<std::string>& outputs,
                            std::string& dir) {
  if (o.out.empty()) {
    try {
      dir = new_run_dir(default_name);
    } catch (const std::exception& e) {
      return e.what();
    }
    return sequencer::prepare_output_dir(dir, outputs, false);
  }
  dir = o.out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create output folder " + dir + ": " + ec.message();
  std::string aside;
  const std::string why = sequencer::prepare_output_dir(dir, outputs, o.overwrite, &aside);
  if (why.empty() && !aside.empty()) spdlog::warn("--overwrite: the earlier outputs in {} were moved to {}", dir, aside);
  return why;
}

// stdout may be a pipe whose reader has gone (`tumblerig run … | head -1`): the run's files and
// exit code are what count, so a failed write to stdout is not an error.
template <class Print>
void to_stdout(Print&& print) {
  try {
    print();
  } catch (const std::exception&) {
  }
}

// The outputs asked for on the command line besides the run folder's own files.
std::vector<std::unique_ptr<sequencer::RecordSink>> extra_sinks(const Options& o) {
  std::vector<std::unique_ptr<sequencer::RecordSink>> v;
  if (!o.junit.empty()) v.push_back(sequencer::junit_sink(o.junit));
  return v;
}

// A record made without a screening run (an analysis, a station that could not be built): to
// report.json in `dir`, then to the extra sinks.
void deliver(sequencer::RunRecord& r, const std::string& dir, const Options& o) {
  sequencer::Sinks sinks;
  sinks.own(sequencer::report_json_sink(dir + "/report.json"));
  sinks.own(sequencer::report_html_sink(dir + "/report.html"));
  for (auto& s : extra_sinks(o)) sinks.own(std::move(s));
  sinks.run_finished(r);
}

void print_outcome(const sequencer::RunRecord& r, const std::string& timing) {
  fmt::print("outcome {}{}  report: {}\n", sequencer::to_string(r.outcome), timing,
             r.written_to.empty() ? "(not written)" : r.written_to);
  if (!r.error.empty()) fmt::print("error: {}\n", r.error);
  if (r.store && r.store->status == "written")
    fmt::print("store: written to {} ({} DUT tests)\n", r.store->db, r.store->dut_tests);
  else if (r.store && r.store->status == "queued")
    fmt::print("store: QUEUED, not in {} ({}); `tumblerig db sync` uploads it\n", r.store->db, r.store->error);
  // "not stored" (a lab run) is said in report.json only: a lab bench needs no line about it.
  std::fflush(stdout);
}

// |g| std per segment: raw -> eq. 3 (offsets) [-> full bias+scale calibration].
std::string g_norm_detail(const sequencer::DeviceRecord& d) {
  const auto* cal = d.calibration && d.calibration->fit.fitted ? &d.calibration->segments : nullptr;
  std::string detail;
  for (size_t s = 0; s < d.analysis.segments.size(); ++s) {
    const auto& seg = d.analysis.segments[s];
    detail += fmt::format("  {}: |g| std {:.4f} -> {:.4f}", config::to_char(seg.axis), seg.g_norm.std,
                          seg.g_norm_corrected.std);
    if (cal && s < cal->size()) detail += fmt::format(" (cal {:.4f})", (*cal)[s].g_norm_calibrated.std);
    detail += " m/s^2";
  }
  return detail;
}

// What failed, as each check says it: "  failed: bias_y = −1.02 m/s² (−104 mg), limit ±60 mg (fit)".
std::string failed_checks(const sequencer::DeviceRecord& d) {
  std::string out;
  for (const auto& c : d.checks)
    if (!c.passed) out += (out.empty() ? "  failed: " : "; ") + (c.message.empty() ? c.name : c.message);
  return out;
}

void print_run_verdicts(const sequencer::RunRecord& r) {
  for (const auto& d : r.devices) {
    std::string detail = g_norm_detail(d);
    if (!d.error.empty()) detail += "  (" + d.error + ")";
    detail += failed_checks(d);
    if (d.marginal()) detail += "  [marginal: a check within 2u of its limit]";
    fmt::print("{:<8} {:<8} {:<6} {}  {}{}\n", d.spec.id, config::to_string(d.spec.model), d.spec.bus,
               hal::hex8(d.spec.address), sequencer::to_string(d.outcome), detail);
  }
  print_outcome(r, fmt::format("  (rig time {:.1f} s, wall {:.3f} s)", r.rig_s, r.wall_s));
}

void print_analysis_verdicts(const sequencer::RunRecord& r) {
  for (const auto& d : r.devices)
    fmt::print("{:<8} {:<8} {}{}{}\n", d.spec.id, config::to_string(d.spec.model), sequencer::to_string(d.outcome),
               d.error.empty() ? "" : "  (" + d.error + ")", failed_checks(d));
  print_outcome(r, "");
}

// Where this station's queued runs are: ./runs (the default run folders) and the folder --out's
// run folder sits in.
std::vector<std::string> queue_roots(const Options& o) {
  std::vector<std::string> roots{"runs"};
  if (!o.out.empty()) roots.push_back(fs::path(o.out).lexically_normal().parent_path().string());
  for (auto& r : roots)
    if (r.empty()) r = ".";
  return roots;
}

// The retest policy (issue 11 item 4), before anything moves: each serial's earlier tests from the
// store and the queue give its attempt number; a serial that passed (without --retest) or that
// was tested retest.max_attempts times already is refused. A store that cannot be reached does
// not stop the line: the queue alone counts, and the records say the attempt is not confirmed.
std::string apply_retest_policy(const Options& o, const Inputs& in, std::map<std::string, sequencer::DutIdentity>& duts) {
  std::unique_ptr<store::Store> db;
  try {
    db = store::Store::open(store_locator(o, in.rig));
  } catch (const std::exception& e) {
    spdlog::warn("results store: {}; attempt numbers count only this station's queue (not confirmed)", e.what());
  }
  std::vector<std::string> serials;
  for (const auto& [id, d] : duts)
    if (!d.serial.empty()) serials.push_back(d.serial);
  const auto earlier = store::earlier_tests(db.get(), serials, queue_roots(o));
  const int max = in.recipe.retest.max_attempts;
  std::string latest;  // the latest earlier start of any of these serials
  for (auto& [id, d] : duts) {
    if (d.serial.empty()) continue;
    const auto& e = earlier.at(d.serial);
    if (e.passed && !o.retest)
      return fmt::format("serial {} (socket {}) already passed ({} earlier test{}): pass --retest to test it again",
                         d.serial, d.socket_label, e.tests, e.tests == 1 ? "" : "s");
    if (e.tests >= max)
      return fmt::format("serial {} (socket {}) was tested {} times already: the recipe's retest.max_attempts is {}",
                         d.serial, d.socket_label, e.tests, max);
    d.attempt = e.tests + 1;
    d.attempt_confirmed = db != nullptr;
    latest = std::max(latest, e.last_started_utc);
  }
  // A DUT test is keyed by serial, station, socket and start second. A real run takes minutes, but
  // a simulated one can end within the second it started: wait for the next second rather than
  // give a retest the key of the test before it.
  while (!latest.empty() && sequencer::iso8601_utc(sequencer::wall_now_seconds()) <= latest)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return "";
}

}  // namespace

std::string store_locator(const Options& o, const config::RigConfig& rig) { return o.db.empty() ? rig.store.db : o.db; }

std::optional<std::string> store_locator(const Options& o) {
  if (!o.db.empty()) return o.db;
  try {
    return (o.rig.empty() ? config::default_sim_rig() : config::load_rig_config(o.rig)).store.db;
  } catch (const config::ConfigError& e) {
    std::cerr << e.what() << '\n';
    return std::nullopt;
  }
}

int cmd_db_sync(const Options& o) {
  const auto located = store_locator(o);
  if (!located) return kExitInvalidInput;
  const std::string loc = *located;
  const std::vector<std::string> roots = o.sync_dirs.empty() ? std::vector<std::string>{"runs"} : o.sync_dirs;
  std::unique_ptr<store::Store> db;
  try {
    db = store::Store::open(loc);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\nnothing was uploaded; the queue is unchanged.\n";
    return sequencer::kExitError;
  }
  const auto res = store::sync_pending(*db, roots);
  for (const auto& e : res.errors) std::cerr << "db sync: " << e << '\n';
  fmt::print("db sync: {} run{} uploaded into {} ({} runs, {} DUT tests, {} measurements, {} stops inserted); {} still queued\n",
             res.uploaded, res.uploaded == 1 ? "" : "s", store::redacted(db->locator()), res.inserted.runs,
             res.inserted.dut_tests, res.inserted.measurements, res.inserted.stops, res.failed);
  return res.failed ? sequencer::kExitError : sequencer::kExitPass;
}

int cmd_validate(const Options& o) {
  try {
    const auto in = load_inputs(o);
    int stops = 0;
    for (const auto& s : in.recipe.segments) stops += static_cast<int>(s.angles_deg.size());
    fmt::print("{}: valid ({} devices, {} segments, {} stops; rig {})\n", o.recipe, in.recipe.devices.size(),
               in.recipe.segments.size(), stops, in.rig.source);
    return sequencer::kExitPass;
  } catch (const config::ConfigError& e) {
    std::cerr << e.what() << '\n';
    return kExitInvalidInput;
  }
}

ScreeningResult screen_fixture(const Options& o, const Prompt& prompt, const ScreeningHooks& hooks) {
  ScreeningResult res;
  Inputs in;
  std::map<std::string, sequencer::DutIdentity> duts;
  sequencer::RunIdentity identity;
  try {
    in = load_inputs(o);
    for (const auto& [option, v] : {std::pair{"--operator", &o.operator_name}, std::pair{"--lot", &o.lot}})
      if (const std::string why = label_problem(option, *v); !why.empty()) throw SerialError(why);
    identity = run_identity(o, in);
    // Every socket gets its serial before anything is created or moved.
    duts = assign_serials(in.recipe, in.rig, {o.serials, o.serials_file, o.no_serials}, prompt);
    if (!o.no_serials)
      if (const std::string why = apply_retest_policy(o, in, duts); !why.empty()) throw SerialError(why);
  } catch (const config::ConfigError& e) {
    res.refused = e.what();
    return res;
  } catch (const SerialError& e) {
    res.refused = e.what();
    return res;
  }
  if (const std::string why = make_output_dir(o, in.recipe.name, sequencer::kRunOutputs, res.dir); !why.empty()) {
    res.refused = why;
    return res;
  }
  if (hooks.folder_ready) hooks.folder_ready(res.dir);
  const auto extra = extra_sinks(o);
  // The store after report.json: a lab run's report says nothing was stored, and never opens it.
  const auto db_sink = store::db_sink(store_locator(o, in.rig), res.dir);
  sequencer::RunOptions opt;
  opt.out_dir = res.dir;
  opt.sinks.push_back(db_sink.get());
  for (const auto& s : extra) opt.sinks.push_back(s.get());
  if (!o.capture_mode.empty())
    opt.capture_mode = o.capture_mode == "fifo" ? sequencer::CaptureMode::fifo : sequencer::CaptureMode::poll;
  opt.abort = &sequencer::install_abort_signals();
  opt.progress = !o.quiet;
  opt.progress_hook = hooks.progress;
  opt.write_offset_registers = o.write_offsets;
  opt.identity = identity;
  opt.duts = duts;
  std::optional<sequencer::Station> station;
  try {
    station.emplace(station::build_station(in.rig, in.recipe));
  } catch (const std::exception& e) {
    // The station could not be built (missing GPIO chip, bus, permissions): nothing moved.
    spdlog::error("station: {}", e.what());
    auto r = sequencer::new_record(in.recipe, in.rig.kind, in.rig.station);
    r.identity = identity;  // no devices were tested: no per-DUT records
    r.outcome = sequencer::Outcome::error;
    r.error = std::string("station: ") + e.what() + "; nothing was moved";
    deliver(r, res.dir, o);
    res.record = std::move(r);
    res.exit_code = sequencer::exit_code(*res.record);
    return res;
  }
  res.record = sequencer::run_screening(in.recipe, *station, opt);
  res.exit_code = sequencer::exit_code(*res.record);
  return res;
}

int cmd_run(const Options& o) {
  // The terminal is asked only when stdin is one (a scanner is a keyboard), never a pipe or /dev/null.
  Prompt prompt;
  if (::isatty(STDIN_FILENO)) prompt = {&std::cin, &std::cerr};
  const auto res = screen_fixture(o, prompt, {});
  if (!res.refused.empty()) {
    std::cerr << res.refused << "\nnothing was moved.\n";
    return kExitInvalidInput;
  }
  to_stdout([&] { print_run_verdicts(*res.record); });
  return res.exit_code;
}

int cmd_analyze(const Options& o) {
  config::Recipe recipe;
  sequencer::RecordedCapture recorded;
  try {
    recipe = config::load_recipe(o.recipe);
    recorded = sequencer::read_capture(o.capture, recipe);
  } catch (const std::exception& e) {  // a config::ConfigError or a malformed capture
    std::cerr << e.what() << '\n';
    return kExitInvalidInput;
  }
  if (recorded.cut_row_line)
    spdlog::warn("{}:{}: the last row is cut (a crash or kill mid-write): ignored", o.capture, recorded.cut_row_line);
  std::string dir;
  if (const std::string why = make_output_dir(o, recipe.name + "-analysis", sequencer::kAnalysisOutputs, dir);
      !why.empty()) {
    std::cerr << why << '\n';
    return kExitInvalidInput;
  }
  auto r = sequencer::analyse_recorded(recipe, recorded.devices, o.capture);
  deliver(r, dir, o);
  to_stdout([&] { print_analysis_verdicts(r); });
  return sequencer::exit_code(r);
}

}  // namespace tr::app
