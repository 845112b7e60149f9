#pragma once
// Rig self-diagnosis from the DUTs themselves: every DUT measures where gravity points, so the
// fixture as a whole measures the table's true angle at each stop. When the DUTs agree that the
// table is not where the motion said (missed steps, a slipping coupling, a loose fixture), the
// verdicts of that run are not trustworthy and the run is a station ERROR.
#include <optional>
#include <vector>

#include "sequencer/record.hpp"

namespace tr::sequencer {

// Default limit: above what a healthy table with in-spec DUTs shows once their readings are
// calibrated (step quantisation and residual fit errors, ≈ 0.1 deg at worst), and a table error
// worth stopping the line for.
inline constexpr double kDefaultMaxTableAngleErrorDeg = 1.0;

// Angle error per stop = atan2 of the calibrated mean (calibrated_force: the full fitted model) in
// the sweep plane − commanded angle, each DUT's mounting offset (its error at the segment's first
// stop, reached straight from home) removed, then the median over DUTs. A DUT that failed stuck_*
// or saturation_*, or whose fit left |g| far from flat, is left out (its axes do not show where
// gravity points). None without an analysed DUT.
std::optional<RigCheckRecord> check_table_angles(const std::vector<DeviceRecord>& devices,
                                                 double limit_deg = kDefaultMaxTableAngleErrorDeg);

}  // namespace tr::sequencer
