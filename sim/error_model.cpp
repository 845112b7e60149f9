#include "sim/error_model.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace tr::sim {

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double standard_normal(uint64_t seed, uint64_t k, unsigned axis) {
  // Key the stream by (seed, 3k + axis); two chained SplitMix64 outputs give two independent
  // 53-bit uniforms. u1 is in (0, 1] so log() is finite.
  const uint64_t h1 = splitmix64(splitmix64(seed) ^ (k * 3 + axis));
  const uint64_t h2 = splitmix64(h1);
  constexpr double kInv53 = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(h1 >> 11) + 1.0) * kInv53;
  const double u2 = static_cast<double>(h2 >> 11) * kInv53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

ErrorModel::ErrorModel(const ErrorParams& p, uint64_t seed) : p_(p), seed_(seed) {
  constexpr double kDeg = 3.141592653589793 / 180.0;
  const Eigen::Matrix3d m = (Eigen::AngleAxisd(p.misalignment_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(p.misalignment_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(p.misalignment_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  sm_ = p.scale_factor.asDiagonal() * cross_axis_matrix(p.cross_axis_pct) * m;
}

Eigen::Matrix3d cross_axis_matrix(const std::array<double, 6>& c) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(0, 1) = c[0] / 100;
  m(0, 2) = c[1] / 100;
  m(1, 0) = c[2] / 100;
  m(1, 2) = c[3] / 100;
  m(2, 0) = c[4] / 100;
  m(2, 1) = c[5] / 100;
  return m;
}

double ErrorModel::noise_sigma_mps2(double bandwidth_hz) const {
  return p_.noise_ug_per_rthz * 1e-6 * 9.80665 * std::sqrt(kEnbwFactor * bandwidth_hz);
}

Eigen::Vector3d ErrorModel::sense(const Eigen::Vector3d& f, uint64_t k, double sigma) const {
  Eigen::Vector3d a = sm_ * f + p_.bias_mps2;
  if (sigma > 0)
    for (unsigned i = 0; i < 3; ++i) a[i] += sigma * standard_normal(seed_, k, i);
  return a;
}

double DieThermal::at(hal::Nanos t) const {
  const double s = std::max(0.0, hal::to_seconds(t));
  return ambient_c + rise_c * (tau_s > 0 ? 1 - std::exp(-s / tau_s) : 1.0);
}

Eigen::Vector3d ErrorModel::thermal_mps2(const Eigen::Vector3d& f, double t_c) const {
  const double dt = t_c - kTempcoReferenceC;
  if (dt == 0) return Eigen::Vector3d::Zero();
  return (sm_ * f).cwiseProduct(p_.scale_tempco_per_c) * dt + p_.bias_tempco_mps2_per_c * dt;
}

Eigen::Vector3d ErrorModel::apply_faults(Eigen::Vector3d a) const {
  if (p_.saturation_axis >= 0)
    a[p_.saturation_axis] = std::clamp(a[p_.saturation_axis], -p_.saturation_mps2, p_.saturation_mps2);
  if (p_.stuck_axis >= 0) a[p_.stuck_axis] = p_.stuck_mps2;
  return a;
}

namespace {

// Three independent N(0, 1) for (key, tick): four uniforms from a SplitMix64 chain, two
// Box–Muller pairs (cos, sin of the first; cos of the second). Cheaper than three standard_normal().
Eigen::Vector3d normal3(uint64_t key, uint64_t tick) {
  constexpr double kInv53 = 1.0 / 9007199254740992.0;  // 2^-53
  constexpr double kTwoPi = 6.283185307179586;
  const uint64_t h1 = splitmix64(key ^ tick);
  const uint64_t h2 = splitmix64(h1), h3 = splitmix64(h2), h4 = splitmix64(h3);
  const double r1 = std::sqrt(-2.0 * std::log((static_cast<double>(h1 >> 11) + 1.0) * kInv53));
  const double t1 = kTwoPi * static_cast<double>(h2 >> 11) * kInv53;
  const double r2 = std::sqrt(-2.0 * std::log((static_cast<double>(h3 >> 11) + 1.0) * kInv53));
  const double t2 = kTwoPi * static_cast<double>(h4 >> 11) * kInv53;
  return {r1 * std::cos(t1), r1 * std::sin(t1), r2 * std::cos(t2)};
}

}  // namespace

void FilteredNoise::start(uint64_t seed, uint64_t run, double internal_hz, unsigned decimation, double bandwidth_hz,
                          double sigma, uint64_t origin) {
  key_ = splitmix64(splitmix64(seed ^ 0xF117E4EDull) + run);
  internal_hz_ = internal_hz;
  d_ = std::max(1u, decimation);
  bw_hz_ = bandwidth_hz;
  sigma_ = sigma;
  origin_ = origin;
  a_ = internal_hz > 0 && bandwidth_hz > 0 ? std::exp(-6.283185307179586 * bandwidth_hz / internal_hz) : 0.0;
  b_ = sigma * std::sqrt(1.0 - a_ * a_);
  primed_ = false;
  tick_ = 0;
  y_.setZero();
}

double FilteredNoise::output_lag1() const { return std::pow(a_, static_cast<double>(d_)); }

void FilteredNoise::advance_to(uint64_t tick) {
  if (!primed_ || tick < tick_) {
    y_ = sigma_ * normal3(key_, 0);  // the stationary law: no start-up transient
    tick_ = 0;
    primed_ = true;
  }
  for (; tick_ < tick;) {
    ++tick_;
    y_ = a_ * y_ + b_ * normal3(key_, tick_);
  }
}

Eigen::Vector3d FilteredNoise::at(uint64_t n) {
  if (!(sigma_ > 0)) return Eigen::Vector3d::Zero();
  advance_to((n > origin_ ? n - origin_ : 0) * d_);
  return y_;
}

std::array<int16_t, 3> quantize(const Eigen::Vector3d& a, double mps2_per_lsb) {
  std::array<int16_t, 3> raw{};
  for (int i = 0; i < 3; ++i) {
    const double counts = std::nearbyint(a[i] / mps2_per_lsb);
    raw[i] = static_cast<int16_t>(std::clamp(counts, -32768.0, 32767.0));
  }
  return raw;
}

void SampleTimeline::start(hal::Nanos t0, double odr_hz) {
  if (running_) base_ += count_at(t0);
  t0_ = t0;
  odr_hz_ = odr_hz;
  running_ = odr_hz > 0;
}

void SampleTimeline::stop(hal::Nanos t) {
  if (running_) base_ += count_at(t);
  running_ = false;
}

hal::Nanos SampleTimeline::time_of(uint64_t n) const {
  return t0_ + hal::Nanos(std::llround(static_cast<double>(n) * 1e9 / odr_hz_));
}

uint64_t SampleTimeline::count_at(hal::Nanos t) const {
  if (!running_ || t <= t0_) return 0;
  // Floating estimate, then exact correction against time_of() so count and instants agree.
  auto n = static_cast<uint64_t>(static_cast<double>((t - t0_).count()) * odr_hz_ * 1e-9);
  while (time_of(n + 1) <= t) ++n;
  while (n > 0 && time_of(n) > t) --n;
  return n;
}

}  // namespace tr::sim
