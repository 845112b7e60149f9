#pragma once
// Register-level driver for the ST LSM9DS1 accelerometer (A/G block) over I2C. The gyro is kept in
// power-down so the accelerometer runs alone at its own ODR_XL.
//
// Rates: the chip has 10/50/119/238/476/952 Hz only; configure() picks the nearest (100 -> 119 Hz)
// and reports it. Bandwidth: BW_SCAL_ODR = 1 and the nearest BW_XL (408/211/105/50 Hz).
//
// FIFO: continuous mode (FMODE 110). The LSM9DS1 FIFO holds whole samples, so overwriting the
// oldest keeps every sample intact and the stream needs no restart after an overrun; OVRN in
// FIFO_SRC says samples were overwritten and read_stream() reports overflowed = true. (FIFO mode
// would stop when full and need a pass through Bypass to restart, losing samples either way.)
// While streaming, the output registers show the FIFO's oldest sample: do not mix read_mps2()
// polling with a running stream.
#include <array>

#include "sensors/accelerometer.hpp"
#include "sensors/driver_support.hpp"
#include "sensors/lsm9ds1_registers.hpp"

namespace tr::sensors {

// The chip settings for a request.
struct Lsm9ds1Plan {
  AppliedSettings applied;
  uint8_t odr_xl = 0, fs_xl = 0, bw_xl = 0;
};

class Lsm9ds1 final : public TableDriver<Lsm9ds1, Lsm9ds1Plan, lsm9ds1::Register> {
 public:
  Lsm9ds1(hal::I2cDevice dev, hal::Clock& clock) : TableDriver(dev, clock) {}

  config::ChipModel model() const override { return config::ChipModel::lsm9ds1; }
  uint8_t probe() override;
  void reset() override;


  // ST's accelerometer self-test (lsm9ds1_registers.hpp): ±2 g, 50 Hz, gyro off, 5 samples off
  // and on after discarding one, 70 mg ≤ |on − off| ≤ 1500 mg per axis. Saves and restores
  // CTRL_REG1_G, CTRL_REG5_XL, CTRL_REG6_XL, CTRL_REG8, CTRL_REG9 and CTRL_REG10; works configured
  // or not. Takes about 0.85 s.
  SelfTestResult self_test() override;
  std::optional<double> read_temperature_c() override;

  // The chip settings for a request (pure). Throws std::invalid_argument for a range other than
  // 2/4/8/16 g or a non-positive rate or bandwidth.
  using Plan = Lsm9ds1Plan;
  static Plan plan(const AccelSettings& s);
  using Table = std::array<RegisterSetting<lsm9ds1::Register>, 4>;
  static Table config_table(const Plan& p);
  // FIFO in bypass until start_stream().
  static constexpr std::array<RegisterSetting<lsm9ds1::Register>, 2> kStreamOff{{
      {lsm9ds1::Register::CTRL_REG9, 0, lsm9ds1::CTRL_REG9_BIT::FIFO_EN | lsm9ds1::CTRL_REG9_BIT::STOP_ON_FTH},
      {lsm9ds1::Register::FIFO_CTRL, 0, lsm9ds1::FIFO_CTRL_BIT::ALL},
  }};
  static constexpr std::size_t kFifoCapacitySamples = lsm9ds1::kFifoCapacitySamples;
  // XLDA in STATUS_REG (cleared by reading the outputs); little-endian outputs (BLE = 0).
  static constexpr PollingLayout kPolling{lsm9ds1::addr(lsm9ds1::Register::STATUS_REG), lsm9ds1::STATUS_BIT::XLDA,
                                          "reading STATUS_REG", lsm9ds1::addr(lsm9ds1::Register::OUT_X_L_XL), le16};

 private:
  friend TableDriver;
  void enable_fifo();
  StreamRead drain_fifo(std::vector<Eigen::Vector3d>& out);
  void disable_fifo();
};

}  // namespace tr::sensors
