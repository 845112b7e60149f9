#pragma once
// Beyond the paper: a calibration (per-axis bias and scale factor, and with the default model the
// non-orthogonality of the x–y and x–z sensing axes) fitted to all stops of all segments, with
// standard uncertainties. Eq. 2 takes each offset from one stop and so folds any scale error into
// it, (s−1)·g; the fit separates the two because the stops span both planes.
//
// The chip reads m = A·f + b, A = diag(s₀)·(I + C)·M (C cross-axis terms, M mounting rotation).
// |f| = g_local at every stop says nothing about where the axes point, only about the Gram matrix
// G = A·Aᵀ of the sensing directions: m satisfies (m − b)ᵀ G⁻¹ (m − b) = g². Written
// G = D·K·D with D = diag(s), s_i the length of sensing direction i (the scale factor), and K the
// cosines between the directions (K_ii = 1, K_ij = cos ≈ C_ij + C_ji to first order):
//   bias+scale        K = I (6 parameters: b, s);
//   bias+scale+cross  K_xy, K_xz fitted, K_yz = 0 (8 parameters). In a Z sweep gravity lies in the
//                     x–y plane and in a Y sweep in the x–z plane, so f_y·f_z = 0 at every stop and
//                     |g| does not depend on K_yz at all: it is not observable, and fixing it at 0
//                     changes the others only at second order. The antisymmetric part of C is a
//                     rotation, as invisible to |g| as the mounting is.
// Least squares on r_i = √((m_i − b)ᵀ G⁻¹ (m_i − b)) − g_local (Levenberg–Marquardt). Covariance
// from the stop means' own uncertainties (std/√n_eff): A⁻¹·JᵀVJ·A⁻¹, V_i = Σ_k J(i,k)²·u(m_ik)²,
// A = JᵀJ, scaled by χ²/dof when the residuals are beyond what V explains (model error); σ²·A⁻¹
// with σ² = Σr²/(n − p) when the stops carry no spread.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sequencer/analysis.hpp"

namespace tr::sequencer {

struct Calibration {
  config::CalibrationModel model = config::CalibrationModel::bias_scale_cross;
  bool fitted = false;
  std::string reason;  // why not fitted (too few stops, one plane only, no convergence)
  Eigen::Vector3d bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_factor = Eigen::Vector3d::Ones();
  Eigen::Vector3d bias_u_mps2 = Eigen::Vector3d::Zero();  // standard uncertainty
  Eigen::Vector3d scale_u = Eigen::Vector3d::Zero();
  // Non-orthogonality of the sensing axes: cosine between x and y, x and z (fraction, not %);
  // zero and not fitted in the bias+scale model.
  Eigen::Vector2d cross_axis = Eigen::Vector2d::Zero();
  Eigen::Vector2d cross_axis_u = Eigen::Vector2d::Zero();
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

// The fit of `model` (bias_scale_cross_yz is refused: not observable, see above).
Calibration fit_calibration(const std::vector<SegmentResult>& segments, double g_local_mps2,
                            config::CalibrationModel model);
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

}  // namespace tr::sequencer
