#pragma once
// A test recipe: what to screen and how. Plain data; parse_recipe() (recipe_parser.hpp) builds it
// from JSON after validating every value, so nothing downstream re-checks input.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tr::config {

// How an enum value is written in recipes, rig configs and reports. Each enum's list below is the
// only place its spellings are defined; the config tables take their choices from it.
template <class E>
struct Spelling {
  E value;
  const char* text;
};

enum class ChipModel { mpu9250, lsm9ds1 };
inline constexpr Spelling<ChipModel> kChipModelSpellings[] = {{ChipModel::mpu9250, "mpu9250"},
                                                              {ChipModel::lsm9ds1, "lsm9ds1"}};
constexpr std::span<const Spelling<ChipModel>> spellings(ChipModel) { return kChipModelSpellings; }
std::string to_string(ChipModel m);  // "mpu9250" | "lsm9ds1"

struct DeviceSpec {
  std::string id;       // the DUT's name in reports and capture.csv
  ChipModel model;
  std::string bus;      // bus name, e.g. "i2c-1"
  uint8_t address = 0;  // 7-bit
};

// Which DUT axis lies along the turntable's (horizontal) rotation axis during a sweep.
enum class SweepAxis { Z, Y, X };
inline constexpr Spelling<SweepAxis> kSweepAxisSpellings[] = {
    {SweepAxis::Z, "Z"}, {SweepAxis::Y, "Y"}, {SweepAxis::X, "X"}};
constexpr std::span<const Spelling<SweepAxis>> spellings(SweepAxis) { return kSweepAxisSpellings; }
char to_char(SweepAxis a);  // 'Z' | 'Y' | 'X'

// The default mount (README, sim/sweep_geometry.hpp): at table angle θ gravity points along
// cos θ·e_first + sin θ·e_second in the sensor frame, and the swept-about axis never sees it:
//   Z sweep (x, y; about z), Y sweep (x, z; about y), X sweep (y, z; about x).
// The one place the sweep planes are written down; the sim, the checks, the rig check and the
// offset-register verification all take them from here.
struct SweepPlane {
  int first, second, about;  // sensor axis indices 0..2 (x, y, z)
};
constexpr SweepPlane sweep_plane(SweepAxis a) {
  switch (a) {
    case SweepAxis::Z: return {0, 1, 2};
    case SweepAxis::Y: return {0, 2, 1};
    case SweepAxis::X: return {1, 2, 0};
  }
  return {0, 1, 2};
}

// A stop at least this far from every multiple of 90° puts gravity between two axes of its sweep
// plane (|sin 2θ| ≥ sin 20°), which is what makes that plane's cross term observable (the recipe's
// check of the calibration model and the fit's list of unobservable terms both ask this).
inline constexpr double kCrossMinOffAxisDeg = 10.0;
inline bool off_axis(double angle_deg) {
  const double r = std::fmod(std::abs(angle_deg), 90.0);
  return std::min(r, 90.0 - r) >= kCrossMinOffAxisDeg - 1e-9;
}

struct Segment {
  SweepAxis axis = SweepAxis::Z;
  std::vector<double> angles_deg;  // table angles of the stops, in schedule order
};

// How samples are collected at a stop.
enum class CaptureMode {
  fifo,  // the chip's FIFO, drained in batches: no sample lost whatever the scheduler does
  poll,  // data-ready polling at the output data rate, one sample per read (the paper's method)
};
inline constexpr Spelling<CaptureMode> kCaptureModeSpellings[] = {{CaptureMode::fifo, "fifo"},
                                                                  {CaptureMode::poll, "poll"}};
constexpr std::span<const Spelling<CaptureMode>> spellings(CaptureMode) { return kCaptureModeSpellings; }

struct CaptureSpec {
  CaptureMode mode = CaptureMode::fifo;
  int samples = 500;
  double rate_hz = 100.0;
  double range_g = 2.0;                  // full scale: 2, 4, 8 or 16
  std::optional<double> bandwidth_hz;    // accelerometer low-pass; default: the chip's nearest to rate/2
  double settle_s = 0;                   // blind wait after each move, before the stillness gate
  // The stillness gate (sequencer/stillness.hpp): windows of this length compared until the fixture
  // reads still; 0 = no gate (settle_s alone). A table not still after still_timeout_s is a rig fault.
  double still_window_s = 0.1;
  double still_timeout_s = 10;
};

struct Limits {
  double g_norm_std_max_mps2 = 0;            // |g| std over a segment's stops, before correction
  double g_norm_corrected_std_max_mps2 = 0;  // after eq. 3
  std::optional<double> g_norm_corrected_mean_tol_mps2;  // |mean corrected |g| − g_local| ≤ tol
  std::optional<double> offset_abs_max_mps2;             // |a_k| per axis ≤ max
  std::optional<double> temperature_drift_max_c;         // die temperature change over the run ≤ max
};

// Which estimate of bias and sensitivity the parameter checks judge: the full six-parameter fit
// over all stops, or the ± pairs (each axis along +g and −g: b = (m₊ + m₋)/2, s = (m₊ − m₋)/(2g)).
enum class ParameterMethod { fit, pairs };
inline constexpr Spelling<ParameterMethod> kParameterMethodSpellings[] = {{ParameterMethod::fit, "fit"},
                                                                          {ParameterMethod::pairs, "pairs"}};
