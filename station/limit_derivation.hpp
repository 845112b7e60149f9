#pragma once
// Limits for the paper's checks, derived rather than guessed (`tumblerig limits RECIPE`).
// g_norm_std and g_norm_corrected_std have no datasheet figure: what they read on a good part
// depends on the part's bias, scale and cross-axis errors, the schedule and g. So a population of
// in-spec parts is drawn across the whole of the recipe's specification and screened through the
// real sequencer on the simulated rig, and each limit is proposed from the distribution:
//   - at the stated false-reject rate α: the (1 − α) quantile of the per-part statistic (the largest
//     over the recipe's segments, since the limit applies to each), for every model of the recipe;
//   - never below the worst corner of the tolerance box (bias and scale at 99 % of ±tol, every sign
//     pattern, 64 parts per model), so no part inside the specification is rejected by design;
//   - rounded up to two significant figures.
// The recipe's present limits are measured against the same population: rejected parts k of n, with
// the one-sided 95 % upper bound of the false-reject rate (exact binomial, Clopper–Pearson).
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "config/recipe.hpp"

namespace tr::station {

struct ModelDistribution {
  int parts = 0;
  double p50 = 0, p99 = 0, max = 0;
  double quantile = 0;    // at 1 − α
  double corner_max = 0;  // worst corner of the tolerance box
};

struct DerivedLimit {
  std::string check;       // "g_norm_std"
  std::string recipe_key;  // "/limits/g_norm_std_max_mps2"
  std::map<std::string, ModelDistribution> models;  // by model name
  double proposed = 0;     // m/s²
  double current = 0;      // the recipe's limit
  int current_rejects = 0, parts = 0;  // in-spec uniform parts the current limit rejects
  double current_frr_upper95 = 0;
};

struct LimitDerivation {
  std::string recipe_name;
  int parts_per_model = 0;
  double false_reject_rate = 0;
  uint64_t seed = 0;
  int runs = 0, rig_errors = 0;
  // In-spec parts that failed some other check (a parameter check at the very edge of its tolerance,
  // within the measurement's uncertainty): reported so nothing is hidden.
  int other_rejects = 0;
  std::vector<DerivedLimit> limits;
};

// `parts_per_model` uniform in-spec parts of each model in the recipe, plus the 64 corners.
LimitDerivation derive_limits(const config::Recipe& recipe, int parts_per_model, double false_reject_rate,
                              uint64_t seed, const std::string& out_dir,
                              const std::function<void(size_t, size_t)>& progress = {});

// The smallest value with two significant figures that is ≥ x (x > 0).
double round_up_2sig(double x);
// One-sided upper confidence bound of a binomial proportion with k successes in n (Clopper–Pearson).
double binomial_upper_bound(int k, int n, double confidence);

}  // namespace tr::station
