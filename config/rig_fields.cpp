#include "config/rig_fields.hpp"

#include "config/rig_config.hpp"

// Each entry names only what its key needs; the rest of Field keeps its defaults.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace tr::config {

namespace {
// Bounded away from 0: a time is distance / speed in int64 ns, and 1e-300 deg/s would overflow it
// (36000° at 0.01 deg/s is 3.6e15 ns, far inside).
const Range kSpeedRange = Range::closed(0.01, 3600);
const std::string kLineExpected =
    "a GPIO line {\"chip\": \"gpiochip0\", \"offset\": 17} or {\"chip\": ..., \"name\": ...}";

// The axis of a fault: "x", "y" or "z", stored as 0..2.
template <class T>
Field axis_field(int T::*m, std::string description) {
  Field f{.key = "axis", .type = Type::choice, .choices = {"x", "y", "z"}, .required = true,
          .description = std::move(description)};
  f.assign = [m](void* obj, const nlohmann::json& v) {
    const std::string& a = v.get_ref<const std::string&>();
    static_cast<T*>(obj)->*m = a == "x" ? 0 : a == "y" ? 1 : 2;
  };
  f.get = [](const void*) { return nlohmann::json(); };  // required: no default to show
  return f;
}

// An optional nested object read into std::optional<M> `member` of T: present in the file = engaged.
template <class T, class M>
Field optional_object_field(std::optional<M> T::*m, Field f) {
  f.type = Type::object;
  f.member = [m](void* obj) -> void* { return &(static_cast<T*>(obj)->*m).emplace(); };
  return f;
}
}  // namespace

const Table& line_table() {
  static const Table t{
      "line", "A GPIO line: chip plus line offset, or chip plus line name (the name wins when both are given).",
      {
          field(&LineRef::chip, {.key = "chip", .type = Type::name, .description = "GPIO chip."}),
          field(&LineRef::offset, {.key = "offset", .type = Type::integer, .range = Range::closed(0, 65535),
                                  .description = "Line offset on the chip."}),
          field(&LineRef::name, {.key = "name", .type = Type::string, .min_length = 1,
                                .expected = "a non-empty line name",
                                .description = "Line name as the kernel knows it, e.g. \"STEP\"."}),
          field(&LineRef::active_low, {.key = "active_low", .type = Type::boolean, .default_text = "false; true for enable",
                                      .description = "The line is active low."}),
      },
      defaults_from<LineRef>()};
  return t;
}

