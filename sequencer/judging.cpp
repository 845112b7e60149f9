#include "sequencer/judging.hpp"

#include <array>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "sequencer/rig_check.hpp"

namespace tr::sequencer {

namespace {

CalibrationRecord calibrate(const DeviceAnalysis& a, double g_local_mps2, double bandwidth_hz,
                            config::CalibrationModel model) {
  CalibrationRecord cr;
  cr.pairs = pair_bias_scale(a.segments, g_local_mps2);
  cr.noise = noise_density(a.segments, bandwidth_hz);
  cr.fit = fit_calibration(a.segments, g_local_mps2, model);
  if (!cr.fit.fitted) return cr;
  for (const auto& seg : a.segments) {
    std::vector<double> norms;
    for (const auto& st : seg.stops) norms.push_back(calibrated_g_norm(cr.fit, st.mean_mps2));
    cr.segments.push_back({seg.axis, mean_std(norms), norms});
  }
  return cr;
}

// Whether the schedule can determine bias and scale of every axis at all (the fit's precondition, and
// each axis along ±g for the pairs needs two sweep planes too): two of the Z, Y and X sweeps of
// ≥ 3 stops (each axis lies in two of the three planes).
bool schedule_determines_bias_scale(const config::Recipe& recipe) {
  std::array<bool, 3> plane{};
  for (const auto& seg : recipe.segments) plane[static_cast<size_t>(seg.axis)] |= seg.angles_deg.size() >= 3;
  return plane[0] + plane[1] + plane[2] >= 2;
}

}  // namespace

void analyse_whole_device(DeviceRecord& d, std::vector<SegmentResult> segments, const config::Recipe& recipe) {
  try {
    d.analysis = analyse_device(std::move(segments), recipe.gravity_mps2, recipe.offset_stops);
    d.analysed = true;
    d.calibration = calibrate(d.analysis, recipe.gravity_mps2, d.bandwidth_hz, recipe.calibration.model);
  } catch (const std::exception& e) {
    d.outcome = Outcome::error;
    d.error = e.what();
  }
}

void analyse_partial_device(DeviceRecord& d, const std::vector<SegmentResult>& segments, const config::Recipe& recipe,
                            const std::string& why) {
  if (!segments.empty()) {
    try {
      d.analysis = analyse_device(segments, recipe.gravity_mps2, recipe.offset_stops);
    } catch (const std::invalid_argument&) {  // a recipe-named offset stop was not reached
      d.analysis = analyse_device(segments, recipe.gravity_mps2, {});
    }
    d.analysed = true;
  }
  if (d.error.empty()) d.error = why.empty() ? "not screened" : why;
  d.outcome = Outcome::error;
}

void judge_device(DeviceRecord& d, const config::Recipe& recipe) {
  if (!d.analysed || !d.error.empty()) return;
  d.checks = judge(d.analysis, recipe.limits, recipe.gravity_mps2);
  if (d.self_test)
    for (auto& c : judge_self_test(*d.self_test, d.spec.model)) d.checks.push_back(std::move(c));
  if (d.calibration) {
    const ParameterEstimates e{&d.calibration->fit, &d.calibration->pairs, &d.calibration->noise};
    for (auto& c : judge_parameters(e, d.spec.model, recipe.spec, schedule_determines_bias_scale(recipe)))
      d.checks.push_back(std::move(c));
  }
  for (auto& c : judge_defects(d.analysis, recipe.gravity_mps2, d.mps2_per_lsb)) d.checks.push_back(std::move(c));
  // The temperature sensors' resolution: MPU-9250 1/333.87 °C, LSM9DS1 1/16 °C.
  const double lsb_c = d.spec.model == config::ChipModel::mpu9250 ? 1 / 333.87 : 1 / 16.0;
  for (auto& c : judge_temperature(d.analysis, recipe.limits, lsb_c)) d.checks.push_back(std::move(c));
  d.outcome = all_passed(d.checks) ? Outcome::pass : Outcome::fail;
}

void conclude_run(RunRecord& r) {
  r.outcome = run_outcome(r.devices);
  r.rig_check = check_table_angles(r.devices);
  if (!r.rig_check || r.rig_check->passed) return;
  // The DUTs' verdicts rest on the table having been where it said: not trustworthy now.
  r.outcome = Outcome::error;
  r.error = "rig check: " + r.rig_check->detail;
  spdlog::error("{}", r.error);
}

}  // namespace tr::sequencer
