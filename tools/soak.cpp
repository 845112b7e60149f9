// All-day soak: N screenings back to back in one process, on the simulated rig, through the same
// path the CLI takes (load the recipe, build the station, a new exclusive run folder, run_screening,
// report.json + capture.csv). The process's resident memory and open file descriptors must stay
// flat; every report must be valid and describe the capture beside it; every capture must re-analyse
// (the `analyze` path) to the same verdicts. The figures go into the README ("Soak").
//   tumblerig_soak [--runs N=1000] [--recipe RECIPE] [--keep]
// Exit 0 when every run checked out and the last 100 runs' mean RSS and fd count are within 5 % /
// equal to the first 100's (after the first run, which warms the allocator up); 1 otherwise.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <malloc.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "sequencer/capture_log.hpp"
#include "sequencer/recorded_analysis.hpp"
#include "sequencer/run_folder.hpp"
#include "sequencer/screening.hpp"
#include "station/build_station.hpp"

using namespace tr;
namespace fs = std::filesystem;

namespace {

long rss_kib() {
  long pages_total = 0, pages_resident = 0;
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return -1;
  const int n = std::fscanf(f, "%ld %ld", &pages_total, &pages_resident);
  std::fclose(f);
  return n == 2 ? pages_resident * (sysconf(_SC_PAGESIZE) / 1024) : -1;
}

// The heap in use (malloc'd and not freed, mmap'd blocks included): a leak grows it; RSS also moves
// with what the allocator keeps of freed memory (fragmentation), which is not a leak.
long heap_in_use_kib() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<long>((m.uordblks + m.hblkhd) / 1024);
}

// RSS split as the kernel counts it: anonymous pages (heap, stacks) and file pages (the program's
// own code and libraries as they are touched), KiB; -1 when unknown.
long status_kib(const char* key) {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + std::strlen(key));
  return -1;
}

int open_fds() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n - 1;  // the iterator's own
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

// "" when the folder's report is valid and names the capture beside it, and the capture re-analyses
// to the run's verdicts; else what is wrong.
std::string check_run(const fs::path& dir, const config::Recipe& recipe, const sequencer::RunRecord& run) {
  nlohmann::json j;
  try {
    std::ifstream f(dir / "report.json");
    j = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    return std::string("report.json does not parse: ") + e.what();
  }
  if (j.value("outcome", "") != sequencer::to_string(run.outcome)) return "report outcome differs from the run's";
  if (!j.contains("devices") || j["devices"].size() != recipe.devices.size()) return "report has the wrong devices";
  for (size_t i = 0; i < run.devices.size(); ++i) {
    const auto& d = j["devices"][i];
    if (d.value("id", "") != run.devices[i].spec.id ||
        d.value("outcome", "") != sequencer::to_string(run.devices[i].outcome))
      return "report device " + std::to_string(i) + " differs from the run's";
    if (!d.contains("checks") || d["checks"].empty()) return "report device " + std::to_string(i) + " has no checks";
  }
  const std::string text = slurp(dir / "capture.csv");
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx",
                static_cast<unsigned long long>(sequencer::fnv1a64(text.data(), text.size())));
  const long long rows = std::count(text.begin(), text.end(), '\n') - 1;
  const auto& c = j["capture"];
  if (c.value("file", "") != "capture.csv" || c.value("rows", -1LL) != rows ||
      c.value("bytes", -1LL) != static_cast<long long>(text.size()) || c.value("fnv1a64", "") != hash)
    return "report's capture (" + c.dump() + ") is not the capture.csv beside it (" + std::to_string(rows) + " rows, " +
           std::to_string(text.size()) + " bytes, " + hash + ")";
  const auto again = sequencer::analyse_recorded(recipe, sequencer::read_capture((dir / "capture.csv").string(), recipe).devices,
                                                 (dir / "capture.csv").string());
  for (size_t i = 0; i < run.devices.size(); ++i) {
    const auto& a = again.devices[i];
    const auto& r = run.devices[i];
    if (a.outcome != r.outcome)
      return "re-analysis of " + r.spec.id + ": " + sequencer::to_string(a.outcome) + ", run said " +
             sequencer::to_string(r.outcome);
    // Every check the capture can judge (all but the live-only ones: self-test, temperature)
    // gets the run's verdict.
    if (a.checks.empty()) return "re-analysis of " + r.spec.id + ": no checks";
    for (const auto& ca : a.checks) {
      const auto it = std::find_if(r.checks.begin(), r.checks.end(),
                                   [&](const auto& c) { return c.name == ca.name && c.segment == ca.segment; });
      if (it == r.checks.end()) return "re-analysis of " + r.spec.id + ": check " + ca.name + " not in the run";
      if (it->passed != ca.passed) return "re-analysis of " + r.spec.id + ": check " + ca.name + " judged otherwise";
    }
  }
  return "";
}