const Table& axis_table() {
  using A = StepperAxisConfig;
  static const Table t{
      "axis",
      "A stepper-driven axis (STEP/DIR/ENABLE driver such as A4988, DRV8825, TMC2209). Every key has a default; "
      "home_slow_deg_s ≤ home_fast_deg_s ≤ max_speed_deg_s, and the top step rate must fit step_high_us.",
      {
          {.key = "step", .type = Type::object, .expected = kLineExpected, .default_text = "required for linux",
           .description = "STEP output line.", .table = &line_table()},
          {.key = "dir", .type = Type::object, .expected = kLineExpected, .default_text = "required for linux",
           .description = "DIR output line.", .table = &line_table()},
          {.key = "enable", .type = Type::object, .expected = kLineExpected, .default_text = "required for linux",
           .description = "ENABLE output line (active-low by default).", .table = &line_table()},
          {.key = "home", .type = Type::object, .default_text = "no homing on this axis",
           .description = "Home switch input.", .table = &line_table()},
          field(&A::dir_positive_high, {.key = "dir_positive_high", .type = Type::boolean,
                                       .description = "The DIR level that turns the axis in the + direction is "
                                                      "high."}),
          field(&A::full_steps_per_rev, {.key = "full_steps_per_rev", .type = Type::integer,
                                        .range = Range::closed(1, 10000),
                                        .description = "Motor full steps per revolution."}),
          field(&A::microsteps, {.key = "microsteps", .type = Type::integer, .range = Range::closed(1, 256),
                                .values = {1, 2, 4, 8, 16, 32, 64, 128, 256},
                                .expected = "a power of two 1, 2, 4, … 256", .description = "Driver microstepping."}),
          field(&A::gear_ratio, {.key = "gear_ratio", .range = Range::closed(0.01, 1000),
                                .description = "Motor revolutions per axis revolution."}),
          field(&A::max_speed_deg_s, {.key = "max_speed_deg_s", .unit = "deg/s", .range = kSpeedRange,
                                     .description = "Top speed; its step rate must fit step_high_us."}),
          field(&A::accel_deg_s2, {.key = "accel_deg_s2", .unit = "deg/s²", .range = Range::closed(0.01, 100000),
                                  .description = "Acceleration."}),
          field(&A::step_high_us, {.key = "step_high_us", .unit = "µs", .range = Range::closed(1, 1000),
                                  .description = "STEP pulse high time (low is at least as long); ≥ 2 suits "
                                                 "A4988, DRV8825 and TMC2209."}),
          field(&A::dir_setup_us, {.key = "dir_setup_us", .unit = "µs", .range = Range::closed(0, 1000),
                                  .description = "DIR setup time before a STEP edge."}),
          field(&A::enable_settle_ms, {.key = "enable_settle_ms", .unit = "ms", .range = Range::closed(0, 1000),
                                      .description = "Wait after ENABLE before the first STEP (DRV8825 needs "
                                                     "≈ 1.7 ms)."}),
          field(&A::approach_direction, {.key = "approach_direction", .type = Type::integer,
                                        .range = Range::closed(-1, 1), .values = {1, -1}, .expected = "+1 or -1",
                                        .description = "Every stop is reached moving this way (backlash)."}),
          field(&A::approach_deg, {.key = "approach_deg", .unit = "deg", .range = Range::closed(0, 90),
                                  .description = "Overshoot when the target lies the other way."}),
          field(&A::home_offset_deg, {.key = "home_offset_deg", .unit = "deg", .range = Range::closed(-360, 360),
                                     .description = "Axis angle of the home switch edge."}),
          field(&A::home_fast_deg_s, {.key = "home_fast_deg_s", .unit = "deg/s", .range = kSpeedRange,
                                     .description = "Homing search speed; ≤ max_speed_deg_s."}),
          field(&A::home_slow_deg_s, {.key = "home_slow_deg_s", .unit = "deg/s", .range = kSpeedRange,
                                     .description = "Homing final approach speed; ≤ home_fast_deg_s."}),
          field(&A::home_backoff_deg, {.key = "home_backoff_deg", .unit = "deg", .range = Range::closed(0, 90),
                                      .description = "Back-off after the first switch hit."}),
          field(&A::home_timeout_s, {.key = "home_timeout_s", .unit = "s", .range = Range::closed(0.1, 600),
                                    .description = "Homing time limit (a timeout is a rig fault)."}),
          field(&A::max_travel_deg, {.key = "max_travel_deg", .unit = "deg", .range = Range::above_upto(0, 36000),
                                    .description = "Soft limit from home either direction (cables); every recipe "
                                                   "stop plus approach_deg must lie within it."}),
          field(&A::hold_current_between_stops, {.key = "hold_current_between_stops", .type = Type::boolean,
                                                .description = "Keep ENABLE asserted while capturing at a stop."}),
          field(&A::max_lateness_us, {.key = "max_lateness_us", .unit = "µs", .range = Range::closed(1, 1e6),
                                     .description = "A STEP edge later than this against its plan is a missed "
                                                    "deadline: the move finishes, then the run is a rig ERROR."}),
      },
      defaults_from<A>()};
  return t;
}

const Table& stuck_fault_table() {
  using S = StuckAxisFault;
  static const Table t{
      "stuck_fault", "Fault: one axis reads a constant, without noise, whatever the force (a stuck proof mass or a "
                     "dead channel). Caught by stuck_x|y|z.",
      {
          axis_field(&S::axis, "The stuck axis: \"x\", \"y\" or \"z\"."),
          field(&S::value_mps2, {.key = "value_mps2", .unit = "m/s²", .range = Range::closed(-200, 200),
                                .required = true, .description = "What the axis reads."}),
      },
      defaults_from<S>()};
  return t;
}

const Table& saturation_fault_table() {
  using S = SaturationFault;
  static const Table t{
      "saturation_fault", "Fault: one axis's analogue output clips at ±level_mps2 (after the noise, before the "
                          "quantisation), as a failing front end does. Caught by saturation_x|y|z.",
      {
          axis_field(&S::axis, "The clipping axis: \"x\", \"y\" or \"z\"."),
          field(&S::level_mps2, {.key = "level_mps2", .unit = "m/s²", .range = Range::above_upto(0, 200),
                                .required = true, .description = "Clip level (the output stays within ±level)."}),
      },
      defaults_from<S>()};
  return t;
}

