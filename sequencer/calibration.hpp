#pragma once
// Beyond the paper: a calibration (per-axis bias and scale factor, and with a cross-term model the
// non-orthogonality of the sensing axes) fitted to all stops of all segments, with standard
// uncertainties. Eq. 2 takes each offset from one stop and so folds any scale error into it,
// (s−1)·g; the fit separates the two because the stops span more than one plane.
//
// The chip reads m = A·f + b, A = diag(s₀)·(I + C)·M (C cross-axis terms, M mounting rotation).
// |f| = g_local at every stop says nothing about where the axes point, only about the Gram matrix
// G = A·Aᵀ of the sensing directions: m satisfies (m − b)ᵀ G⁻¹ (m − b) = g². Written
// G = D·K·D with D = diag(s), s_i the length of sensing direction i (the scale factor), and K the
// cosines between the directions (K_ii = 1, K_ij = cos ≈ C_ij + C_ji to first order):
//   bias+scale           K = I (6 parameters: b, s);
//   bias+scale+cross     K_xy, K_xz fitted, K_yz = 0 (8 parameters);
//   bias+scale+cross+yz  K_xy, K_xz, K_yz (9 parameters, as imu_tk's).
// Each sweep observes the cosine of its own plane and no other: in a Z sweep gravity lies in the
// x–y plane (K_xy), in a Y sweep in x–z (K_xz), in an X sweep in y–z (K_yz); without the X sweep
// f_y·f_z = 0 at every stop and |g| does not depend on K_yz at all. It is then not observable,
// named so in the report (Calibration::unobservable), and fixed at 0, which changes the others only
// at second order (≈ K_yz·K_xz on K_xy). The antisymmetric part of C is a rotation, as invisible to
// |g| as the mounting is.
// Least squares on r_i = √((m_i − b)ᵀ G⁻¹ (m_i − b)) − g_local (Levenberg–Marquardt). Covariance
// from the stop means' own uncertainties (std/√n_eff): A⁻¹·JᵀVJ·A⁻¹, V_i = Σ_k J(i,k)²·u(m_ik)²,
// A = JᵀJ, scaled by χ²/dof when the residuals are beyond what V explains (model error); σ²·A⁻¹
// with σ² = Σr²/(n − p) when the stops carry no spread.
//
// Model choice ("auto"): the observable models are fitted, simplest first, and a larger one is
// taken only when an F-test of the nested pair says its extra terms explain the residual:
// F = ((RSS_small − RSS_large)/Δp) / (RSS_large/dof_large) above the F(Δp, dof_large) quantile at
// kModelChoiceAlpha. An F-test, not χ²/dof against the noise model alone: a warming die or any other
// unmodelled drift leaves every model's χ²/dof above 1, and "the simplest model with χ²/dof ≈ 1"
// would then be none; F asks only whether the terms added take out more than noise would. The
// χ²/dof of each candidate is reported beside it.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sequencer/analysis.hpp"

