// `tumblerig design RECIPE`: the schedule of least predicted rig time that meets target uncertainties
// (station/recipe_design.hpp), its predictions next to the input recipe's, and the designed recipe
// with limits derived for it by `tumblerig limits`' method (its |g| statistics depend on the schedule).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "app/commands.hpp"
#include "config/json_error.hpp"
#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "sequencer/exit_codes.hpp"
#include "station/limit_derivation.hpp"
#include "station/recipe_design.hpp"

namespace tr::app {

namespace {

std::string angles(const std::vector<double>& a) {
  std::string s;
  for (double x : a) s += (s.empty() ? "" : " ") + fmt::format("{:g}", x);
  return s;
}

void print_design(const char* title, const station::Design& d) {
  const auto& c = d.choice;
  fmt::print("{}: Z and Y sweeps at [{}] ({} stops), {} samples per stop at {:g} Hz{}\n", title, angles(c.angles_deg),
             2 * c.angles_deg.size(), c.samples, c.rate_hz,
             c.bandwidth_hz ? fmt::format(", bandwidth {:g} Hz asked", *c.bandwidth_hz) : std::string());
  const auto& t = d.time;
  fmt::print("  predicted rig time {:.1f} s = fixed {:.1f} (probe, self-tests, homing, changeover) + moves {:.1f} + "
             "stillness gate {:.1f} + capture {:.1f}\n",
             t.total_s, t.fixed_s, t.moves_s, t.gate_s, t.capture_s);
  for (const auto& m : d.models)
    fmt::print("  {:<8} ODR {:g} Hz, bandwidth {:g} Hz, sample std {:.4f} m/s², n_eff {:.1f} per stop, {:.0f} I2C "
               "transfers per run: a chip NACKing 0.1 % of them passes with P = {:.1e}\n",
               m.model, m.odr_hz, m.bandwidth_hz, m.sigma_mps2, m.n_eff_per_stop, m.transfers, m.nack_escape);
  fmt::print("  {:<8} {:<18} {:>11} {:>11} {:>8} {:>8}\n", "model", "check", "u", "tolerance", "u/tol", "target");
  for (const auto& k : d.checks)
    fmt::print("  {:<8} {:<18} {:>11.3g} {:>11.4g} {:>7.2f}% {:>7.2f}%\n", k.model, k.check, k.u, k.tolerance,
               100 * k.fraction, 100 * k.target);
  fmt::print("  predicted edge false-reject rate (bias and sensitivity, parts uniform in spec): {:.2f} %\n",
             100 * d.edge_false_reject);
}

}  // namespace

int cmd_design(const Options& o) {
  config::Recipe base;
  nlohmann::ordered_json base_json;
  config::RigConfig rig = config::default_sim_rig();
  try {
    base = config::load_recipe(o.recipe);
    std::ifstream in(o.recipe);
    base_json = nlohmann::ordered_json::parse(in);
    if (!o.rig.empty()) rig = config::load_rig_config(o.rig);
  } catch (const config::ConfigError& e) {
    std::cerr << e.what() << '\n';
    return sequencer::kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << o.recipe << ": " << e.what() << '\n';
    return sequencer::kExitInvalidInput;
  }
  if (rig.kind != "sim") {
    std::cerr << "design: the station's fixed time is measured on the simulated rig; give a sim rig config\n";
    return sequencer::kExitInvalidInput;
  }
  station::DesignTargets targets;
  targets.u_fraction = o.design_u_fraction;
  targets.cross_u_fraction = o.design_cross_u_fraction;
  targets.noise_u_fraction = o.design_noise_u_fraction;
  targets.nack_escape = o.design_nack_escape;
  const auto scratch = std::filesystem::temp_directory_path() / fmt::format("tumblerig-design-{}", ::getpid());
  std::error_code ec;
  std::filesystem::create_directories(scratch, ec);
  const auto saved = spdlog::get_level();
  spdlog::set_level(spdlog::level::err);
  int rc = sequencer::kExitPass;
  try {
    const double fixed = station::measure_fixed_s(base, rig, scratch.string());
    const auto was = station::predict(base, rig, fixed, targets);
    const auto d = station::design(base, rig, fixed, targets);
    fmt::print("targets: u(bias_*, sensitivity_*) <= {:g} % of the half-tolerance, u(cross_axis_*) <= {:g} %, "
               "u(noise_density_*) <= {:g} % of the typical density; a chip NACKing {:g} % of its transfers passes "
               "with P <= {:g}\n",
               100 * targets.u_fraction, 100 * targets.cross_u_fraction, 100 * targets.noise_u_fraction,
               100 * targets.nack_rate, targets.nack_escape);
    fmt::print("station's fixed time measured on a simulated run of {}: {:.1f} s\n\n", base.name, fixed);
    print_design(("input " + base.name).c_str(), was);
    fmt::print("\n");
    print_design(fmt::format("designed ({} schedules considered)", d.candidates).c_str(), d);
    fmt::print("\npredicted rig time {:.1f} s against {:.1f} s: {:.3f}x\n", d.time.total_s, was.time.total_s,
               d.time.total_s / was.time.total_s);
    if (!d.meets_targets) {
      fmt::print("no schedule meets the targets; the closest is shown\n");
      rc = sequencer::kExitFail;
    }
    if (!o.out.empty()) {
      const std::string name = o.name.empty() ? base.name + "_designed" : o.name;
      std::optional<nlohmann::ordered_json> limits;
      if (o.parts > 0) {
        // The |g| statistics' limits belong to the schedule: derived for the designed recipe by the
        // same method as `tumblerig limits`.
        auto designed = config::parse_recipe(
            nlohmann::json::parse(station::designed_recipe_json(base_json, d, name, std::nullopt).dump()), o.out);
        const bool tty = ::isatty(2);
        const auto ld = station::derive_limits(designed, o.parts, o.false_reject, o.seed, scratch.string(),
                                               [&](size_t done, size_t n) {
                                                 if (!o.quiet && tty) std::fprintf(stderr, "\r  limits: screened %zu / %zu parts", done, n);
                                               });
        if (!o.quiet && tty) std::fprintf(stderr, "\n");
        limits = base_json.contains("limits") ? base_json["limits"] : nlohmann::ordered_json::object();
        for (const auto& L : ld.limits) {
          (*limits)[L.recipe_key.substr(L.recipe_key.rfind('/') + 1)] = L.proposed;
          fmt::print("derived {} limit: {:g} m/s² ({} in-spec parts per model + corners, seed {}, q{:g})\n", L.check,
                     L.proposed, o.parts, o.seed, 100 * (1 - o.false_reject));
        }
      }
      const auto j = station::designed_recipe_json(base_json, d, name, limits);
      (void)config::parse_recipe(nlohmann::json::parse(j.dump()), o.out);  // what is written must load
      std::ofstream out(o.out);
      out << station::recipe_text(j);
      if (!out) throw std::runtime_error("cannot write " + o.out);
      fmt::print("wrote {}\n", o.out);
    }
  } catch (const std::exception& e) {
    spdlog::set_level(saved);
    std::filesystem::remove_all(scratch, ec);
    std::cerr << "design: " << e.what() << '\n';
    return sequencer::kExitError;
  }
  spdlog::set_level(saved);
  std::filesystem::remove_all(scratch, ec);
  return rc;
}

}  // namespace tr::app