const Table& sim_faults_table() {
  using F = SimFaults;
  static const Table t{
      "sim_faults", "Defects of a simulated part, each caught by the check named after it; every key is optional.",
      {
          optional_object_field(&F::stuck, {.key = "stuck", .default_text = "none",
                                            .description = "One axis stuck at a constant (fails stuck_x|y|z).",
                                            .table = &stuck_fault_table()}),
          optional_object_field(&F::saturation, {.key = "saturation", .default_text = "none",
                                                 .description = "One axis clipping (fails saturation_x|y|z).",
                                                 .table = &saturation_fault_table()}),
          field(&F::self_test_gain, {.key = "self_test_gain", .range = Range::closed(0, 10),
                                    .description = "Factor on the chip's self-test response (1 = a typical part; the "
                                                   "MPU-9250 fails self_test_x|y|z at 0.3 or 3, the LSM9DS1's wider "
                                                   "window below ≈ 0.13 or, saturating ±2 g, at 3)."}),
          // Counter-based like the noise: transaction k to this chip NACKs when a SplitMix64 uniform of
          // (seed, k) is below the rate, so a run repeats exactly.
          field(&F::nack_rate, {.key = "nack_rate", .range = Range::closed(0, 1),
                               .description = "Probability that an I2C transaction to this chip is not acknowledged "
                                              "(an intermittent contact; drawn deterministically from the seed). "
                                              "Any NACK makes the DUT ERROR."}),
      },
      defaults_from<F>()};
  return t;
}

// Cross-axis terms as the datasheets give them: C_ij, the output on axis i per unit specific force
// along axis j relative to axis i's sensitivity, as fractions in a matrix whose row is the output
// axis. Stored in SimDeviceConfig::cross_axis_pct (%, order xy, xz, yx, yz, zx, zy).
Field cross_axis_field() {
  Field f{.key = "cross_axis", .type = Type::cross3, .range = Range::closed(-0.2, 0.2), .default_text = "all 0",
          .description = "Cross-axis sensitivity C_ij as fractions, [[0, xy, xz], [yx, 0, yz], [zx, zy, 0]] (row = output "
                         "axis: C_xy is the output on x per unit force along y, relative to x's sensitivity); each "
                         "within ±0.2. The chip reads diag(s)·(I + C)·M·f + b + n, M the mounting rotation "
                         "(misalignment_deg). A |g| fit sees only the sensing axes' non-orthogonality ≈ C_ij + C_ji."};
  static constexpr int kRow[6] = {0, 0, 1, 1, 2, 2}, kCol[6] = {1, 2, 0, 2, 0, 1};
  f.assign = [](void* obj, const nlohmann::json& v) {
    auto& c = static_cast<SimDeviceConfig*>(obj)->cross_axis_pct;
    for (int t = 0; t < 6; ++t) c[t] = 100 * v[kRow[t]][kCol[t]].get<double>();
  };
  f.get = [](const void* obj) {
    const auto& c = static_cast<const SimDeviceConfig*>(obj)->cross_axis_pct;
    nlohmann::json m = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int t = 0; t < 6; ++t) m[kRow[t]][kCol[t]] = c[t] / 100;
    return m;
  };
  return f;
}

const Table& sim_device_table() {
  using D = SimDeviceConfig;
  static const Table t{
      "sim_device", "A simulated accelerometer.",
      {
          field(&D::bus, {.key = "bus", .type = Type::name, .required = true, .description = "I2C bus name."}),
          field(&D::address, {.key = "address", .type = Type::i2c_address, .required = true,
                             .description = "7-bit I2C address."}),
          field(&D::model, {.key = "model", .type = Type::choice, .required = true,
                           .description = "Simulated part; must equal the recipe device's model at this "
                                          "bus+address (simulate a wrong chip with who_am_i)."}),
          // Zero-g offsets of these parts are tens of mg; ±20 m/s² (2 g) bounds any fault we simulate.
          field(&D::bias_mps2, {.key = "bias_mps2", .type = Type::vec3, .unit = "m/s²", .range = Range::closed(-20, 20),
                               .description = "Zero-g offset [x, y, z]."}),
          field(&D::scale_factor, {.key = "scale_factor", .type = Type::vec3, .range = Range::closed(0.5, 1.5),
                                  .description = "Sensitivity factor [x, y, z]."}),
          field(&D::noise_ug_per_rthz, {.key = "noise_ug_per_rthz", .unit = "µg/√Hz",
                                       .range = Range::closed(0.1, 100000), .default_text = "the datasheet's",
                                       .description = "Noise density."}),
          field(&D::bias_tempco_mps2_per_c,
               {.key = "bias_tempco_mps2_per_c", .type = Type::vec3, .unit = "m/s² per °C", .range = Range::closed(-0.1, 0.1),
                .description = "Zero-g offset change per °C of die temperature away from 25 °C [x, y, z] (MPU-9250 "
                               "datasheet: within ±1.5 mg/°C = ±0.0147 m/s²/°C)."}),
          field(&D::scale_tempco_per_c,
               {.key = "scale_tempco_per_c", .type = Type::vec3, .unit = "1/°C", .range = Range::closed(-0.01, 0.01),
                .description = "Relative sensitivity change per °C away from 25 °C [x, y, z] (MPU-9250 datasheet: "
                               "within ±0.026 %/°C = ±0.00026/°C)."}),
          field(&D::misalignment_deg, {.key = "misalignment_deg", .type = Type::vec3, .unit = "deg",
                                      .range = Range::closed(-10, 10),
                                      .description = "Small rotation of the sensing axes about x, y, z."}),
          cross_axis_field(),
          field(&D::absent, {.key = "absent", .type = Type::boolean,
                            .description = "Simulate a missing chip (NACK)."}),
          field(&D::who_am_i, {.key = "who_am_i", .type = Type::byte, .default_text = "the model's",
                              .description = "WHO_AM_I to report (wrong-chip fault simulation)."}),
          object_field(&D::faults, {.key = "faults", .default_text = "none (a healthy part)",
                                   .description = "Simulated defects: stuck axis, saturation, self-test gain, "
                                                  "intermittent NACK.",
                                   .table = &sim_faults_table()}),
      },
      defaults_from<D>()};
  return t;
}