constexpr std::span<const Spelling<ParameterMethod>> spellings(ParameterMethod) { return kParameterMethodSpellings; }

// The calibration model fitted to all stops (|g| = g_local at every stop, so it observes the Gram
// matrix of the sensing directions, not their orientation):
//   bias_scale           6 parameters: bias b and scale s per axis, m = diag(s)·f + b;
//   bias_scale_cross     8: also the non-orthogonality (cosine) of the x–y and x–z sensing axes;
//   bias_scale_cross_yz  9: also y–z, which a Z and a Y sweep cannot observe (f_y·f_z = 0 at every
//                        stop): it needs an X sweep (gravity in the y–z plane), and load_recipe
//                        refuses it without one;
//   automatic            ("auto") not a model but the request to let the data choose among the
//                        models the schedule observes (sequencer/calibration.hpp: F-test between
//                        the nested fits). A fitted Calibration always holds one of the three.
enum class CalibrationModel { bias_scale, bias_scale_cross, bias_scale_cross_yz, automatic };
inline constexpr Spelling<CalibrationModel> kCalibrationModelSpellings[] = {
    {CalibrationModel::bias_scale, "bias+scale"},
    {CalibrationModel::bias_scale_cross, "bias+scale+cross"},
    {CalibrationModel::bias_scale_cross_yz, "bias+scale+cross+yz"},
    {CalibrationModel::automatic, "auto"}};
constexpr std::span<const Spelling<CalibrationModel>> spellings(CalibrationModel) { return kCalibrationModelSpellings; }
std::string to_string(CalibrationModel m);  // "bias+scale" | ...
// Number of fitted parameters of a model (6, 8, 9; 0 for automatic).
int parameter_count(CalibrationModel m);
inline bool has_cross_terms(CalibrationModel m) {
  return m == CalibrationModel::bias_scale_cross || m == CalibrationModel::bias_scale_cross_yz;
}
inline bool has_yz_term(CalibrationModel m) { return m == CalibrationModel::bias_scale_cross_yz; }

struct CalibrationConfig {
  CalibrationModel model = CalibrationModel::bias_scale_cross;
};

// A recipe's tighter (or looser) figures for one model; unset ones come from the datasheet table
// (sensors/datasheet_spec.hpp). Each is [x, y, z].
struct SpecOverride {
  std::optional<std::array<double, 3>> bias_tol_mg;            // ± zero-g offset
  std::optional<std::array<double, 3>> sensitivity_tol_pct;    // ± scale factor
  std::optional<std::array<double, 3>> noise_density_ug_rthz;  // typical noise density
  std::optional<double> cross_axis_tol_pct;                    // ± non-orthogonality of x–y, x–z (and y–z) [%]
};

struct SpecConfig {
  ParameterMethod method = ParameterMethod::fit;
  // A part fails noise_density_* above noise_k × the specified (typical) density.
  double noise_k = 2.0;
  // Run the chip's built-in self-test before the sweep and judge self_test_x|y|z (the driver's window).
  // On by default (issue 8: the probe's self-test runs as part of every screening).
  bool self_test = true;
  SpecOverride mpu9250, lsm9ds1;
};

// Explicit choice of the stop an axis offset (eq. 2) is taken from.
struct OffsetStop {
  SweepAxis segment = SweepAxis::Z;
  double angle_deg = 0;
};

// Where the rig stands, for local gravity from the WGS84 normal-gravity formula (config/gravity.hpp).
struct Site {
  double latitude_deg = 0;
  double height_m = 0;  // above the WGS84 ellipsoid
};

// Where the analysis's g_local came from.
enum class GravitySource { recipe, somigliana };
inline constexpr Spelling<GravitySource> kGravitySourceSpellings[] = {{GravitySource::recipe, "recipe"},
                                                                      {GravitySource::somigliana, "somigliana"}};
constexpr std::span<const Spelling<GravitySource>> spellings(GravitySource) { return kGravitySourceSpellings; }
std::string to_string(GravitySource s);  // "recipe" | "somigliana"

// What a production line knows about the parts before they are screened (issue 11): which part
// this recipe screens, and what its serial numbers look like.
// How often a serial may be tested (issue 11 retest policy; app/commands.cpp asks the store).
struct RetestConfig {
  int max_attempts = 3;  // tests of one serial, the first included
};

struct DutConfig {
  // ECMAScript regex the whole serial must match (std::regex_match); none = any non-empty serial.
  std::optional<std::string> serial_pattern;
  std::optional<std::string> part_number;  // the part screened, into every per-DUT record
};

struct Recipe {
  std::string source;  // file path (or "<built-in>") for messages
  std::string name;
  std::vector<DeviceSpec> devices;
  double gravity_mps2 = 9.80665;  // local g used by eq. 2: the recipe's, or computed from `site`
  double gravity_u_mps2 = 0;      // its standard uncertainty (recipe: as given, default 0 = exact)
  GravitySource gravity_source = GravitySource::recipe;
  std::optional<Site> site;
  std::vector<Segment> segments;
  CaptureSpec capture;
  Limits limits;
  CalibrationConfig calibration;  // the model fitted to all stops
  SpecConfig spec;  // parameter checks: bias, sensitivity and noise per axis against the datasheet
  std::array<std::optional<OffsetStop>, 3> offset_stops;  // x, y, z; empty = automatic
  DutConfig dut;
  RetestConfig retest;
};

}  // namespace tr::config
