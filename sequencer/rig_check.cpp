#include "sequencer/rig_check.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <spdlog/fmt/fmt.h>

namespace tr::sequencer {

namespace {

double wrap180(double d) {
  d = std::fmod(d + 180.0, 360.0);
  if (d < 0) d += 360.0;
  return d - 180.0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A stop mean corrected to the specific force by the full fitted model (calibrated_force: bias,
// scale and, with the default model, the axes' non-orthogonality). A scale error left in would fake
// an angle error of up to (sᵢ − sⱼ)/2 rad (1.7 deg for +3 %/−3 %), a non-orthogonality c up to c/2.
// Without a fit (a partial schedule), only the eq. 2 offsets are removed.
Eigen::Vector3d calibrated(const DeviceRecord& d, const Eigen::Vector3d& m) {
  if (d.calibration && d.calibration->fit.fitted) {
    return calibrated_force(d.calibration->fit, m);
  }
  return m - d.analysis.offsets_mps2;
}

// A DUT measures the table's angle only if its own readings are trustworthy: its calibration
// fitted and left |g| flat to within this (≈ 0.3° of angle at 1 g). A bad part (an axis stuck or
// clipping, a gross cross-axis error) fits badly or not at all; it is judged on its own checks and
// must not move the fixture's verdict on the table. A missed step does not raise a DUT's residual
// (the fit is orientation-free), so this never hides a rig fault.
constexpr double kMaxVoterResidualMps2 = 0.05;

bool trusted(const DeviceRecord& d) {
  return d.calibration && d.calibration->fit.fitted && d.calibration->fit.residual_std_mps2 <= kMaxVoterResidualMps2;
}

// A DUT whose axis is stuck or clips does not measure where gravity points: its angles are no
// evidence about the table (a stuck x gave the rig a 22° "error" and the run an ERROR).
bool measures_gravity(const DeviceRecord& d) {
  for (const auto& c : d.checks)
    if (!c.passed && (c.name.rfind("stuck_", 0) == 0 || c.name.rfind("saturation_", 0) == 0)) return false;
  return true;
}

}  // namespace

std::optional<RigCheckRecord> check_table_angles(const std::vector<DeviceRecord>& devices, double limit_deg) {
  // errors[(segment index, stop index)] -> one value per DUT
  std::map<std::pair<size_t, size_t>, std::vector<double>> errors;
  std::map<std::pair<size_t, size_t>, std::pair<config::SweepAxis, double>> names;
  // With a schedule no DUT can be calibrated on (one sweep plane), every analysed DUT measures
  // with its eq. 2 offsets; otherwise only the trusted ones do.
  const bool any_fit = std::any_of(devices.begin(), devices.end(), [](const DeviceRecord& d) {
    return d.calibration && d.calibration->fit.fitted;
  });
  for (const auto& d : devices) {
    if (!d.analysed || d.outcome == Outcome::error || !measures_gravity(d)) continue;
    if (any_fit && !trusted(d)) continue;
    for (size_t s = 0; s < d.analysis.segments.size(); ++s) {
      const auto& seg = d.analysis.segments[s];
      const config::SweepPlane plane = config::sweep_plane(seg.axis);  // θ from `first` toward `second`
      std::vector<double> e;
      for (const auto& st : seg.stops) {
        const Eigen::Vector3d a = calibrated(d, st.mean_mps2);
        e.push_back(wrap180(std::atan2(a[plane.second], a[plane.first]) * 180.0 / std::numbers::pi - st.angle_deg));
      }
      if (e.size() < 2) continue;
      // This DUT's mounting in the fixture is not the table's fault. It is taken at the segment's
      // first stop, the one reached straight from the homed position, so every later stop is
      // measured against the commanded angle from home: a drift (missed steps) shows in full.
      // (The mean over all stops would be the drift's own mean and hide half of it.)
      const double mount = e.front();
      for (size_t i = 0; i < e.size(); ++i) {
        errors[{s, i}].push_back(wrap180(e[i] - mount));
        names[{s, i}] = {seg.axis, seg.stops[i].angle_deg};
      }
    }
  }
  if (errors.empty()) return std::nullopt;
  RigCheckRecord rc;
  rc.limit_deg = limit_deg;
  std::pair<config::SweepAxis, double> worst{};
  for (const auto& [key, v] : errors) {
    const double m = median(v);
    rc.stops.push_back({names[key].first, names[key].second, m, v.size()});
    if (std::abs(m) > rc.max_abs_error_deg) {
      rc.max_abs_error_deg = std::abs(m);
      worst = names[key];
    }
  }
  rc.passed = rc.max_abs_error_deg <= limit_deg;
  rc.worst_segment = worst.first;
  rc.worst_angle_deg = worst.second;
  rc.detail = fmt::format("table angle error {:.2f} deg at {} {:g} deg, limit {:.2f} deg (the DUTs against the commanded angle from home){}",
                          rc.max_abs_error_deg, config::to_char(worst.first), worst.second, limit_deg,
                          rc.passed ? "" : ": missed steps, a slipping coupling or a loose fixture");
  return rc;
}

}  // namespace tr::sequencer
