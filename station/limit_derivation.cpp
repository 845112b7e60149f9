#include "station/limit_derivation.hpp"

#include <algorithm>
#include <cmath>

#include "station/population.hpp"

namespace tr::station {

namespace {

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = p * double(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v[i];
}

// P(X ≤ k) for X ~ Binomial(n, p).
double binomial_cdf(int k, int n, double p) {
  if (p <= 0) return 1;
  if (p >= 1) return k >= n ? 1 : 0;
  double sum = 0;
  for (int i = 0; i <= k; ++i)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) + i * std::log(p) +
                    (n - i) * std::log1p(-p));
  return sum;
}

// The paper's per-segment statistic of one part: the largest over the recipe's segments (NaN when the
// part was not analysed).
double worst_over_segments(const sequencer::DeviceRecord& d, const std::string& check) {
  double worst = NAN;
  for (const auto& c : d.checks)
    if (c.name == check && !c.segment.empty()) worst = std::isnan(worst) ? c.value : std::max(worst, c.value);
  return worst;
}

}  // namespace

double round_up_2sig(double x) {
  if (!(x > 0)) return x;
  const double scale = std::pow(10.0, std::floor(std::log10(x)) - 1);
  double r = std::ceil(x / scale - 1e-9) * scale;
  return std::round(r / scale) * scale;
}

double binomial_upper_bound(int k, int n, double confidence) {
  if (n <= 0) return 1;
  if (k >= n) return 1;
  double lo = double(k) / n, hi = 1;
  for (int it = 0; it < 100; ++it) {  // P(X ≤ k; p) falls with p: find where it reaches 1 − confidence
    const double mid = (lo + hi) / 2;
    (binomial_cdf(k, n, mid) > 1 - confidence ? lo : hi) = mid;
  }
  return hi;
}

LimitDerivation derive_limits(const config::Recipe& recipe, int parts_per_model, double false_reject_rate,
                              uint64_t seed, const std::string& out_dir,
                              const std::function<void(size_t, size_t)>& progress) {
  std::vector<config::ChipModel> models;
  for (const auto& d : recipe.devices)
    if (std::find(models.begin(), models.end(), d.model) == models.end()) models.push_back(d.model);

  constexpr int kCorners = 64;
  std::vector<Part> parts;
  for (const auto m : models) {
    for (int i = 0; i < parts_per_model; ++i) parts.push_back(draw_in_spec(m, recipe.spec, seed, uint64_t(i)));
    for (int c = 0; c < kCorners; ++c) parts.push_back(draw_in_spec(m, recipe.spec, seed, uint64_t(c), c));
  }
  const auto screened = screen_population(recipe, parts, seed, out_dir, progress);

  LimitDerivation out;
  out.recipe_name = recipe.name;
  out.parts_per_model = parts_per_model;
  out.false_reject_rate = false_reject_rate;
  out.seed = seed;
  out.runs = screened.runs;
  out.rig_errors = screened.rig_errors;

  struct Paper {
    const char* check;
    const char* key;
    double current;
  };
  const Paper paper[] = {
      {"g_norm_std", "/limits/g_norm_std_max_mps2", recipe.limits.g_norm_std_max_mps2},
      {"g_norm_corrected_std", "/limits/g_norm_corrected_std_max_mps2", recipe.limits.g_norm_corrected_std_max_mps2}};
  for (const auto& pc : paper) {
    DerivedLimit L;
    L.check = pc.check;
    L.recipe_key = pc.key;
    L.current = pc.current;
    std::map<std::string, std::vector<double>> uniform, corners;
    for (const auto& sp : screened.parts) {
      const double v = worst_over_segments(sp.record, pc.check);
      if (std::isnan(v)) continue;
      const std::string model = config::to_string(sp.part.device.model);
      const bool corner = sp.part.detail.rfind("corner", 0) == 0;
      (corner ? corners : uniform)[model].push_back(v);
      if (!corner) {
        ++L.parts;
        L.current_rejects += v > pc.current;
      }
    }
    double proposal = 0;
    for (const auto& [model, v] : uniform) {
      ModelDistribution md;
      md.parts = static_cast<int>(v.size());
      md.p50 = quantile(v, 0.50);
      md.p99 = quantile(v, 0.99);
      md.max = quantile(v, 1.0);
      md.quantile = quantile(v, 1 - false_reject_rate);
      const auto& c = corners[model];
      md.corner_max = c.empty() ? NAN : *std::max_element(c.begin(), c.end());
      proposal = std::max({proposal, md.quantile, std::isnan(md.corner_max) ? 0.0 : md.corner_max});
      L.models[model] = md;
    }
    L.proposed = round_up_2sig(proposal);
    L.current_frr_upper95 = binomial_upper_bound(L.current_rejects, L.parts, 0.95);
    out.limits.push_back(L);
  }
  for (const auto& sp : screened.parts) {
    if (sp.part.detail.rfind("corner", 0) == 0) continue;
    bool other = sp.record.outcome != sequencer::Outcome::pass && sp.record.outcome != sequencer::Outcome::fail;
    for (const auto& c : sp.record.checks)
      if (!c.passed && c.name != "g_norm_std" && c.name != "g_norm_corrected_std") other = true;
    out.other_rejects += other;
  }
  return out;
}

}  // namespace tr::station
