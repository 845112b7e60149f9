#include "sequencer/calibration.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <spdlog/fmt/fmt.h>

namespace tr::sequencer {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

struct Eval {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
};

Eval evaluate(const std::vector<Eigen::Vector3d>& m, const Vec6& p, double g) {
  Eval e{Eigen::VectorXd(m.size()), Eigen::MatrixXd(m.size(), 6)};
  for (size_t i = 0; i < m.size(); ++i) {
    Eigen::Vector3d u;
    for (int k = 0; k < 3; ++k) u[k] = (m[i][k] - p[k]) / p[3 + k];
    const double n = u.norm();
    e.r[i] = n - g;
    for (int k = 0; k < 3; ++k) {
      const double d = n > 0 ? u[k] / n : 0;       // d|u|/du_k
      e.J(i, k) = -d / p[3 + k];                   // du_k/db_k = -1/s_k
      e.J(i, 3 + k) = -d * u[k] / p[3 + k];        // du_k/ds_k = -u_k/s_k
    }
  }
  return e;
}

}  // namespace

double calibrated_g_norm(const Calibration& c, const Eigen::Vector3d& mean_mps2) {
  return ((mean_mps2 - c.bias_mps2).cwiseQuotient(c.scale_factor)).norm();
}

Calibration fit_bias_scale(const std::vector<SegmentResult>& segments, double g) {
  Calibration c;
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
  // One sweep plane leaves the swept-about axis' scale unobservable (it never sees gravity).
  if (!z || !y) {
    c.reason = "needs a Z and a Y sweep of at least 3 stops each";
    return c;
  }
  if (m.size() < 8) {
    c.reason = "needs at least 8 stops";
    return c;
  }
  Vec6 p;
  p << 0, 0, 0, 1, 1, 1;
  double lambda = 1e-3;
  Eval e = evaluate(m, p, g);
  double cost = e.r.squaredNorm();
  bool converged = false;
  for (c.iterations = 0; c.iterations < 100; ++c.iterations) {
    const Mat6 A = e.J.transpose() * e.J;
    const Vec6 grad = e.J.transpose() * e.r;
    Mat6 damped = A;
    damped.diagonal() += lambda * A.diagonal().cwiseMax(1e-12);
    const Vec6 step = damped.ldlt().solve(-grad);
    const Vec6 trial = p + step;
    if (trial.tail<3>().minCoeff() <= 0) {
      lambda *= 10;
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
  const Mat6 A = e.J.transpose() * e.J;
  Eigen::FullPivLU<Mat6> lu(A);
  if (!lu.isInvertible()) {
    c.reason = "the stops do not determine all six parameters";
    return c;
  }
  const double dof = static_cast<double>(m.size()) - 6.0;
  const double sigma2 = cost / dof;
  // The covariance from the stop means' own uncertainties: residual i moves by −J(i,k) per unit of
  // stop mean k, so Var(r_i) = Σ_k J(i,k)²·u(m_ik)² and, for the unweighted least squares,
  // cov = A⁻¹ JᵀVJ A⁻¹ (the sandwich; A = JᵀJ). σ²A⁻¹ of the residuals would be as good only with
  // 42 residuals' worth of scatter in σ² (±22 %) and no structure in them. When the model does
  // not explain the data (χ²/dof of the residuals against V beyond 1 + 3√(2/dof), its 3σ point),
  // what is left over is model error, not noise, and the noise covariance is scaled by χ²/dof (the
  // Birge ratio), which then equals σ²A⁻¹ for uniform V. Without stop uncertainties (no spread
  // recorded): σ²A⁻¹ as before.
  const Mat6 ainv = lu.inverse();
  Eigen::VectorXd v(m.size());
  for (size_t i = 0; i < m.size(); ++i) {
    v[i] = 0;
    for (int k = 0; k < 3; ++k) v[i] += e.J(i, k) * e.J(i, k) * um[i][k] * um[i][k];
  }
  Mat6 cov = sigma2 * ainv;
  if (v.minCoeff() > 0) {
    const Mat6 meat = e.J.transpose() * v.asDiagonal() * e.J;
    const double chi2_red = e.r.cwiseAbs2().cwiseQuotient(v).sum() / dof;
    cov = ainv * meat * ainv;
    if (chi2_red > 1 + 3 * std::sqrt(2 / dof)) cov *= chi2_red;
  }
  c.fitted = true;
  c.bias_mps2 = p.head<3>();
  c.scale_factor = p.tail<3>();
  for (int k = 0; k < 3; ++k) {
    c.bias_u_mps2[k] = std::sqrt(std::max(0.0, cov(k, k)));
    c.scale_u[k] = std::sqrt(std::max(0.0, cov(3 + k, 3 + k)));
  }
  c.residual_std_mps2 = std::sqrt(sigma2);
  // A fit whose parameters the stops barely pin down is no calibration: say so rather than
  // report figures (and let the rig check lean on them).
  if (c.scale_u.maxCoeff() > kMaxScaleU || c.bias_u_mps2.maxCoeff() > kMaxBiasUMps2) {
    c.fitted = false;
    c.reason = fmt::format("poorly determined by these stops (u(s) up to {:.3g}, u(b) up to {:.3g} m/s^2)",
                           c.scale_u.maxCoeff(), c.bias_u_mps2.maxCoeff());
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
