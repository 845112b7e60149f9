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

// Parameters p: b (0..2), s (3..5), then with cross terms K_xy (6), K_xz (7), and K_yz (8).
Eigen::Matrix3d cosines(const Eigen::VectorXd& p) {
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  if (p.size() >= 8) {
    k(0, 1) = k(1, 0) = p[6];
    k(0, 2) = k(2, 0) = p[7];
  }
  if (p.size() >= 9) k(1, 2) = k(2, 1) = p[8];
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
    if (np >= 9) e.J(i, 8) = -w[1] * w[2] * inv_n;
  }
  return e;
}

bool admissible(const Eigen::VectorXd& p) {
  if (p.segment<3>(3).minCoeff() <= 0) return false;
  // K must stay positive definite, and a cosine beyond 0.5 (60° between axes) is no accelerometer:
  // det K = 1 − K_xy² − K_xz² − K_yz² + 2·K_xy·K_xz·K_yz above 0.5.
  if (p.size() >= 9)
    return std::abs(p[6]) < 0.5 && std::abs(p[7]) < 0.5 && std::abs(p[8]) < 0.5 &&
           1 - p[6] * p[6] - p[7] * p[7] - p[8] * p[8] + 2 * p[6] * p[7] * p[8] > 0.5;
  if (p.size() >= 8) return std::abs(p[6]) < 0.5 && std::abs(p[7]) < 0.5 && p[6] * p[6] + p[7] * p[7] < 0.5;
  return true;
}

}  // namespace

namespace {
// L of G = D·K·D = L·Lᵀ, lower triangular (bias+scale: diag(s)).
Eigen::Matrix3d sensing_factor(const Calibration& c) {
  if (!config::has_cross_terms(c.model)) return c.scale_factor.asDiagonal();
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  k(0, 1) = k(1, 0) = c.cross_axis[0];
  k(0, 2) = k(2, 0) = c.cross_axis[1];
  k(1, 2) = k(2, 1) = c.cross_axis[2];  // 0 unless fitted
  const Eigen::Matrix3d gram = c.scale_factor.asDiagonal() * k * c.scale_factor.asDiagonal();
  return gram.llt().matrixL();
}
}  // namespace

Eigen::Vector3d calibrated_force(const Calibration& c, const Eigen::Vector3d& mean_mps2) {
  const Eigen::Vector3d d = mean_mps2 - c.bias_mps2;
  if (!config::has_cross_terms(c.model)) return d.cwiseQuotient(c.scale_factor);
  const Eigen::Matrix3d l = sensing_factor(c);
  return l.triangularView<Eigen::Lower>().solve(d);
}

Eigen::Vector3d modelled_mean(const Calibration& c, const Eigen::Vector3d& force_mps2) {
  return sensing_factor(c) * force_mps2 + c.bias_mps2;
}

double calibrated_g_norm(const Calibration& c, const Eigen::Vector3d& mean_mps2) {
  return calibrated_force(c, mean_mps2).norm();
}

Calibration fit_bias_scale(const std::vector<SegmentResult>& segments, double g) {
  return fit_calibration(segments, g, config::CalibrationModel::bias_scale);
}

