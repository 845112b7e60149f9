#pragma once
// The single record a run produces (OpenHTF's TestRecord shape): run → devices → segments → stops,
// with each device's checks, calibration and offset-register step, and at run level the rig self-
// check and the motion statistics. Everything is typed; record_json.cpp is the one place that turns
// it into JSON, and the outputs (record sinks) all receive this same record.
// FAIL belongs to a DUT; ERROR and ABORTED belong to the station.
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "config/recipe.hpp"
#include "rig/turntable.hpp"
#include "sensors/accelerometer.hpp"
#include "sequencer/analysis.hpp"
#include "sequencer/calibration.hpp"
#include "sequencer/checks.hpp"

namespace tr::sequencer {

enum class Outcome { pass, fail, error, aborted };
std::string to_string(Outcome o);  // "PASS" | "FAIL" | "ERROR" | "ABORTED"

// The full bias+scale fit, and per segment the |g| spread it leaves.
struct CalibratedSegment {
  config::SweepAxis axis = config::SweepAxis::Z;
  MeanStd g_norm_calibrated;
  // |g| of each stop mean after the full correction, in the order of the segment's stops
  // (DeviceAnalysis::segments): the third series of report.html's |g| plot.
  std::vector<double> g_norm_calibrated_mps2;
};
struct CalibrationRecord {
  Calibration fit;
  std::vector<CalibratedSegment> segments;  // only when fit.fitted
  PairEstimate pairs;   // bias and scale from the ± pairs, per axis
  NoiseEstimate noise;  // noise density at the stops
};

// The re-capture after writing the offset registers, at the schedule's last stop.
struct OffsetVerification {
  config::SweepAxis segment = config::SweepAxis::Z;
  double angle_deg = 0;
  Eigen::Vector3d expected_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d measured_mps2 = Eigen::Vector3d::Zero();
  double residual_mps2 = 0, tolerance_mps2 = 0;
  bool passed = false;
};
// The residual bias after the write, from antipodal table positions: per axis (m₊ + m₋)/2.
struct BiasPosition {
  config::SweepAxis segment = config::SweepAxis::Z;  // the fixture's orientation
  double angle_deg = 0;
  Eigen::Vector3d measured_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_mps2 = Eigen::Vector3d::Zero();  // standard uncertainty of each mean
  int samples = 0;
};
struct BiasVerification {
  std::vector<BiasPosition> positions;
  std::array<std::vector<double>, 3> axis_angles_deg{};  // the positions each axis uses (+g, −g; all four at 0 g)
  std::array<bool, 3> along_gravity{};  // false: the axis lies along the rotation axis (0 g at all four)
  Eigen::Vector3d residual_bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d residual_bias_u_mps2 = Eigen::Vector3d::Zero();  // measurement ⊕ the fit's bias_u
  Eigen::Vector3d tolerance_mps2 = Eigen::Vector3d::Zero();        // 2u + one register LSB
  bool passed = false;
};
struct OffsetRegisterRecord {
  bool written = false;
  std::string reason;  // why not written: the chip has no offset registers, or no fitted bias
  std::string error;   // why not written: the write or its verification failed
  std::optional<OffsetVerification> verify;  // when written
  // What was asked and what the register holds (when written): the fitted bias, and the correction
  // actually programmed after the register's rounding (a reader compares the two), m/s².
  std::string bias_source;  // "calibration" (the calibration fit, any model)
  Eigen::Vector3d bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d written_mps2 = Eigen::Vector3d::Zero();
  double lsb_mps2 = 0;
  std::optional<BiasVerification> verify_bias;  // when written
};

// Which part sat where (issue 11): the socket of the fixture and the serial the operator gave it.
struct DutIdentity {
  std::string serial;  // empty with --no-serials (a lab run: no per-DUT record)
  std::string socket_label;
  int socket_number = 0;
  // The how-many-th test of this serial: 1 + its earlier tests in the results store and in this
  // station's queue (app/retest.hpp).
  int attempt = 1;
  // false when the store could not be asked before the run: the attempt counts only the queue.
  bool attempt_confirmed = true;
};

struct DeviceRecord {
  config::DeviceSpec spec;
  DutIdentity identity;
  std::optional<uint8_t> who_am_i;  // as the probe read it (none when the chip did not answer)
  Outcome outcome = Outcome::error;
  std::string error;  // why ERROR, empty otherwise
  double odr_hz = 0, bandwidth_hz = 0, range_g = 0;
  double mps2_per_lsb = 0;  // the output's resolution at range_g (the driver's plan); 0 = unknown
  bool analysed = false;  // false when no stop was captured
  DeviceAnalysis analysis;  // the segments and their stops, eqs. 1-3
  std::vector<Check> checks;
  std::optional<CalibrationRecord> calibration;          // whole DUTs only
  std::optional<OffsetRegisterRecord> offset_registers;  // with --write-offsets
  std::optional<long long> samples_skipped;               // poll capture only
  std::optional<sensors::SelfTestResult> self_test;      // with the recipe's spec.self_test

