#pragma once
// The paper's conclusion made a step of the run: write each MPU-9250's bias into its accelerometer
// offset registers, then re-capture to show the correction took.
//
// What is written is the FITTED bias (calibration.bias_mps2 of the calibration fit), not the
// eq. 2 offsets: those estimate b + (s − 1)·g, so a part with a 1 % scale error would be left
// reading ≈ −0.1 m/s² at 0 g. Two verifications follow the write:
//   - `verify`: a re-capture at the schedule's last stop (where the table stands): the write took.
//   - `verify_bias`: the residual bias, (m₊ + m₋)/2 of each axis from two antipodal table
//     positions of the last segment's orientation (0/180 deg and 90/270 deg), so a bias
//     contaminated by scale would show; the axis along the rotation axis reads 0 g at all four and
//     gets the mean of the four (its bias, with no scale in it). Limit per axis: 2u + one LSB.
#include <atomic>
#include <vector>

#include "config/recipe.hpp"
#include "hal/clock.hpp"
#include "rig/turntable.hpp"
#include "sensors/accelerometer.hpp"
#include "sequencer/record.hpp"

namespace tr::sequencer {

struct OffsetTarget {
  DeviceRecord* record = nullptr;
  sensors::Accelerometer* driver = nullptr;
};

// Fills each target's offset_registers. A chip without offset registers gets a section saying so;
// a verification that misses its tolerance makes the DUT FAIL. The table is moved to the four
// verification positions (`orientation`: the sweep axis the fixture is mounted for now).
void write_and_verify_offsets(const std::vector<OffsetTarget>& targets, hal::Clock& clock, rig::Turntable& table,
                              config::SweepAxis orientation, const config::Recipe& recipe,
                              const std::atomic<bool>* abort = nullptr);

// One register LSB is 0.98 mg; the same-stop verification allows two of them plus the noise of the mean.
inline constexpr double kOffsetVerifyTolMps2 = 0.03;

// The register's step, m/s² (0.98 mg: 1/1024 g in the ±16 g format of OFFS[14:0]).
double offset_register_lsb_mps2();

// The correction the register will hold for a requested bias, after its rounding, m/s².
Eigen::Vector3d offset_register_rounded_mps2(const Eigen::Vector3d& bias_mps2);

}  // namespace tr::sequencer
