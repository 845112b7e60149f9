#pragma once
// Builds the simulated chip for one SimDeviceConfig: the register-level model of its ChipModel with
// the configured errors, or a chip that never acknowledges when `absent` is set.
#include <cstdint>
#include <memory>

#include "config/rig_config.hpp"
#include "hal/clock.hpp"
#include "sim/error_model.hpp"
#include "sim/lsm9ds1_model.hpp"
#include "sim/mpu9250_model.hpp"
#include "sim/sim_i2c_bus.hpp"

namespace tr::sim {

// The error parameters of a device: its configured bias, scale, misalignment, and noise density
// (the datasheet default of the model when not given).
ErrorParams error_params(const config::SimDeviceConfig& cfg);

// The chip to attach at cfg.address on the bus named cfg.bus. `force` gives the true specific force
// in the sensor frame; `seed` keys the device's noise (and MPU-9250 factory trim): give each device
// its own. Never null: an absent device is a target that throws hal::I2cError (no acknowledge) on
// every transfer, exactly as the bus does for an empty address. Tests reach the model through
// std::dynamic_pointer_cast<Mpu9250Model / Lsm9ds1Model>. `thermal`: the die temperature over time
// (default: 25 °C throughout, where the tempcos do nothing).
std::shared_ptr<SimI2cTarget> make_chip_model(const config::SimDeviceConfig& cfg, const hal::Clock& clock,
                                              ForceFn force, uint64_t seed, const DieThermal& thermal = {});

}  // namespace tr::sim
