#pragma once
// Statistical process control of one check's values over the last N parts (issue 11 item 6):
// pure computation, so that every figure is tested by hand (store_query.hpp fetches the points).
//
// Definitions (README "SPC"), over the n points in time order:
//   mean, std        x̄ and the sample standard deviation (n - 1)
//   MR̄               mean of |x_i - x_{i-1}| (n - 1 moving ranges)
//   sigma_within     MR̄ / d2, d2 = 1.128 (the I-MR chart's σ estimate)
//   I chart          centre x̄, limits x̄ ± 2.66·MR̄ (= x̄ ± 3·sigma_within)
//   MR chart         centre MR̄, UCL 3.267·MR̄, LCL 0
//   Cp  = (USL - LSL) / (6·sigma_within);  Cpk = min(USL - x̄, x̄ - LSL) / (3·sigma_within)
//   Pp, Ppk          the same with `std` (overall spread, not only point-to-point)
//   One-sided limits ("<=": USL only, ">=": LSL only): Cp and Pp have no value, and Cpk / Ppk are
//   the one side there is (Cpu or Cpl); `cpk_side` says which.
//   Western Electric rule 1: a point beyond x̄ ± 3·sigma_within (outside the I chart's limits).
//   Western Electric rule 4: 8 points in a row on one side of the centre line; every point that
//   is the 8th or later of such a run is flagged (a point exactly on the centre ends a run).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tr::quality {

struct SpcPoint {
  int64_t dut_test_id = 0;
  std::string serial;
  std::string started_utc;
  double value = 0;
};

struct SpcLimits {
  std::optional<double> low, high;  // the check's limits (measurements.limit_low / limit_high)
};

enum class Side { above, below };

struct RuleBreak {
  size_t index = 0;  // into the points, oldest first
  Side side = Side::above;
};

struct SpcResult {
  size_t n = 0;
  double mean = 0, std = 0, mr_bar = 0, sigma_within = 0;
  double i_cl = 0, i_ucl = 0, i_lcl = 0;
  double mr_cl = 0, mr_ucl = 0, mr_lcl = 0;
  std::optional<double> cp, cpk, pp, ppk;  // none where a limit is missing or a σ is 0
  std::string cpk_side;                    // "both" | "upper" | "lower" | "" (no limits)
  std::vector<RuleBreak> rule1, rule4;
};

inline constexpr double kD2 = 1.128;        // E[range of 2] / σ
inline constexpr double kIChartE2 = 2.66;   // 3 / d2
inline constexpr double kMrChartD4 = 3.267; // D4 for subgroups of 2
inline constexpr size_t kRule4Run = 8;

// Needs at least 2 points (one moving range); throws std::invalid_argument otherwise.
SpcResult compute_spc(const std::vector<double>& values, const SpcLimits& limits);

}  // namespace tr::quality
