#include "config/recipe_fields.hpp"

#include <string>

#include "config/recipe.hpp"

// Each entry names only what its key needs; the rest of Field keeps its defaults.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace tr::config {

namespace {

// Two turns either way (cables); shared by the schedule and the offset stops that point into it.
const Range kAngleRange = Range::closed(-720, 720);
// Limits are thresholds on m/s² quantities: they must be > 0, and a "limit" beyond a few g (here
// 100 m/s²) cannot fail for a ±16 g sensor at rest, so it is a units slip (mg? µg?).
const Range kLimitRange = Range::above_upto(0, 100);

}  // namespace

const Table& device_table() {
  static const Table t{
      "device", "One DUT.",
      {
          field(&DeviceSpec::id, {.key = "id", .type = Type::name, .required = true,
                                 .description = "DUT name in reports and capture.csv; unique in the recipe."}),
          field(&DeviceSpec::model, {.key = "model", .type = Type::choice, .required = true,
                                    .description = "Accelerometer part."}),
          field(&DeviceSpec::bus, {.key = "bus", .type = Type::name, .required = true,
                                  .description = "I2C bus name such as \"i2c-1\" (the rig config maps it to a "
                                                 "device node, default /dev/<bus>)."}),
          field(&DeviceSpec::address, {.key = "address", .type = Type::i2c_address, .required = true,
                                      .description = "7-bit I2C address; one device per bus and address."}),
      },
      defaults_from<DeviceSpec>()};
  return t;
}

const Table& segment_table() {
  static const Table t{
      "segment", "One sweep: the table visits the stops in order and captures at each.",
      {
          field(&Segment::axis, {.key = "axis", .type = Type::choice, .required = true,
                                .description = "The DUT axis along the turntable's horizontal rotation axis during "
                                               "this sweep (\"Z\": gravity in the x–y plane, \"Y\": x–z, \"X\": "
                                               "y–z; the operator remounts the fixture between segments, and only Z "
                                               "and Y can be reached by a flip axis); each axis appears in one "
                                               "segment only."}),
          {.key = "angles_deg", .type = Type::array, .unit = "deg", .range = kAngleRange,
           .expected = "an array of at least 2 angles", .required = true,
           .description = "Table angles of the stops, in schedule order; at least 2 (a std needs 2 stops), no "
                          "angle twice (0 and 360 are two stops).",
           .min_items = 2},
      },
      defaults_from<Segment>()};
  return t;
}

const Table& capture_table() {
  static const Table t{
      "capture", "How each stop is captured.",
      {
          field(&CaptureSpec::samples, {.key = "samples", .type = Type::integer, .range = Range::closed(2, 100000),
                                       .required = true,
                                       .description = "Samples captured per stop (a std needs 2)."}),
          field(&CaptureSpec::rate_hz, {.key = "rate_hz", .unit = "Hz", .range = Range::closed(1, 1000),
                                       .required = true,
                                       .description = "Output data rate; the driver picks the chip's nearest "
                                                      "(LSM9DS1: 119 Hz for 100, recorded as odr_hz)."}),
          field(&CaptureSpec::range_g, {.key = "range_g", .type = Type::integer, .unit = "g",
                                       .range = Range::closed(2, 16), .values = {2, 4, 8, 16},
                                       .expected = "a full scale of 2, 4, 8 or 16",
                                       .description = "Full scale."}),
          field(&CaptureSpec::bandwidth_hz,
               {.key = "bandwidth_hz", .unit = "Hz", .range = Range::closed(1, 2000),
                .default_text = "the chip's filter nearest to rate_hz/2",
                .description = "Accelerometer low-pass bandwidth."}),
          field(&CaptureSpec::settle_s, {.key = "settle_s", .unit = "s", .range = Range::closed(0, 60),
                                        .description = "Blind wait after each move, before the stillness gate."}),
          field(&CaptureSpec::still_window_s,
               {.key = "still_window_s", .unit = "s", .range = Range::closed(0, 5),
                .description = "Stillness gate: after settle_s, windows of this length are read from every DUT "
                               "until at least half of them read still (window mean steady within its noise, "
                               "std at most twice the DUT's std at rest at the previous stop); 0 = no gate. Those samples are not "
                               "captured."}),
          field(&CaptureSpec::still_timeout_s,
               {.key = "still_timeout_s", .unit = "s", .range = Range::closed(0.01, 600),
                .description = "A fixture not still this long after settle_s is a rig fault (run ERROR)."}),
          field(&CaptureSpec::mode, {.key = "mode", .type = Type::choice,
                                    .description = "\"fifo\": the chip's FIFO drained in batches, so no sample is "
                                                   "lost whatever the scheduler does and an overflow is a device "
                                                   "ERROR, never silent; \"poll\": data-ready polling, one sample "
                                                   "per read (the paper's method)."}),
      },
      defaults_from<CaptureSpec>()};
  return t;
}

