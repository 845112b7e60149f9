#pragma once
// Register-level model of the LSM9DS1 accelerometer/gyroscope block, accelerometer side: reset
// values, WHO_AM_I, SW_RESET self-clearing, IF_ADD_INC auto-increment, BLE byte order, XLDA
// (cleared by reading the outputs), ODR_XL or gyro-driven ODR, BW_XL / BW_SCAL_ODR, and the
// 32-sample FIFO (FIFO and continuous modes, FIFO_SRC count and OVRN), and the accelerometer
// self-test response while CTRL_REG10 ST_XL is set. Samples are computed lazily
// at the start of each transaction from the clock.
#include <array>
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "hal/clock.hpp"
#include "sim/error_model.hpp"
#include "sim/lsm9ds1_regs.hpp"
#include "sim/register_chip.hpp"

namespace tr::sim {

class Lsm9ds1Model final : public RegisterChip {
 public:
  // The LSM9DS1 datasheet (DocID025715) gives no accelerometer noise density (its Table 3 lists
  // sensitivity, zero-g level and self-test only). 200 µg/√Hz is an engineering assumption that
  // lies between ST's later LSM6DS3 (90 µg/√Hz) and the MPU-9250 (300 µg/√Hz); override it per
  // device with SimDeviceConfig::noise_ug_per_rthz once a part has been measured.
  static constexpr double kDefaultNoiseUgPerRtHz = 200;

  Lsm9ds1Model(const hal::Clock& clock, ForceFn force, ErrorModel errors,
               std::optional<uint8_t> who_am_i = std::nullopt);

  double odr_hz() const { return timeline_.odr_hz(); }
  double bandwidth_hz() const;
  double mps2_per_lsb() const { return lsb_mps2_; }
  double noise_sigma_mps2() const { return sigma_mps2_; }
  // Lag-1 autocorrelation of consecutive output samples' noise: exp(−2π·BW/ODR).
  double noise_lag1() const { return noise_.output_lag1(); }
  const ErrorModel& errors() const { return errors_; }
  std::size_t fifo_samples() const { return fifo_count_; }

  // Self-test response with ST_XL set, per axis [mg]. The datasheet gives no typical value that could
  // be verified (ST's limits are 70..1500 mg on |on − off|); these are an assumption chosen inside the
  // window, different per axis and of mixed sign (ST compares magnitudes), and large enough that 3×
  // leaves the window on x and y (z at 3× saturates ±2 g on top of gravity: also a fail).
  static constexpr std::array<double, 3> kTypicalSelfTestMg{550, -600, 700};
  // Fault injection: 0 = no response, 3 = far too strong; default 1. Through the scale factor.
  void set_self_test_gain(double gain) { st_gain_ = gain; }
  // The die temperature over time (tempcos in the error model act on it; TEMP registers show it).
  void set_thermal(const DieThermal& t) { thermal_ = t; }
  double die_temperature_c() const { return thermal_.at(clock_.now()); }
  double self_test_gain() const { return st_gain_; }
  Eigen::Vector3d self_test_response_mps2() const;  // at the current gain

 private:
  void begin_transaction() override;
  uint8_t read_byte(uint8_t reg) override;
  void write_byte(uint8_t reg, uint8_t value) override;
  uint8_t next_pointer(uint8_t reg) const override;

  void power_on_reset(hal::Nanos now);
  void retime(hal::Nanos now);
  void catch_up(hal::Nanos now);
  std::array<int16_t, 3> sample(uint64_t n) const;
  Eigen::Vector3d self_test_force_mps2() const;
  uint8_t fifo_mode() const;
  bool fifo_collecting() const;
  void fifo_push(const std::array<int16_t, 3>& raw);
  void fifo_clear();

  const hal::Clock& clock_;
  ForceFn force_;
  ErrorModel errors_;
  uint8_t who_am_i_;
  double st_gain_ = 1;
  DieThermal thermal_;

  SampleTimeline timeline_;
  mutable FilteredNoise noise_;  // a cache of the filter state: sample() stays a pure function of n
  uint64_t noise_runs_ = 0;
  uint64_t produced_ = 0;
  double lsb_mps2_ = 0, sigma_mps2_ = 0;
  bool xlda_ = false;
  std::array<int16_t, 3> latest_{};

  std::array<std::array<int16_t, 3>, lsm9ds1_regs::kFifoSamples> fifo_{};
  std::size_t fifo_head_ = 0, fifo_count_ = 0;
  bool overrun_ = false;
};

}  // namespace tr::sim
