#include "sequencer/checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include <spdlog/fmt/fmt.h>

#include "sensors/datasheet_spec.hpp"

namespace tr::sequencer {

namespace {

constexpr double kMg = 9.80665e-3;  // m/s² per mg

Check at_most(std::string name, std::string segment, double value, double limit, double u) {
  Check c;
  c.name = std::move(name);
  c.segment = std::move(segment);
  c.value = value;
  c.limit = limit;
  // NaN never passes: a measurement that could not be made is not a good one.
  c.passed = std::isfinite(value) && value <= limit;
  c.u = std::isfinite(u) ? u : 0.0;
  c.marginal = std::isfinite(value) && std::abs(value - limit) <= 2 * c.u;
  return c;
}

Check within(std::string name, double value, double lo, double hi, double u, std::string units) {
  Check c;
  c.name = std::move(name);
  c.value = value;
  c.range = std::array<double, 2>{lo, hi};
  c.limit = hi;
  c.units = std::move(units);
  c.comparison = "in";
  c.passed = std::isfinite(value) && value >= lo && value <= hi;
  c.u = std::isfinite(u) ? u : 0.0;
  c.marginal = std::isfinite(value) && std::min(std::abs(value - lo), std::abs(value - hi)) <= 2 * c.u;
  return c;
}

std::string signed_num(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", std::abs(v), decimals);
  return (v < 0 ? "−" : v > 0 ? "+" : "") + s;
}

// The stop of a segment at an angle (the eq. 2 offset's source), or null.
const StopResult* stop_at(const DeviceAnalysis& a, config::SweepAxis axis, double angle_deg) {
  for (const auto& seg : a.segments)
    if (seg.axis == axis)
      for (const auto& st : seg.stops)
        if (std::abs(st.angle_deg - angle_deg) < 1e-6) return &st;
  return nullptr;
}

// Standard uncertainty, due to the measurement noise, of a statistic of one segment's |g| values
// (|m_i| raw, |m_i − o| corrected by the eq. 2 offsets o), whose gradient with respect to each
// stop's |g| is w_i. First-order propagation of the stop means' covariance (independent stops,
// independent axes, u(m_ik) = std/√n_eff): ∂|g|_i/∂m_i = e_i (the unit vector of m_i − o), and for
// the corrected values the offsets move too: o_k is stop j(k)'s mean on axis k minus g, so stop
// j(k) (in this segment or the other) also gets −Σ_i w_i·e_ik on axis k. The deterministic
// structure of |g| over the angle carries no noise and contributes nothing, which s/√(2(n−1)) got
// wrong (it treats that structure as noise: 17–31× too big).
double u_of_norm_statistic(const DeviceAnalysis& a, const SegmentResult& seg, bool corrected,
                           const std::vector<double>& w) {
  std::vector<std::pair<const StopResult*, Eigen::Vector3d>> grad;
  Eigen::Vector3d g_offset = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < seg.stops.size(); ++i) {
    const auto& st = seg.stops[i];
    const Eigen::Vector3d v = corrected ? Eigen::Vector3d(st.mean_mps2 - a.offsets_mps2) : st.mean_mps2;
    const double n = v.norm();
    if (!(n > 0)) continue;
    grad.emplace_back(&st, w[i] * v / n);
    g_offset -= w[i] * v / n;
  }
  if (corrected)
    for (int k = 0; k < 3; ++k) {
      const auto& src = a.offset_sources[k];
      if (!src.determined) continue;
      const StopResult* st = stop_at(a, src.segment, src.angle_deg);
      if (!st) continue;
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      g[k] = g_offset[k];
      grad.emplace_back(st, g);
    }
  // Merge the gradients per stop (an offset's stop can also be one of the segment's).
  double var = 0;
  for (size_t i = 0; i < grad.size(); ++i) {
    if (!grad[i].first) continue;
    Eigen::Vector3d g = grad[i].second;
    for (size_t j = i + 1; j < grad.size(); ++j)
      if (grad[j].first == grad[i].first) {
        g += grad[j].second;
        grad[j].first = nullptr;
      }
    var += g.cwiseProduct(mean_u_mps2(*grad[i].first)).squaredNorm();
  }
  return std::sqrt(var);
}

// d std / d x_i = (x_i − mean) / ((n − 1)·std).
std::vector<double> std_gradient(const std::vector<double>& x, const MeanStd& ms) {
  std::vector<double> w(x.size(), 0.0);
  if (x.size() < 2 || !(ms.std > 0)) return w;
  for (size_t i = 0; i < x.size(); ++i) w[i] = (x[i] - ms.mean) / (double(x.size() - 1) * ms.std);
  return w;
}

}  // namespace

