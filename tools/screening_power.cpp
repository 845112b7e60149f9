// Screening power: does a recipe reject the bad parts, each by the check named after its defect, and
// pass the good ones? A fault-injected population is screened through the real sequencer and drivers
// on the simulated rig. Each run's fixture holds a few bad parts, each with one defect, among in-spec
// parts (drawn uniformly over the whole specification: station/population.hpp), as a line's fixture
// does. Prints a confusion matrix per defect kind. A benchmark for the README, not a timed test.
//   tumblerig_screening_power [RECIPE...] [--per-kind N] [--bad-per-run K] [--seed S]...
//                             [--load-s L] [--max-ratio R]
// Several recipes (same sockets) screen the same population, side by side: confusion matrices, rig
// time per run, its ratio to the first recipe's, the station's parts per hour with and without an
// operator's load/unload time L per fixture (default 20 s); several seeds, each a new population,
// and the totals over them with Clopper–Pearson 95 % intervals.
// Exit 0 when the bar holds for every recipe and seed (≥ 99 % of the bad parts caught by the named
// check, a NACKing chip as ERROR; ≤ 1 % of in-spec parts rejected) and, with --max-ratio, every
// recipe's mean rig time is at most R × the first's; 1 otherwise.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include <spdlog/spdlog.h>

#include "config/recipe_parser.hpp"
#include "sensors/datasheet_spec.hpp"
#include "station/limit_derivation.hpp"
#include "station/population.hpp"

using namespace tr;

