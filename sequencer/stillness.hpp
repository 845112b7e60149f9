#pragma once
// The stillness gate: after a move and the recipe's blind settle_s, capture starts only when the
// fixture reads still, not after a fixed time. The DUTs themselves are the sensors: the gate
// reads short windows from every DUT in lockstep and compares each window with the one before.
// A DUT reads still when, on every axis,
//   - its window mean has not moved: |m₂ − m₁| ≤ k·s·√(2/n_eff) (s the pooled window std, n_eff the
//     window's effective sample count for the chip's filter, so correlated noise is not mistaken
//     for motion), with a floor of a few LSB for a quiet, coarse chip; and
//   - its window std is consistent with its noise at rest: s ≤ k_var·σ_rest per axis, σ_rest the
//     sample std the DUT showed at its previous stop (captured still). A swinging table inflates
//     the std of every DUT; a noisy part (or a whole noisy lot) is consistent with itself, so it is
//     judged by noise_density rather than stalling the rig. At the first stop there is no σ_rest
//     and the window means alone decide.
// The fixture is still when at least half of its DUTs read still: a table that rings moves every DUT
// alike, while one bad part (5× noise, a stuck or clipping axis) must not stall the rig; it is
// judged by its own checks. The gate gives up after timeout_s: a table that never settles (a loose
// fixture, a resonance) is a rig fault. The samples read by the gate are not part of the capture.
#include <atomic>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "hal/clock.hpp"
#include "sensors/accelerometer.hpp"
#include "sequencer/lockstep_capture.hpp"

namespace tr::sequencer {

// What a still DUT reads like: per-axis noise σ at rest [m/s²] (zero: not known yet), the lag-1
// correlation of its samples behind the chip's filter, and the output's LSB [m/s²].
struct NoiseModel {
  Eigen::Vector3d rest_std_mps2 = Eigen::Vector3d::Zero();
  double rho1 = 0;
  double lsb_mps2 = 0;
};
// A first-order low-pass of -3 dB bandwidth `bandwidth_hz` sampled at `odr_hz`: ρ₁ = exp(−2πB/odr).
NoiseModel first_order_noise(const Eigen::Vector3d& rest_std_mps2, double bandwidth_hz, double odr_hz,
                             double lsb_mps2);

inline constexpr double kStillMeanK = 4.0;  // window means agree within 4 standard uncertainties
inline constexpr double kStillStdK = 2.0;   // window std at most 2× the rest std (10 samples: ±25 % scatter)
inline constexpr double kStillFloorLsb = 4.0;

// Whether one DUT reads still from two consecutive windows.
bool reads_still(const std::vector<Eigen::Vector3d>& previous, const std::vector<Eigen::Vector3d>& current,
                 const NoiseModel& model);

struct StillnessSpec {
  double window_s = 0.1;
  double timeout_s = 10;
};

class NotStill : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads windows from `duts` (models[i] for duts[i]) until at least half read still; returns the time
// waited [s]. Throws NotStill after spec.timeout_s, Aborted when `abort` is set.
double wait_until_still(hal::Clock& clock, const std::vector<sensors::Accelerometer*>& duts,
                        const std::vector<NoiseModel>& models, double odr_hz, const StillnessSpec& spec,
                        CaptureMode mode, const std::atomic<bool>* abort);

}  // namespace tr::sequencer