  bool marginal() const;  // some check within 2u of its limit
};

// The fixture's measurement of the table angle at one stop (median over DUTs).
struct TableAngleError {
  config::SweepAxis segment = config::SweepAxis::Z;
  double angle_deg = 0;
  double error_deg = 0;
  size_t duts = 0;
};
struct RigCheckRecord {
  double limit_deg = 0;
  std::vector<TableAngleError> stops;
  double max_abs_error_deg = 0;
  config::SweepAxis worst_segment = config::SweepAxis::Z;  // where max_abs_error_deg was measured
  double worst_angle_deg = 0;
  bool passed = true;
  std::string detail;
};

// One move of the table to a stop.
struct MoveAtStop {
  config::SweepAxis segment = config::SweepAxis::Z;
  double angle_deg = 0;
  rig::MoveRecord move;
};
// What one axis did over the run (homing included): every STEP edge against its plan.
struct AxisMotion {
  std::vector<MoveAtStop> moves;
  long long total_edges = 0;
  rig::LatenessStats lateness;
  long long late_edges = 0;
  double max_lateness_us = 0;
  bool enabled_at_end = false;  // false: the run left the driver de-energised
};
struct MotionRecord {
  bool virtual_clock = true;
  std::string realtime;  // how the motion thread was scheduled (SCHED_FIFO or why not); empty in sim
  AxisMotion table;
  std::optional<AxisMotion> flip;
};

// The g_local every analysis of the run used, where it came from and its standard uncertainty.
struct GravityRecord {
  double value_mps2 = 0;
  config::GravitySource source = config::GravitySource::recipe;
  double u_mps2 = 0;
  std::optional<config::Site> site;  // with source somigliana
};

// What capture.csv holds, as its writer counted it (run only). report.json carries it, so a reader
// can tell that the report belongs to the capture beside it: same rows, bytes and hash.
struct CaptureFileStats {
  std::string file;      // the capture's name in the run folder
  long long rows = 0;    // data rows, the header not counted
  long long bytes = 0;   // the file's size
  uint64_t fnv1a64 = 0;  // FNV-1a 64 of the file's bytes (a check against mix-ups, not a signature)
};

// Who screened, which batch, and exactly which inputs (issue 11): the per-DUT record repeats it.
struct RunIdentity {
  std::string operator_name;  // --operator; empty when not given
  std::string lot;            // --lot; empty when not given
  std::string part_number;    // the recipe's dut.part_number; empty when it has none
  std::string recipe_sha256;  // of the recipe's canonical JSON (config/canonical_json.hpp)
  std::string rig_file;       // the rig config's path, or "<built-in>"
  std::optional<std::string> rig_sha256;  // of its canonical JSON; none for the built-in rig
};

// What became of the run's rows in the results store (issue 11; store/db_sink.hpp).
struct StoreRecord {
  std::string status;  // "written" | "queued" (db sync uploads it later) | "not stored" (a lab run)
  std::string db;      // the store's locator, its password redacted; empty when not stored
  std::string error;   // why queued, or why not stored
  long long dut_tests = 0;  // rows inserted by this run's upload
};

struct RunRecord {
  std::string recipe_name, recipe_file;
  RunIdentity identity;
  // Wall-clock UTC, whole seconds: when the run began (before anything moved) and when its record
  // was finished. Unset in records made without a screening (analyze, a station that was not built).
  std::optional<std::chrono::system_clock::time_point> started, finished;
  std::string rig_kind, station;
  std::optional<uint64_t> seed;
  GravityRecord gravity;
  Outcome outcome = Outcome::error;
  std::string error;
  double rig_s = 0, wall_s = 0;
  std::vector<DeviceRecord> devices;
  std::optional<MotionRecord> motion;       // none without a rig (analyze, a station that failed to build)
  std::optional<RigCheckRecord> rig_check;  // when at least one DUT was analysed
  std::optional<CaptureFileStats> capture;  // the run's capture.csv (none in analyze)

  // Where the outputs went (not part of the record's content).
  std::string written_to;                  // report.json, or its fallback
  std::vector<std::string> dut_records;    // the per-DUT records written, relative to the run folder
  std::vector<std::string> output_errors;  // outputs that could not be written
  std::optional<StoreRecord> store;        // set by the DB sink (tumblerig run), after report.json
};

// A record for `recipe`, before anything has run.
RunRecord new_record(const config::Recipe& recipe, std::string rig_kind, std::string station);

// PASS only if every DUT passed; any station or device error makes the run ERROR.
Outcome run_outcome(const std::vector<DeviceRecord>& devices);

}  // namespace tr::sequencer
