#pragma once
// Verdicts are data: each recipe limit becomes a named check with a value, a limit, units and a
// comparison, evaluated per segment (or once per device), and the outcome is derived from them.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "config/recipe.hpp"
#include "sequencer/analysis.hpp"
#include "sensors/accelerometer.hpp"
#include "sequencer/calibration.hpp"

namespace tr::sequencer {

struct Check {
  std::string name;     // e.g. "g_norm_std", "g_norm_corrected_std", "offset_abs_x", "bias_y"
  std::string segment;  // "Z", "Y" or "all"; empty (null in the report) for a per-device parameter
  double value = 0;
  double limit = 0;     // one-sided limit; with `range`, its upper end (the report shows `range`)
  std::optional<std::array<double, 2>> range;  // two-sided: pass if lo ≤ value ≤ hi (comparison "in")
  std::string units = "m/s^2";
  std::string comparison = "<=";
  bool passed = false;
  // Standard uncertainty of `value`, and whether the verdict could flip within ±2u (a guard band:
  // a marginal PASS is a part to watch, a marginal FAIL one to re-test rather than scrap).
  double u = 0;
  bool marginal = false;
  std::string message;  // what was found, against what: "bias_y = −1.02 m/s² (−104 mg), limit ±60 mg"
};

// Every enabled limit of the recipe, applied to every segment (or to the device as a whole).
std::vector<Check> judge(const DeviceAnalysis& a, const config::Limits& limits, double g_local_mps2);

// The parameter checks of one DUT against its model's specification (datasheet table with the
// recipe's overrides): bias_x|y|z and sensitivity_x|y|z by the recipe's method (the full fit or
// the ± pairs), with a cross-term fit model cross_axis_xy|xz (the fit's non-orthogonality, in %),
// noise_density_x|y|z. A figure the schedule could not determine is NaN and fails.
struct ParameterEstimates {
  const Calibration* fit = nullptr;  // null: no calibration was attempted
  const PairEstimate* pairs = nullptr;
  const NoiseEstimate* noise = nullptr;
};
// `bias_scale` false: the recipe's schedule cannot determine bias and scale whatever the part does
// (one sweep plane), so those checks are left out rather than failed; noise_density stays.
std::vector<Check> judge_parameters(const ParameterEstimates& e, config::ChipModel model, const config::SpecConfig& spec,
                                    bool bias_scale = true);

// self_test_x|y|z: the chip's self-test response against the driver's window (m/s²; LSM9DS1: its
// magnitude, as ST limits it). None when the chip has no self-test.
std::vector<Check> judge_self_test(const sensors::SelfTestResult& st, config::ChipModel model);

// The checks named after a part's defects, per axis, from the per-stop data of all stops:
//  stuck_x|y|z       the axis follows gravity: value = (max − min of its stop means) / (the span the
//                    schedule's geometry gives that axis, 2g for a full 360° sweep of it), ">=" 0.5.
//                    Left out for an axis the schedule swings through less than 0.5 g (z in a
//                    Z-only recipe), which no reading could show to be stuck or not.
//  saturation_x|y|z  the axis does not clip: value = the stops at which its samples do not vary (std
//                    below half an LSB of the configured range, `mps2_per_lsb`) while at other stops
//                    they do, "<=" 0.
// `g_local_mps2` is the recipe's g (the geometry's span); `mps2_per_lsb` ≤ 0 leaves saturation out.
std::vector<Check> judge_defects(const DeviceAnalysis& a, double g_local_mps2, double mps2_per_lsb);

// temperature_drift: the change of the die temperature over the run's stops (max − min), against
// limits.temperature_drift_max_c; none without that limit or without temperatures (a recorded
// capture). `lsb_c`: the sensor's resolution, for u (a difference of two readings: lsb/√6).
std::vector<Check> judge_temperature(const DeviceAnalysis& a, const config::Limits& limits, double lsb_c);

bool all_passed(const std::vector<Check>& checks);

}  // namespace tr::sequencer
