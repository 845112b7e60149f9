#pragma once
// Capturing every DUT of the fixture at one stop, in lockstep on one clock: all start together
// and each collects exactly the recipe's sample count. A DUT that fails drops out with its error;
// the others carry on.
#include <atomic>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "config/recipe.hpp"
#include "hal/clock.hpp"
#include "sensors/accelerometer.hpp"

namespace tr::sequencer {

using CaptureMode = config::CaptureMode;

struct DutCapture {
  std::vector<hal::Nanos> t;
  std::vector<Eigen::Vector3d> a_mps2;
  std::string error;  // non-empty: this DUT failed during the capture
  // Poll mode only: chip samples that came and went between two reads (the reader fell behind,
  // e.g. a busy scheduler). The count of samples kept is still exact; FIFO mode never skips.
  long long skipped = 0;
};

class Aborted : public std::runtime_error {
 public:
  Aborted() : std::runtime_error("aborted by signal") {}
};

// Waits settle_s on `clock` in 50 ms slices, checking `abort` (may be null) between them, so a
// signal never leaves the motor holding for the whole settle time; throws Aborted.
void settle(hal::Clock& clock, double settle_s, const std::atomic<bool>* abort);

// FIFO capture drains a chip's FIFO every this many samples, or at half its capacity if smaller
// (LSM9DS1: 16 of 32). Far from overflow either way; and every drain is a few more transactions on
// the bus, which is what shows an intermittent contact (a NACK ends the DUT as ERROR): at half of
// the MPU-9250's 85 frames a drain every 42 samples gave a 1 kHz screening a third fewer transfers
// per second than this, for the cost of two short register reads per drain (INT_STATUS and
// FIFO_COUNT: ≈ 3 kbit/s more per DUT at 1 kHz, under 1 % of a 400 kHz bus).
inline constexpr int kFifoDrainSamples = 16;

// `abort` (may be null) is checked between samples; when set, throws Aborted.
std::vector<DutCapture> capture_stop(hal::Clock& clock, const std::vector<sensors::Accelerometer*>& duts,
                                     int samples, CaptureMode mode, const std::atomic<bool>* abort);

}  // namespace tr::sequencer