const Table& sim_world_table() {
  using W = SimWorldConfig;
  static const Table t{
      "sim_world", "The simulated table's mechanics; each has a default.",
      {
          field(&W::initial_angle_deg, {.key = "initial_angle_deg", .unit = "deg", .range = Range::closed(-360, 360),
                                       .description = "Table angle at power-up, relative to the home edge."}),
          field(&W::backlash_deg, {.key = "backlash_deg", .unit = "deg", .range = Range::closed(0, 10),
                                  .description = "Dead band between motor and table."}),
          field(&W::home_switch_width_deg, {.key = "home_switch_width_deg", .unit = "deg",
                                           .range = Range::above_upto(0, 90),
                                           .description = "Angular width of the home flag."}),
          field(&W::ringing_deg, {.key = "ringing_deg", .unit = "deg", .range = Range::closed(0, 5),
                                 .description = "Table oscillation amplitude right after a move."}),
          field(&W::ringing_tau_s, {.key = "ringing_tau_s", .unit = "s", .range = Range::closed(0.001, 10),
                                   .description = "Decay time constant of that oscillation."}),
          field(&W::missed_step_every, {.key = "missed_step_every", .type = Type::integer,
                                       .range = Range::closed(0, 1000000),
                                       .description = "Fault: the motor stalls on every Nth STEP pulse (0 = never), "
                                                      "so the table lags its commanded angle."}),
          field(&W::ambient_c, {.key = "ambient_c", .unit = "°C", .range = Range::closed(-40, 85),
                               .description = "Die temperature of every simulated chip at power-up (sim time 0)."}),
          field(&W::die_warmup_c, {.key = "die_warmup_c", .unit = "°C", .range = Range::closed(0, 30),
                                  .description = "Self-heating: the die warms by this much above ambient, "
                                                 "exponentially."}),
          field(&W::die_warmup_tau_s, {.key = "die_warmup_tau_s", .unit = "s", .range = Range::closed(1, 36000),
                                      .description = "Time constant of that warm-up."}),
      },
      defaults_from<W>()};
  return t;
}

const Table& socket_table() {
  using S = SocketConfig;
  static const Table t{
      "socket",
      "A device position of the fixture (TestStand's socket index, STDF's SITE_NUM): the chip at bus+address sits "
      "in the socket with this label and number.",
      {
          field(&S::bus, {.key = "bus", .type = Type::name, .required = true, .description = "I2C bus name."}),
          field(&S::address, {.key = "address", .type = Type::i2c_address, .required = true,
                             .description = "7-bit I2C address."}),
          field(&S::label, {.key = "label", .type = Type::name, .required = true,
                           .description = "The socket's name on the fixture (what --serial LABEL=SN names)."}),
          field(&S::number, {.key = "number", .type = Type::integer, .range = Range::closed(1, 255), .required = true,
                            .description = "The socket's position, 1-based (per-socket yield)."}),
      },
      nullptr};
  return t;
}

