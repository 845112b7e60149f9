#include "quality/quality_text.hpp"

#include <cstdio>
#include <vector>

namespace tr::quality {

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string pct(double v) { return fmt("%.1f %%", 100 * v); }
std::string num(const std::optional<double>& v) { return v ? fmt("%.3f", *v) : "-"; }
std::string g(double v) { return fmt("%.6g", v); }

// Rows of cells, the first one the header; each column padded to its widest cell.
std::string table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> w;
  for (const auto& r : rows)
    for (size_t i = 0; i < r.size(); ++i) {
      if (w.size() <= i) w.push_back(0);
      w[i] = std::max(w[i], r[i].size());
    }
  std::string out;
  for (const auto& r : rows) {
    std::string line = "  ";
    for (size_t i = 0; i < r.size(); ++i) {
      const std::string pad(w[i] - r[i].size(), ' ');
      line += i == 0 ? r[i] + pad : pad + r[i];  // names left, numbers right
      if (i + 1 < r.size()) line += "  ";
    }
    out += line + "\n";
  }
  return out;
}

std::vector<std::string> counts_cells(const std::string& name, const YieldCounts& c) {
  return {name, std::to_string(c.tested), std::to_string(c.tests), std::to_string(c.passed), std::to_string(c.failed),
          std::to_string(c.error), pct(c.fpy), pct(c.lpy)};
}
const std::vector<std::string> kCountsHeader = {"", "tested", "tests", "passed", "failed", "error", "FPY", "LPY"};

}  // namespace

std::string yield_text(const YieldSummary& s, const Filters& f) {
  const std::string filters = describe(f);
  std::string out = "Yield" + (filters.empty() ? std::string(" (every stored DUT test)") : " (" + filters + ")") + "\n";
  out += table({kCountsHeader, counts_cells("all", s.total)});
  if (s.total.aborted > 0) out += "  (error includes " + std::to_string(s.total.aborted) + " ABORTED)\n";

  out += "\nFailing checks (Pareto: failed attempts per check)\n";
  if (s.pareto.empty()) {
    out += "  none\n";
  } else {
    std::vector<std::vector<std::string>> rows = {{"check", "count", "of failed"}};
    for (const auto& e : s.pareto)
      rows.push_back({e.check, std::to_string(e.count),
                      s.total.failed ? pct(static_cast<double>(e.count) / static_cast<double>(s.total.failed)) : "-"});
    out += table(rows);
  }

  out += "\nPer socket\n";
  std::vector<std::vector<std::string>> sockets = {kCountsHeader};
  sockets[0][0] = "socket";
  for (const auto& [k, c] : s.per_socket) sockets.push_back(counts_cells(std::to_string(k.number) + " " + k.label, c));
  out += table(sockets);

  out += "\nPer station\n";
  std::vector<std::vector<std::string>> stations = {kCountsHeader};
  stations[0][0] = "station";
  for (const auto& [name, c] : s.per_station) stations.push_back(counts_cells(name, c));
  out += table(stations);
  return out;
}

std::string spc_text(const std::string& check, const std::string& segment, const SpcSeries& series,
                     const SpcResult& r, const Filters& f) {
  const std::string filters = describe(f);
  std::string out = "SPC of " + check + (segment.empty() ? "" : " (segment " + segment + ")") + " over the last " +
                    std::to_string(r.n) + " DUT tests" + (filters.empty() ? "" : " (" + filters + ")") + ", " +
                    series.units + "\n";
  const auto lim = [](const std::optional<double>& v) { return v ? g(*v) : std::string("none"); };
  out += table({{"mean", g(r.mean)},
                {"std", g(r.std)},
                {"limits", lim(series.limits.low) + " .. " + lim(series.limits.high) + " (" + series.comparison + ")" +
                               (series.limits_vary ? ", newest; earlier points had others" : "")},
                {"Cp / Cpk", num(r.cp) + " / " + num(r.cpk) + (r.cpk_side == "both" || r.cpk_side.empty()
                                                                   ? ""
                                                                   : " (one-sided: " + r.cpk_side + " limit only)")},
                {"Pp / Ppk", num(r.pp) + " / " + num(r.ppk)},
                {"I chart", "CL " + g(r.i_cl) + ", UCL " + g(r.i_ucl) + ", LCL " + g(r.i_lcl)},
                {"MR chart", "CL " + g(r.mr_cl) + ", UCL " + g(r.mr_ucl) + ", LCL 0"}});
  if (series.null_values > 0)
    out += "  (" + std::to_string(series.null_values) + " DUT tests had no value for this check and are left out)\n";
  const auto breaks = [&](const char* title, const std::vector<RuleBreak>& b) {
    out += std::string("\n") + title + ": " + (b.empty() ? "none" : std::to_string(b.size()) + " point(s)") + "\n";
    if (b.empty()) return;
    std::vector<std::vector<std::string>> rows = {{"#", "serial", "started", "value", "side"}};
    for (const auto& x : b) {
      const auto& p = series.points[x.index];
      rows.push_back({std::to_string(x.index + 1), p.serial, p.started_utc, g(p.value),
                      x.side == Side::above ? "above" : "below"});
    }
    out += table(rows);
  };
  breaks("Western Electric rule 1 (beyond 3 sigma)", r.rule1);
  breaks("Western Electric rule 4 (8 in a row on one side)", r.rule4);
  return out;
}

}  // namespace tr::quality