const Table& limits_table() {
  static const Table t{
      "limits",
      "Pass/fail limits, applied to every segment. Each must be > 0; a value above 100 m/s² cannot fail and is "
      "rejected as a units slip.",
      {
          field(&Limits::g_norm_std_max_mps2,
               {.key = "g_norm_std_max_mps2", .unit = "m/s²", .range = kLimitRange, .required = true,
                .description = "Maximum std of |g| over a segment's stops, before offset correction."}),
          field(&Limits::g_norm_corrected_std_max_mps2,
               {.key = "g_norm_corrected_std_max_mps2", .unit = "m/s²", .range = kLimitRange, .required = true,
                .description = "Maximum std of |g| over a segment's stops after offset correction (eq. 3)."}),
          field(&Limits::g_norm_corrected_mean_tol_mps2,
               {.key = "g_norm_corrected_mean_tol_mps2", .unit = "m/s²", .range = kLimitRange,
                .default_text = "not checked",
                .description = "Maximum |mean corrected |g| − gravity_mps2|."}),
          field(&Limits::offset_abs_max_mps2,
               {.key = "offset_abs_max_mps2", .unit = "m/s²", .range = kLimitRange, .default_text = "not checked",
                .description = "Maximum |offset| per axis."}),
          field(&Limits::temperature_drift_max_c,
               {.key = "temperature_drift_max_c", .unit = "°C", .range = Range::above_upto(0, 100),
                .default_text = "not checked",
                .description = "Maximum change of each DUT's die temperature (its own sensor, read at every stop) "
                               "over the run: check temperature_drift. A part that warms through the sweep "
                               "moves its bias by tempco × ΔT while the stops are taken."}),
      },
      defaults_from<Limits>()};
  return t;
}

namespace {

// The overrides of one model (the two tables differ only in name and description).
Table spec_override_table(const char* name, const char* part) {
  return Table{
      name,
      std::string("Figures for every ") + part +
          " of the recipe; each key left out keeps the datasheet's (sensors/datasheet_spec.cpp).",
      {
          field(&SpecOverride::bias_tol_mg,
                {.key = "bias_tol_mg", .type = Type::vec3, .unit = "mg", .range = Range::above_upto(0, 2000),
                 .default_text = "the datasheet's",
                 .description = "Zero-g offset tolerance ± [x, y, z]: bias_x|y|z must lie within it."}),
          field(&SpecOverride::sensitivity_tol_pct,
                {.key = "sensitivity_tol_pct", .type = Type::vec3, .unit = "%", .range = Range::above_upto(0, 50),
                 .default_text = "the datasheet's",
                 .description = "Sensitivity tolerance ± [x, y, z]: the scale factor sensitivity_x|y|z must lie "
                                "within 1 ± tol/100."}),
          field(&SpecOverride::noise_density_ug_rthz,
                {.key = "noise_density_ug_rthz", .type = Type::vec3, .unit = "µg/√Hz",
                 .range = Range::closed(1, 100000), .default_text = "the datasheet's",
                 .description = "Typical noise density [x, y, z]; noise_density_x|y|z must be ≤ noise_k times "
                                "it."}),
          field(&SpecOverride::cross_axis_tol_pct,
                {.key = "cross_axis_tol_pct", .unit = "%", .range = Range::above_upto(0, 20),
                 .default_text = "the datasheet's",
                 .description = "Cross-axis tolerance ±: cross_axis_xy, cross_axis_xz and cross_axis_yz (the fitted "
                                "non-orthogonality of the sensing axes) must lie within it."}),
      },
      defaults_from<SpecOverride>()};
}

}  // namespace

