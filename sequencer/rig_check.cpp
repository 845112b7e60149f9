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

}  // namespace

std::optional<RigCheckRecord> check_table_angles(const std::vector<DeviceRecord>& devices, double limit_deg) {
  // errors[(segment index, stop index)] -> one value per DUT
  std::map<std::pair<size_t, size_t>, std::vector<double>> errors;
  std::map<std::pair<size_t, size_t>, std::pair<config::SweepAxis, double>> names;
  for (const auto& d : devices) {
    if (!d.analysed || d.outcome == Outcome::error) continue;
    for (size_t s = 0; s < d.analysis.segments.size(); ++s) {
      const auto& seg = d.analysis.segments[s];
      const int k2 = seg.axis == config::SweepAxis::Z ? 1 : 2;  // the other axis of the sweep plane
      std::vector<double> e;
      for (const auto& st : seg.stops) {
        const Eigen::Vector3d a = calibrated(d, st.mean_mps2);
        e.push_back(wrap180(std::atan2(a[k2], a[0]) * 180.0 / std::numbers::pi - st.angle_deg));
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