const Table& rig_table() {
  using R = RigConfig;
  static const Table t{
      "rig",
      "What hardware the station has and how it is wired; kind \"sim\" adds the simulated world. Loaded by "
      "config::load_rig_config(); config::check_rig_against_recipe() then checks it against the recipe.",
      {
          {.key = "$schema", .type = Type::string, .description = "Path or URL of this schema, for editors; ignored."},
          {.key = "kind", .type = Type::choice, .choices = {"sim", "linux"}, .required = true,
           .description = "A simulated rig, or a real station on Linux (libgpiod lines, /dev/i2c-* buses)."},
          field(&R::station, {.key = "station", .type = Type::name, .default_text = "\"sim-station\" (linux: required)",
                             .description = "Station name in reports."}),
          {.key = "table", .type = Type::object, .expected = "a stepper axis object",
           .default_text = "all defaults (linux: required)", .description = "The turntable axis.",
           .table = &axis_table()},
          field(&R::changeover, {.key = "changeover", .type = Type::choice,
                                .description = "\"remount\": the operator remounts the fixture between sweeps (the "
                                               "motor is disabled first); \"flip_axis\": a second stepper axis turns "
                                               "the fixture by 90° about the DUTs' x axis (Z and Y sweeps only; an "
                                               "X sweep needs \"remount\")."}),
          {.key = "flip", .type = Type::object, .expected = "a stepper axis object (changeover is \"flip_axis\")",
           .default_text = "none (flip_axis: required)", .description = "The flip axis.", .table = &axis_table()},
          field(&R::sim, &SimWorldConfig::seed, {.key = "seed", .type = Type::unsigned_integer,
                                                .description = "Random seed of the simulated world.",
                                                .only_kind = "sim"}),
          // The simulated world may deliberately differ from the recipe's g (fault simulation), but not
          // by more than a units slip would: 9.5..10.1 m/s².
          field(&R::sim, &SimWorldConfig::gravity_mps2,
               {.key = "gravity_mps2", .unit = "m/s²", .range = Range::closed(9.5, 10.1),
                .default_text = "the recipe's", .description = "True g of the simulated world.", .only_kind = "sim"}),
          {.key = "devices", .type = Type::array, .default_text = "the recipe's, with typical errors",
           .description = "Simulated chips; each recipe device needs one at its bus+address with the same model.",
           .table = &sim_device_table(), .only_kind = "sim"},
          object_field(&R::sim, {.key = "sim", .default_text = "all defaults", .description = "The table's mechanics.",
                                .table = &sim_world_table(), .only_kind = "sim"}),
          {.key = "buses", .type = Type::map, .pattern = "^/",
           .expected = "an absolute device path such as \"/dev/i2c-1\"", .default_text = "/dev/<name>",
           .description = "Bus name to device node, e.g. {\"i2c-1\": \"/dev/i2c-1\"}.", .only_kind = "linux"},
          // A token of printable ASCII, long enough not to be guessed; the panel compares it whole.
          field(&R::panel_token,
                {.key = "panel_token", .type = Type::string, .pattern = "^[!-~]{16,256}$",
                 .expected = "16 to 256 printable ASCII characters without spaces",
                 .default_text = "none (the environment's TUMBLERIG_PANEL_TOKEN, else the panel serves 127.0.0.1 only)",
                 .description = "The operator panel's access token (`tumblerig serve`): every request must carry "
                                "it. Required to listen on any address but 127.0.0.1."}),
          {.key = "sockets", .type = Type::array, .expected = "an array of sockets",
           .default_text = "each recipe device is a socket: label its id, number its place in the recipe",
           .description = "The fixture's device positions; every recipe device must sit in one. Labels and "
                          "numbers are unique.",
           .table = &socket_table()},
          object_field(&R::store, {.key = "store", .default_text = "db \"./tumblerig.db\"",
                                  .description = "The results store.", .table = &store_table()}),
      },
      defaults_from<R>()};
  return t;
}

const Table& store_table() {
  static const Table t{
      "store", "Where the station's results go (issue 11): the database `tumblerig run` and `db sync` write and `yield` and `spc` read.",
      {
          field(&StoreConfig::db,
                {.key = "db", .type = Type::string, .min_length = 1,
                 .expected = "a SQLite file path or a postgresql:// URI", .default_text = "\"./tumblerig.db\"",
                 .description = "The results store: a SQLite file (created when its folder exists) or a PostgreSQL "
                                "connection string (postgresql://… URI or libpq keywords \"host=… dbname=…\"). "
                                "--db overrides it."}),
      },
      defaults_from<StoreConfig>()};
  return t;
}

std::vector<const Table*> rig_tables() {
  return {&rig_table(),        &axis_table(),         &line_table(),           &sim_device_table(),
          &sim_faults_table(), &stuck_fault_table(), &saturation_fault_table(),
          &sim_world_table(),  &socket_table(),        &store_table()};
}

}  // namespace tr::config