const Table& spec_mpu9250_table() {
  static const Table t = spec_override_table("spec_mpu9250", "MPU-9250");
  return t;
}

const Table& spec_lsm9ds1_table() {
  static const Table t = spec_override_table("spec_lsm9ds1", "LSM9DS1");
  return t;
}

const Table& calibration_table() {
  static const Table t{
      "calibration",
      "The calibration model fitted to all stops of all sweeps (Levenberg–Marquardt on |g| = gravity_mps2). "
      "|g| does not depend on where the axes point, only on the lengths of the sensing directions and the angles "
      "between them, so the cross terms it sees are the axes' non-orthogonality (cosine ≈ C_ij + C_ji).",
      {
          field(&CalibrationConfig::model,
                {.key = "model", .type = Type::choice,
                 .default_text = "\"bias+scale+cross\"; \"bias+scale\" on a schedule that cannot determine it",
                 .description = "\"bias+scale\": 6 parameters, m = diag(s)·f + b; \"bias+scale+cross\": 8, also "
                                "the x–y and x–z non-orthogonality (checks cross_axis_xy, cross_axis_xz; needs a stop "
                                "at least 10° off every multiple of 90° in both the Z and the Y sweep); "
                                "\"bias+scale+cross+yz\": 9, also y–z (check cross_axis_yz), which needs an X sweep "
                                "with such a stop too (in a Z and a Y sweep f_y·f_z = 0 at every stop, so |g| is the "
                                "same whatever the y–z term is: refused without one); \"auto\": the data choose among "
                                "the models the schedule observes, the simplest one that the F-test of the next larger "
                                "one (p < 0.01) does not beat, reported in calibration.model_choice."}),
      },
      defaults_from<CalibrationConfig>()};
  return t;
}

const Table& spec_table() {
  static const Table t{
      "spec",
      "Parameter checks per DUT and axis (bias_x|y|z, sensitivity_x|y|z, noise_density_x|y|z, and with a "
      "cross-term calibration model cross_axis_xy|xz, and |yz with the nine-parameter one) against the datasheet figures of sensors/datasheet_spec.cpp, which this object overrides per model and axis.",
      {
          field(&SpecConfig::method,
                {.key = "method", .type = Type::choice,
                 .description = "Which estimate of bias and sensitivity the checks judge: \"fit\", the "
                                "calibration fit over all stops (cross_axis_* always come from it), or \"pairs\", each axis from the stops where it "
                                "lies along +g and −g (b = (m₊ + m₋)/2, s = (m₊ − m₋)/(2g)). The report carries "
                                "both."}),
          field(&SpecConfig::noise_k,
                {.key = "noise_k", .range = Range::closed(1, 100),
                 .description = "noise_density_x|y|z fails above noise_k × the typical density: the datasheet "
                                "figure is typical, not a maximum, and the chip filter's shape (hence its noise "
                                "bandwidth) is not specified."}),
          field(&SpecConfig::self_test,
                {.key = "self_test", .type = Type::boolean,
                 .description = "Run each chip's built-in self-test at the start (as `probe` does: MPU-9250 "
                                "InvenSense's factory-trim ratio, LSM9DS1 ST's output-change window) and judge "
                                "self_test_x|y|z against the driver's window. On by default, part of every "
                                "screening (about 0.9 s of rig time per DUT, one after the other); false only where the chip cannot "
                                "respond (i2c-stub)."}),
          object_field(&SpecConfig::mpu9250, {.key = "mpu9250", .default_text = "the datasheet's",
                                              .description = "Overrides for the MPU-9250.",
                                              .table = &spec_mpu9250_table()}),
          object_field(&SpecConfig::lsm9ds1, {.key = "lsm9ds1", .default_text = "the datasheet's",
                                              .description = "Overrides for the LSM9DS1.",
                                              .table = &spec_lsm9ds1_table()}),
      },
      defaults_from<SpecConfig>()};
  return t;
}

