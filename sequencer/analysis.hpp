#pragma once
// The paper's analysis (eqs. 1-3, Tables 1-3) as pure functions over per-stop means, so a live run
// and `tumblerig analyze` of a recorded capture compute exactly the same figures.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "config/recipe.hpp"

namespace tr::sequencer {

// One stop of one DUT: the per-axis mean and spread of its samples.
struct StopResult {
  double angle_deg = 0;
  Eigen::Vector3d mean_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d std_mps2 = Eigen::Vector3d::Zero();  // sample std (n-1) of the raw samples
  int samples = 0;
  // Effective sample size of the mean: the number of independent samples that would give the mean
  // the same variance (≤ samples; the chip's filter correlates consecutive samples). 0 = not
  // estimated (treated as `samples`). See summarise_stop().
  double n_eff = 0;
  double g_norm_mps2 = 0;            // eq. 1 on the means
  double g_norm_corrected_mps2 = 0;  // eq. 3, filled by analyse_device()
  // Time from the end of the move to the start of the capture (blind settle + stillness gate); none
  // when analysed from a recorded capture.
  std::optional<double> settle_s;
  // The die temperature read from the chip's sensor right after the capture; none for a chip
  // without one, or when analysed from a recorded capture.
  std::optional<double> temperature_c;
};

struct MeanStd {
  double mean = 0;
  double std = 0;  // experimental standard deviation, n-1
};

struct SegmentResult {
  config::SweepAxis axis = config::SweepAxis::Z;
  std::vector<StopResult> stops;
  MeanStd g_norm;
  MeanStd g_norm_corrected;
};

// Where an axis offset came from (eq. 2).
struct OffsetSource {
  config::SweepAxis segment = config::SweepAxis::Z;
  double angle_deg = 0;
  bool explicit_in_recipe = false;
  // False when no stop put the axis within ~25 deg of +g (e.g. the swept-about axis of a recipe with
  // one segment): eq. 2 would give nonsense (about −g), so the offset is left at 0.
  bool determined = true;
  // The stop the automatic choice looked at (the axis's strongest reading, at segment/angle_deg
  // above): its reading, and the angle between the axis and the stop's measured gravity direction.
  double strongest_mps2 = 0;
  double off_vertical_deg = 0;
};

// An axis never lay near +g when, at its strongest stop, it is more than 25.8° from the measured
// gravity direction (direction cosine below this). The direction, not the reading: a bias or scale
// error within the datasheet moves a reading by up to ~0.12 g but the direction by < 0.3°.
inline constexpr double kOffsetMinAlignment = 0.9;

struct DeviceAnalysis {
  std::vector<SegmentResult> segments;
  Eigen::Vector3d offsets_mps2 = Eigen::Vector3d::Zero();  // a_k = a - g_local, eq. 2
  std::array<OffsetSource, 3> offset_sources{};
  // Standard uncertainty of each offset: its stop mean's, std / sqrt(n_eff).
  Eigen::Vector3d offsets_u_mps2 = Eigen::Vector3d::Zero();
};

// Why an automatic eq. 2 offset is undetermined, from what the axis saw: "strongest reading 0.310 m/s²
// at segment Z 90°, 88.2° from gravity; eq. 2 needs a stop within 25.8° of +g".
std::string undetermined_offset(const OffsetSource& s);

// Per-axis mean and n-1 std of raw samples, and the mean's effective sample size n_eff from the
// samples' lag-1 autocorrelation (pooled over the axes).
StopResult summarise_stop(double angle_deg, const std::vector<Eigen::Vector3d>& samples);

// n_eff of the mean of n samples of an AR(1) process with lag-1 correlation rho (exact for finite n).
double ar1_n_eff(double n, double rho);

// Standard uncertainty of a stop's mean per axis due to noise: std / √n_eff (std / √samples when
// n_eff was not estimated; 0 without samples).
Eigen::Vector3d mean_u_mps2(const StopResult& s);

double g_norm(const Eigen::Vector3d& a);  // eq. 1
MeanStd mean_std(const std::vector<double>& v);

// Fills offsets (eq. 2: from the stop where the axis reads the most, or the recipe's choice),
// corrected norms (eq. 3) and the segment statistics (Table 3).
// Throws std::invalid_argument when a recipe-named offset stop is missing from the data.
DeviceAnalysis analyse_device(std::vector<SegmentResult> segments, double g_local_mps2,
                              const std::array<std::optional<config::OffsetStop>, 3>& offset_stops);

}  // namespace tr::sequencer