std::vector<Check> judge(const DeviceAnalysis& a, const config::Limits& limits, double g_local_mps2) {
  std::vector<Check> out;
  auto said = [](Check c, const std::string& what) {
    c.message = std::isfinite(c.value) ? fmt::format("{} = {:.4f} m/s², limit ≤ {:g} m/s²", what, c.value, c.limit)
                                       : fmt::format("{} not determined (too few stops), limit ≤ {:g} m/s²", what, c.limit);
    return c;
  };
  for (const auto& seg : a.segments) {
    const std::string s(1, config::to_char(seg.axis));
    const size_t n = seg.stops.size();
    std::vector<double> raw, cor;
    for (const auto& st : seg.stops) {
      raw.push_back(st.g_norm_mps2);
      cor.push_back(st.g_norm_corrected_mps2);
    }
    out.push_back(said(at_most("g_norm_std", s, seg.g_norm.std, limits.g_norm_std_max_mps2,
                               u_of_norm_statistic(a, seg, false, std_gradient(raw, seg.g_norm))),
                       "g_norm_std[" + s + "] (|g| std over the stops, eq. 1)"));
    out.push_back(said(at_most("g_norm_corrected_std", s, seg.g_norm_corrected.std, limits.g_norm_corrected_std_max_mps2,
                               u_of_norm_statistic(a, seg, true, std_gradient(cor, seg.g_norm_corrected))),
                       "g_norm_corrected_std[" + s + "] (after the eq. 2 offsets, eq. 3)"));
    if (limits.g_norm_corrected_mean_tol_mps2)
      out.push_back(said(at_most("g_norm_corrected_mean_error", s, std::abs(seg.g_norm_corrected.mean - g_local_mps2),
                                 *limits.g_norm_corrected_mean_tol_mps2,
                                 n > 0 ? u_of_norm_statistic(a, seg, true, std::vector<double>(n, 1.0 / double(n))) : 0.0),
                         "g_norm_corrected_mean_error[" + s + "]"));
  }
  if (limits.offset_abs_max_mps2)
    for (int k = 0; k < 3; ++k) {
      const auto& src = a.offset_sources[k];
      // An offset the schedule could not measure is not a small one.
      Check c = at_most(std::string("offset_abs_") + "xyz"[k], "all",
                        src.determined ? std::abs(a.offsets_mps2[k]) : std::numeric_limits<double>::quiet_NaN(),
                        *limits.offset_abs_max_mps2, a.offsets_u_mps2[k]);
      c.message = src.determined
                      ? fmt::format("offset_{} = {} m/s² (eq. 2, segment {} {:g}°), limit |offset| ≤ {:g} m/s²", "xyz"[k],
                                    signed_num(a.offsets_mps2[k], 3), config::to_char(src.segment), src.angle_deg,
                                    c.limit)
                      : fmt::format("offset_{} undetermined: {}", "xyz"[k], undetermined_offset(src));
      out.push_back(std::move(c));
    }
  return out;
}

