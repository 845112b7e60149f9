// What in-spec parts give on the simulated rig: draws parts over the whole datasheet tolerance
// (station/population.hpp, as `tumblerig limits` does) and runs them through the real sequencer on the
// default screening recipe, then prints per model the percentiles of every check's value.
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
#include "station/population.hpp"

using namespace tr;

namespace {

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
  if (corners) parts = 64;
  // The recipe's models, `parts` of each, drawn by the same code as `tumblerig limits`.
  std::vector<station::Part> population;
  std::vector<config::ChipModel> models;
  for (const auto& d : recipe.devices)
    if (std::find(models.begin(), models.end(), d.model) == models.end()) models.push_back(d.model);
  for (const auto m : models)
    for (int i = 0; i < parts; ++i)
      population.push_back(station::draw_in_spec(m, recipe.spec, seed, uint64_t(i), corners ? i : -1));
  const auto res = station::screen_population(recipe, population, seed, out.string());
  // model -> check name (with segment) -> values; and failures per check
  std::map<std::string, std::map<std::string, std::vector<double>>> values;
  std::map<std::string, std::map<std::string, int>> failures;
  std::map<std::string, int> screened, passed;
  for (const auto& sp : res.parts) {
    const auto& d = sp.record;
    const std::string model = config::to_string(d.spec.model);
    ++screened[model];
    passed[model] += d.outcome == sequencer::Outcome::pass;
    for (const auto& c : d.checks) {
      const std::string key = c.segment.empty() || c.segment == "all" ? c.name : c.name + "[" + c.segment + "]";
      values[model][key].push_back(c.value);
      failures[model][key] += !c.passed;
    }
  }
  const int runs = res.runs, rig_errors = res.rig_errors;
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
