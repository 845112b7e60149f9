#include "quality/quality_json.hpp"

#include <cmath>

namespace tr::quality {

namespace {

using nlohmann::json;

json counts_json(const YieldCounts& c) {
  return {{"tested", c.tested}, {"tests", c.tests},           {"passed", c.passed},
          {"failed", c.failed}, {"error", c.error},           {"aborted", c.aborted},
          {"first_pass", c.first_pass}, {"last_pass", c.last_pass}, {"fpy", c.fpy},
          {"lpy", c.lpy}};
}

json filters_json(const Filters& f) {
  const auto v = [](const std::string& s) { return s.empty() ? json(nullptr) : json(s); };
  return {{"since", v(f.since)}, {"station", v(f.station)}, {"model", v(f.model)}, {"lot", v(f.lot)}};
}

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json breaks_json(const std::vector<RuleBreak>& b, const std::vector<SpcPoint>& p) {
  json out = json::array();
  for (const auto& x : b) {
    const auto& pt = p.at(x.index);
    out.push_back({{"index", x.index}, {"dut_test_id", pt.dut_test_id}, {"serial", pt.serial},
                   {"started_utc", pt.started_utc}, {"value", pt.value},
                   {"side", x.side == Side::above ? "above" : "below"}});
  }
  return out;
}

}  // namespace

nlohmann::json yield_json(const YieldSummary& s, const Filters& f) {
  json j = counts_json(s.total);
  j["filters"] = filters_json(f);
  j["pareto"] = json::array();
  for (const auto& e : s.pareto) j["pareto"].push_back({{"check", e.check}, {"count", e.count}});
  j["per_socket"] = json::array();
  for (const auto& [k, c] : s.per_socket) {
    json e = {{"socket_number", k.number}, {"socket", k.label}};
    e.update(counts_json(c));
    j["per_socket"].push_back(e);
  }
  j["per_station"] = json::array();
  for (const auto& [station, c] : s.per_station) {
    json e = {{"station", station}};
    e.update(counts_json(c));
    j["per_station"].push_back(e);
  }
  return j;
}

nlohmann::json spc_json(const std::string& check, const std::string& segment, const SpcSeries& series,
                        const SpcResult& r, const Filters& f) {
  json points = json::array();
  for (size_t i = 0; i < series.points.size(); ++i) {
    const auto& p = series.points[i];
    points.push_back({{"dut_test_id", p.dut_test_id}, {"serial", p.serial}, {"started_utc", p.started_utc},
                      {"value", p.value},
                      {"mr", i == 0 ? json(nullptr) : json(std::fabs(p.value - series.points[i - 1].value))}});
  }
  return {{"check", check},
          {"segment", segment},
          {"units", series.units},
          {"filters", filters_json(f)},
          {"n", r.n},
          {"null_values", series.null_values},
          {"limits", {{"low", opt(series.limits.low)}, {"high", opt(series.limits.high)},
                      {"comparison", series.comparison}, {"vary", series.limits_vary}}},
          {"mean", r.mean},
          {"std", r.std},
          {"mr_bar", r.mr_bar},
          {"sigma_within", r.sigma_within},
          {"cp", opt(r.cp)},
          {"cpk", opt(r.cpk)},
          {"pp", opt(r.pp)},
          {"ppk", opt(r.ppk)},
          {"cpk_side", r.cpk_side.empty() ? json(nullptr) : json(r.cpk_side)},
          {"i_chart", {{"cl", r.i_cl}, {"ucl", r.i_ucl}, {"lcl", r.i_lcl}}},
          {"mr_chart", {{"cl", r.mr_cl}, {"ucl", r.mr_ucl}, {"lcl", r.mr_lcl}}},
          {"rule1", breaks_json(r.rule1, series.points)},
          {"rule4", breaks_json(r.rule4, series.points)},
          {"points", points}};
}

}  // namespace tr::quality
