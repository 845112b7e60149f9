#pragma once
// Rig config JSON -> RigConfig, validating every value against the rig tables (rig_fields.hpp).
// kind "sim" or "linux"; everything but `kind` has a default (linux needs its lines).
//
// Layout: `kind`, `station`, `table`, `changeover`, `flip` for both kinds; `buses` for linux;
// `seed`, `gravity_mps2`, `devices` at top level for sim, and the other sim-world tunables
// (initial_angle_deg, backlash_deg, home_switch_width_deg, ringing_deg, ringing_tau_s) under a
// `"sim"` object. A sim config without `devices` simulates the recipe's devices
// (SimWorldConfig::devices_from_recipe).
#include <string>

#include <nlohmann/json.hpp>

#include "config/json_error.hpp"
#include "config/recipe.hpp"
#include "config/rig_config.hpp"

namespace tr::config {

// Throws ConfigError with every problem of the document.
RigConfig parse_rig_config(const nlohmann::json& j, const std::string& source);

// Reads `path` (missing file / invalid JSON -> ConfigError with the path and position) and parses it.
RigConfig load_rig_config(const std::string& path);

// The built-in sim rig: kind sim, devices_from_recipe = true, source "<built-in>", all defaults.
RigConfig default_sim_rig();

// Cross-checks before anything moves; throws ConfigError (issues name the file they concern):
// a sim rig with its own device list must simulate every recipe device (same bus+address) with the
// same model (a wrong chip is simulated through who_am_i only); flip_axis needs a flip axis; every
// stop (plus the approach overshoot) must lie within the table's max_travel_deg from home; flip_axis
// cannot reach an X segment (it turns about the DUTs' x axis); with flip_axis, the flip's targets (0° for a Z segment, 90° for a Y segment) and its overshoot past
// them against approach_direction must lie within the flip's max_travel_deg from home.
void check_rig_against_recipe(const RigConfig& rig, const Recipe& recipe);

// The socket recipe device `device` sits in: the rig's socket at its bus+address, or without
// sockets in the rig config the device itself (label its id, number its 1-based place in the
// recipe), so `--serial dut1=SN0001` works on the built-in sim rig.
struct DutSocket {
  std::string label;
  int number = 0;
};
DutSocket dut_socket(const RigConfig& rig, const Recipe& recipe, std::size_t device);

// The device node for a bus: the `buses` entry, else "/dev/<bus>".
std::string bus_device_path(const RigConfig& rig, const std::string& bus);

// Steps per axis degree: full_steps_per_rev · microsteps · gear_ratio / 360.
double steps_per_deg(const StepperAxisConfig& axis);

// The highest STEP rate step_high_us allows (high and low phase each at least step_high_us).
double max_step_rate_hz(const StepperAxisConfig& axis);

}  // namespace tr::config
