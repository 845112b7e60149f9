#pragma once
// Shared helpers of the end-to-end tests: fixtures by name, temporary run folders, running the
// real screening on the simulated rig.
#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "sequencer/capture_log.hpp"
#include "sequencer/screening.hpp"
#include "station/build_station.hpp"

namespace e2e {

inline std::string fixture(const std::string& rel) { return std::string(TUMBLERIG_SOURCE_DIR) + "/fixtures/" + rel; }

inline std::filesystem::path fresh_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("tumblerig-e2e-" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

inline size_t count_lines(const std::filesystem::path& p) {
  std::ifstream f(p);
  size_t n = 0;
  std::string line;
  while (std::getline(f, line)) ++n;
  return n;
}

// The tumblerig binary as a production line and CI call it.
struct CliResult {
  int code = -1;
  std::string out;  // stdout, and stderr too unless asked for stdout only
};

// Runs a shell command line and collects its output and exit code.
inline CliResult run_shell(const std::string& cmdline, bool stdout_only = false) {
  const std::string cmd = cmdline + (stdout_only ? " 2>/dev/null" : " 2>&1");
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline CliResult run_cli(const std::string& args, bool stdout_only = false) {
  const std::string launcher = TUMBLERIG_LAUNCHER;
  return run_shell((launcher.empty() ? "" : launcher + " ") + TUMBLERIG_BINARY + " " + args, stdout_only);
}

inline std::string q(const std::string& s) { return "'" + s + "'"; }  // one shell word

struct Run {
  tr::sequencer::RunRecord report;
  std::filesystem::path dir;
};

// A DUT's check by name (throws when it has none), the names of the failed ones, and every
// check's message (with the DUT's error first) for a failure's diagnostics.
inline const tr::sequencer::Check& check(const tr::sequencer::DeviceRecord& d, const std::string& name) {
  for (const auto& c : d.checks)
    if (c.name == name) return c;
  throw std::runtime_error("no check " + name);
}

inline std::set<std::string> failed(const tr::sequencer::DeviceRecord& d) {
  std::set<std::string> out;
  for (const auto& c : d.checks)
    if (!c.passed) out.insert(c.name);
  return out;
}

inline std::string messages(const tr::sequencer::DeviceRecord& d) {
  std::string out = d.error.empty() ? "" : d.error + "\n";
  for (const auto& c : d.checks) out += c.message + "\n";
  return out;
}

inline Run screen(const tr::config::Recipe& recipe, const tr::config::RigConfig& rig, const std::string& name,
                  tr::sequencer::RunOptions opt = {}) {
  tr::config::check_rig_against_recipe(rig, recipe);
  Run r;
  r.dir = fresh_dir(name);
  opt.out_dir = r.dir.string();
  opt.progress = false;
  auto st = tr::station::build_station(rig, recipe);
  r.report = tr::sequencer::run_screening(recipe, st, opt);
  return r;
}

// A tumblerig process of our own (fork + exec), for tests that signal or kill it, give it an
// environment, a working folder, stdout to a file or a file-size limit (a "full disk").
struct Spawn {
  std::vector<std::string> args;               // after the binary
  std::vector<std::string> env;                // NAME=VALUE, added
  std::string cwd;                             // "" = ours
  std::string out_file = "/dev/null";          // stdout and stderr
  long long fsize_limit = -1;                  // RLIMIT_FSIZE in bytes (SIGXFSZ ignored: writes fail EFBIG)
};

inline pid_t spawn(const Spawn& s) {
  std::vector<std::string> argv_s;
  const std::string launcher = TUMBLERIG_LAUNCHER;
  if (!launcher.empty()) argv_s.push_back(launcher);
  argv_s.push_back(TUMBLERIG_BINARY);
  argv_s.insert(argv_s.end(), s.args.begin(), s.args.end());
  const pid_t pid = fork();
  if (pid != 0) return pid;
  if (!s.cwd.empty() && chdir(s.cwd.c_str()) != 0) _exit(126);
  FILE* out = std::freopen(s.out_file.c_str(), "w", stdout);
  if (!out || dup2(fileno(stdout), 2) < 0) _exit(126);
  for (const auto& e : s.env) putenv(const_cast<char*>(e.c_str()));
  if (s.fsize_limit >= 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // survives exec: a write past the limit fails instead of killing
    const rlimit lim{static_cast<rlim_t>(s.fsize_limit), static_cast<rlim_t>(s.fsize_limit)};
    setrlimit(RLIMIT_FSIZE, &lim);
  }
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  _exit(127);
}

inline int wait_status(pid_t pid) {
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  return st;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

// The folder guarantees (README "Run folders") of a run folder in any state a run can leave it
// in, killed or not: "" when they hold, else which one does not.
//  - capture.csv, if there, starts with the header and holds whole 7-column rows; only a last line
//    without '\n' may be cut (read_capture ignores it);
//  - report.json is absent, or it parses and names the capture beside it: same rows, bytes, hash.
inline std::string folder_invariants(const std::filesystem::path& dir, bool* cut_row = nullptr) {
  namespace fs = std::filesystem;
  if (fs::exists(dir / "report.json.tmp")) return "a fixed-name report.json.tmp is there";
  std::string cap;
  const bool have_capture = fs::exists(dir / "capture.csv");
  if (have_capture) {
    cap = slurp(dir / "capture.csv");
    const std::string header = std::string(tr::sequencer::kCaptureHeader) + "\n";
    if (cap.size() < header.size()) {
      if (header.compare(0, cap.size(), cap) != 0) return "capture.csv: not even the start of the header";
    } else if (cap.compare(0, header.size(), header) != 0) {
      return "capture.csv: no header";
    }
    size_t pos = std::min(cap.size(), header.size());
    while (pos < cap.size()) {
      const size_t nl = cap.find('\n', pos);
      if (nl == std::string::npos) {
        if (cut_row) *cut_row = true;
        break;  // the cut last row
      }
      const std::string row = cap.substr(pos, nl - pos);
      if (std::count(row.begin(), row.end(), ',') != 6) return "capture.csv: a row that is not 7 columns: " + row;
      pos = nl + 1;
    }
  }
  if (!fs::exists(dir / "report.json")) return "";
  nlohmann::json j;
  try {
    j = read_json(dir / "report.json");
  } catch (const std::exception& e) {
    return std::string("report.json does not parse: ") + e.what();
  }
  if (!have_capture) return j.contains("capture") ? "report.json names a capture that is not there" : "";
  if (!j.contains("capture")) return "report.json does not name the capture beside it";
  char hash[17];
  const uint64_t h = tr::sequencer::fnv1a64(cap.data(), cap.size());
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(h));
  const long long rows = static_cast<long long>(std::count(cap.begin(), cap.end(), '\n')) - 1;
  const auto& c = j["capture"];
  if (c.value("rows", -1LL) != rows || c.value("bytes", -1LL) != static_cast<long long>(cap.size()) ||
      c.value("fnv1a64", "") != hash)
    return "report.json's capture " + c.dump() + " is not the capture.csv beside it (" + std::to_string(rows) +
           " rows, " + std::to_string(cap.size()) + " bytes, " + hash + ")";
  return "";
}

}  // namespace e2e
