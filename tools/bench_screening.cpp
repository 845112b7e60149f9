// How much faster than the rig's own clock the simulated full screening runs: the 8-DUT recipe
// (2 segments x 24 stops x 500 samples) on the built-in simulated rig, in poll and FIFO capture.
// The figure is the ratio rig time / wall time within one run of this program, best of N.
//   tumblerig_bench [RECIPE] [--repeat N]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include <spdlog/spdlog.h>

#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "sequencer/screening.hpp"
#include "station/build_station.hpp"

using namespace tr;

int main(int argc, char** argv) {
  std::string recipe_path = std::string(TUMBLERIG_SOURCE_DIR) + "/fixtures/recipes/eol_8dut.json";
  int repeat = 5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else recipe_path = argv[i];
  }
  spdlog::set_level(spdlog::level::warn);
  const auto recipe = config::load_recipe(recipe_path);
  const auto rig = config::default_sim_rig();
  const auto out = std::filesystem::temp_directory_path() / "tumblerig-bench";
  std::filesystem::create_directories(out);
  size_t samples = 0;
  for (const auto& s : recipe.segments) samples += s.angles_deg.size();
  samples *= recipe.devices.size() * static_cast<size_t>(recipe.capture.samples);
  std::printf("recipe %s: %zu DUTs, %zu samples in all, best of %d\n", recipe.name.c_str(), recipe.devices.size(),
              samples, repeat);
  for (auto mode : {sequencer::CaptureMode::poll, sequencer::CaptureMode::fifo}) {
    double best_wall = 1e9, rig_s = 0;
    for (int r = 0; r < repeat; ++r) {
      sequencer::RunOptions opt;
      opt.out_dir = out.string();
      opt.replace_outputs = true;  // one scratch folder for every run
      opt.progress = false;
      opt.capture_mode = mode;
      const auto t0 = std::chrono::steady_clock::now();
      auto st = station::build_station(rig, recipe);
      const auto rep = sequencer::run_screening(recipe, st, opt);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (rep.outcome != sequencer::Outcome::pass) {
        std::fprintf(stderr, "run did not pass (%s): %s\n", sequencer::to_string(rep.outcome).c_str(), rep.error.c_str());
        return 1;
      }
      rig_s = rep.rig_s;
      best_wall = std::min(best_wall, wall);
    }
    std::printf("%-4s capture: rig time %.1f s, wall %.3f s, %.0fx faster than the rig, %.2f us per sample\n",
                mode == sequencer::CaptureMode::poll ? "poll" : "fifo", rig_s, best_wall, rig_s / best_wall,
                best_wall * 1e6 / double(samples));
  }
  return 0;
}
