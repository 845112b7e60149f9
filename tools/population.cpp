// What in-spec parts give on the simulated rig: draws parts over the whole datasheet tolerance
// (sensors/datasheet_spec.cpp) and runs them through the real sequencer, 4 MPU-9250 + 4 LSM9DS1 at a
// time on the default screening recipe, then prints per model the percentiles of every check's value.
// The paper's checks (g_norm_std, g_norm_corrected_std) have no datasheet limit of their own; this is
// how the fixtures' limits were derived (README, "Limits of the paper's checks").
//   tumblerig_population [RECIPE] [--parts N] [--corners] [--seed S]
// --corners: instead of uniform draws, every corner of the tolerance box (bias and scale at 99 % of
// ±tol on each axis, every sign: 64 parts per model), the worst an in-spec part can be. Uniform draws
// also get cross-axis terms within ±tol/2 each (non-orthogonality within ±tol); corners get none.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "sensors/datasheet_spec.hpp"
#include "sequencer/screening.hpp"
#include "station/build_station.hpp"

using namespace tr;

namespace {

uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
double uniform(uint64_t seed, uint64_t k) {  // [-1, 1)
  return static_cast<double>(splitmix(seed * 0x100000001b3ULL + k) >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = p / 100 * double(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v[i];
}

}  // namespace

int main(int argc, char** argv) {
  std::string recipe_path = std::string(TUMBLERIG_SOURCE_DIR) + "/fixtures/recipes/eol_8dut.json";
  int parts = 100;
  bool corners = false;
  uint64_t seed = 2026;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--parts") && i + 1 < argc) parts = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--corners")) corners = true;
    else recipe_path = argv[i];
  }
  spdlog::set_level(spdlog::level::off);
  const auto recipe = config::load_recipe(recipe_path);
  const auto out = std::filesystem::temp_directory_path() / "tumblerig-population";
  std::filesystem::create_directories(out);
  constexpr double mg = 9.80665e-3;
  if (corners) parts = 64;
  // model -> check name (with segment) -> values; and failures per check
  std::map<std::string, std::map<std::string, std::vector<double>>> values;
  std::map<std::string, std::map<std::string, int>> failures;
  std::map<std::string, int> screened, passed;
  int runs = 0, rig_errors = 0;
  uint64_t draw = 0;
  for (int done = 0; done < parts;) {
    auto rig = config::default_sim_rig();
    rig.sim.seed = seed + static_cast<uint64_t>(done);
    rig.sim.devices_from_recipe = false;
    rig.sim.devices.clear();
    const int batch = std::min(4, parts - done);
    std::map<config::ChipModel, int> in_batch;
    for (const auto& dev : recipe.devices) {
      const int idx = done + in_batch[dev.model]++;  // the part's number among its model's
      if (idx >= done + batch) continue;
      config::SimDeviceConfig d;
      d.bus = dev.bus;
      d.address = dev.address;
      d.model = dev.model;
      const auto& ds = sensors::datasheet_spec(dev.model);
      for (int k = 0; k < 3; ++k) {
        double ub, us;
        if (corners) {  // 99 % of the tolerance: in spec, whatever the fit's last digit
          ub = ((idx >> (3 + k)) & 1 ? 1 : -1) * 0.99;
          us = ((idx >> k) & 1 ? 1 : -1) * 0.99;  // the scale pattern varies within a run's 4 parts
        } else {
          ub = uniform(seed, draw++);
          us = uniform(seed, draw++);
        }
        d.bias_mps2[k] = ub * ds.bias_tol_mg.value[k] * mg;
        d.scale_factor[k] = 1 + us * ds.sensitivity_tol_pct.value[k] / 100;
        d.misalignment_deg[k] = 0.2 * uniform(seed, draw++);
      }
      // Cross-axis terms C_ij within ±tol/2 each, so every pair's non-orthogonality (≈ C_ij + C_ji)
      // lies within the datasheet's ±tol. Their own stream (draw index 2^32 + ...), so the bias and
      // scale draws are those of a run without them. None in --corners.
      if (!corners)
        for (int c = 0; c < 6; ++c)
          d.cross_axis_pct[c] = 0.5 * ds.cross_axis_pct.value[0] *
                                uniform(seed, (uint64_t{1} << 32) + 6 * static_cast<uint64_t>(idx) + c);
      rig.sim.devices.push_back(d);
    }
    auto r = recipe;
    r.devices.erase(std::remove_if(r.devices.begin(), r.devices.end(),
                                   [&](const config::DeviceSpec& s) {
                                     return std::none_of(rig.sim.devices.begin(), rig.sim.devices.end(), [&](const auto& d) {
                                       return d.bus == s.bus && d.address == s.address;
                                     });
                                   }),
                    r.devices.end());
    sequencer::RunOptions opt;
    opt.out_dir = out.string();
    opt.progress = false;
    auto st = station::build_station(rig, r);
    const auto rep = sequencer::run_screening(r, st, opt);
    ++runs;
    rig_errors += rep.rig_check && !rep.rig_check->passed;
    for (const auto& d : rep.devices) {
      const std::string model = config::to_string(d.spec.model);
      ++screened[model];
      passed[model] += d.outcome == sequencer::Outcome::pass;
      for (const auto& c : d.checks) {
        const std::string key = c.segment.empty() || c.segment == "all" ? c.name : c.name + "[" + c.segment + "]";
        values[model][key].push_back(c.value);
        failures[model][key] += !c.passed;
      }
    }
    done += batch;
  }
  std::printf("recipe %s, %s, seed %llu\n", recipe.name.c_str(),
              corners ? "corners of the tolerance box (bias and scale at 99 % of ±tol, every sign)"
                      : "uniform over the tolerance",
              static_cast<unsigned long long>(seed));
  std::printf("%d runs, %d with a rig check ERROR (the fixture's table-angle measurement)\n", runs, rig_errors);
  for (const auto& [model, checks] : values) {
    std::printf("\n%s: %d parts, %d PASS\n", model.c_str(), screened[model], passed[model]);
    std::printf("  %-28s %10s %10s %10s %10s %10s %6s\n", "check", "min", "p50", "p95", "p99", "max", "fail");
    for (const auto& [name, v] : checks)
      std::printf("  %-28s %10.4f %10.4f %10.4f %10.4f %10.4f %6d\n", name.c_str(), percentile(v, 0), percentile(v, 50),
                  percentile(v, 95), percentile(v, 99), percentile(v, 100), failures[model][name]);
  }
  return 0;
}