struct Window {
  double rss_sum = 0, heap_sum = 0;
  long rss_max = 0, heap_max = 0;
  int fd_min = 1 << 30, fd_max = 0;
  int n = 0;
  void add(long rss, long heap, int fds) {
    rss_sum += double(rss);
    rss_max = std::max(rss_max, rss);
    heap_sum += double(heap);
    heap_max = std::max(heap_max, heap);
    fd_min = std::min(fd_min, fds);
    fd_max = std::max(fd_max, fds);
    ++n;
  }
  double rss_mean() const { return n ? rss_sum / n : 0; }
  double heap_mean() const { return n ? heap_sum / n : 0; }
};

}  // namespace

int main(int argc, char** argv) {
  int runs = 1000;
  bool keep = false;
  std::string recipe_path = std::string(TUMBLERIG_SOURCE_DIR) + "/fixtures/recipes/paper_procedure.json";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--recipe") && i + 1 < argc) recipe_path = argv[++i];
    else if (!std::strcmp(argv[i], "--keep")) keep = true;
    else {
      std::fprintf(stderr, "usage: tumblerig_soak [--runs N=1000] [--recipe RECIPE] [--keep]\n");
      return 2;
    }
  }
  if (runs < 2) runs = 2;
  spdlog::set_level(spdlog::level::warn);
  const auto recipe = config::load_recipe(recipe_path);
  auto rig = config::default_sim_rig();
  const fs::path root = fs::temp_directory_path() / ("tumblerig-soak-" + std::to_string(::getpid()));
  const int window = std::min(100, runs / 2);
  Window first, last;
  int bad = 0;
  std::printf("soak: %d runs of %s on the simulated rig (seed varies per run), folders under %s\n", runs,
              recipe.name.c_str(), root.c_str());
  std::fflush(stdout);
  for (int i = 0; i < runs; ++i) {
    rig.sim.seed = 1000 + static_cast<uint64_t>(i);  // a different population draw each run
    const std::string dir = sequencer::create_new_folder((root / "run").string());
    sequencer::RunOptions opt;
    opt.out_dir = dir;
    opt.progress = false;
    sequencer::RunRecord rec;
    {
      auto st = station::build_station(rig, recipe);
      rec = sequencer::run_screening(recipe, st, opt);
    }
    std::string why;
    try {
      why = check_run(dir, recipe, rec);
    } catch (const std::exception& e) {
      why = std::string("check threw: ") + e.what();
    }
    if (!why.empty()) {
      ++bad;
      std::fprintf(stderr, "run %d (%s): %s\n", i + 1, dir.c_str(), why.c_str());
    }
    if (!keep) fs::remove_all(dir);
    // Measured after the folder is gone: what the process holds, not the page cache.
    const long rss = rss_kib();
    const long heap = heap_in_use_kib();
    const int fds = open_fds();
    if (i >= 1 && i < 1 + window) first.add(rss, heap, fds);  // run 1 warms allocator and caches up
    if (i >= runs - window) last.add(rss, heap, fds);
    if ((i + 1) % 50 == 0) {
      std::printf("  %d runs, RSS %ld KiB (anon %ld, file %ld), heap in use %ld KiB (of an arena of %zu KiB), %d fds, "
                  "%d bad\n",
                  i + 1, rss, status_kib("RssAnon:"), status_kib("RssFile:"), heap, mallinfo2().arena / 1024, fds, bad);
      std::fflush(stdout);
    }
  }
  if (!keep) fs::remove_all(root);
  for (const auto* w : {&first, &last})
    std::printf("%s %d runs%s: RSS mean %.0f KiB, max %ld KiB; heap in use mean %.0f KiB, max %ld KiB; fds %d..%d\n",
                w == &first ? "first" : "last ", w->n, w == &first ? " (after run 1)" : "              ", w->rss_mean(),
                w->rss_max, w->heap_mean(), w->heap_max, w->fd_min, w->fd_max);
  std::printf("invalid or mismatched runs: %d of %d\n", bad, runs);
  const bool flat = last.rss_mean() <= 1.05 * first.rss_mean() && last.fd_max <= first.fd_max;
  std::printf("%s\n", flat && bad == 0 ? "FLAT: memory and descriptors steady, every run valid" : "NOT FLAT or invalid runs");
  return flat && bad == 0 ? 0 : 1;
}
