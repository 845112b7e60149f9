#include "quality/spc.hpp"

#include <cmath>
#include <stdexcept>

namespace tr::quality {

namespace {

// Cp/Cpk (or Pp/Ppk) for one σ: none where σ is 0 (a constant process has no spread to compare).
void capability(const SpcLimits& lim, double mean, double sigma, std::optional<double>& cp,
                std::optional<double>& cpk) {
  if (!(sigma > 0)) return;
  if (lim.low && lim.high) {
    cp = (*lim.high - *lim.low) / (6 * sigma);
    cpk = std::min(*lim.high - mean, mean - *lim.low) / (3 * sigma);
  } else if (lim.high) {
    cpk = (*lim.high - mean) / (3 * sigma);
  } else if (lim.low) {
    cpk = (mean - *lim.low) / (3 * sigma);
  }
}

}  // namespace

SpcResult compute_spc(const std::vector<double>& x, const SpcLimits& limits) {
  if (x.size() < 2) throw std::invalid_argument("SPC needs at least 2 values (one moving range)");
  SpcResult r;
  r.n = x.size();
  const double n = static_cast<double>(x.size());
  double sum = 0;
  for (double v : x) sum += v;
  r.mean = sum / n;
  double ss = 0, mr_sum = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    ss += (x[i] - r.mean) * (x[i] - r.mean);
    if (i > 0) mr_sum += std::fabs(x[i] - x[i - 1]);
  }
  r.std = std::sqrt(ss / (n - 1));
  r.mr_bar = mr_sum / (n - 1);
  r.sigma_within = r.mr_bar / kD2;

  r.i_cl = r.mean;
  r.i_ucl = r.mean + kIChartE2 * r.mr_bar;
  r.i_lcl = r.mean - kIChartE2 * r.mr_bar;
  r.mr_cl = r.mr_bar;
  r.mr_ucl = kMrChartD4 * r.mr_bar;
  r.mr_lcl = 0;

  capability(limits, r.mean, r.sigma_within, r.cp, r.cpk);
  capability(limits, r.mean, r.std, r.pp, r.ppk);
  r.cpk_side = (limits.low && limits.high) ? "both" : limits.high ? "upper" : limits.low ? "lower" : "";

  // Rule 1 against the chart's own limits, so that the flagged points are the ones drawn outside.
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i] > r.i_ucl) r.rule1.push_back({i, Side::above});
    if (x[i] < r.i_lcl) r.rule1.push_back({i, Side::below});
  }
  size_t run = 0;
  Side side = Side::above;
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i] == r.mean) {
      run = 0;
      continue;
    }
    const Side s = x[i] > r.mean ? Side::above : Side::below;
    run = (run > 0 && s == side) ? run + 1 : 1;
    side = s;
    if (run >= kRule4Run) r.rule4.push_back({i, s});
  }
  return r;
}

}  // namespace tr::quality
