#include "sequencer/stillness.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <spdlog/fmt/fmt.h>

namespace tr::sequencer {

namespace {

struct WindowStats {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d var = Eigen::Vector3d::Zero();  // n − 1
};

WindowStats stats(const std::vector<Eigen::Vector3d>& w) {
  WindowStats s;
  if (w.empty()) return s;
  for (const auto& a : w) s.mean += a;
  s.mean /= double(w.size());
  if (w.size() < 2) return s;
  for (const auto& a : w) s.var += (a - s.mean).cwiseAbs2();
  s.var /= double(w.size() - 1);
  return s;
}

}  // namespace

NoiseModel first_order_noise(const Eigen::Vector3d& rest_std_mps2, double bandwidth_hz, double odr_hz,
                             double lsb_mps2) {
  NoiseModel m;
  m.rest_std_mps2 = rest_std_mps2;
  m.rho1 = odr_hz > 0 ? std::exp(-2 * std::numbers::pi * bandwidth_hz / odr_hz) : 0;
  m.lsb_mps2 = lsb_mps2;
  return m;
}

bool reads_still(const std::vector<Eigen::Vector3d>& previous, const std::vector<Eigen::Vector3d>& current,
                 const NoiseModel& model) {
  if (previous.size() < 2 || current.size() < 2) return false;
  const WindowStats a = stats(previous), b = stats(current);
  // Effective samples of a window mean for AR(1)-like noise: n(1 − ρ)/(1 + ρ).
  const double n = double(std::min(previous.size(), current.size()));
  const double n_eff = std::max(1.0, n * (1 - model.rho1) / (1 + model.rho1));
  for (int k = 0; k < 3; ++k) {
    const double s = std::sqrt((a.var[k] + b.var[k]) / 2);
    const double allowed = std::max(kStillMeanK * s * std::sqrt(2 / n_eff), kStillFloorLsb * model.lsb_mps2);
    if (std::abs(b.mean[k] - a.mean[k]) > allowed) return false;
    const double rest = model.rest_std_mps2[k];
    if (rest > 0 && std::sqrt(b.var[k]) > kStillStdK * rest + model.lsb_mps2) return false;
  }
  return true;
}

double wait_until_still(hal::Clock& clock, const std::vector<sensors::Accelerometer*>& duts,
                        const std::vector<NoiseModel>& models, double odr_hz, const StillnessSpec& spec,
                        CaptureMode mode, const std::atomic<bool>* abort) {
  const hal::Nanos t0 = clock.now();
  if (duts.empty()) return 0;
  const int n = std::max(5, static_cast<int>(std::lround(spec.window_s * odr_hz)));
  std::vector<DutCapture> previous = capture_stop(clock, duts, n, mode, abort);
  for (;;) {
    std::vector<DutCapture> current = capture_stop(clock, duts, n, mode, abort);
    size_t voters = 0, still = 0;
    for (size_t i = 0; i < duts.size(); ++i) {
      if (!previous[i].error.empty() || !current[i].error.empty()) continue;  // the capture will say why
      ++voters;
      still += reads_still(previous[i].a_mps2, current[i].a_mps2, models[i]);
    }
    const double waited = hal::to_seconds(clock.now() - t0);
    if (voters == 0 || 2 * still >= voters) return waited;  // at least half: one bad part of two cannot stall
    if (waited >= spec.timeout_s)
      throw NotStill(fmt::format("the fixture did not read still within {:g} s after the move ({} of {} DUTs still): "
                                 "a table that keeps moving, a loose fixture or a resonance",
                                 spec.timeout_s, still, voters));
    previous = std::move(current);
  }
}

}  // namespace tr::sequencer
