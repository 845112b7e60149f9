#pragma once
// The rig (station) configuration: what hardware is there and how it is wired. kind "sim" adds the
// simulated world. Every key has a default except the sim devices, so a short file is complete.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/recipe.hpp"

namespace tr::config {

// A GPIO line: chip + offset, or chip + line name (name wins when both are given).
struct LineRef {
  std::string chip = "gpiochip0";
  std::optional<unsigned> offset;
  std::optional<std::string> name;
  bool active_low = false;
};

struct StepperAxisConfig {
  std::string name = "table";
  LineRef step;
  LineRef dir;
  LineRef enable{"gpiochip0", std::nullopt, std::nullopt, true};  // active_low defaults to true for ENABLE (A4988/DRV8825/TMC2209)
  bool dir_positive_high = true;  // DIR level that turns the axis in the + direction
  double full_steps_per_rev = 200;
  int microsteps = 16;
  double gear_ratio = 1.0;    // motor revolutions per axis revolution
  double max_speed_deg_s = 90;
  double accel_deg_s2 = 180;
  double step_high_us = 2.0;  // ≥ 2 µs suits A4988, DRV8825 and TMC2209
  double dir_setup_us = 1.0;
  double enable_settle_ms = 2.0;  // wake-up after ENABLE before the first STEP (DRV8825 ≈ 1.7 ms)
  int approach_direction = +1;    // every stop is reached moving this way (backlash)
  double approach_deg = 2.0;      // overshoot distance when the target lies the other way
  std::optional<LineRef> home;    // home switch input; absent = no homing on this axis
  double home_offset_deg = 0;     // axis angle of the home switch edge
  double home_fast_deg_s = 30, home_slow_deg_s = 3, home_backoff_deg = 5, home_timeout_s = 30;
  double max_travel_deg = 720;    // soft limit from home, either direction (cables)
  // A STEP edge later than this against its plan is a missed real-time deadline: the move is
  // finished (stopping dead is worse) and then reported as a rig fault.
  double max_lateness_us = 2000;
  bool hold_current_between_stops = true;   // keep ENABLE asserted while capturing at a stop
};

enum class Changeover { remount, flip_axis };
inline constexpr Spelling<Changeover> kChangeoverSpellings[] = {{Changeover::remount, "remount"},
                                                                {Changeover::flip_axis, "flip_axis"}};
constexpr std::span<const Spelling<Changeover>> spellings(Changeover) { return kChangeoverSpellings; }

// Defects a simulated part can have, so a screening can be shown to catch each by the check named
// after it (stuck_<axis>, saturation_<axis>, self_test_<axis>; an intermittent NACK makes the DUT ERROR).
struct StuckAxisFault { int axis = 0; double value_mps2 = 0; };      // axis 0..2 = x,y,z
struct SaturationFault { int axis = 0; double level_mps2 = 0; };
struct SimFaults {
  std::optional<StuckAxisFault> stuck;        // the axis reads this constant, no noise, ignores force
  std::optional<SaturationFault> saturation;  // the axis's analogue output clips at ±level_mps2 (after noise, before quantisation)
  double self_test_gain = 1.0;                // multiplies the chip's self-test response (1 = typical part)
  double nack_rate = 0.0;                     // probability that an I2C transaction to this chip is NACKed
};

struct SimDeviceConfig {
  std::string bus;
  uint8_t address = 0;
  ChipModel model = ChipModel::mpu9250;
  std::array<double, 3> bias_mps2{0, 0, 0};
  std::array<double, 3> scale_factor{1, 1, 1};
  std::array<double, 3> misalignment_deg{0, 0, 0};  // small rotation of the sensing axes: about x, y, z
  std::array<double, 6> cross_axis_pct{0, 0, 0, 0, 0, 0};
  // Temperature coefficients against the die temperature's difference from 25 °C (where the
  // datasheets specify bias and sensitivity): bias moves by tempco·ΔT, each axis's output by
  // (1 + tempco·ΔT).
  std::array<double, 3> bias_tempco_mps2_per_c{0, 0, 0};
  std::array<double, 3> scale_tempco_per_c{0, 0, 0};  // C_ij in %, order xy, xz, yx, yz, zx, zy
  std::optional<double> noise_ug_per_rthz;          // default: datasheet
  bool absent = false;                              // simulate a missing chip (NACK)
  std::optional<uint8_t> who_am_i;                  // simulate a wrong chip
  SimFaults faults;
};

struct SimWorldConfig {
  uint64_t seed = 1;
  std::optional<double> gravity_mps2;  // true g of the simulated world; default: the recipe's
  std::vector<SimDeviceConfig> devices;
  bool devices_from_recipe = false;    // built-in default: simulate the recipe's devices, typical errors
  double initial_angle_deg = 37.0;     // table angle at power-up, relative to the home edge
  double backlash_deg = 0.3;           // dead band between motor and table
  double home_switch_width_deg = 4.0;  // angular width of the home flag
  double ringing_deg = 0.05;           // table oscillation amplitude right after a move
  double ringing_tau_s = 0.08;         // its decay time constant
  unsigned missed_step_every = 0;      // fault: the motor stalls on every Nth step (0 = never)
  // Die temperature of every simulated chip: ambient at power-up (sim time 0), warming by
  // die_warmup_c towards its steady state with time constant die_warmup_tau_s (self-heating).
  double ambient_c = 25.0;
  double die_warmup_c = 4.0;
  double die_warmup_tau_s = 180.0;
};

// A device position of the fixture (TestStand's TEST_SOCKET_INDEX, STDF's SITE_NUM): the chip at
// bus+address sits in the socket the operator knows by its label.
struct SocketConfig {
  std::string bus;
  uint8_t address = 0;
  std::string label;  // printed on the fixture, e.g. "A1"; what --serial LABEL=SN names
  int number = 0;     // 1-based position, for per-socket yield
};

// Where the station's results go (issue 11, store/store.hpp).
struct StoreConfig {
  std::string db = "./tumblerig.db";  // a SQLite path or a postgresql:// URI / libpq keyword string
};

struct RigConfig {
  std::string source;  // file path or "<built-in>"
  std::string kind = "sim";  // "sim" | "linux"
  std::string station = "sim-station";
  StepperAxisConfig table;
  Changeover changeover = Changeover::remount;
  std::optional<StepperAxisConfig> flip;  // required when changeover is flip_axis
  std::vector<std::pair<std::string, std::string>> buses;  // name -> device path (linux); default /dev/<name>
  SimWorldConfig sim;
  std::vector<SocketConfig> sockets;  // empty: each recipe device is its own socket (dut_socket())
  StoreConfig store;
  std::string panel_token;  // the operator panel's access token; empty: none (tumblerig serve)
};

}  // namespace tr::config
