#pragma once
// What a simulated accelerometer sample is: when it exists (SampleTimeline) and what it reads
// (ErrorModel). Both are pure and deterministic: the noise of sample k depends only on
// (seed, k, axis), never on when or how often the registers are read.
//
//   reading = sat(quant(S·M·f + b + n))
//   f  true specific force in the sensor frame [m/s²]     b  bias [m/s²]
//   S  diag(scale_factor)·(I + C)                         M  small rotation from misalignment_deg
//   C  cross-axis terms, C_ij = output on axis i per unit specific force along axis j (zero diagonal)
//   n  the chip's noise through the chip's filter (FilteredNoise below): white noise at the chip's
//      internal rate through a first-order low-pass of -3 dB bandwidth BW, decimated to the output
//      rate; its std is σ = ND[µg/√Hz]·1e-6·9.80665·√ENBW, ENBW = π/2·BW (the equivalent noise
//      bandwidth of a single pole at BW), the datasheet's definition, so a noise density measured
//      as σ/√ENBW reads ND. Consecutive output samples are correlated (lag 1: exp(−2π·BW/ODR)).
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
  // Temperature: coefficients against ΔT = T_die − 25 °C (config::SimDeviceConfig).
  Eigen::Vector3d bias_tempco_mps2_per_c = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_tempco_per_c = Eigen::Vector3d::Zero();
};

// The die temperature: ambient at power-up (t = 0), then an exponential warm-up by rise_c with
// time constant tau_s (the chip's own dissipation into the fixture).
struct DieThermal {
  double ambient_c = 25.0, rise_c = 0.0, tau_s = 180.0;
  double at(hal::Nanos t) const;
};
inline constexpr double kTempcoReferenceC = 25.0;  // datasheet figures are given at 25 °C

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
  // The analogue reading of global sample k before quantisation: S·M·f + b + σ·z(seed, k, axis)
  // (white: the chip models pass σ = 0 and add FilteredNoise instead).
  Eigen::Vector3d sense(const Eigen::Vector3d& f_mps2, uint64_t k, double sigma_mps2) const;
  // The configured faults on a complete analogue reading (sense() plus what the chip adds: offset
  // registers, self-test force): the stuck axis is replaced by its constant, the saturating axis
  // clipped at ±level. Identity for a healthy part.
  Eigen::Vector3d apply_faults(Eigen::Vector3d a_mps2) const;
  // What temperature adds to the reading of force f at die temperature t_c: the bias tempco and
  // the sensitivity tempco on the deterministic part S·M·f.
  Eigen::Vector3d thermal_mps2(const Eigen::Vector3d& f_mps2, double t_c) const;
  uint64_t seed() const { return seed_; }

 private:
  ErrorParams p_;
  Eigen::Matrix3d sm_;
  uint64_t seed_;
};

// I + C from cross_axis_pct (percent, order xy, xz, yx, yz, zx, zy).
Eigen::Matrix3d cross_axis_matrix(const std::array<double, 6>& cross_axis_pct);
// The chip's noise through the chip's filter, per axis:
//   w[t]  white, N(0, 1), counter-based on (run key, internal tick t, axis): one value per tick of
//         the chip's internal rate f_int (MPU-9250: 1 kHz, the rate its A_DLPF runs at; LSM9DS1:
//         the ODR, at which its ADC samples behind the analogue anti-aliasing filter BW_XL)
//   y[t] = a·y[t−1] + σ·√(1−a²)·w[t],  a = exp(−2π·BW/f_int),  y[0] = σ·w[0]
//         a first-order IIR low-pass with -3 dB bandwidth BW (the register table's), pole by
//         impulse invariance: its autocorrelation a^|t| is that of the analogue single pole at BW
//         sampled at f_int, exactly for any BW (for BW ≪ f_int its -3 dB point is BW; near
//         f_int/2, e.g. 460 Hz at 1 kHz, the digital response differs from the analogue one,
//         which the model accepts). The gain is chosen so the stationary std is exactly σ (the
//         datasheet's ND·√(π/2·BW)), and y[0] is drawn from the stationary law, so there is no
//         start-up transient.
//   n[k] = y[k·D]  decimation to the output rate: output sample k of the run reads the filter's
//         value at tick k·D (D = 1 + SMPLRT_DIV on the MPU-9250, 1 on the LSM9DS1), as the chip's
//         output register does. At the output rate this is AR(1): lag-1 correlation a^D.
// The state is advanced lazily and cached: reads are monotonic in time, so each internal tick is
// computed once. A request for an earlier sample recomputes from the run start (same values).
// start() begins a new run (enable, rate, filter or σ change) with a fresh key: the noise of a
// run depends only on (seed, run number, tick, axis).
class FilteredNoise {
 public:
  // Output sample `origin` + k (k ≥ 0) reads tick k·decimation.
  void start(uint64_t seed, uint64_t run, double internal_hz, unsigned decimation, double bandwidth_hz,
             double sigma, uint64_t origin = 0);
  bool same(double internal_hz, unsigned decimation, double bandwidth_hz, double sigma) const {
    return internal_hz == internal_hz_ && decimation == d_ && bandwidth_hz == bw_hz_ && sigma == sigma_;
  }
  double sigma() const { return sigma_; }
  double pole() const { return a_; }
  // The theoretical lag-1 autocorrelation of consecutive output samples: a^D.
  double output_lag1() const;
  // The noise [3] of output sample n (n ≥ origin) of the current timeline run.
  Eigen::Vector3d at(uint64_t n);

 private:
  void advance_to(uint64_t tick);
  uint64_t key_ = 0, origin_ = 0, tick_ = 0;
  double internal_hz_ = 0, bw_hz_ = 0, sigma_ = 0, a_ = 0, b_ = 0;
  unsigned d_ = 1;
  bool primed_ = false;
  Eigen::Vector3d y_ = Eigen::Vector3d::Zero();
};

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