const Table& offset_stop_table() {
  static const Table t{
      "offset_stop", "A stop of the schedule that an axis offset (eq. 2) is taken from.",
      {
          field(&OffsetStop::segment, {.key = "segment", .type = Type::choice, .required = true,
                                      .description = "Axis of the segment holding the stop; that segment must "
                                                     "exist."}),
          field(&OffsetStop::angle_deg, {.key = "angle_deg", .unit = "deg", .range = kAngleRange, .required = true,
                                        .description = "Angle of the stop; one of that segment's angles_deg."}),
      },
      defaults_from<OffsetStop>()};
  return t;
}

const Table& offset_stops_table() {
  static const Table t{
      "offset_stops",
      "Per axis the stop eq. 2 uses. Without it, an axis's offset comes from the stop, over all segments, where "
      "that axis reads the most (first in schedule order on a tie). \"Closest to g\" would be wrong: with a scale "
      "error, a stop 15° off can read closer to g than the aligned one.",
      {
          {.key = "x", .type = Type::object, .default_text = "automatic", .description = "Stop for the x offset.",
           .table = &offset_stop_table()},
          {.key = "y", .type = Type::object, .default_text = "automatic", .description = "Stop for the y offset.",
           .table = &offset_stop_table()},
          {.key = "z", .type = Type::object, .default_text = "automatic", .description = "Stop for the z offset.",
           .table = &offset_stop_table()},
      },
      nullptr};
  return t;
}

const Table& dut_table() {
  static const Table t{
      "dut", "What the line knows about the parts: their part number and what their serials look like (issue 11).",
      {
          field(&DutConfig::serial_pattern,
                {.key = "serial_pattern", .type = Type::string, .min_length = 1, .expected = "a non-empty regex",
                 .default_text = "any non-empty serial",
                 .description = "ECMAScript regular expression the whole serial must match (std::regex_match: "
                                "\"SN[0-9]{4}\" takes SN0001, not xSN0001y); a serial that does not match is "
                                "refused before anything moves (exit 2)."}),
          field(&DutConfig::part_number, {.key = "part_number", .type = Type::string, .min_length = 1,
                                          .expected = "a non-empty part number", .default_text = "none",
                                          .description = "The part screened, written into every per-DUT record."}),
      },
      defaults_from<DutConfig>()};
  return t;
}

const Table& retest_table() {
  static const Table t{
      "retest", "How often one serial may be tested (issue 11): the results store counts its earlier tests.",
      {
          field(&RetestConfig::max_attempts,
                {.key = "max_attempts", .type = Type::integer, .range = Range::closed(1, 100), .default_text = "3",
                 .description = "Tests of one serial, the first included: a serial tested this often already is "
                                "refused before anything moves (exit 2). A serial that passed is refused unless "
                                "--retest."}),
      },
      defaults_from<RetestConfig>()};
  return t;
}

const Table& site_table() {
  static const Table t{
      "site", "Where the rig stands (for local gravity).",
      {
          field(&Site::latitude_deg, {.key = "latitude_deg", .unit = "deg", .range = Range::closed(-90, 90),
                                     .required = true, .description = "Geodetic latitude, north positive."}),
          field(&Site::height_m, {.key = "height_m", .unit = "m", .range = Range::closed(-500, 9000),
                                 .required = true,
                                 .description = "Height above the WGS84 ellipsoid. A height above sea level differs by "
                                                "the geoid (30..50 m in Europe, within ±100 m anywhere): 1 m is "
                                                "3·10⁻⁶ m/s²."}),
      },
      defaults_from<Site>()};
  return t;
}

