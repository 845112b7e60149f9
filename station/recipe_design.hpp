#pragma once
// The recipe designer (`tumblerig design RECIPE`): from the noise model, the specification's
// tolerances and target uncertainties, the rig's motion limits and the stillness gate's timing, it
// chooses the stops of each sweep, the samples per stop and the output rate / filter bandwidth that
// minimise the predicted rig time, keeping the paper's structure (a Z sweep, then a Y sweep, the
// |g| statistics).
//
// Predictions, not guesses:
//   - u of every parameter check: synthetic stop summaries of an ideal part (the schedule's nominal
//     gravity per stop, the sample std σ = ND·√(π/2·BW) of the chip's filtered noise, n_eff of
//     AR(1) noise with ρ = exp(−2π·BW/ODR): sim/error_model.hpp and sequencer/analysis.cpp) go
//     through the real analysis, calibration fit and checks (sequencer/judging.hpp), so u is what a
//     run would report, to first order; u(noise_density) from the sampling spread of a variance;
//   - rig time: a fixed part (probe, self-tests, homing, changeover) measured once on a simulated run
//     of the input recipe, plus per stop the move (the rig config's speed and acceleration, the
//     approach rule of rig/turntable.cpp), the stillness gate (two windows when the table is still)
//     and the capture (samples at the slowest DUT's applied ODR);
//   - NACK screening: the I2C transfers each DUT sees in a run (the drivers' FIFO reads), and the
//     probability that a chip NACKing at the smallest rate the screening must catch passes anyway.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/recipe.hpp"
#include "config/rig_config.hpp"

namespace tr::station {

struct DesignTargets {
  // u of each bias_* and sensitivity_* check at most this fraction of its half-tolerance: edge
  // false rejects of a population uniform in spec ≈ 0.4·u/T per check (T the half-tolerance).
  double u_fraction = 0.01;
  // u of each cross_axis_* check at most this fraction of its tolerance (in-spec non-orthogonality
  // is a sum of two terms, so few parts lie at its edge; a 3 % defect against 2 % must still fail).
  double cross_u_fraction = 0.05;
  // u of each noise_density_* check at most this fraction of the specified (typical) density.
  double noise_u_fraction = 0.05;
  // A chip NACKing this fraction of its transfers must end ERROR with at least 1 − nack_escape.
  double nack_rate = 0.001;
  double nack_escape = 1e-3;
};

// One candidate schedule.
struct ScheduleChoice {
  std::vector<double> angles_deg;      // each sweep's stops (Z and Y alike), ascending
  int samples = 0;                     // per stop
  double rate_hz = 0;                  // asked of the chips
  std::optional<double> bandwidth_hz;  // asked; default the chips' nearest to rate/2
};

struct TimePrediction {
  double fixed_s = 0;    // probe, self-tests, homing, changeover (measured on the input recipe's run)
  double moves_s = 0;    // table moves to the stops
  double gate_s = 0;     // stillness gate
  double capture_s = 0;  // capture at the stops
  double total_s = 0;
};

struct CheckPrediction {
  std::string model, check;
  double u = 0;
  double tolerance = 0;  // half-width (two-sided checks) or the limit's distance from the typical value
  double fraction = 0;   // u / tolerance
  double target = 0;     // the fraction asked
};

struct ModelPrediction {
  std::string model;
  double odr_hz = 0, bandwidth_hz = 0;
  double sigma_mps2 = 0;       // sample std of the filtered noise
  double n_eff_per_stop = 0;
  double transfers = 0;        // I2C transfers per DUT per run (stops and stillness gate)
  double nack_escape = 0;      // P(no NACK in a run) at the target's nack_rate
};

struct Design {
  ScheduleChoice choice;
  TimePrediction time;
  std::vector<CheckPrediction> checks;
  std::vector<ModelPrediction> models;
  double edge_false_reject = 0;  // Σ 0.4·u/T over bias_* and sensitivity_*, the worse model
  bool meets_targets = false;
  int candidates = 0;            // schedules considered
};

// The fixed part of the rig time of `recipe` on `rig`: one simulated run, minus its moves,
// stillness gates and captures. `out_dir` receives that run's outputs.
double measure_fixed_s(const config::Recipe& recipe, const config::RigConfig& rig, const std::string& out_dir);

// Predictions for `recipe`'s own schedule (Z and Y sweeps with the same stops are assumed only by
// the designer; this evaluates any schedule).
Design predict(const config::Recipe& recipe, const config::RigConfig& rig, double fixed_s,
               const DesignTargets& targets);

// The schedule of least predicted rig time that meets the targets (the recipe's devices, spec,
// calibration model and stillness gate kept). meets_targets false when no candidate does: then the
// one with the smallest worst u fraction.
Design design(const config::Recipe& base, const config::RigConfig& rig, double fixed_s, const DesignTargets& targets);

// `base_json` (the input recipe's JSON, its key order kept) with the design's name, segments and
// capture, and `limits` replaced when given.
nlohmann::ordered_json designed_recipe_json(const nlohmann::ordered_json& base_json, const Design& d,
                                            const std::string& name, const std::optional<nlohmann::ordered_json>& limits);
// A recipe's text in the fixtures' layout: a key per line, a device or segment per line.
std::string recipe_text(const nlohmann::ordered_json& j);

}  // namespace tr::station
