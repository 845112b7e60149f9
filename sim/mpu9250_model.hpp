#pragma once
// Register-level model of the MPU-9250 accelerometer: the registers the driver uses, with the chip's
// reset values and semantics (H_RESET and FIFO_RST self-clear, INT_STATUS read-to-clear, FIFO_COUNT
// latching, FIFO_R_W popping, FIFO_MODE stop-when-full vs overwrite, overflow flag, accel offset
// registers that add to the output, factory self-test codes at SELF_TEST_X/Y/Z_ACCEL and the
// electrostatic self-test response while ACCEL_CONFIG XA/YA/ZA_ST are set). Samples are computed lazily at the start of each transaction
// from the clock: nothing runs between transfers, so virtual time can jump freely.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>

#include <Eigen/Core>

#include "hal/clock.hpp"
#include "sim/error_model.hpp"
#include "sim/mpu9250_regs.hpp"
#include "sim/register_chip.hpp"

namespace tr::sim {

class Mpu9250Model final : public RegisterChip {
 public:
  static constexpr double kDefaultNoiseUgPerRtHz = 300;  // MPU-9250 Product Spec: 300 µg/√Hz

  // `seed` also picks the non-zero factory trim in the offset registers (bit 0 set on x), the
  // factory self-test codes and how far this part's self-test response lies from them.
  Mpu9250Model(const hal::Clock& clock, ForceFn force, ErrorModel errors, uint64_t seed,
               std::optional<uint8_t> who_am_i = std::nullopt);

  // What the chip currently runs at, from its registers (0 Hz when asleep).
  double odr_hz() const { return timeline_.odr_hz(); }
  double bandwidth_hz() const;
  double mps2_per_lsb() const { return lsb_mps2_; }
  double noise_sigma_mps2() const { return sigma_mps2_; }
  // Lag-1 autocorrelation of consecutive output samples' noise: exp(−2π·BW/ODR).
  double noise_lag1() const { return noise_.output_lag1(); }
  const ErrorModel& errors() const { return errors_; }
  // Offset words (H<<8 | L) the chip loads at power-on and after H_RESET.
  const std::array<uint16_t, 3>& factory_offset_words() const { return factory_; }
  std::size_t fifo_bytes() const { return fifo_size_; }

  // Self-test. The codes (SELF_TEST_X/Y/Z_ACCEL, OTP: reloaded at reset) are seeded in 40..90, so the
  // factory value 2620·1.01^(code−1) LSB at ±2 g is ≈ 0.24–0.39 g, the size InvenSense's 225–675 mg
  // fallback window implies; the part's true response is that value times a seeded 0.9..1.1 (a healthy
  // part), times `gain` (fault injection: 0 = dead actuator, 3 = far too strong; default 1). The
  // response is a force on the proof masses: it goes through the scale factor, not the misalignment.
  const std::array<uint8_t, 3>& self_test_codes() const { return st_codes_; }
  Eigen::Vector3d self_test_response_mps2() const;  // at the current gain, all three axes
  void set_self_test_gain(double gain) { st_gain_ = gain; }
  // The die temperature over time (tempcos in the error model act on it; TEMP registers show it).
  void set_thermal(const DieThermal& t) { thermal_ = t; }
  double die_temperature_c() const { return thermal_.at(clock_.now()); }
  double self_test_gain() const { return st_gain_; }

 private:
  void begin_transaction() override;
  uint8_t read_byte(uint8_t reg) override;
  void write_byte(uint8_t reg, uint8_t value) override;
  uint8_t next_pointer(uint8_t reg) const override;

  void power_on_reset(hal::Nanos now);
  void retime(hal::Nanos now);  // after a write that may change rate, filter or range
  void catch_up(hal::Nanos now);
  std::array<int16_t, 3> sample(uint64_t n) const;
  Eigen::Vector3d offset_correction_mps2() const;
  Eigen::Vector3d self_test_force_mps2() const;  // for the axes whose ST bit is set
  bool fifo_collecting() const;
  void fifo_push(const std::array<int16_t, 3>& raw);
  void fifo_clear();

  const hal::Clock& clock_;
  ForceFn force_;
  ErrorModel errors_;
  std::array<uint16_t, 3> factory_{};
  std::array<uint8_t, 3> st_codes_{};
  Eigen::Vector3d st_spread_ = Eigen::Vector3d::Ones();
  double st_gain_ = 1;
  DieThermal thermal_;
  uint8_t who_am_i_;

  SampleTimeline timeline_;
  mutable FilteredNoise noise_;  // a cache of the filter state: sample() stays a pure function of n
  uint64_t noise_runs_ = 0;
  uint64_t produced_ = 0;  // samples of the current run already taken into registers and FIFO
  double lsb_mps2_ = 0, sigma_mps2_ = 0;
  bool data_ready_ = false, fifo_overflow_ = false;  // INT_STATUS sources, cleared on read

  std::array<uint8_t, mpu9250_regs::kFifoBytes> fifo_{};
  std::size_t fifo_head_ = 0, fifo_size_ = 0;
  uint16_t count_latch_ = 0;  // FIFO_COUNTH read latches the count for FIFO_COUNTL
};

}  // namespace tr::sim