namespace {

constexpr double kMg = 9.80665e-3;
const char* const kAxis[] = {"x", "y", "z"};

struct DefectKind {
  std::string name;
  std::string description;
  // Turns an in-spec part into a bad one (index i: which axis, sign, ... in turn).
  void (*make)(station::Part& p, const sensors::EffectiveSpec& e, const sensors::DatasheetSpec& ds, int i, double u);
};

const std::vector<DefectKind>& kinds() {
  static const std::vector<DefectKind> k{
      {"bias", "zero-g offset 1.2x tolerance, either sign, each axis",
       [](station::Part& p, const sensors::EffectiveSpec& e, const sensors::DatasheetSpec&, int i, double) {
         const int axis = i % 3;
         const double sign = (i / 3) % 2 ? -1 : 1;
         p.device.bias_mps2[axis] = sign * 1.2 * e.bias_tol_mg[axis] * kMg;
         p.detail = std::string("bias_") + kAxis[axis] + (sign > 0 ? " +" : " -") + "1.2x tol";
         p.expected = std::string("bias_") + kAxis[axis];
       }},
      {"sensitivity", "sensitivity error 4 %, either sign, each axis",
       [](station::Part& p, const sensors::EffectiveSpec&, const sensors::DatasheetSpec&, int i, double) {
         const int axis = i % 3;
         const double sign = (i / 3) % 2 ? -1 : 1;
         p.device.scale_factor[axis] = 1 + sign * 0.04;
         p.detail = std::string("sensitivity_") + kAxis[axis] + (sign > 0 ? " +4 %" : " -4 %");
         p.expected = std::string("sensitivity_") + kAxis[axis];
       }},
      {"cross_axis", "cross-axis sensitivity 3 %, either sign, on an observable pair (x-y or x-z)",
       [](station::Part& p, const sensors::EffectiveSpec&, const sensors::DatasheetSpec&, int i, double) {
         // C_ij: output on i per unit force along j; order xy, xz, yx, yz, zx, zy.
         static const int term[] = {0, 2, 1, 4};  // xy, yx, xz, zx
         static const char* pair[] = {"xy", "xy", "xz", "xz"};
         const double sign = (i / 4) % 2 ? -1 : 1;
         p.device.cross_axis_pct = {0, 0, 0, 0, 0, 0};
         p.device.cross_axis_pct[term[i % 4]] = sign * 3.0;
         p.detail = std::string("C_") + (term[i % 4] == 0 ? "xy" : term[i % 4] == 2 ? "yx" : term[i % 4] == 1 ? "xz" : "zx") +
                    (sign > 0 ? " +3 %" : " -3 %");
         p.expected = std::string("cross_axis_") + pair[i % 4];
       }},
      {"noise", "noise density 5x the datasheet's",
       [](station::Part& p, const sensors::EffectiveSpec& e, const sensors::DatasheetSpec&, int, double) {
         p.device.noise_ug_per_rthz = 5 * e.noise_density_ug_rthz[0];
         p.detail = "5x noise";
         p.expected = "noise_density_*";
       }},
      {"stuck", "an axis stuck at a constant",
       [](station::Part& p, const sensors::EffectiveSpec&, const sensors::DatasheetSpec&, int i, double u) {
         const int axis = i % 3;
         p.device.faults.stuck = config::StuckAxisFault{axis, u * 9.80665};
         p.detail = std::string("stuck_") + kAxis[axis];
         p.expected = std::string("stuck_") + kAxis[axis];
       }},
      {"saturation", "an axis clipping at 0.5..0.8 g",
       [](station::Part& p, const sensors::EffectiveSpec&, const sensors::DatasheetSpec&, int i, double u) {
         const int axis = i % 3;
         p.device.faults.saturation = config::SaturationFault{axis, (0.65 + 0.15 * u) * 9.80665};
         p.detail = std::string("saturation_") + kAxis[axis];
         p.expected = std::string("saturation_") + kAxis[axis];
       }},
      {"self_test", "self-test response out of its window (0.1x or 3x the part's)",
       [](station::Part& p, const sensors::EffectiveSpec&, const sensors::DatasheetSpec&, int i, double) {
         // 0.1x: below both windows (MPU-9250 0.5..1.5 x trim; the LSM9DS1's 70..1500 mg passes 0.3x).
         p.device.faults.self_test_gain = i % 2 ? 3.0 : 0.1;
         p.detail = i % 2 ? "self-test 3x" : "self-test 0.1x";
         p.expected = "self_test_*";
       }},
      {"nack", "a chip NACKing intermittently (0.1..1 % of transactions)",
       [](station::Part& p, const sensors::EffectiveSpec&, const sensors::DatasheetSpec&, int, double u) {
         p.device.faults.nack_rate = 0.001 + 0.0045 * (u + 1);
         p.detail = "nack";
         p.expected = "ERROR";
       }},
  };
  return k;
}

bool matches(const std::string& pattern, const std::string& name) {
  if (!pattern.empty() && pattern.back() == '*') return name.rfind(pattern.substr(0, pattern.size() - 1), 0) == 0;
  return name == pattern;
}

bool caught_as_expected(const station::ScreenedPart& sp) {
  const auto& r = sp.record;
  if (sp.part.expected == "ERROR") return r.outcome == sequencer::Outcome::error;
  if (r.outcome != sequencer::Outcome::fail) return false;
  return std::any_of(r.checks.begin(), r.checks.end(),
                     [&](const sequencer::Check& c) { return !c.passed && matches(sp.part.expected, c.name); });
}


struct Row {
  int parts = 0, caught = 0, other_fail = 0, passed = 0, error = 0;
  std::map<std::string, int> failed_checks;  // how often each check failed on this kind
};

struct Screened {
  std::string recipe;
  uint64_t seed = 0;
  size_t parts = 0;
  int runs = 0, rig_errors = 0;
  std::map<std::string, Row> rows;
  std::vector<std::string> escapes;
  int bad_parts = 0, bad_caught = 0, good_parts = 0, good_rejected = 0;
  double rig_s_sum = 0, rig_s_max = 0;
  bool bar = false;
  double rig_s_mean() const { return runs ? rig_s_sum / runs : 0; }
};

// The population of one seed, in fixture order: every run gets `bad_per_run` bad parts, the rest in
// spec. Parts go to sockets by model, so the list alternates the recipe's socket models run by run.
// Empty when the recipe has no socket for some bad part's model.
std::vector<station::Part> population(const config::Recipe& recipe, int per_kind, int bad_per_run, uint64_t seed) {
  const size_t sockets = recipe.devices.size();
  std::vector<station::Part> bad;
  uint64_t draw = 1u << 20;  // bad parts' base draws come after the in-spec ones'
  for (const auto& kind : kinds()) {
    for (int i = 0; i < per_kind; ++i) {
      const auto model = recipe.devices[static_cast<size_t>(i) % sockets].model;
      auto p = station::draw_in_spec(model, recipe.spec, seed, draw++);
      const auto e = sensors::effective_spec(model, recipe.spec);
      kind.make(p, e, sensors::datasheet_spec(model), i, station::population_uniform(seed ^ 0x5eed, draw++));
      p.kind = kind.name;
      bad.push_back(p);
    }
  }
  // Shuffle the bad parts deterministically so a run mixes defect kinds.
  for (size_t i = bad.size(); i > 1; --i) {
    const size_t j = static_cast<size_t>((station::population_uniform(seed, 9'000'000 + i) + 1) / 2 * double(i)) % i;
    std::swap(bad[i - 1], bad[j]);
  }
  std::vector<station::Part> parts;
  uint64_t good = 0;
  size_t next_bad = 0;
  while (next_bad < bad.size()) {
    // One run: the recipe's sockets in order; the first `bad_per_run` sockets whose model has a bad
    // part waiting take it, the others an in-spec part.
    int placed = 0;
    for (const auto& socket : recipe.devices) {
      if (placed < bad_per_run && next_bad < bad.size() && bad[next_bad].device.model == socket.model) {
        parts.push_back(bad[next_bad++]);
        ++placed;
      } else {
        parts.push_back(station::draw_in_spec(socket.model, recipe.spec, seed, good++));
      }
    }
    if (placed == 0 && next_bad < bad.size()) {  // no socket of that model: this recipe cannot screen it
      std::fprintf(stderr, "recipe %s has no socket for a %s part\n", recipe.name.c_str(),
                   config::to_string(bad[next_bad].device.model).c_str());
      return {};
    }
  }
  return parts;
}

Screened screen(const config::Recipe& recipe, const std::vector<station::Part>& parts, uint64_t seed) {
  // One scratch folder per process: ctest runs screening_power_bar and screening_power_fast at
  // once, and two populations in one folder would collide on its capture.csv.
  const auto out = std::filesystem::temp_directory_path() / ("tumblerig-screening-power-" + std::to_string(::getpid()));
  std::filesystem::create_directories(out);
  const auto res = station::screen_population(recipe, parts, seed, out.string(), [&](size_t done, size_t n) {
    std::fprintf(stderr, "\r  %s, seed %llu: screened %zu / %zu parts", recipe.name.c_str(),
                 static_cast<unsigned long long>(seed), done, n);
  });
  std::fprintf(stderr, "\n");
  std::error_code ec;
  std::filesystem::remove_all(out, ec);  // scratch only: the figures are in `res`
  Screened s;
  s.recipe = recipe.name;
  s.seed = seed;
  s.parts = res.parts.size();
  s.runs = res.runs;
  s.rig_errors = res.rig_errors;
  for (double t : res.rig_s) {
    s.rig_s_sum += t;
    s.rig_s_max = std::max(s.rig_s_max, t);
  }
  for (const auto& sp : res.parts) {
    Row& r = s.rows[sp.part.kind];
    ++r.parts;
    const auto o = sp.record.outcome;
    for (const auto& c : sp.record.checks)
      if (!c.passed) ++r.failed_checks[c.name];
    if (sp.part.kind == "in_spec") {
      r.passed += o == sequencer::Outcome::pass;
      r.other_fail += o == sequencer::Outcome::fail;
      r.error += o == sequencer::Outcome::error;
      if (o != sequencer::Outcome::pass) {
        std::string why = sp.record.error;
        for (const auto& c : sp.record.checks)
          if (!c.passed) why += (why.empty() ? "" : "; ") + (c.message.empty() ? c.name : c.message);
        s.escapes.push_back("in_spec " + config::to_string(sp.part.device.model) + " rejected: " + why);
      }
      continue;
    }
    if (caught_as_expected(sp)) ++r.caught;
    else if (o == sequencer::Outcome::fail) ++r.other_fail;
    else if (o == sequencer::Outcome::pass) ++r.passed;
    else ++r.error;
    if (!caught_as_expected(sp)) {
      std::string why = sp.record.error;
      for (const auto& c : sp.record.checks)
        if (!c.passed) why += (why.empty() ? "" : "; ") + c.name;
      s.escapes.push_back(config::to_string(sp.part.device.model) + " " + sp.part.detail + " -> " +
                          sequencer::to_string(o) + (why.empty() ? "" : " (" + why + ")"));
    }
  }
  for (const auto& kind : kinds()) {
    s.bad_parts += s.rows[kind.name].parts;
    s.bad_caught += s.rows[kind.name].caught;
  }
  const Row& g = s.rows["in_spec"];
  s.good_parts = g.parts;
  s.good_rejected = g.parts - g.passed;
  const double caught_pct = s.bad_parts ? 100.0 * s.bad_caught / s.bad_parts : 0;
  const double false_reject_pct = s.good_parts ? 100.0 * s.good_rejected / s.good_parts : 0;
  s.bar = caught_pct >= 99 && false_reject_pct <= 1 && s.parts >= 500;
  return s;
}

void print_matrix(const Screened& s, int bad_per_run) {
  std::printf("recipe %s, seed %llu: %zu parts in %d runs (%d bad per fixture), %d runs with a rig check ERROR\n\n",
              s.recipe.c_str(), static_cast<unsigned long long>(s.seed), s.parts, s.runs, bad_per_run, s.rig_errors);
  std::printf("%-12s %6s %8s %9s %7s %6s  %-8s  %s\n", "defect", "parts", "caught", "other", "PASS", "ERROR", "caught%",
              "checks that failed (count)");
  for (const auto& kind : kinds()) {
    const Row& r = s.rows.at(kind.name);
    std::string fired;
    for (const auto& [name, n] : r.failed_checks) fired += name + "(" + std::to_string(n) + ") ";
    std::printf("%-12s %6d %8d %9d %7d %6d  %7.1f%%  %s\n", kind.name.c_str(), r.parts, r.caught, r.other_fail, r.passed,
                r.error, r.parts ? 100.0 * r.caught / r.parts : 0.0, fired.c_str());
  }
  const Row& g = s.rows.at("in_spec");
  std::string fired;
  for (const auto& [name, n] : g.failed_checks) fired += name + "(" + std::to_string(n) + ") ";
  std::printf("%-12s %6d %8s %9d %7d %6d  %7s   %s\n", "in_spec", g.parts, "-", g.other_fail, g.passed, g.error, "-",
              fired.c_str());
  std::printf("\nbad parts caught by the check named after their defect: %d of %d (%.2f %%; bar >= 99 %%)\n", s.bad_caught,
              s.bad_parts, s.bad_parts ? 100.0 * s.bad_caught / s.bad_parts : 0.0);
  std::printf("in-spec parts rejected: %d of %d (%.2f %%; bar <= 1 %%)\n", s.good_rejected, s.good_parts,
              s.good_parts ? 100.0 * s.good_rejected / s.good_parts : 0.0);
  for (size_t i = 0; i < s.escapes.size() && i < 20; ++i) std::printf("  %s\n", s.escapes[i].c_str());
  std::printf("%s\n\n", s.bar ? "bar met" : "bar NOT met");
}

// Two-sided 95 % Clopper–Pearson interval of k in n, in %.
std::string cp95(int k, int n) {
  const double hi = station::binomial_upper_bound(k, n, 0.975);
  const double lo = k == 0 ? 0.0 : 1 - station::binomial_upper_bound(n - k, n, 0.975);
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%.2f, %.2f] %%", 100 * lo, 100 * hi);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> recipe_paths;
  std::vector<uint64_t> seeds;
  int per_kind = 60, bad_per_run = 2;
  double load_s = 20, max_ratio = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--per-kind") && i + 1 < argc) per_kind = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--bad-per-run") && i + 1 < argc) bad_per_run = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seeds.push_back(std::strtoull(argv[++i], nullptr, 10));
    else if (!std::strcmp(argv[i], "--load-s") && i + 1 < argc) load_s = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--max-ratio") && i + 1 < argc) max_ratio = std::atof(argv[++i]);
    else recipe_paths.push_back(argv[i]);
  }
  if (recipe_paths.empty()) recipe_paths.push_back(std::string(TUMBLERIG_SOURCE_DIR) + "/fixtures/recipes/eol_8dut.json");
  if (seeds.empty()) seeds.push_back(2026);
  spdlog::set_level(spdlog::level::off);
  std::vector<config::Recipe> recipes;
  for (const auto& p : recipe_paths) recipes.push_back(config::load_recipe(p));
  const size_t sockets = recipes.front().devices.size();
  if (bad_per_run < 1 || static_cast<size_t>(bad_per_run) > sockets) bad_per_run = 1;
  for (const auto& r : recipes) {
    bool same = r.devices.size() == sockets;
    for (size_t k = 0; same && k < sockets; ++k) same = r.devices[k].model == recipes.front().devices[k].model;
    if (!same) {
      std::fprintf(stderr, "recipe %s has other sockets than %s: they cannot screen the same population\n",
                   r.name.c_str(), recipes.front().name.c_str());
      return 2;
    }
  }

  std::vector<std::vector<Screened>> all(recipes.size());  // [recipe][seed]
  bool ok = true;
  for (uint64_t seed : seeds) {
    const auto parts = population(recipes.front(), per_kind, bad_per_run, seed);
    if (parts.empty()) return 2;
    for (size_t r = 0; r < recipes.size(); ++r) {
      all[r].push_back(screen(recipes[r], parts, seed));
      print_matrix(all[r].back(), bad_per_run);
      ok = ok && all[r].back().bar;
    }
  }
  if (recipes.size() < 2 && seeds.size() < 2) return ok ? 0 : 1;

  // Side by side, over all seeds.
  std::printf("side by side: %zu seed(s), the same population for every recipe, %zu DUTs per fixture, operator "
              "load/unload %g s per fixture\n",
              seeds.size(), sockets, load_s);
  std::printf("%-12s %9s %9s %7s %9s %9s %15s %15s %24s\n", "recipe", "rig s/run", "max s", "ratio", "parts/h",
              "parts/h", "bad caught", "in-spec rej.", "in-spec rej. CP 95 %");
  std::printf("%-12s %9s %9s %7s %9s %9s %15s %15s %24s\n", "", "", "", "", "(rig)", "(+load)", "", "", "");
  double first_mean = 0;
  for (size_t r = 0; r < recipes.size(); ++r) {
    int runs = 0, caught = 0, bad = 0, rej = 0, good = 0;
    double sum = 0, mx = 0;
    for (const auto& s : all[r]) {
      runs += s.runs, caught += s.bad_caught, bad += s.bad_parts, rej += s.good_rejected, good += s.good_parts;
      sum += s.rig_s_sum;
      mx = std::max(mx, s.rig_s_max);
    }
    const double mean = runs ? sum / runs : 0;
    if (r == 0) first_mean = mean;
    const double ratio = first_mean > 0 ? mean / first_mean : 0;
    if (r > 0 && max_ratio > 0 && ratio > max_ratio) ok = false;
    char caught_s[32], rej_s[32];
    std::snprintf(caught_s, sizeof caught_s, "%d/%d", caught, bad);
    std::snprintf(rej_s, sizeof rej_s, "%d/%d %.2f%%", rej, good, good ? 100.0 * rej / good : 0.0);
    std::printf("%-12s %9.1f %9.1f %7.3f %9.0f %9.0f %15s %15s %24s\n", recipes[r].name.c_str(), mean, mx, ratio,
                mean > 0 ? 3600.0 * double(sockets) / mean : 0.0, 3600.0 * double(sockets) / (mean + load_s), caught_s,
                rej_s, cp95(rej, good).c_str());
  }
  if (max_ratio > 0) std::printf("rig-time ratio bar: <= %g x the first recipe's\n", max_ratio);
  std::printf("%s\n", ok ? "bar met" : "bar NOT met");
  return ok ? 0 : 1;
}