namespace {

// The cross terms, in parameter order, and the sweep that observes each.
constexpr config::SweepAxis kTermSweep[3] = {config::SweepAxis::Z, config::SweepAxis::Y, config::SweepAxis::X};
constexpr const char* kTermName[3] = {"cross_axis_xy", "cross_axis_xz", "cross_axis_yz"};

struct Stops {
  std::vector<Eigen::Vector3d> m, um;  // stop means and their standard uncertainties
  std::array<bool, 3> plane{};         // by SweepAxis: a sweep of at least 3 stops
  std::array<bool, 3> off_axis{};      // ... with a stop between two of its axes (its cross term)
  int planes() const { return plane[0] + plane[1] + plane[2]; }
  bool observes(int term) const {
    const auto a = static_cast<size_t>(kTermSweep[term]);
    return plane[a] && off_axis[a];
  }
};

Stops gather(const std::vector<SegmentResult>& segments) {
  Stops d;
  for (const auto& seg : segments) {
    const auto a = static_cast<size_t>(seg.axis);
    for (const auto& st : seg.stops) {
      d.m.push_back(st.mean_mps2);
      d.um.push_back(mean_u_mps2(st));
      d.off_axis[a] = d.off_axis[a] || config::off_axis(st.angle_deg);
    }
    d.plane[a] = d.plane[a] || seg.stops.size() >= 3;
  }
  return d;
}

// One model's fit; `cand` gets its figures (RSS, χ²/dof) whether or not the fit counts as a
// calibration.
Calibration fit_model(const Stops& d, double g, config::CalibrationModel model, ModelCandidate& cand) {
  Calibration c;
  c.model = model;
  cand.model = model;
  const int np = config::parameter_count(model);
  const auto& m = d.m;
  const auto& um = d.um;
  c.stops = static_cast<int>(m.size());
  auto refuse = [&](std::string why) {
    c.fitted = false;
    c.reason = std::move(why);
    cand.fitted = false;
    cand.reason = c.reason;
    return c;
  };
  if (config::has_yz_term(model) && !d.plane[static_cast<size_t>(config::SweepAxis::X)])
    return refuse("the y-z cross term is not observable from a Z and a Y sweep (f_y·f_z = 0 at every stop): it needs "
                  "an X sweep");
  // One sweep plane leaves the swept-about axis' scale unobservable (it never sees gravity); the
  // cross terms each need their own plane.
  if (config::has_yz_term(model)) {
    if (d.planes() < 3) return refuse("needs a Z, a Y and an X sweep of at least 3 stops each");
  } else if (config::has_cross_terms(model)) {
    if (!d.plane[0] || !d.plane[1]) return refuse("needs a Z and a Y sweep of at least 3 stops each");
  } else if (d.planes() < 2) {
    return refuse(d.plane[2] ? "needs two of the Z, Y and X sweeps of at least 3 stops each"
                             : "needs a Z and a Y sweep of at least 3 stops each");
  }
  const size_t min_stops = np == 6 ? 8 : static_cast<size_t>(np) + 2;
  if (m.size() < min_stops) return refuse(fmt::format("needs at least {} stops", min_stops));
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
  if (!converged) return refuse("did not converge in 100 iterations");
  const Eigen::MatrixXd A = e.J.transpose() * e.J;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (!lu.isInvertible())
    return refuse(np == 6 ? "the stops do not determine all six parameters"
                          : fmt::format("the stops do not determine all {} parameters", np));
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
  cand.rss = cost;
  cand.dof = static_cast<int>(dof);
  cand.converged = true;
  if (v.minCoeff() > 0) {
    const Eigen::MatrixXd meat = e.J.transpose() * v.asDiagonal() * e.J;
    const double chi2_red = e.r.cwiseAbs2().cwiseQuotient(v).sum() / dof;
    cand.chi2_dof = chi2_red;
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
  for (int k = 0; k < np - 6; ++k) {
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
    cand.reason = c.reason;
  }
  cand.fitted = c.fitted;
  return c;
}

std::string p_text(double p) { return p < 1e-6 ? "< 1e-6" : fmt::format("= {:.2g}", p); }

}  // namespace

double f_distribution_upper_tail(double f, double d1, double d2) {
  if (!(f > 0)) return 1.0;
  // P(F > f) = I_x(d2/2, d1/2) with x = d2/(d2 + d1·f): the regularised incomplete beta function
  // from its continued fraction (modified Lentz), evaluated on the side where it converges fast.
  auto beta_cf = [](double a, double b, double x) {
    constexpr double tiny = 1e-300;
    auto guard = [](double v) { return std::abs(v) < tiny ? tiny : v; };
    double c = 1, d = 1 / guard(1 - (a + b) * x / (a + 1));
    double h = d;
    for (int m = 1; m <= 300; ++m) {
      const double m2 = 2.0 * m;
      double aa = m * (b - m) * x / ((a - 1 + m2) * (a + m2));
      d = 1 / guard(1 + aa * d);
      c = guard(1 + aa / c);
      h *= d * c;
      aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1 + m2));
      d = 1 / guard(1 + aa * d);
      c = guard(1 + aa / c);
      const double del = d * c;
      h *= del;
      if (std::abs(del - 1) < 1e-14) break;
    }
    return h;
  };
  auto ibeta = [&](double a, double b, double x) {
    if (x <= 0) return 0.0;
    if (x >= 1) return 1.0;
    const double front =
        std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
    if (x < (a + 1) / (a + b + 2)) return front * beta_cf(a, b, x) / a;
    return 1 - front * beta_cf(b, a, 1 - x) / b;
  };
  return std::clamp(ibeta(d2 / 2, d1 / 2, d2 / (d2 + d1 * f)), 0.0, 1.0);
}