const Table& recipe_table() {
  static const Table t{
      "recipe",
      "What to screen and how: the devices under test, the turntable schedule, the capture settings and the "
      "pass/fail limits. Loaded by config::load_recipe(), which also checks what a schema cannot: unique device "
      "ids, one device per bus+address, one segment per axis, no stop twice in a segment, and offset_stops naming "
      "a stop of the schedule.",
      {
          {.key = "$schema", .type = Type::string, .description = "Path or URL of this schema, for editors; ignored."},
          field(&Recipe::name,
               {.key = "name", .type = Type::string, .pattern = "^(?!\\.\\.?$)[A-Za-z0-9._-]{1,64}(?![\\s\\S])",
                .expected = "a name of letters, digits, '.', '_' or '-' (used as a folder name)",
                .default_text = "the file name without extension",
                .description = "Recipe name in reports and in the run folder name under ./runs/: 1 to 64 letters, "
                               "digits, '.', '_' or '-', not \".\" or \"..\"."}),
          {.key = "devices", .type = Type::array, .expected = "an array of devices", .required = true,
           .description = "The devices under test (DUTs) on the fixture.", .table = &device_table(), .min_items = 1},
          field(&Recipe::gravity_mps2,
               {.key = "gravity_mps2", .unit = "m/s²", .range = Range::closed(9.7, 9.9),
                .default_text = "from site",
                // Local gravity lies within 9.76..9.84 m/s² everywhere people build test rigs (equator to
                // pole, sea level to high plateaus), so a value outside 9.7..9.9 is a typo (98.123, 9.18123).
                .description = "Local g used by eq. 2 (9.8123 for Warsaw); outside 9.7..9.9 it is a typo, not "
                               "a place. Exactly one of gravity_mps2 and site is required."}),
          field(&Recipe::gravity_u_mps2,
               {.key = "gravity_u_mps2", .unit = "m/s²", .range = Range::closed(0, 0.01),
                .description = "Standard uncertainty of gravity_mps2 (a gravimeter survey's, say); 0 takes it as "
                               "exact. Only with gravity_mps2."}),
          {.key = "site", .type = Type::object, .default_text = "none",
           .description = "Where the rig stands, instead of gravity_mps2: g_local then comes from the WGS84 "
                          "normal-gravity (Somigliana) formula with the height correction, u 3·10⁻⁴ m/s² (the "
                          "local anomaly it leaves out).",
           .table = &site_table()},
          {.key = "segments", .type = Type::array, .expected = "an array of segments", .required = true,
           .description = "Sweeps in run order, each naming the DUT axis along the rotation axis.",
           .table = &segment_table(), .min_items = 1, .max_items = spellings(SweepAxis{}).size()},
          object_field(&Recipe::capture, {.key = "capture", .expected = "an object with samples and rate_hz",
                                         .required = true, .description = "How each stop is captured.",
                                         .table = &capture_table()}),
          object_field(&Recipe::limits,
                      {.key = "limits",
                       .expected = "an object with g_norm_std_max_mps2 and g_norm_corrected_std_max_mps2",
                       .required = true, .description = "Pass/fail limits, applied to every segment.",
                       .table = &limits_table()}),
          object_field(&Recipe::calibration, {.key = "calibration", .default_text = "model \"bias+scale+cross\" (\"bias+scale\" when the schedule cannot determine it)",
                                              .description = "The calibration model fitted to all stops.",
                                              .table = &calibration_table()}),
          object_field(&Recipe::spec, {.key = "spec", .default_text = "the datasheet's, method \"fit\"",
                                       .description = "Parameter checks against the datasheet, and a line's own "
                                                      "figures.",
                                       .table = &spec_table()}),
          {.key = "offset_stops", .type = Type::object, .default_text = "automatic",
           .description = "The stop each axis offset (eq. 2) is taken from.", .table = &offset_stops_table()},
          object_field(&Recipe::dut, {.key = "dut", .default_text = "no pattern, no part number",
                                      .description = "The parts' identity: serial pattern and part number.",
                                      .table = &dut_table()}),
          object_field(&Recipe::retest, {.key = "retest", .default_text = "max_attempts 3",
                                         .description = "The retest policy.", .table = &retest_table()}),
      },
      defaults_from<Recipe>()};
  return t;
}

std::vector<const Table*> recipe_tables() {
  return {&recipe_table(), &device_table(), &segment_table(), &capture_table(), &limits_table(),
          &calibration_table(), &spec_table(), &spec_mpu9250_table(),
          &spec_lsm9ds1_table(), &offset_stops_table(), &offset_stop_table(), &site_table(), &dut_table(),
          &retest_table()};
}

}  // namespace tr::config
