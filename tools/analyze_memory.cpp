// `tumblerig analyze`'s peak memory against the capture's size: it must stay flat, because the
// reader keeps one stop per DUT and stops at what the recipe holds (capture_reader.hpp).
//   tumblerig_analyze_memory [--max-mb N=1024] [--dir D]
// Writes captures of the 8-DUT recipe (eol_8dut.json) to D (default: the temp directory) and runs
// the real binary on each, reading the child's peak RSS from wait4():
//   whole   valid captures of the recipe with 500, 5000, 50000 samples per stop (the recipe's
//           `samples` raised to match): a real, larger capture;
//   padded  the 500-sample capture followed by rows of its last DUT's last stop up to N MB: a file
//           growing without bound for a recipe that stays the same.
// Each file is removed after its run. Figures go in the README ("Hostile input"). The synthetic
// parts carry a bias, so `exit` is 1 (FAIL) for whole captures and 3 (the padded DUT is an ERROR).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct Result {
  double file_mb = 0, rss_mb = 0, wall_s = 0;
  int exit_code = -1;
};

Result analyze(const fs::path& recipe, const fs::path& capture, const fs::path& out) {
  Result r;
  r.file_mb = double(fs::file_size(capture)) / 1e6;
  const auto t0 = std::chrono::steady_clock::now();
  std::fflush(stdout);  // or the child's freopen would write our buffered lines a second time
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string rs = recipe.string(), cs = capture.string(), os = out.string();
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(TUMBLERIG_BINARY, "tumblerig", "-q", "analyze", "--recipe", rs.c_str(), cs.c_str(), "--out", os.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.rss_mb = double(ru.ru_maxrss) / 1024.0;  // KiB on Linux
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A whole capture of `recipe_json` (its devices, segments and samples): gravity in the sweep's
// plane plus a small bias, so the analysis has real work to do.
void write_capture(const nlohmann::json& recipe, const fs::path& p, int samples, double pad_mb) {
  std::FILE* f = std::fopen(p.c_str(), "w");
  std::fprintf(f, "device,segment,angle_deg,t_s,ax_mps2,ay_mps2,az_mps2\n");
  double t = 0;
  std::string last_prefix;
  for (const auto& seg : recipe["segments"]) {
    const std::string axis = seg["axis"];
    for (const auto& a : seg["angles_deg"]) {
      const double rad = a.get<double>() * M_PI / 180, g = 9.8123;
      const double c = g * std::cos(rad) + 0.3, s = g * std::sin(rad) + 0.2;
      for (const auto& d : recipe["devices"]) {
        last_prefix = d["id"].get<std::string>() + "," + axis + "," + std::to_string(a.get<int>()) + ",";
        for (int i = 0; i < samples; ++i)
          std::fprintf(f, "%s%.6f,%.6f,%.6f,%.6f\n", last_prefix.c_str(), t + i * 0.01, c + 1e-3 * ((i * 7919) % 13 - 6),
                       axis == "Z" ? s : 0.1, axis == "Z" ? 0.1 : s);
      }
      t += samples * 0.01 + 2;
    }
  }
  const auto pad = static_cast<long>(pad_mb * 1e6);
  while (std::ftell(f) < pad) std::fprintf(f, "%s%.6f,9.810000,0.100000,0.100000\n", last_prefix.c_str(), t += 0.01);
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  double max_mb = 1024;
  fs::path dir = fs::temp_directory_path();
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--max-mb") && i + 1 < argc) max_mb = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--dir") && i + 1 < argc) dir = argv[++i];
    else {
      std::fprintf(stderr, "usage: tumblerig_analyze_memory [--max-mb N] [--dir D]\n");
      return 2;
    }
  }
  dir /= "tumblerig-analyze-memory-" + std::to_string(getpid());
  fs::create_directories(dir);
  std::ifstream in(std::string(TUMBLERIG_SOURCE_DIR) + "/fixtures/recipes/eol_8dut.json");
  const auto base = nlohmann::json::parse(in);
  std::printf("%-8s %8s %12s %12s %8s %6s\n", "series", "samples", "file MB", "peak RSS MB", "wall s", "exit");
  auto one = [&](const char* series, int samples, double pad_mb) {
    auto recipe = base;
    recipe["capture"]["samples"] = samples;
    const fs::path rp = dir / "recipe.json", cp = dir / "capture.csv";
    std::ofstream(rp) << recipe.dump();
    write_capture(recipe, cp, samples, pad_mb);
    const auto r = analyze(rp, cp, dir / ("out-" + std::to_string(samples) + "-" + std::to_string(int(pad_mb))));
    std::printf("%-8s %8d %12.1f %12.1f %8.1f %6d\n", series, samples, r.file_mb, r.rss_mb, r.wall_s, r.exit_code);
    std::fflush(stdout);
    fs::remove(cp);
  };
  for (int samples : {500, 5000, 50000})
    if (samples * 8.0 * 48 * 62 / 1e6 <= max_mb * 1.3) one("whole", samples, 0);
  for (double mb : {100.0, 1000.0})
    if (mb <= max_mb) one("padded", 500, mb);
  fs::remove_all(dir);
  return 0;
}