Calibration fit_calibration(const std::vector<SegmentResult>& segments, double g, config::CalibrationModel model) {
  const Stops d = gather(segments);
  std::vector<std::string> unobservable;
  for (int t = 0; t < 3; ++t)
    if (!d.observes(t)) unobservable.push_back(kTermName[t]);
  // The candidates: bias+scale, and each cross-term model whose terms the schedule observes.
  std::vector<config::CalibrationModel> models{config::CalibrationModel::bias_scale};
  if (d.observes(0) && d.observes(1)) {
    models.push_back(config::CalibrationModel::bias_scale_cross);
    if (d.observes(2)) models.push_back(config::CalibrationModel::bias_scale_cross_yz);
  }
  std::vector<Calibration> fits;
  std::vector<ModelCandidate> cands;
  for (auto mdl : models) {
    ModelCandidate cand;
    fits.push_back(fit_model(d, g, mdl, cand));
    cands.push_back(std::move(cand));
  }
  // Nested F-tests, simplest first: a larger model replaces the chosen one only when its extra
  // terms take out significantly more than noise would.
  size_t chosen = 0;
  std::string why = fmt::format("{} ({} parameters) is the simplest model", config::to_string(models[0]),
                                config::parameter_count(models[0]));
  if (models.size() == 1) why += " this schedule observes";
  for (size_t k = 1; k < fits.size(); ++k) {
    const ModelCandidate &small = cands[chosen], &large = cands[k];
    if (!large.converged) continue;
    if (!small.converged) {  // nothing to compare against: take the one that fits
      why = fmt::format("{}: {} did not fit ({})", config::to_string(large.model), config::to_string(small.model),
                        small.reason);
      chosen = k;
      continue;
    }
    // Both least squares converged (a fit too poorly determined to count as a calibration still
    // has its residual: cross terms that the smaller model lacks make it just that).
    const int dp = config::parameter_count(large.model) - config::parameter_count(small.model);
    const double f = large.rss > 0 ? std::max(0.0, (small.rss - large.rss) / dp) / (large.rss / large.dof) : 0.0;
    const double pv = large.rss > 0 ? f_distribution_upper_tail(f, dp, large.dof) : 1.0;
    cands[k].f = f;
    cands[k].p_value = pv;
    if (pv < kModelChoiceAlpha) {
      why = fmt::format("{}: its {} more term{} take{} out more of the residual than noise would, over {} (F = {:.4g}, "
                        "p {} < {:g})",
                        config::to_string(large.model), dp, dp == 1 ? "" : "s", dp == 1 ? "s" : "", config::to_string(small.model),
                        f, p_text(pv), kModelChoiceAlpha);
      chosen = k;
    } else if (!small.fitted && large.fitted) {
      why = fmt::format("{}: {} is no calibration ({}), though the F-test does not need the extra terms (F = {:.3g}, "
                        "p {})",
                        config::to_string(large.model), config::to_string(small.model), small.reason, f, p_text(pv));
      chosen = k;
    } else {
      why += fmt::format("; {} takes out no more than noise would (F = {:.3g}, p {} ≥ {:g})",
                         config::to_string(large.model), f, p_text(pv), kModelChoiceAlpha);
    }
  }
  Calibration out;
  ModelChoice choice;
  choice.requested = model;
  if (model == config::CalibrationModel::automatic) {
    out = fits[chosen];
    choice.reason = why;
  } else {
    const auto it = std::find(models.begin(), models.end(), model);
    if (it != models.end()) {
      out = fits[static_cast<size_t>(it - models.begin())];
    } else {  // not observable here: the fit refuses with its reason
      ModelCandidate unused;
      out = fit_model(d, g, model, unused);
    }
    choice.reason = "requested by the recipe";
  }
  choice.candidates = std::move(cands);
  out.choice = std::move(choice);
  out.unobservable = std::move(unobservable);
  return out;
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
