#include "sequencer/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace tr::sequencer {

double g_norm(const Eigen::Vector3d& a) { return a.norm(); }

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd r;
  if (v.empty()) {
    r.mean = r.std = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  double sum = 0;
  for (double x : v) sum += x;
  r.mean = sum / static_cast<double>(v.size());
  // One value has no spread to speak of: NaN, so a limit on it can never pass by accident.
  if (v.size() < 2) {
    r.std = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  double ss = 0;
  for (double x : v) ss += (x - r.mean) * (x - r.mean);
  r.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return r;
}

std::string undetermined_offset(const OffsetSource& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "strongest reading %.3f m/s^2 at segment %c %g deg, %.1f deg from the measured gravity "
                "direction; eq. 2 needs a stop within %.1f deg of +g",
                s.strongest_mps2, config::to_char(s.segment), s.angle_deg, s.off_vertical_deg,
                std::acos(kOffsetMinAlignment) * 180.0 / M_PI);
  return buf;
}

StopResult summarise_stop(double angle_deg, const std::vector<Eigen::Vector3d>& samples) {
  StopResult s;
  s.angle_deg = angle_deg;
  s.samples = static_cast<int>(samples.size());
  if (samples.empty()) return s;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& a : samples) sum += a;
  s.mean_mps2 = sum / static_cast<double>(samples.size());
  if (samples.size() > 1) {
    Eigen::Vector3d ss = Eigen::Vector3d::Zero();
    for (const auto& a : samples) ss += (a - s.mean_mps2).cwiseAbs2();
    s.std_mps2 = (ss / static_cast<double>(samples.size() - 1)).cwiseSqrt();
  }
  s.n_eff = static_cast<double>(samples.size());
  if (samples.size() > 2) {
    // Lag-1 autocorrelation pooled over the three axes (the chip's filter is the same on all of
    // them; pooling triples the data behind one figure): Σ_k Σ_i d_ik·d_i+1,k / Σ_k Σ_i d_ik².
    double c0 = 0, c1 = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
      const Eigen::Vector3d d = samples[i] - s.mean_mps2;
      c0 += d.squaredNorm();
      if (i + 1 < samples.size()) c1 += d.dot(samples[i + 1] - s.mean_mps2);
    }
    if (c0 > 0) {
      const double n = static_cast<double>(samples.size());
      // The sample autocorrelation of AR(1) is biased low by ≈ (1 + 4ρ)/n (Kendall): corrected.
      double rho = c1 / c0;
      rho += (1 + 4 * rho) / n;
      s.n_eff = ar1_n_eff(n, rho);
    }
  }
  s.g_norm_mps2 = g_norm(s.mean_mps2);
  return s;
}

// Why AR(1) and one lag: the chip's noise is white noise through a first-order low-pass sampled
// (or decimated) at the output rate, which is exactly AR(1) there (sim/error_model.hpp), and to
// first order what both chips' filters do. One lag is then a sufficient description, and ρ̂₁ from
// 3 × 500 samples is far less noisy than the initial-positive-sequence sum of many lags (whose
// estimate of n_eff scatters by tens of % at 500 samples) or batch means (which need ≥ 20 batches
// each much longer than the correlation time). ρ is clamped to [0, 0.99]: a negative estimate of
// white noise is sampling noise and must not claim n_eff > n; above 0.99 the stop is a drift, not
// noise, and n_eff ≈ 1 says so.
double ar1_n_eff(double n, double rho) {
  if (!(n > 1)) return n > 0 ? n : 0;
  rho = std::clamp(rho, 0.0, 0.99);
  // Var(mean) = σ²/n · [(1+ρ)/(1−ρ) − 2ρ(1−ρⁿ)/(n(1−ρ)²)]
  const double f = (1 + rho) / (1 - rho) - 2 * rho * (1 - std::pow(rho, n)) / (n * (1 - rho) * (1 - rho));
  return std::clamp(n / f, 1.0, n);
}

Eigen::Vector3d mean_u_mps2(const StopResult& s) {
  if (s.samples <= 0) return Eigen::Vector3d::Zero();
  const double n = s.n_eff > 0 ? s.n_eff : static_cast<double>(s.samples);
  return s.std_mps2 / std::sqrt(n);
}

namespace {

// The stop where `axis` reads the most: the one most nearly along +g. Not "closest to g": with a
// scale error, a stop 15 degrees off can read closer to g than the aligned one.
const StopResult* strongest_stop(const std::vector<SegmentResult>& segs, int axis, OffsetSource& src) {
  const StopResult* best = nullptr;
  double best_v = -std::numeric_limits<double>::infinity();
  for (const auto& seg : segs)
    for (const auto& stop : seg.stops)
      if (stop.mean_mps2[axis] > best_v) {  // strict: the first in schedule order wins a tie
        best_v = stop.mean_mps2[axis];
        best = &stop;
        src = {seg.axis, stop.angle_deg, false};
      }
  return best;
}

const StopResult* named_stop(const std::vector<SegmentResult>& segs, const config::OffsetStop& want) {
  for (const auto& seg : segs)
    if (seg.axis == want.segment)
      for (const auto& stop : seg.stops)
        if (std::abs(stop.angle_deg - want.angle_deg) < 1e-6) return &stop;
  return nullptr;
}

}  // namespace

DeviceAnalysis analyse_device(std::vector<SegmentResult> segments, double g_local_mps2,
                              const std::array<std::optional<config::OffsetStop>, 3>& offset_stops) {
  DeviceAnalysis d;
  for (int k = 0; k < 3; ++k) {
    const StopResult* stop = nullptr;
    if (offset_stops[k]) {
      stop = named_stop(segments, *offset_stops[k]);
      if (!stop)
        throw std::invalid_argument(std::string("offset stop for axis ") + "xyz"[k] + " (segment " +
                                    config::to_char(offset_stops[k]->segment) + ", " +
                                    std::to_string(offset_stops[k]->angle_deg) + " deg) is not in the data");
      d.offset_sources[k] = {offset_stops[k]->segment, offset_stops[k]->angle_deg, true};
    } else {
      stop = strongest_stop(segments, k, d.offset_sources[k]);
      if (stop) {
        const double n = stop->mean_mps2.norm();
        const double cosine = n > 0 ? stop->mean_mps2[k] / n : -1.0;
        d.offset_sources[k].strongest_mps2 = stop->mean_mps2[k];
        d.offset_sources[k].off_vertical_deg = std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / M_PI;
        if (cosine < kOffsetMinAlignment) {
          d.offset_sources[k].determined = false;
          continue;
        }
      }
    }
    if (!stop) continue;  // no stops at all: offsets stay zero, checks will say so
    d.offsets_mps2[k] = stop->mean_mps2[k] - g_local_mps2;  // eq. 2
    d.offsets_u_mps2[k] = mean_u_mps2(*stop)[k];
  }
  for (auto& seg : segments) {
    std::vector<double> raw, corrected;
    for (auto& stop : seg.stops) {
      stop.g_norm_mps2 = g_norm(stop.mean_mps2);
      stop.g_norm_corrected_mps2 = g_norm(stop.mean_mps2 - d.offsets_mps2);  // eq. 3
      raw.push_back(stop.g_norm_mps2);
      corrected.push_back(stop.g_norm_corrected_mps2);
    }
    seg.g_norm = mean_std(raw);
    seg.g_norm_corrected = mean_std(corrected);
  }
  d.segments = std::move(segments);
  return d;
}

}  // namespace tr::sequencer