namespace tr::sequencer {

// One model the choice looked at.
struct ModelCandidate {
  config::CalibrationModel model = config::CalibrationModel::bias_scale;
  bool fitted = false;
  bool converged = false;  // the least squares converged (rss, dof valid), fitted or poorly determined
  std::string reason;      // why not fitted
  double chi2_dof = 0;  // Σ r²/V over dof (0 when the stops carry no spread)
  int dof = 0;          // stops − parameters
  double rss = 0;       // Σ r² [m²/s⁴]
  // F-test against the model chosen before this one was looked at (none for the simplest).
  std::optional<double> f, p_value;
};

struct ModelChoice {
  config::CalibrationModel requested = config::CalibrationModel::bias_scale_cross;
  std::vector<ModelCandidate> candidates;  // the observable models, simplest first
  std::string reason;                      // why the model used is the one used
};

struct Calibration {
  config::CalibrationModel model = config::CalibrationModel::bias_scale_cross;  // the one fitted (never automatic)
  bool fitted = false;
  std::string reason;  // why not fitted (too few stops, one plane only, no convergence)
  Eigen::Vector3d bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_factor = Eigen::Vector3d::Ones();
  Eigen::Vector3d bias_u_mps2 = Eigen::Vector3d::Zero();  // standard uncertainty
  Eigen::Vector3d scale_u = Eigen::Vector3d::Zero();
  // Non-orthogonality of the sensing axes: cosine between x and y, x and z, y and z (fraction, not
  // %); zero and not fitted where the model has no such term (yz: only bias+scale+cross+yz).
  Eigen::Vector3d cross_axis = Eigen::Vector3d::Zero();
  Eigen::Vector3d cross_axis_u = Eigen::Vector3d::Zero();
  ModelChoice choice;
  // Terms the schedule cannot observe ("cross_axis_yz" without an X sweep), whatever the model.
  std::vector<std::string> unobservable;
  double residual_std_mps2 = 0;  // spread of |g| after the full correction, over all stops
  int iterations = 0;
  int stops = 0;
};

// Largest standard uncertainties a fit may have and still count as a calibration.
// A 24+24-stop schedule gives u(s) ≈ 1e-5 and u(b) ≈ 1e-4 m/s²: these leave a wide margin and
// still refuse a schedule that only spans part of the circle.
inline constexpr double kMaxScaleU = 2e-3;     // 0.2 % of scale
inline constexpr double kMaxBiasUMps2 = 0.02;  // 2 mg
inline constexpr double kMaxCrossU = 5e-3;     // 0.5 % of non-orthogonality (24+24 stops: ≈ 1e-4 %)

// Significance of the F-test that takes a larger model (see above): 1 %.
inline constexpr double kModelChoiceAlpha = 0.01;

// The fit of `model` (bias_scale_cross_yz is refused without an X sweep: not observable, see
// above); `automatic` fits the observable models and keeps the one the F-tests choose. Either way
// choice.candidates holds every observable model's fit figures.
Calibration fit_calibration(const std::vector<SegmentResult>& segments, double g_local_mps2,
                            config::CalibrationModel model);
// P(F(d1, d2) > f): the upper tail of Fisher's F distribution.
double f_distribution_upper_tail(double f, double d1, double d2);
// The six-parameter fit: fit_calibration(..., bias_scale).
Calibration fit_bias_scale(const std::vector<SegmentResult>& segments, double g_local_mps2);

// Bias and sensitivity from ± pairs, as PX4 does: each axis of a 360° sweep lies along +g at one
// stop and along −g at another, so b = (m₊ + m₋)/2 and s = (m₊ − m₋)/(2g). The stops are those where
// the axis reads the most and the least; each must point the axis within 25.8° of ±g (direction
// cosine ≥ kOffsetMinAlignment, which a bias or scale error barely moves), else the axis is not
// determined. u from the stop means' standard uncertainties (sample spread / √n).
struct PairAxis {
  bool determined = false;
  std::string reason;  // why not determined
  config::SweepAxis plus_segment = config::SweepAxis::Z, minus_segment = config::SweepAxis::Z;
  double plus_angle_deg = 0, minus_angle_deg = 0;
  double plus_mps2 = 0, minus_mps2 = 0;  // m₊, m₋
  double bias_mps2 = 0, bias_u_mps2 = 0;
  double scale_factor = 1, scale_u = 0;
};
using PairEstimate = std::array<PairAxis, 3>;

PairEstimate pair_bias_scale(const std::vector<SegmentResult>& segments, double g_local_mps2);

// Noise density per axis from the per-stop sample spread: σ at a stop is the noise behind the chip's
// low-pass, whose equivalent noise bandwidth for a first-order filter is π/2 · f₃dB, so
// ND = σ / √ENBW. The value is the RMS σ over all stops; u is the spread of the per-stop estimates
// over √stops. In µg/√Hz (1 µg = 9.80665e-6 m/s²).
struct NoiseEstimate {
  bool determined = false;
  std::string reason;
  double bandwidth_hz = 0, enbw_hz = 0;
  Eigen::Vector3d density_ug_rthz = Eigen::Vector3d::Zero();
  Eigen::Vector3d density_u_ug_rthz = Eigen::Vector3d::Zero();
  int stops = 0;
};
inline constexpr double kFirstOrderEnbwFactor = 1.5707963267948966;  // π/2

NoiseEstimate noise_density(const std::vector<SegmentResult>& segments, double bandwidth_hz);

// The one map from a raw stop mean to the calibrated specific force, every user of the calibration
// goes through it: f = L⁻¹·(m − b), L the lower Cholesky factor of G = D·K·D (bias+scale: L = diag(s),
// f = (m − b) ./ s). The frame is the one whose x is the x sensing axis and whose y lies in the plane
// of the x and y sensing axes: a rotation of the true frame, which |g| cannot see.
Eigen::Vector3d calibrated_force(const Calibration& c, const Eigen::Vector3d& mean_mps2);
// |g| of a stop mean corrected by a fitted calibration: |calibrated_force|.
double calibrated_g_norm(const Calibration& c, const Eigen::Vector3d& mean_mps2);
// The inverse map: the mean the fitted model predicts for a specific force in the calibrated frame,
// m = L·f + b (the model's curve under the measured stop means in report.html).
Eigen::Vector3d modelled_mean(const Calibration& c, const Eigen::Vector3d& force_mps2);

}  // namespace tr::sequencer
