// `tumblerig limits RECIPE`: proposes the limits of the paper's checks from a simulated population of
// in-spec parts (station/limit_derivation.hpp), and measures the recipe's present limits against it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "app/commands.hpp"
#include "config/json_error.hpp"
#include "config/recipe_parser.hpp"
#include "sequencer/exit_codes.hpp"
#include "station/limit_derivation.hpp"

namespace tr::app {

int cmd_limits(const Options& o) {
  config::Recipe recipe;
  try {
    recipe = config::load_recipe(o.recipe);
  } catch (const config::ConfigError& e) {
    std::cerr << e.what() << '\n';
    return sequencer::kExitInvalidInput;
  }
  if (o.parts < 10) {
    std::cerr << "--parts: expected at least 10 parts per model, got " << o.parts << '\n';
    return sequencer::kExitInvalidInput;
  }
  if (!(o.false_reject > 0 && o.false_reject < 0.5)) {
    std::cerr << "--false-reject: expected a rate in (0, 0.5), got " << o.false_reject << '\n';
    return sequencer::kExitInvalidInput;
  }
  std::error_code ec;
  const auto scratch = std::filesystem::temp_directory_path() / fmt::format("tumblerig-limits-{}", ::getpid());
  std::filesystem::create_directories(scratch, ec);
  if (ec) {
    std::cerr << "cannot create scratch folder " << scratch.string() << ": " << ec.message() << '\n';
    return sequencer::kExitError;
  }
  const auto saved = spdlog::get_level();
  spdlog::set_level(spdlog::level::err);  // hundreds of runs: their info lines would bury the result
  const bool tty = ::isatty(2);
  station::LimitDerivation d;
  try {
    d = station::derive_limits(recipe, o.parts, o.false_reject, o.seed, scratch.string(), [&](size_t done, size_t n) {
      if (!o.quiet && tty) std::fprintf(stderr, "\r  screened %zu / %zu parts", done, n);
    });
  } catch (const std::exception& e) {
    spdlog::set_level(saved);
    std::filesystem::remove_all(scratch, ec);
    std::cerr << "\nlimits: " << e.what() << '\n';
    return sequencer::kExitError;
  }
  spdlog::set_level(saved);
  std::filesystem::remove_all(scratch, ec);
  if (!o.quiet && tty) std::fprintf(stderr, "\n");

  fmt::print("recipe {}: {} uniform in-spec parts per model + 64 tolerance corners, seed {}, {} runs\n", d.recipe_name,
             d.parts_per_model, d.seed, d.runs);
  fmt::print("proposed limit: the largest over models of the {:g} % quantile and of the worst corner, rounded up\n",
             100 * (1 - d.false_reject_rate));
  nlohmann::json proposed = nlohmann::json::object();
  for (const auto& L : d.limits) {
    fmt::print("\n{} (largest over segments), m/s^2\n", L.check);
    fmt::print("  {:<8} {:>6} {:>8} {:>8} {:>8} {:>10} {:>11}\n", "model", "parts", "p50", "p99", "max",
               fmt::format("q{:g}", 100 * (1 - d.false_reject_rate)), "corner max");
    for (const auto& [model, m] : L.models)
      fmt::print("  {:<8} {:>6} {:>8.4f} {:>8.4f} {:>8.4f} {:>10.4f} {:>11.4f}\n", model, m.parts, m.p50, m.p99, m.max,
                 m.quantile, m.corner_max);
    fmt::print("  proposed {:.2g}   recipe {:g}: rejects {} of {} in-spec parts (false-reject rate <= {:.2f} % at 95 %)\n",
               L.proposed, L.current, L.current_rejects, L.parts, 100 * L.current_frr_upper95);
    proposed[L.recipe_key.substr(L.recipe_key.rfind('/') + 1)] = L.proposed;
  }
  fmt::print("\nin-spec parts failing another check (within its uncertainty at the edge of the tolerance): {}\n",
             d.other_rejects);
  if (d.rig_errors) fmt::print("runs with a rig check ERROR: {} of {}\n", d.rig_errors, d.runs);
  fmt::print("\n\"limits\": {}\n", proposed.dump());
  return sequencer::kExitPass;
}

}  // namespace tr::app
