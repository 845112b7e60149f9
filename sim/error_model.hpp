#pragma once
// What a simulated accelerometer sample is: when it exists (SampleTimeline) and what it reads
// (ErrorModel). Both are pure and deterministic: the noise of sample k depends only on
// (seed, k, axis), never on when or how often the registers are read.
//
//   reading = sat(quant(S·M·f + b + n))
//   f  true specific force in the sensor frame [m/s²]     b  bias [m/s²]
//   S  diag(scale_factor)·(I + C)                         M  small rotation from misalignment_deg
//   C  cross-axis terms, C_ij = output on axis i per unit specific force along axis j (zero diagonal)
//   n  white noise, σ = ND[µg/√Hz]·1e-6·9.80665·√ENBW, ENBW = π/2·BW (first-order low-pass: the
//      equivalent noise bandwidth of a single pole at -3 dB frequency BW is π/2 times BW)
//   quant: round to the range's LSB;  sat: int16 clamp (the output register's full scale)
//   faults (ErrorModel::apply_faults, on the analogue value before quant): a stuck axis reads its
//   constant (no noise, no force); a saturating axis clips at ±level.
#include <array>
#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "hal/clock.hpp"

namespace tr::sim {

// The true specific force in the sensor frame at time t [m/s²] (+g on the axis pointing up).
using ForceFn = std::function<Eigen::Vector3d(hal::Nanos)>;

struct ErrorParams {
  Eigen::Vector3d bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_factor = Eigen::Vector3d::Ones();
  Eigen::Vector3d misalignment_deg = Eigen::Vector3d::Zero();  // rotation about x, then y, then z
  std::array<double, 6> cross_axis_pct{0, 0, 0, 0, 0, 0};  // C_ij in %, order xy, xz, yx, yz, zx, zy
  double noise_ug_per_rthz = 0;
  // Fault injection (config::SimFaults): axis −1 = none.
  int stuck_axis = -1;
  double stuck_mps2 = 0;
  int saturation_axis = -1;
  double saturation_mps2 = 0;
};

// Counter-based Gaussian: SplitMix64 of (seed, k, axis) -> two uniforms -> Box–Muller.
double standard_normal(uint64_t seed, uint64_t k, unsigned axis);
uint64_t splitmix64(uint64_t x);

// Equivalent noise bandwidth of a first-order filter with -3 dB bandwidth `bw_hz`.
constexpr double kEnbwFactor = 1.5707963267948966;  // π/2

class ErrorModel {
 public:
  ErrorModel() : ErrorModel(ErrorParams{}, 0) {}
  ErrorModel(const ErrorParams& p, uint64_t seed);

  const ErrorParams& params() const { return p_; }
  // S·M = diag(s)·(I + C)·M, the deterministic part of the sensing matrix.
  const Eigen::Matrix3d& sensing_matrix() const { return sm_; }
  // Per-axis noise σ [m/s²] behind a filter of -3 dB bandwidth `bandwidth_hz`.
  double noise_sigma_mps2(double bandwidth_hz) const;
  // The analogue reading of global sample k before quantisation: S·M·f + b + σ·z(seed, k, axis).
  Eigen::Vector3d sense(const Eigen::Vector3d& f_mps2, uint64_t k, double sigma_mps2) const;
  // The configured faults on a complete analogue reading (sense() plus what the chip adds: offset
  // registers, self-test force): the stuck axis is replaced by its constant, the saturating axis
  // clipped at ±level. Identity for a healthy part.
  Eigen::Vector3d apply_faults(Eigen::Vector3d a_mps2) const;

 private:
  ErrorParams p_;
  Eigen::Matrix3d sm_;
  uint64_t seed_;
};

// I + C from cross_axis_pct (percent, order xy, xz, yx, yz, zx, zy).
Eigen::Matrix3d cross_axis_matrix(const std::array<double, 6>& cross_axis_pct);

// Round to the nearest LSB and clamp to int16, as the chip's output register does.
std::array<int16_t, 3> quantize(const Eigen::Vector3d& a_mps2, double mps2_per_lsb);

// The sample instants of a chip: run r starts at t0 (enable or rate change) and its sample n
// (n ≥ 1: the first conversion completes one period after enable) exists at t0 + n/odr. Sample
// numbers continue across runs (global index = base + n), so noise never repeats after a reconfigure.
class SampleTimeline {
 public:
  // (Re)starts sampling at `t0`; samples of the previous run up to t0 keep their global indices.
  void start(hal::Nanos t0, double odr_hz);
  void stop(hal::Nanos t);
  bool running() const { return running_; }
  double odr_hz() const { return running_ ? odr_hz_ : 0; }
  // Samples of the current run that exist at time t (0 before the first period has passed).
  uint64_t count_at(hal::Nanos t) const;
  hal::Nanos time_of(uint64_t n) const;
  uint64_t global_index(uint64_t n) const { return base_ + n; }

 private:
  hal::Nanos t0_{0};
  double odr_hz_ = 0;
  uint64_t base_ = 0;
  bool running_ = false;
};

}  // namespace tr::sim
