#pragma once
// The whole simulated rig behind the three seams: one virtual clock, one GPIO bank with the
// stepper physics of the table (and flip) axis on it, and I2C buses hosting the chip models. The
// chips feel gravity through the table's true angle (backlash and ringing included) and the
// fixture's orientation (flip axis angle, or the operator's remount).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "config/recipe.hpp"
#include "config/rig_config.hpp"
#include "sim/sim_clock.hpp"
#include "sim/sim_gpio.hpp"
#include "sim/sim_i2c_bus.hpp"
#include "sim/stepper_model.hpp"

namespace tr::sim {

// Conventional wiring of the simulated bank for axes whose lines give no offset.
inline constexpr unsigned kSimGpioLines = 32;

class SimRig {
 public:
  // `rig.kind` must be "sim". Line offsets missing in the rig config get the sim defaults (table
  // STEP/DIR/ENABLE/HOME = 0/1/2/3, flip = 4/5/6/7); the resolved axes are table_axis()/flip_axis().
  SimRig(const config::RigConfig& rig, const config::Recipe& recipe);
  SimRig(const SimRig&) = delete;
  SimRig& operator=(const SimRig&) = delete;

  SimClock& clock() { return clock_; }
  SimGpioChip& gpio() { return gpio_; }
  SimI2cBus& bus(const std::string& name);  // throws std::out_of_range for an unknown bus
  const config::StepperAxisConfig& table_axis() const { return table_axis_; }
  const std::optional<config::StepperAxisConfig>& flip_axis() const { return flip_axis_; }
  const SimStepperModel& table_model() const { return *table_; }
  const SimStepperModel* flip_model() const { return flip_.get(); }
  // The devices simulated (from the rig config, or drawn from the recipe with typical errors).
  const std::vector<config::SimDeviceConfig>& devices() const { return devices_; }
  double true_gravity_mps2() const { return g_; }

  // The operator remounted the fixture (remount changeover).
  void remount(config::SweepAxis axis) { mount_ = axis; }
  double fixture_flip_deg(hal::Nanos t) const;  // flip axis angle (remount: 0 Z, 90 Y; X is no flip angle)

 private:
  SimClock clock_;
  SimGpioChip gpio_;
  std::map<std::string, std::unique_ptr<SimI2cBus>> buses_;
  config::StepperAxisConfig table_axis_;
  std::optional<config::StepperAxisConfig> flip_axis_;
  std::unique_ptr<SimStepperModel> table_, flip_;
  std::vector<config::SimDeviceConfig> devices_;
  double g_ = 9.80665;
  config::SweepAxis mount_ = config::SweepAxis::Z;  // the operator's last remount
};

// Datasheet-typical errors for a device the recipe names but the rig does not describe: biases
// within half the zero-g initial tolerance (MPU-9250 ±60 mg X/Y, ±80 mg Z; LSM9DS1 ±90 mg),
// sensitivity within ±0.5 %, misalignment within ±0.2 deg, cross-axis terms within ±0.25 % each
// (non-orthogonality within ±0.5 %) — drawn deterministically from the seed.
config::SimDeviceConfig typical_device(const config::DeviceSpec& spec, uint64_t seed, unsigned index);

}  // namespace tr::sim