std::vector<Check> judge_parameters(const ParameterEstimates& e, config::ChipModel model, const config::SpecConfig& spec,
                                    bool bias_scale) {
  const sensors::EffectiveSpec es = sensors::effective_spec(model, spec);
  const bool pairs = spec.method == config::ParameterMethod::pairs;
  const char* method = pairs ? "pairs" : "fit";
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Check> out;
  for (int k = 0; k < 3 && bias_scale; ++k) {
    const std::string ax(1, "xyz"[k]);
    double b = nan, ub = 0, s = nan, us = 0;
    std::string why;
    if (pairs) {
      if (!e.pairs) why = "no pair estimate";
      else if (!(*e.pairs)[k].determined) why = (*e.pairs)[k].reason;
      else {
        b = (*e.pairs)[k].bias_mps2, ub = (*e.pairs)[k].bias_u_mps2;
        s = (*e.pairs)[k].scale_factor, us = (*e.pairs)[k].scale_u;
      }
    } else {
      if (!e.fit) why = "no calibration";
      else if (!e.fit->fitted) why = e.fit->reason;
      else {
        b = e.fit->bias_mps2[k], ub = e.fit->bias_u_mps2[k];
        s = e.fit->scale_factor[k], us = e.fit->scale_u[k];
      }
    }
    const double tol_b = es.bias_tol_mg[k] * kMg;
    Check cb = within("bias_" + ax, b, -tol_b, tol_b, ub, "m/s^2");
    cb.message = std::isfinite(b) ? fmt::format("bias_{} = {} m/s² ({} mg), limit ±{:g} mg ({})", ax, signed_num(b, 3),
                                                signed_num(b / kMg, 0), es.bias_tol_mg[k], method)
                                  : fmt::format("bias_{} not determined ({}): {}", ax, method, why);
    out.push_back(std::move(cb));
    const double tol_s = es.sensitivity_tol_pct[k] / 100;
    Check cs = within("sensitivity_" + ax, s, 1 - tol_s, 1 + tol_s, us, "1");
    cs.message = std::isfinite(s) ? fmt::format("sensitivity_{} = {:.4f} ({} %), limit ±{:g} % ({})", ax, s,
                                                signed_num((s - 1) * 100, 2), es.sensitivity_tol_pct[k], method)
                                  : fmt::format("sensitivity_{} not determined ({}): {}", ax, method, why);
    out.push_back(std::move(cs));
  }
  // The sensing axes' non-orthogonality, from the fit whatever the method (the pairs cannot see it):
  // x–y and x–z with a cross-term model, y–z only with the nine-parameter one (an X sweep observes
  // it; without one it is named unobservable in the report, and not judged).
  const bool cross = e.fit && config::has_cross_terms(e.fit->model);
  const int terms = cross && config::has_yz_term(e.fit->model) ? 3 : 2;
  for (int k = 0; k < terms && bias_scale && cross; ++k) {
    static const char* const kPair[3] = {"xy", "xz", "yz"};
    const std::string name = std::string("cross_axis_") + kPair[k];
    const double v = e.fit->fitted ? 100 * e.fit->cross_axis[k] : nan;
    const double tol = es.cross_axis_tol_pct;
    Check c = within(name, v, -tol, tol, e.fit->fitted ? 100 * e.fit->cross_axis_u[k] : 0.0, "%");
    c.message = std::isfinite(v) ? fmt::format("{} = {} % (cosine between the {} and {} sensing axes), limit ±{:g} % (fit)",
                                               name, signed_num(v, 2), kPair[k][0], kPair[k][1], tol)
                                 : fmt::format("{} not determined (fit): {}", name, e.fit->reason);
    out.push_back(std::move(c));
  }
  for (int k = 0; k < 3; ++k) {
    const std::string ax(1, "xyz"[k]);
    const bool ok = e.noise && e.noise->determined;
    const double v = ok ? e.noise->density_ug_rthz[k] : nan;
    const double lim = spec.noise_k * es.noise_density_ug_rthz[k];
    Check c = at_most("noise_density_" + ax, "", v, lim, ok ? e.noise->density_u_ug_rthz[k] : 0.0);
    c.units = "ug/sqrt(Hz)";
    c.message = ok ? fmt::format("noise_density_{} = {:.0f} µg/√Hz (σ / √(π/2 · {:g} Hz)), limit {:g} µg/√Hz ({:g} × {:g})", ax, v,
                                 e.noise->bandwidth_hz, lim, spec.noise_k, es.noise_density_ug_rthz[k])
                   : fmt::format("noise_density_{} not determined: {}", ax, e.noise ? e.noise->reason : "no estimate");
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<Check> judge_self_test(const sensors::SelfTestResult& st, config::ChipModel model) {
  std::vector<Check> out;
  if (!st.supported) return out;
  const bool magnitude = model == config::ChipModel::lsm9ds1;  // ST limits |on − off|
  const auto& ds = sensors::datasheet_spec(model);
  for (int k = 0; k < 3; ++k) {
    const double v = magnitude ? std::abs(st.response_mps2[k]) : st.response_mps2[k];
    Check c = within(std::string("self_test_") + "xyz"[k], v, st.low_mps2[k], st.high_mps2[k], 0.0, "m/s^2");
    // A clipped output (the driver's own verdict fails it too) measures the register's full scale,
    // not the response, whatever window it lands in.
    if (st.saturated[k]) c.passed = c.marginal = false;
    c.message = fmt::format("self_test_{} response {}{:.3f} m/s² ({:.0f} mg){}, window [{:.3f}, {:.3f}] m/s² ({} {:g}..{:g})",
                            "xyz"[k], magnitude ? "|on − off| = " : "on − off = ", v, v / kMg,
                            st.saturated[k] ? " with the output saturated (no measurement)" : "", st.low_mps2[k],
                            st.high_mps2[k], ds.self_test.units, ds.self_test.lo, ds.self_test.hi);
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

// The direction of gravity in the sensor frame the schedule puts a stop at (sim/sweep_geometry.hpp
// and README "default mount"): Z sweep g·(cos θ, sin θ, 0), Y sweep g·(cos θ, 0, sin θ), X sweep
// g·(0, cos θ, sin θ) (config::sweep_plane).
Eigen::Vector3d nominal_gravity(config::SweepAxis seg, double angle_deg) {
  const double t = angle_deg * M_PI / 180.0;
  const config::SweepPlane p = config::sweep_plane(seg);
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  e[p.first] = std::cos(t);
  e[p.second] = std::sin(t);
  return e;
}

struct StopRef {
  config::SweepAxis segment;
  const StopResult* stop;
};

std::string where(const StopRef& s) { return fmt::format("{} {:g}°", config::to_char(s.segment), s.stop->angle_deg); }

// "Z 45°, Z 60°, … (14 stops)": at most `shown` named, then the count.
std::string list_stops(const std::vector<StopRef>& stops, size_t shown = 6) {
  std::string out;
  for (size_t i = 0; i < stops.size() && i < shown; ++i) out += (i ? ", " : "") + where(stops[i]);
  if (stops.size() > shown) out += fmt::format(", … ({} stops)", stops.size());
  return out;
}

// Fewer samples than this at a stop and a constant reading could be chance: with the smallest noise
// of a healthy part on any configured range (≈ 1.7 LSB: MPU-9250 at ±16 g behind its 5 Hz filter)
// n samples all round to one value with probability below 0.25^(n−1), 1e-11 at n = 20.
constexpr int kFlatMinSamples = 20;

}  // namespace

std::vector<Check> judge_defects(const DeviceAnalysis& a, double g, double mps2_per_lsb) {
  std::vector<StopRef> stops;
  for (const auto& seg : a.segments)
    for (const auto& st : seg.stops) stops.push_back({seg.axis, &st});
  std::vector<Check> out;
  if (stops.empty()) return out;
  for (int k = 0; k < 3; ++k) {
    const char ax = "xyz"[k];
    // stuck_<axis>. A healthy axis's stop means follow s·g·(nominal component) + b: their span is
    // s times the geometry's (the bias cancels; misalignment within the datasheet changes it by
    // < 0.1 %), so in-spec parts give 0.97..1.03 and a 4 % sensitivity error 0.96 (for
    // sensitivity_* to fail). A stuck axis reads one constant: 0. An axis that clips at ±L spans
    // at most 2L: below 0.5 g it no longer follows gravity over half its range and fails here too.
    // The limit 0.5 lies 0.47 from either case, thousands of u away (u ≈ 1e-4 on 500 samples).
    const StopRef *lo = &stops[0], *hi = &stops[0];
    double e_lo = nominal_gravity(stops[0].segment, stops[0].stop->angle_deg)[k], e_hi = e_lo;
    for (const auto& s : stops) {
      if (s.stop->mean_mps2[k] < lo->stop->mean_mps2[k]) lo = &s;
      if (s.stop->mean_mps2[k] > hi->stop->mean_mps2[k]) hi = &s;
      const double e = nominal_gravity(s.segment, s.stop->angle_deg)[k];
      e_lo = std::min(e_lo, e);
      e_hi = std::max(e_hi, e);
    }
    const double expected = (e_hi - e_lo) * g;
    if (expected >= 0.5 * g) {
      const double span = hi->stop->mean_mps2[k] - lo->stop->mean_mps2[k];
      auto u_mean = [k](const StopRef& s) {
        return s.stop->samples > 0 ? s.stop->std_mps2[k] / std::sqrt(double(s.stop->samples)) : 0.0;
      };
      Check c;
      c.name = std::string("stuck_") + ax;
      c.value = span / expected;
      c.limit = 0.5;
      c.units = "1";
      c.comparison = ">=";
      c.passed = std::isfinite(c.value) && c.value >= c.limit;
      c.u = std::hypot(u_mean(*lo), u_mean(*hi)) / expected;
      c.marginal = std::isfinite(c.value) && std::abs(c.value - c.limit) <= 2 * c.u;
      c.message = fmt::format(
          "stuck_{} = {:.3f}: the {} stop means of {} span {:.3f} m/s² ({:+.3f} at {} .. {:+.3f} at {}), of the "
          "{:.3f} m/s² the schedule's geometry gives; limit ≥ {:g}{}",
          ax, c.value, stops.size(), ax, span, lo->stop->mean_mps2[k], where(*lo), hi->stop->mean_mps2[k], where(*hi),
          expected, c.limit, c.passed ? "" : fmt::format(" — {} does not follow gravity", ax));
      out.push_back(std::move(c));
    }
  }
  for (int k = 0; k < 3 && mps2_per_lsb > 0; ++k) {
    const char ax = "xyz"[k];
    // saturation_<axis>. Clipping (a front end at its rail, or the output register at full scale)
    // turns every sample at the stop into the same code: a sample std of exactly 0. A healthy part's
    // noise is many LSB (MPU-9250 at ±2 g behind 44 Hz: ≈ 40 LSB; the least on any range ≈ 1.7
    // LSB), so its std is never below half an LSB at a stop of ≥ kFlatMinSamples samples. Flat
    // stops count only while the axis is live elsewhere (some stop not flat): an axis flat at
    // every stop is not clipping but dead or noise-free (stuck_<axis> judges it, and an emulated
    // chip such as i2c-stub, a register file, returns a constant without any defect).
    const double flat_below = 0.5 * mps2_per_lsb;
    std::vector<StopRef> flat;
    bool live = false;
    for (const auto& s : stops) {
      if (s.stop->samples < kFlatMinSamples) continue;
      if (s.stop->std_mps2[k] < flat_below) flat.push_back(s);
      else live = true;
    }
    Check c;
    c.name = std::string("saturation_") + ax;
    c.value = live ? double(flat.size()) : 0.0;
    c.limit = 0;
    c.units = "stops";
    c.passed = c.value <= c.limit;
    if (!live && !flat.empty())
      c.message = fmt::format("saturation_{} = 0: {} does not vary at any stop (std < {:.2g} m/s², half an LSB), "
                              "so nothing to tell clipping from; limit ≤ 0 flat stops",
                              ax, ax, flat_below);
    else if (flat.empty())
      c.message = fmt::format("saturation_{} = 0: {} varies at every stop (std ≥ {:.2g} m/s², half an LSB); "
                              "limit ≤ 0 flat stops",
                              ax, ax, flat_below);
    else
      c.message = fmt::format("saturation_{} = {}: {} reads a constant (std < {:.2g} m/s², half an LSB) at {}: "
                              "{:+.3f} m/s² at {}, while it varies at the other stops; limit ≤ 0 flat stops",
                              ax, flat.size(), ax, flat_below, list_stops(flat), flat.front().stop->mean_mps2[k],
                              where(flat.front()));
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<Check> judge_temperature(const DeviceAnalysis& a, const config::Limits& limits, double lsb_c) {
  if (!limits.temperature_drift_max_c) return {};
  double lo = INFINITY, hi = -INFINITY;
  std::string at_lo, at_hi;
  for (const auto& seg : a.segments)
    for (const auto& st : seg.stops) {
      if (!st.temperature_c) continue;
      const std::string where = fmt::format("{} {:g}°", config::to_char(seg.axis), st.angle_deg);
      if (*st.temperature_c < lo) lo = *st.temperature_c, at_lo = where;
      if (*st.temperature_c > hi) hi = *st.temperature_c, at_hi = where;
    }
  if (!(hi >= lo)) return {};
  Check c = at_most("temperature_drift", "", hi - lo, *limits.temperature_drift_max_c, lsb_c / std::sqrt(6.0));
  c.units = "degC";
  c.message = fmt::format("temperature_drift = {:.2f} °C ({:.2f} °C at {} to {:.2f} °C at {}), limit {:g} °C", hi - lo,
                          lo, at_lo, hi, at_hi, *limits.temperature_drift_max_c);
  return {c};
}

bool all_passed(const std::vector<Check>& checks) {
  for (const auto& c : checks)
    if (!c.passed) return false;
  return !checks.empty();
}

}  // namespace tr::sequencer
