#pragma once
// Register-level driver for the InvenSense MPU-9250 accelerometer over I2C.
//
// WHO_AM_I: 0x71 (MPU-9250) and 0x73 (MPU-9255) are accepted. The 9255 has the same accel/gyro
// register map (it differs in the magnetometer die and the sample-rate range), and this rig screens
// only the accelerometer. 0x70 (MPU-6500) and 0x68 (MPU-6050) are rejected as wrong parts even
// though their accel registers match: the recipe names the part under test.
//
// FIFO: accel-only 6-byte frames, FIFO_MODE = 1 (stop when full). The MPU writes its FIFO byte by
// byte and 512 is not a multiple of 6, so in overwrite mode an overflow shifts the frame boundary;
// stopping when full keeps the oldest 85 frames intact and in order. After an overflow the driver
// returns those frames, reports overflowed = true and resets the FIFO to regain alignment.
// INT_STATUS is read-to-clear for both RAW_DATA_RDY and FIFO_OVERFLOW, so a data_ready() poll
// during streaming can eat the overflow flag; read_stream() therefore also treats a count past the
// last whole frame (> 510 bytes: a frame was cut at the 512-byte end) as an overflow.
#include <array>
#include <cstdint>

#include "sensors/accelerometer.hpp"
#include "sensors/driver_support.hpp"
#include "sensors/mpu9250_registers.hpp"

namespace tr::sensors {

// The chip settings for a request.
struct Mpu9250Plan {
  AppliedSettings applied;
  uint8_t fs_sel = 0, smplrt_div = 0, a_dlpfcfg = 0, dlpf_cfg = 0;
};

class Mpu9250 final : public TableDriver<Mpu9250, Mpu9250Plan, mpu9250::Register> {
 public:
  Mpu9250(hal::I2cDevice dev, hal::Clock& clock) : TableDriver(dev, clock) {}

  config::ChipModel model() const override { return config::ChipModel::mpu9250; }
  uint8_t probe() override;
  void reset() override;

  bool has_offset_registers() const override { return true; }
  // new field = field now held (factory trim or an earlier correction) − bias in 1/1024 g units;
  // bit 0 (temperature compensation) is kept as the chip had it. Throws std::out_of_range when the
  // result does not fit the 15-bit field, before writing anything.
  void apply_offsets_mps2(const Eigen::Vector3d& bias_mps2) override;
  std::array<uint16_t, 3> read_offset_words();  // XA, YA, ZA as H<<8 | L


  // InvenSense self-test (AN-MPU-9250A-03; see mpu9250_registers.hpp): ±2 g, 1 kHz, 92 Hz DLPF,
  // 200 samples off and on, response compared with the factory value from SELF_TEST_X/Y/Z_ACCEL.
  // Saves and restores SMPLRT_DIV, CONFIG, ACCEL_CONFIG(2), INT_ENABLE, FIFO_EN, USER_CTRL and
  // PWR_MGMT_1/2; works configured or not. Takes about 0.65 s.
  SelfTestResult self_test() override;
  std::optional<double> read_temperature_c() override;

  // The chip settings for a request (pure). Throws std::invalid_argument for a range other than
  // 2/4/8/16 g or a non-positive rate or bandwidth.
  using Plan = Mpu9250Plan;
  static Plan plan(const AccelSettings& s);
  using Table = std::array<RegisterSetting<mpu9250::Register>, 7>;
  static Table config_table(const Plan& p);
  // Streaming off until start_stream().
  static constexpr std::array<RegisterSetting<mpu9250::Register>, 2> kStreamOff{{
      {mpu9250::Register::USER_CTRL, 0, mpu9250::USER_CTRL_BIT::FIFO_EN},
      {mpu9250::Register::FIFO_EN, 0, mpu9250::FIFO_EN_BIT::ALL},
  }};
  static constexpr std::size_t kFifoCapacitySamples = mpu9250::kFifoCapacityFrames;
  // Data-ready in INT_STATUS (read-to-clear); big-endian outputs.
  static constexpr PollingLayout kPolling{mpu9250::addr(mpu9250::Register::INT_STATUS), mpu9250::INT_BIT::RAW_DATA_RDY,
                                          "reading INT_STATUS", mpu9250::addr(mpu9250::Register::ACCEL_XOUT_H), be16};

 private:
  friend TableDriver;
  void enable_fifo();
  StreamRead drain_fifo(std::vector<Eigen::Vector3d>& out);
  void disable_fifo();
  void reset_fifo();
};

}  // namespace tr::sensors
