#pragma once
// What the sequencer needs from an accelerometer driver. Drivers are register-level and talk only
// to hal::I2cDevice; they sleep only through hal::Clock.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "config/recipe.hpp"
#include "hal/clock.hpp"
#include "hal/i2c.hpp"

namespace tr::sensors {

// A fault of a device (absent, wrong chip, no data-ready): the run's outcome is ERROR, not FAIL.
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AccelSettings {
  double range_g = 2;
  double rate_hz = 100;
  std::optional<double> bandwidth_hz;  // default: the chip's nearest to rate/2
};

// What the chip actually runs at after configure(): rates and filters are discrete.
struct AppliedSettings {
  double range_g = 2;
  double odr_hz = 0;
  double bandwidth_hz = 0;
  double mps2_per_lsb = 0;
};

// The chip's built-in self-test: an electrostatic force moves the proof masses and the output
// change is compared with the manufacturer's limits. Only meaningful with the device at rest.
struct SelfTestResult {
  bool supported = false;
  bool passed = false;
  Eigen::Vector3d response_mps2 = Eigen::Vector3d::Zero();  // output with self-test on minus off, per axis
  // The accepted window per axis. Where the manufacturer limits the magnitude of the change (ST:
  // LSM9DS1), the window applies to |response_mps2|; otherwise (InvenSense) to the signed response.
  Eigen::Vector3d low_mps2 = Eigen::Vector3d::Zero(), high_mps2 = Eigen::Vector3d::Zero();
  // An axis whose output hit the register's full scale, on or off: its response is no measurement
  // (a 3× response on top of gravity clips at ±2 g and can land inside the window) and it fails.
  std::array<bool, 3> saturated{};
  std::string detail;  // what was compared, human-readable
  // The factory self-test trim the chip holds (MPU-9250: SELF_TEST_X/Y/Z_ACCEL codes, 0 = none),
  // where the driver reads it; none for chips without (LSM9DS1: fixed datasheet limits).
  std::optional<std::array<int, 3>> factory_trim;
};

class Accelerometer {
 public:
  virtual ~Accelerometer() = default;
  virtual config::ChipModel model() const = 0;
  // Reads WHO_AM_I; returns it when it is this model's, else throws DeviceError saying
  // bus, address, expected and found (or that nothing acknowledged).
  virtual uint8_t probe() = 0;
  virtual void reset() = 0;  // software reset, waits the chip's start-up time on the clock
  virtual AppliedSettings configure(const AccelSettings& s) = 0;
  virtual bool data_ready() = 0;             // one status-register read
  virtual Eigen::Vector3d read_mps2() = 0;   // latest sample, scaled to m/s²
  virtual const AppliedSettings& applied() const = 0;

  // Hardware offset registers (MPU-9250 XA/YA/ZA_OFFSET): the paper's conclusion. Chips without
  // them (LSM9DS1) return false and the correction stays in software.
  virtual bool has_offset_registers() const { return false; }
  // Subtracts `bias_mps2` from the output in hardware (volatile: lost at power-off).
  virtual void apply_offsets_mps2(const Eigen::Vector3d& /*bias_mps2*/) {
    throw DeviceError("this chip has no accelerometer offset registers");
  }
  // Streaming through the chip's FIFO (MPU-9250: 512 bytes, LSM9DS1: 32 samples), so a capture
  // loses no sample whatever the scheduler does. start_stream() resets and enables the FIFO;
  // read_stream() appends every complete sample the FIFO holds (scaled, oldest first) and says
  // whether the FIFO overflowed since the last read (samples were lost: never silent).
  struct StreamRead {
    std::size_t samples = 0;
    bool overflowed = false;
  };
  virtual void start_stream() = 0;
  virtual StreamRead read_stream(std::vector<Eigen::Vector3d>& out) = 0;
  virtual void stop_stream() = 0;
  virtual std::size_t fifo_capacity_samples() const = 0;

  // Runs the accelerometer self-test (device at rest) and leaves every register it touched as it
  // found it, so a configured chip stays configured. Sleeps only through the clock. A transfer
  // error or a missing data-ready throws DeviceError (after a best-effort restore); an out-of-window
  // response is a result with passed = false, not an exception. Not while streaming (logic_error).
  // The die temperature from the chip's own sensor [°C], read once; none for a chip without one.
  // I2C errors throw DeviceError like every other read. Not while streaming (the LSM9DS1's FIFO
  // reads go through the output registers, the temperature does not, but one rule for both).
  virtual std::optional<double> read_temperature_c() { return std::nullopt; }

  // Default: a chip without self-test (supported = false).
  virtual SelfTestResult self_test() {
    SelfTestResult r;
    r.detail = describe() + ": no self-test implemented for this chip";
    return r;
  }

  std::string describe() const;  // "mpu9250 at i2c-1 0x68"

 protected:
  Accelerometer(hal::I2cDevice dev, hal::Clock& clock) : dev_(dev), clock_(clock) {}
  hal::I2cDevice dev_;
  hal::Clock& clock_;
};

std::unique_ptr<Accelerometer> make_accelerometer(config::ChipModel model, hal::I2cDevice dev, hal::Clock& clock);

}  // namespace tr::sensors
