#pragma once
// Shared helpers of the end-to-end tests: fixtures by name, temporary run folders, running the
// real screening on the simulated rig.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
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

}  // namespace e2e
