#include "sequencer/calibration.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <spdlog/fmt/fmt.h>

namespace tr::sequencer {

namespace {

struct Eval {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
};

// Parameters p: b (0..2), s (3..5), then with cross terms K_xy (6), K_xz (7).
Eigen::Matrix3d cosines(const Eigen::VectorXd& p) {
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  if (p.size() >= 8) {
    k(0, 1) = k(1, 0) = p[6];
    k(0, 2) = k(2, 0) = p[7];
  }
  return k;
}

// r = √(uᵀK⁻¹u) − g with u = (m − b) ./ s; w = K⁻¹u, n = |r + g|:
// ∂r/∂b_k = −w_k/(n s_k), ∂r/∂s_k = −w_k u_k/(n s_k), ∂r/∂K_ij = −w_i w_j / n (K symmetric).
Eval evaluate(const std::vector<Eigen::Vector3d>& m, const Eigen::VectorXd& p, double g) {
  const auto np = p.size();
  Eval e{Eigen::VectorXd(m.size()), Eigen::MatrixXd(m.size(), np)};
  const Eigen::Matrix3d kinv = cosines(p).inverse();
  for (size_t i = 0; i < m.size(); ++i) {
    Eigen::Vector3d u;
    for (int k = 0; k < 3; ++k) u[k] = (m[i][k] - p[k]) / p[3 + k];
    const Eigen::Vector3d w = kinv * u;
    const double n = std::sqrt(std::max(0.0, u.dot(w)));
    e.r[i] = n - g;
    const double inv_n = n > 0 ? 1 / n : 0;
    for (int k = 0; k < 3; ++k) {
      e.J(i, k) = -w[k] * inv_n / p[3 + k];
      e.J(i, 3 + k) = -w[k] * u[k] * inv_n / p[3 + k];
    }
    if (np >= 8) {
      e.J(i, 6) = -w[0] * w[1] * inv_n;
      e.J(i, 7) = -w[0] * w[2] * inv_n;
    }
  }
  return e;
}

bool admissible(const Eigen::VectorXd& p) {
  if (p.segment<3>(3).minCoeff() <= 0) return false;
  // K must stay positive definite, and a cosine beyond 0.5 (60° between axes) is no accelerometer.
  if (p.size() >= 8) return std::abs(p[6]) < 0.5 && std::abs(p[7]) < 0.5 && p[6] * p[6] + p[7] * p[7] < 0.5;
  return true;
}

}  // namespace

Eigen::Vector3d calibrated_force(const Calibration& c, const Eigen::Vector3d& mean_mps2) {
  const Eigen::Vector3d d = mean_mps2 - c.bias_mps2;
  if (!config::has_cross_terms(c.model)) return d.cwiseQuotient(c.scale_factor);
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  k(0, 1) = k(1, 0) = c.cross_axis[0];
  k(0, 2) = k(2, 0) = c.cross_axis[1];
  const Eigen::Matrix3d gram = c.scale_factor.asDiagonal() * k * c.scale_factor.asDiagonal();
  const Eigen::Matrix3d l = gram.llt().matrixL();
  return l.triangularView<Eigen::Lower>().solve(d);
}

double calibrated_g_norm(const Calibration& c, const Eigen::Vector3d& mean_mps2) {
  return calibrated_force(c, mean_mps2).norm();
}

Calibration fit_bias_scale(const std::vector<SegmentResult>& segments, double g) {
  return fit_calibration(segments, g, config::CalibrationModel::bias_scale);
}

Calibration fit_calibration(const std::vector<SegmentResult>& segments, double g, config::CalibrationModel model) {
  Calibration c;
  c.model = model;
  const int np = config::parameter_count(model);
  std::vector<Eigen::Vector3d> m, um;  // stop means and their standard uncertainties
  bool z = false, y = false;
  for (const auto& seg : segments) {
    for (const auto& st : seg.stops) {
      m.push_back(st.mean_mps2);
      um.push_back(mean_u_mps2(st));
    }
    (seg.axis == config::SweepAxis::Z ? z : y) |= seg.stops.size() >= 3;
  }
  c.stops = static_cast<int>(m.size());
  if (model == config::CalibrationModel::bias_scale_cross_yz) {
    c.reason = "the y-z cross term is not observable from a Z and a Y sweep (f_y·f_z = 0 at every stop)";
    return c;
  }
  // One sweep plane leaves the swept-about axis' scale unobservable (it never sees gravity).
  if (!z || !y) {
    c.reason = "needs a Z and a Y sweep of at least 3 stops each";
    return c;
  }
  const size_t min_stops = np == 6 ? 8 : static_cast<size_t>(np) + 2;
  if (m.size() < min_stops) {
    c.reason = fmt::format("needs at least {} stops", min_stops);
    return c;
  }
  Eigen::VectorXd p = Eigen::VectorXd::Zero(np);
  p.segment<3>(3).setOnes();
  double lambda = 1e-3;
  Eval e = evaluate(m, p, g);
  double cost = e.r.squaredNorm();
  bool converged = false;
  for (c.iterations = 0; c.iterations < 100; ++c.iterations) {
    const Eigen::MatrixXd A = e.J.transpose() * e.J;
    const Eigen::VectorXd grad = e.J.transpose() * e.r;
    Eigen::MatrixXd damped = A;
    damped.diagonal() += lambda * A.diagonal().cwiseMax(1e-12);
    const Eigen::VectorXd step = damped.ldlt().solve(-grad);
    const Eigen::VectorXd trial = p + step;
    if (!admissible(trial)) {
      lambda *= 10;
      if (lambda > 1e12) break;
      continue;
    }
    const Eval et = evaluate(m, trial, g);
    const double ct = et.r.squaredNorm();
    if (ct < cost) {
      p = trial;
      e = et;
      converged = cost - ct < 1e-14 * (1 + cost) && step.norm() < 1e-10;
      cost = ct;
      lambda = std::max(lambda / 10, 1e-12);
      if (converged) break;
    } else {
      lambda *= 10;
      if (lambda > 1e12) {  // no step improves: at the minimum to machine precision
        converged = true;
        break;
      }
    }
  }
  if (!converged) {
    c.reason = "did not converge in 100 iterations";
    return c;
  }
  const Eigen::MatrixXd A = e.J.transpose() * e.J;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (!lu.isInvertible()) {
    c.reason = np == 6 ? "the stops do not determine all six parameters"
                       : fmt::format("the stops do not determine all {} parameters", np);
    return c;
  }
  const double dof = static_cast<double>(m.size()) - np;
  const double sigma2 = cost / dof;
  // The covariance from the stop means' own uncertainties: residual i moves by −J(i,k) per unit of
  // stop mean k, so Var(r_i) = Σ_k J(i,k)²·u(m_ik)² and, for the unweighted least squares,
  // cov = A⁻¹ JᵀVJ A⁻¹ (the sandwich; A = JᵀJ). σ²A⁻¹ of the residuals would be as good only with
  // 42 residuals' worth of scatter in σ² (±22 %) and no structure in them. When the model does
  // not explain the data (χ²/dof of the residuals against V beyond 1 + 3√(2/dof), its 3σ point),
  // what is left over is model error, not noise, and the noise covariance is scaled by χ²/dof (the
  // Birge ratio), which then equals σ²A⁻¹ for uniform V. Without stop uncertainties (no spread
  // recorded): σ²A⁻¹ as before.
  const Eigen::MatrixXd ainv = lu.inverse();
  Eigen::VectorXd v(m.size());
  for (size_t i = 0; i < m.size(); ++i) {
    v[i] = 0;
    for (int k = 0; k < 3; ++k) v[i] += e.J(i, k) * e.J(i, k) * um[i][k] * um[i][k];
  }
  Eigen::MatrixXd cov = sigma2 * ainv;
  if (v.minCoeff() > 0) {
    const Eigen::MatrixXd meat = e.J.transpose() * v.asDiagonal() * e.J;
    const double chi2_red = e.r.cwiseAbs2().cwiseQuotient(v).sum() / dof;
    cov = ainv * meat * ainv;
    if (chi2_red > 1 + 3 * std::sqrt(2 / dof)) cov *= chi2_red;
  }
  c.fitted = true;
  c.bias_mps2 = p.head<3>();
  c.scale_factor = p.segment<3>(3);
  for (int k = 0; k < 3; ++k) {
    c.bias_u_mps2[k] = std::sqrt(std::max(0.0, cov(k, k)));
    c.scale_u[k] = std::sqrt(std::max(0.0, cov(3 + k, 3 + k)));
  }
  if (np >= 8)
    for (int k = 0; k < 2; ++k) {
      c.cross_axis[k] = p[6 + k];
      c.cross_axis_u[k] = std::sqrt(std::max(0.0, cov(6 + k, 6 + k)));
    }
  c.residual_std_mps2 = std::sqrt(sigma2);
  // A fit whose parameters the stops barely pin down is no calibration: say so rather than
  // report figures (and let the rig check lean on them).
  if (c.scale_u.maxCoeff() > kMaxScaleU || c.bias_u_mps2.maxCoeff() > kMaxBiasUMps2 ||
      c.cross_axis_u.maxCoeff() > kMaxCrossU) {
    c.fitted = false;
    c.reason = np == 6 ? fmt::format("poorly determined by these stops (u(s) up to {:.3g}, u(b) up to {:.3g} m/s^2)",
                                     c.scale_u.maxCoeff(), c.bias_u_mps2.maxCoeff())
                       : fmt::format("poorly determined by these stops (u(s) up to {:.3g}, u(b) up to {:.3g} m/s^2, "
                                     "u(cross) up to {:.3g} %)",
                                     c.scale_u.maxCoeff(), c.bias_u_mps2.maxCoeff(), 100 * c.cross_axis_u.maxCoeff());
  }
  return c;
}

PairEstimate pair_bias_scale(const std::vector<SegmentResult>& segments, double g) {
  PairEstimate out;
  for (int k = 0; k < 3; ++k) {
    PairAxis& a = out[k];
    const StopResult *plus = nullptr, *minus = nullptr;
    for (const auto& seg : segments)
      for (const auto& st : seg.stops) {
        if (!plus || st.mean_mps2[k] > plus->mean_mps2[k]) {
          plus = &st;
          a.plus_segment = seg.axis;
          a.plus_angle_deg = st.angle_deg;
        }
        if (!minus || st.mean_mps2[k] < minus->mean_mps2[k]) {
          minus = &st;
          a.minus_segment = seg.axis;
          a.minus_angle_deg = st.angle_deg;
        }
      }
    if (!plus) {
      a.reason = "no stops";
      continue;
    }
    a.plus_mps2 = plus->mean_mps2[k];
    a.minus_mps2 = minus->mean_mps2[k];
    auto cosine = [k](const StopResult& st) { const double n = st.mean_mps2.norm(); return n > 0 ? st.mean_mps2[k] / n : 0.0; };
    const double c_plus = cosine(*plus), c_minus = -cosine(*minus);
    if (c_plus < kOffsetMinAlignment || c_minus < kOffsetMinAlignment) {
      a.reason = fmt::format("no stop put the axis along {}g: closest {:.1f}° (segment {}, {:g}°)",
                             c_plus < c_minus ? "+" : "−",
                             std::acos(std::clamp(std::min(c_plus, c_minus), -1.0, 1.0)) * 180 / M_PI,
                             config::to_char(c_plus < c_minus ? a.plus_segment : a.minus_segment),
                             c_plus < c_minus ? a.plus_angle_deg : a.minus_angle_deg);
      continue;
    }
    auto u_mean = [k](const StopResult& st) { return mean_u_mps2(st)[k]; };
    const double up = u_mean(*plus), um = u_mean(*minus);
    a.determined = true;
    a.bias_mps2 = (a.plus_mps2 + a.minus_mps2) / 2;
    a.bias_u_mps2 = std::hypot(up, um) / 2;
    a.scale_factor = (a.plus_mps2 - a.minus_mps2) / (2 * g);
    a.scale_u = std::hypot(up, um) / (2 * g);
  }
  return out;
}

NoiseEstimate noise_density(const std::vector<SegmentResult>& segments, double bandwidth_hz) {
  NoiseEstimate n;
  n.bandwidth_hz = bandwidth_hz;
  n.enbw_hz = kFirstOrderEnbwFactor * bandwidth_hz;
  if (!(bandwidth_hz > 0)) {
    n.reason = "the chip's filter bandwidth is not known";
    return n;
  }
  constexpr double kUg = 9.80665e-6;  // m/s² per µg
  const double root_enbw = std::sqrt(n.enbw_hz);
  std::vector<Eigen::Vector3d> per_stop;
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  // Correlated samples spread less about their own mean than about the true one:
  // E[Σ(x − x̄)²] = n·σ²·(1 − 1/n_eff), so σ² = s²·(n − 1)/(n − n/n_eff) (1 for white noise; at
  // 5 Hz and 100 Hz, n_eff ≈ 78 of 500, s alone reads 0.55 % low, 0.7 u of the density).
  // The u stays the empirical spread of the per-stop figures over √stops: a correlated stop's
  // s is noisier, and that spread measures it as it is.
  for (const auto& seg : segments)
    for (const auto& st : seg.stops)
      if (st.samples > 1) {
        const double n = st.samples, ne = st.n_eff > 1 ? st.n_eff : n;
        const double f = std::sqrt((n - 1) / (n - n / ne));
        per_stop.push_back(f * st.std_mps2 / (kUg * root_enbw));
        var += f * f * st.std_mps2.cwiseAbs2();
      }
  n.stops = static_cast<int>(per_stop.size());
  if (per_stop.size() < 2) {
    n.reason = "needs at least 2 stops of at least 2 samples";
    return n;
  }
  n.determined = true;
  n.density_ug_rthz = (var / double(per_stop.size())).cwiseSqrt() / (kUg * root_enbw);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), ss = Eigen::Vector3d::Zero();
  for (const auto& d : per_stop) mean += d;
  mean /= double(per_stop.size());
  for (const auto& d : per_stop) ss += (d - mean).cwiseAbs2();
  n.density_u_ug_rthz = (ss / double(per_stop.size() - 1)).cwiseSqrt() / std::sqrt(double(per_stop.size()));
  return n;
}

}  // namespace tr::sequencer
