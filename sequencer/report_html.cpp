#include "sequencer/report_html.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "html/escape.hpp"
#include "html/svg_plot.hpp"
#include "sequencer/utc_time.hpp"
#include "sequencer/whole_file.hpp"
#include "version/version.hpp"

namespace tr::sequencer {

namespace {

using html::escape;

// The colours of the page: verdicts, and the series of the plots (print-safe, distinct in grey).
constexpr const char* kRaw = "#c0392b";         // eq. 1
constexpr const char* kCorrected = "#e67e22";   // eq. 3
constexpr const char* kCalibrated = "#1f5fa8";  // the full calibration
constexpr const char* kReference = "#222222";   // g_local
constexpr const char* kBand = "rgba(46, 160, 67, 0.16)";
constexpr const char* kAxisColour[3] = {"#1f5fa8", "#2e9e43", "#8e44ad"};

std::string num(double v, int significant = 6) {
  if (std::isnan(v)) return "NaN";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

std::string verdict_class(Outcome o) {
  switch (o) {
    case Outcome::pass: return "pass";
    case Outcome::fail: return "fail";
    case Outcome::aborted: return "aborted";
    case Outcome::error: break;
  }
  return "error";
}

std::string badge(Outcome o) {
  return "<span class=\"verdict " + verdict_class(o) + "\">" + to_string(o) + "</span>";
}

std::string segment_name(config::SweepAxis a) { return std::string(1, config::to_char(a)); }

// "socket 3 (A3)": the number always, the label when it says more than the number.
std::string socket_text(const DutIdentity& id) {
  std::string s = "socket " + std::to_string(id.socket_number);
  if (!id.socket_label.empty() && id.socket_label != std::to_string(id.socket_number)) s += " (" + id.socket_label + ")";
  return s;
}

std::string limit_text(const Check& c) {
  if (c.range) return "[" + num((*c.range)[0]) + ", " + num((*c.range)[1]) + "]";
  return c.comparison + " " + num(c.limit);
}

std::string check_row(const Check& c) {
  std::string o = "<tr class=\"check " + std::string(c.passed ? "passed" : "failed") + (c.marginal ? " marginal" : "") +
                  "\" data-check=\"" + escape(c.name) + "\" data-segment=\"" + escape(c.segment) + "\" data-value=\"" +
                  html::exact_number(c.value) + "\">";
  o += "<td>" + escape(c.name) + "</td><td>" + escape(c.segment.empty() ? "—" : c.segment) + "</td>";
  o += "<td class=\"n\">" + num(c.value) + "</td><td class=\"n\">" + escape(limit_text(c)) + "</td>";
  o += "<td>" + escape(c.units) + "</td><td class=\"n\">" + num(c.u, 3) + "</td>";
  o += "<td>" + std::string(c.marginal ? "<b>marginal</b>" : "") + "</td>";
  o += "<td>" + std::string(c.passed ? "pass" : "<b>FAIL</b>") + "</td><td>" + escape(c.message) + "</td></tr>";
  return o;
}

std::string check_table(const std::vector<const Check*>& checks, const std::string& cls) {
  std::string o = "<table class=\"checks " + cls +
                  "\"><thead><tr><th>check</th><th>segment</th><th>value</th><th>limit</th><th>units</th><th>u</th>"
                  "<th>marginal</th><th>verdict</th><th>message</th></tr></thead><tbody>";
  for (const auto* c : checks) o += check_row(*c);
  return o + "</tbody></table>";
}

// The band of the |g| plot: the recipe's tolerance on the corrected mean where it has one, else
// the corrected-|g| std limit around g_local (the paper's tolerance), both as the checks state them.
std::optional<html::PlotLevel> tolerance_band(const DeviceRecord& d, const std::string& segment, double g_local) {
  const Check* mean = nullptr;
  const Check* spread = nullptr;
  for (const auto& c : d.checks) {
    if (c.segment != segment) continue;
    if (c.name == "g_norm_corrected_mean_error") mean = &c;
    if (c.name == "g_norm_corrected_std") spread = &c;
  }
  if (mean) return html::PlotLevel{"tolerance ±" + num(mean->limit, 3), kBand, g_local, mean->limit};
  if (spread) return html::PlotLevel{"±corrected std limit " + num(spread->limit, 3), kBand, g_local, spread->limit};
  return std::nullopt;
}

std::vector<std::pair<std::string, std::string>> plot_attributes(const DeviceRecord& d, const std::string& segment) {
  return {{"dut", d.spec.id}, {"segment", segment}};
}

// |g| against table angle: eq. 1, eq. 3 and the full calibration (the paper's figures 4–12), with
// g_local and the tolerance band. `zoomed`: the corrected series only, on a scale where their
// spread shows (against eq. 1 they are a flat line at g_local).
std::string g_norm_plot(const DeviceRecord& d, size_t s, const RunRecord& r, bool zoomed) {
  const auto& seg = d.analysis.segments[s];
  const std::string name = segment_name(seg.axis);
  html::Plot p;
  p.id = zoomed ? "g-norm-corrected" : "g-norm";
  p.title = d.spec.id + " · sweep " + name + (zoomed ? ": corrected |g|, zoomed" : ": |g| against table angle");
  p.x_label = "table angle [°]";
  p.y_label = "|g| [m/s²]";
  p.x_tick_step = 45;
  p.attributes = plot_attributes(d, name);
  const double g = r.gravity.value_mps2;
  if (!zoomed)
    if (auto band = tolerance_band(d, name, g)) p.levels.push_back(*band);
  p.levels.push_back({"g_local " + num(g, 7), kReference, g, 0});
  html::PlotSeries raw{"raw (eq. 1)", kRaw, {}, true, true, false, "angle", "g"};
  html::PlotSeries corrected{"eq. 3 offsets", kCorrected, {}, true, true, false, "angle", "g"};
  for (const auto& st : seg.stops) {
    raw.points.push_back({st.angle_deg, st.g_norm_mps2});
    corrected.points.push_back({st.angle_deg, st.g_norm_corrected_mps2});
  }
  if (!zoomed) p.series.push_back(std::move(raw));
  p.series.push_back(std::move(corrected));
  if (d.calibration && d.calibration->fit.fitted && s < d.calibration->segments.size()) {
    html::PlotSeries cal{"calibrated (" + config::to_string(d.calibration->fit.model) + ")", kCalibrated, {}, true, true,
                         false, "angle", "g"};
    const auto& norms = d.calibration->segments[s].g_norm_calibrated_mps2;
    for (size_t i = 0; i < seg.stops.size() && i < norms.size(); ++i) cal.points.push_back({seg.stops[i].angle_deg, norms[i]});
    p.series.push_back(std::move(cal));
  }
  return html::svg(p);
}

// The per-axis stop means against angle, and the curve the fitted model puts under them
// (modelled_mean of g_local along the sweep plane); the ideal part's curve without a fit.
std::string axis_means_plot(const DeviceRecord& d, size_t s, const RunRecord& r) {
  const auto& seg = d.analysis.segments[s];
  const std::string name = segment_name(seg.axis);
  html::Plot p;
  p.id = "axis-means";
  p.title = d.spec.id + " · sweep " + name + ": stop means per axis";
  p.x_label = "table angle [°]";
  p.y_label = "stop mean [m/s²]";
  p.x_tick_step = 45;
  p.attributes = plot_attributes(d, name);
  const bool fitted = d.calibration && d.calibration->fit.fitted;
  const char* axis_names[3] = {"x", "y", "z"};
  double lo = 0, hi = 360;
  if (!seg.stops.empty()) {
    lo = hi = seg.stops.front().angle_deg;
    for (const auto& st : seg.stops) {
      lo = std::min(lo, st.angle_deg);
      hi = std::max(hi, st.angle_deg);
    }
  }
  const auto plane = config::sweep_plane(seg.axis);
  const double g = r.gravity.value_mps2;
  std::array<html::PlotSeries, 3> model;
  for (int k = 0; k < 3; ++k)
    model[k] = {std::string(fitted ? "model " : "ideal ") + axis_names[k], kAxisColour[k], {}, false, true, true, "angle", "a"};
  const int steps = std::max(2, static_cast<int>(std::ceil(hi - lo)));
  for (int i = 0; i <= steps; ++i) {
    const double a = lo + (hi - lo) * i / steps;
    const double rad = a * std::numbers::pi / 180;
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    f[plane.first] = g * std::cos(rad);
    f[plane.second] = g * std::sin(rad);
    const Eigen::Vector3d m = fitted ? modelled_mean(d.calibration->fit, f) : f;
    for (int k = 0; k < 3; ++k) model[k].points.push_back({a, m[k]});
  }
  for (int k = 0; k < 3; ++k) {
    html::PlotSeries means{axis_names[k], kAxisColour[k], {}, true, false, false, "angle", "a"};
    for (const auto& st : seg.stops) means.points.push_back({st.angle_deg, st.mean_mps2[k]});
    p.series.push_back(std::move(model[k]));
    p.series.push_back(std::move(means));
  }
  return html::svg(p);
}

std::string rig_check_plot(const RigCheckRecord& rc) {
  html::Plot p;
  p.id = "rig-check";
  p.title = "Rig check: table angle error per stop (median over the DUTs)";
  p.x_label = "table angle [°]";
  p.y_label = "angle error [°]";
  p.x_tick_step = 45;
  p.levels.push_back({"limit ±" + num(rc.limit_deg, 3) + "°", kBand, 0, rc.limit_deg});
  for (const auto axis : {config::SweepAxis::Z, config::SweepAxis::Y, config::SweepAxis::X}) {
    html::PlotSeries s{"sweep " + segment_name(axis), kAxisColour[static_cast<int>(axis)], {}, true, true, false, "angle",
                       "error"};
    for (const auto& st : rc.stops)
      if (st.segment == axis) s.points.push_back({st.angle_deg, st.error_deg});
    if (!s.points.empty()) p.series.push_back(std::move(s));
  }
  return html::svg(p);
}

// STEP-edge lateness per move, where the clock is real (a virtual clock has none to measure).
std::string motion_section(const RunRecord& r) {
  std::string o = "<section id=\"motion\"><h2>Motion</h2>";
  if (!r.motion) return o + "<p>No rig: nothing moved.</p></section>";
  const auto& m = *r.motion;
  bool measured = false;
  for (const auto& mv : m.table.moves) measured |= mv.move.lateness.count > 0;
  o += "<p>Table: " + std::to_string(m.table.moves.size()) + " moves, " + std::to_string(m.table.total_edges) +
       " STEP edges, " + std::to_string(m.table.late_edges) + " later than " + num(m.table.max_lateness_us, 4) +
       " µs; driver " + (m.table.enabled_at_end ? "still enabled" : "disabled") + " at the end.";
  if (!m.realtime.empty()) o += " Scheduling: " + escape(m.realtime) + ".";
  o += "</p>";
  if (m.virtual_clock || !measured)
    return o + "<p class=\"note\">Lateness not measured: " +
           (m.virtual_clock ? "the simulated rig runs on a virtual clock, where every edge is on time."
                            : "no edge was timed.") +
           "</p></section>";
  html::Plot p;
  p.id = "motion-lateness";
  p.title = "Table: STEP-edge lateness per move";
  p.x_label = "move";
  p.y_label = "lateness [µs]";
  p.levels.push_back({"limit " + num(m.table.max_lateness_us, 4) + " µs", kReference, m.table.max_lateness_us, 0});
  html::PlotSeries p50{"p50", kAxisColour[1], {}, true, true, false, "move", "lateness-us"};
  html::PlotSeries p99{"p99", kCorrected, {}, true, true, false, "move", "lateness-us"};
  html::PlotSeries mx{"max", kRaw, {}, true, true, false, "move", "lateness-us"};
  for (size_t i = 0; i < m.table.moves.size(); ++i) {
    const auto& l = m.table.moves[i].move.lateness;
    if (l.count == 0) continue;
    const double x = static_cast<double>(i + 1);
    p50.points.push_back({x, l.p50.count() / 1e3});
    p99.points.push_back({x, l.p99.count() / 1e3});
    mx.points.push_back({x, l.max.count() / 1e3});
  }
  p.series = {p50, p99, mx};
  return o + "<figure>" + html::svg(p) + "</figure></section>";
}

std::string fixture_section(const RunRecord& r) {
  std::vector<size_t> order(r.devices.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return r.devices[a].identity.socket_number < r.devices[b].identity.socket_number;
  });
  std::string o = "<section id=\"fixture\"><h2>Fixture</h2><div class=\"fixture-grid\">";
  for (const size_t i : order) {
    const auto& d = r.devices[i];
    o += "<a class=\"socket " + verdict_class(d.outcome) + "\" href=\"#dut-" + std::to_string(i + 1) +
         "\" data-socket=\"" + std::to_string(d.identity.socket_number) + "\" data-dut=\"" + escape(d.spec.id) +
         "\" data-verdict=\"" + to_string(d.outcome) + "\">";
    o += "<span class=\"socket-name\">" + escape(socket_text(d.identity)) + "</span>";
    o += "<span class=\"socket-verdict\">" + to_string(d.outcome) + (d.marginal() ? " · marginal" : "") + "</span>";
    o += "<span class=\"socket-serial\">" + escape(d.identity.serial.empty() ? "no serial" : d.identity.serial) +
         "</span>";
    o += "<span class=\"socket-dut\">" + escape(d.spec.id) + " · " + escape(config::to_string(d.spec.model)) + "</span>";
    o += "</a>";
  }
  return o + "</div></section>";
}

std::string header(const RunRecord& r) {
  std::string o = "<header><h1>" + escape(r.recipe_name.empty() ? "tumblerig run" : r.recipe_name) + " " +
                  badge(r.outcome) + "</h1><dl class=\"facts\">";
  const auto fact = [&](const std::string& k, const std::string& v) {
    if (!v.empty()) o += "<dt>" + k + "</dt><dd>" + escape(v) + "</dd>";
  };
  fact("recipe", r.recipe_file);
  fact("station", r.station);
  fact("rig", r.rig_kind);
  if (r.started) fact("started", iso8601_utc(*r.started));
  if (r.finished) fact("finished", iso8601_utc(*r.finished));
  fact("operator", r.identity.operator_name);
  fact("lot", r.identity.lot);
  fact("part number", r.identity.part_number);
  fact("g_local", num(r.gravity.value_mps2, 8) + " m/s² (" + config::to_string(r.gravity.source) + ")");
  if (r.rig_s > 0) fact("rig time", num(r.rig_s, 4) + " s");
  if (r.seed) fact("seed", std::to_string(*r.seed));
  fact("tool", std::string("tumblerig ") + version::version() + " (" + version::commit() + ")");
  o += "</dl>";
  if (!r.error.empty()) o += "<p class=\"error\">" + escape(r.error) + "</p>";
  return o + "</header>";
}

std::string device_section(const DeviceRecord& d, size_t index, const RunRecord& r) {
  std::string o = "<section class=\"dut " + verdict_class(d.outcome) + "\" id=\"dut-" + std::to_string(index + 1) +
                  "\" data-dut=\"" + escape(d.spec.id) + "\" data-serial=\"" + escape(d.identity.serial) +
                  "\" data-verdict=\"" + to_string(d.outcome) + "\">";
  o += "<h2>" + escape(socket_text(d.identity)) + " · " +
       escape(d.identity.serial.empty() ? "no serial" : d.identity.serial) + " " + badge(d.outcome) +
       (d.marginal() ? " <span class=\"marginal-tag\">marginal</span>" : "") + "</h2>";
  char addr[8];
  std::snprintf(addr, sizeof addr, "0x%02x", d.spec.address);
  o += "<p class=\"dut-facts\">" + escape(d.spec.id) + " · " + escape(config::to_string(d.spec.model)) + " on " +
       escape(d.spec.bus) + " at " + addr;
  if (d.who_am_i) {
    char w[8];
    std::snprintf(w, sizeof w, "0x%02x", *d.who_am_i);
    o += " · WHO_AM_I " + std::string(w);
  }
  if (d.odr_hz > 0) o += " · " + num(d.odr_hz, 4) + " Hz, ±" + num(d.range_g, 3) + " g";
  o += "</p>";
  if (!d.error.empty()) o += "<p class=\"error\">" + escape(d.error) + "</p>";

  std::vector<const Check*> failed, all;
  for (const auto& c : d.checks) {
    all.push_back(&c);
    if (!c.passed) failed.push_back(&c);
  }
  if (!failed.empty()) o += "<h3>Failed checks</h3>" + check_table(failed, "failed-checks");

  if (d.analysed && !d.analysis.segments.empty()) {
    for (size_t s = 0; s < d.analysis.segments.size(); ++s) {
      const auto& seg = d.analysis.segments[s];
      o += "<h3>Sweep " + segment_name(seg.axis) + " (" + std::to_string(seg.stops.size()) + " stops): |g| std " +
           num(seg.g_norm.std, 3) + " → " + num(seg.g_norm_corrected.std, 3) + " m/s² (eq. 3)";
      if (d.calibration && d.calibration->fit.fitted && s < d.calibration->segments.size())
        o += " → " + num(d.calibration->segments[s].g_norm_calibrated.std, 3) + " m/s² (calibrated)";
      o += "</h3><div class=\"figures\">";
      o += "<figure>" + g_norm_plot(d, s, r, false) + "</figure>";
      o += "<figure>" + g_norm_plot(d, s, r, true) + "</figure>";
      o += "<figure>" + axis_means_plot(d, s, r) + "</figure>";
      o += "</div>";
    }
  }
  if (!all.empty()) o += "<details class=\"all-checks\" open><summary>All checks (" + std::to_string(all.size()) +
                         ")</summary>" + check_table(all, "all-checks") + "</details>";
  return o + "</section>";
}

// Inline, so that the file opens anywhere; the print rules keep a figure or a table row on one
// page and print the verdict colours.
constexpr const char* kStyle = R"CSS(
:root { --pass: #2e9e43; --fail: #c0392b; --error: #8a6d00; --aborted: #6b6b6b; }
* { box-sizing: border-box; }
body { font: 14px/1.4 system-ui, -apple-system, "Segoe UI", sans-serif; color: #1b1b1b; margin: 0 auto;
       max-width: 1900px; padding: 16px 24px; }
h1 { font-size: 22px; margin: 0 0 8px; } h2 { font-size: 18px; margin: 24px 0 6px; } h3 { font-size: 15px; margin: 14px 0 6px; }
.verdict { display: inline-block; padding: 1px 10px; border-radius: 4px; color: #fff; font-weight: 700; font-size: 0.9em; }
.verdict.pass { background: var(--pass); } .verdict.fail { background: var(--fail); }
.verdict.error { background: var(--error); } .verdict.aborted { background: var(--aborted); }
.marginal-tag { font-size: 0.75em; border: 1px solid #8a6d00; color: #8a6d00; padding: 0 6px; border-radius: 4px; }
dl.facts { display: grid; grid-template-columns: max-content 1fr; gap: 2px 14px; margin: 0; }
dl.facts dt { color: #555; } dl.facts dd { margin: 0; }
.error { color: var(--fail); font-weight: 600; }
.note { color: #555; }
.fixture-grid { display: grid; grid-template-columns: repeat(auto-fill, minmax(160px, 1fr)); gap: 8px; }
.socket { display: flex; flex-direction: column; padding: 8px 10px; border-radius: 6px; color: #fff; text-decoration: none; }
.socket.pass { background: var(--pass); } .socket.fail { background: var(--fail); }
.socket.error { background: var(--error); } .socket.aborted { background: var(--aborted); }
.socket-name { font-size: 12px; opacity: 0.9; } .socket-verdict { font-size: 20px; font-weight: 700; }
.socket-serial { font-family: ui-monospace, monospace; overflow-wrap: anywhere; } .socket-dut { font-size: 12px; opacity: 0.9; }
section.dut { border-top: 3px solid #ccc; margin-top: 20px; }
section.dut.pass { border-top-color: var(--pass); } section.dut.fail { border-top-color: var(--fail); }
section.dut.error { border-top-color: var(--error); }
.figures { display: grid; grid-template-columns: 1fr 1fr; gap: 8px 16px; }
@media (min-width: 1600px) { .figures { grid-template-columns: 1fr 1fr 1fr; } }
@media (max-width: 900px) { .figures { grid-template-columns: 1fr; } }
figure { margin: 0; }
svg.plot { width: 100%; height: auto; display: block; max-width: 760px; }
svg.plot text { font: 11px system-ui, sans-serif; fill: #222; }
svg.plot .plot-title { font-size: 12.5px; font-weight: 600; }
svg.plot .axis-label { font-size: 11.5px; }
svg.plot .plot-area { fill: #fff; } svg.plot .plot-frame { fill: none; stroke: #555; stroke-width: 1; }
svg.plot .grid line { stroke: #e3e3e3; stroke-width: 1; }
svg.plot .series-line { stroke-width: 1.4; } svg.plot .level { stroke-width: 1.2; stroke-dasharray: 6 3; }
svg.plot circle.pt { stroke: #fff; stroke-width: 0.6; }
table.checks { border-collapse: collapse; width: 100%; font-size: 12.5px; }
table.checks th, table.checks td { border-bottom: 1px solid #e3e3e3; padding: 3px 6px; text-align: left; vertical-align: top; }
table.checks td.n { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.checks tr.failed td { background: #fdecea; } table.checks tr.marginal td:first-child { border-left: 3px solid #8a6d00; }
summary { cursor: pointer; font-weight: 600; margin: 12px 0 6px; }
@media print {
  body { max-width: none; padding: 0; font-size: 11px; }
  * { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
  section.dut { break-before: page; }
  figure, tr, .socket { break-inside: avoid; }
  .figures { grid-template-columns: 1fr 1fr; }
  section#rig { break-before: page; }
  svg.plot { max-width: none; }
  a { color: inherit; }
}
)CSS";

}  // namespace

std::string report_html(const RunRecord& r) {
  std::string o = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                  "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
                  "<title>" + escape("tumblerig · " + (r.recipe_name.empty() ? std::string("run") : r.recipe_name) + " · " +
                                     to_string(r.outcome)) +
                  "</title><style>" + kStyle + "</style></head><body data-outcome=\"" + to_string(r.outcome) + "\">\n";
  o += header(r) + "\n" + fixture_section(r) + "\n";
  // The DUTs first (what the page is read for), then the station's own health.
  for (size_t i = 0; i < r.devices.size(); ++i) o += device_section(r.devices[i], i, r) + "\n";
  o += "<section id=\"rig\"><h2>Rig check</h2>";
  if (r.rig_check) {
    const auto& rc = *r.rig_check;
    o += "<p>" + std::string(rc.passed ? "Passed" : "<b>Failed</b>") + ": " + escape(rc.detail) + "</p>";
    if (!rc.stops.empty()) o += "<figure>" + rig_check_plot(rc) + "</figure>";
  } else {
    o += "<p class=\"note\">No rig check: no DUT was analysed.</p>";
  }
  o += "</section>\n" + motion_section(r) + "\n";
  o += "<footer class=\"note\"><p>Written by tumblerig with report.json beside it; the values under each plot's "
       "points are the report's.</p></footer></body></html>\n";
  return o;
}

void write_report_html(const RunRecord& r, const std::string& path) {
  write_whole_file(path, report_html(r), Replace::never);
}

std::unique_ptr<RecordSink> report_html_sink(const std::string& path) {
  return std::make_unique<FileSink>("report.html", path, [](RunRecord& r, const std::string& p) { write_report_html(r, p); });
}

}  // namespace tr::sequencer
