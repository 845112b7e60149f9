#include "html/svg_plot.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <tuple>

#include "html/escape.hpp"

namespace tr::html {

namespace {

// The plot area inside the viewBox: room on the left for the y tick labels and the y label, at the
// top for the title, and below for the x tick labels, the x label and the legend.
constexpr double kLeft = 74, kRight = 16, kTop = 30, kBottom = 76;
constexpr double kCharWidth = 6.6;  // of the 11-unit sans-serif labels, for laying out the legend

std::string coord(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// A tick label with as many decimals as the step needs (0.005 → "9.805", 45 → "90").
std::string tick_label(double v, double step) {
  const int decimals = step > 0 ? std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 9) : 3;
  if (std::abs(v) < step * 1e-6) v = 0;  // no "-0.000"
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::pair<double, double> padded(double lo, double hi) {
  if (!(hi > lo)) {
    const double d = std::max(std::abs(lo) * 1e-3, 1e-9);
    return {lo - d, hi + d};
  }
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

struct Extent {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

}  // namespace

std::string exact_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (const double m : {1.0, 2.0, 5.0})
    if (raw <= m * mag * (1 + 1e-9)) {
      step = m * mag;
      break;
    }
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; ++k) ticks.push_back(k * step);
  return ticks;
}

std::string svg(const Plot& p) {
  // The ranges: as given, else what the data and the levels span, padded.
  Extent ex, ey;
  for (const auto& s : p.series)
    for (const auto& pt : s.points) {
      ex.add(pt.x);
      ey.add(pt.y);
    }
  for (const auto& l : p.levels) {
    ey.add(l.y - l.half_width);
    ey.add(l.y + l.half_width);
  }
  // Plain variables, not structured bindings: clang 14 (the fuzz build's) cannot capture those in
  // the lambdas below.
  double x0, x1, y0, y1;
  std::tie(x0, x1) = p.x_range ? *p.x_range : (ex.empty() ? std::pair{0.0, 1.0} : padded(ex.lo, ex.hi));
  std::tie(y0, y1) = p.y_range ? *p.y_range : (ey.empty() ? std::pair{0.0, 1.0} : padded(ey.lo, ey.hi));
  if (!(x1 > x0)) std::tie(x0, x1) = padded(x0, x0);
  if (!(y1 > y0)) std::tie(y0, y1) = padded(y0, y0);

  const double w = p.width, h = p.height;
  const double pw = w - kLeft - kRight, ph = h - kTop - kBottom;
  const auto sx = [&](double x) { return kLeft + (x - x0) / (x1 - x0) * pw; };
  const auto sy = [&](double y) { return kTop + (y1 - y) / (y1 - y0) * ph; };

  // The legend under the x label, items side by side, wrapping onto more rows (the viewBox grows).
  std::string legend = "<g class=\"legend\">";
  double lx = kLeft, ly = kTop + ph + 52;
  int rows = 1;
  const auto item = [&](const std::string& name, const std::string& swatch) {
    const double width = 30 + kCharWidth * static_cast<double>(name.size());
    if (lx > kLeft && lx + width > w - kRight) {
      lx = kLeft;
      ly += 16;
      ++rows;
    }
    legend += "<g transform=\"translate(" + coord(lx) + " " + coord(ly) + ")\">" + swatch + "<text x=\"22\" y=\"4\">" +
              escape(name) + "</text></g>";
    lx += width;
  };
  for (const auto& l : p.levels)
    item(l.name, l.half_width > 0 ? "<rect x=\"0\" y=\"-5\" width=\"16\" height=\"10\" fill=\"" + escape(l.color) + "\"/>"
                                  : "<line x1=\"0\" y1=\"0\" x2=\"16\" y2=\"0\" stroke=\"" + escape(l.color) + "\"/>");
  for (const auto& s : p.series) {
    std::string sw;
    if (s.line)
      sw += "<line x1=\"0\" y1=\"0\" x2=\"16\" y2=\"0\" stroke=\"" + escape(s.color) + "\"" +
            (s.dashed ? " stroke-dasharray=\"5 3\"" : "") + "/>";
    if (s.markers) sw += "<circle cx=\"8\" cy=\"0\" r=\"3\" fill=\"" + escape(s.color) + "\"/>";
    item(s.name, sw);
  }
  legend += "</g>";
  const double total_h = h + 16 * (rows - 1);

  std::string o;
  o += "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + coord(w) + " " + coord(total_h) +
       "\" role=\"img\" data-plot=\"" + escape(p.id) + "\"";
  for (const auto& [k, v] : p.attributes) o += " data-" + escape(k) + "=\"" + escape(v) + "\"";
  o += " aria-label=\"" + escape(p.title) + "\">";
  o += "<title>" + escape(p.title) + "</title>";
  o += "<text class=\"plot-title\" x=\"" + coord(kLeft) + "\" y=\"18\">" + escape(p.title) + "</text>";
  o += "<rect class=\"plot-area\" x=\"" + coord(kLeft) + "\" y=\"" + coord(kTop) + "\" width=\"" + coord(pw) +
       "\" height=\"" + coord(ph) + "\"/>";

  // Grid and ticks.
  std::vector<double> xt;
  if (p.x_tick_step && *p.x_tick_step > 0) {
    for (double k = std::ceil(x0 / *p.x_tick_step - 1e-9); k * *p.x_tick_step <= x1 + 1e-9; ++k)
      xt.push_back(k * *p.x_tick_step);
  } else {
    xt = nice_ticks(x0, x1, 8);
  }
  const std::vector<double> yt = nice_ticks(y0, y1, 5);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : (x1 - x0);
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : (y1 - y0);
  o += "<g class=\"grid\">";
  for (const double t : xt)
    o += "<line x1=\"" + coord(sx(t)) + "\" y1=\"" + coord(kTop) + "\" x2=\"" + coord(sx(t)) + "\" y2=\"" +
         coord(kTop + ph) + "\"/>";
  for (const double t : yt)
    o += "<line x1=\"" + coord(kLeft) + "\" y1=\"" + coord(sy(t)) + "\" x2=\"" + coord(kLeft + pw) + "\" y2=\"" +
         coord(sy(t)) + "\"/>";
  o += "</g><g class=\"ticks\">";
  for (const double t : xt)
    o += "<text x=\"" + coord(sx(t)) + "\" y=\"" + coord(kTop + ph + 15) + "\" text-anchor=\"middle\">" +
         tick_label(t, xstep) + "</text>";
  for (const double t : yt)
    o += "<text x=\"" + coord(kLeft - 5) + "\" y=\"" + coord(sy(t) + 4) + "\" text-anchor=\"end\">" +
         tick_label(t, ystep) + "</text>";
  o += "</g>";
  o += "<text class=\"axis-label\" x=\"" + coord(kLeft + pw / 2) + "\" y=\"" + coord(kTop + ph + 32) +
       "\" text-anchor=\"middle\">" + escape(p.x_label) + "</text>";
  o += "<text class=\"axis-label\" transform=\"translate(14 " + coord(kTop + ph / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">" + escape(p.y_label) + "</text>";

  // Everything drawn from data is clipped to the plot area (a point outside a given range).
  const std::string clip = "clip-" + std::to_string(std::hash<std::string>{}(p.id + p.title) % 1000000007u);
  o += "<clipPath id=\"" + escape(clip) + "\"><rect x=\"" + coord(kLeft) + "\" y=\"" + coord(kTop) + "\" width=\"" +
       coord(pw) + "\" height=\"" + coord(ph) + "\"/></clipPath>";
  o += "<g clip-path=\"url(#" + escape(clip) + ")\">";
  for (const auto& l : p.levels) {
    if (l.half_width > 0) {
      const double top = sy(l.y + l.half_width), bottom = sy(l.y - l.half_width);
      o += "<rect class=\"band\" data-level=\"" + escape(l.name) + "\" data-y=\"" + exact_number(l.y) +
           "\" data-half-width=\"" + exact_number(l.half_width) + "\" x=\"" + coord(kLeft) + "\" y=\"" + coord(top) +
           "\" width=\"" + coord(pw) + "\" height=\"" + coord(bottom - top) + "\" fill=\"" + escape(l.color) +
           "\"/>";
    } else {
      o += "<line class=\"level\" data-level=\"" + escape(l.name) + "\" data-y=\"" + exact_number(l.y) + "\" x1=\"" +
           coord(kLeft) + "\" y1=\"" + coord(sy(l.y)) + "\" x2=\"" + coord(kLeft + pw) + "\" y2=\"" +
           coord(sy(l.y)) + "\" stroke=\"" + escape(l.color) + "\"/>";
    }
  }
  for (const auto& s : p.series) {
    if (s.line && s.points.size() > 1) {
      o += "<polyline class=\"series-line\" data-series=\"" + escape(s.name) + "\" fill=\"none\" stroke=\"" +
           escape(s.color) + "\"" + (s.dashed ? " stroke-dasharray=\"5 3\"" : "") + " points=\"";
      for (const auto& pt : s.points)
        if (std::isfinite(pt.x) && std::isfinite(pt.y)) o += coord(sx(pt.x)) + "," + coord(sy(pt.y)) + " ";
      o += "\"/>";
    }
    if (!s.markers) continue;
    o += "<g class=\"series\" data-series=\"" + escape(s.name) + "\" fill=\"" + escape(s.color) + "\">";
    for (const auto& pt : s.points) {
      // A point that is not a number keeps its marker (its value is data too), at the axis.
      const double cx = std::isfinite(pt.x) ? sx(pt.x) : kLeft, cy = std::isfinite(pt.y) ? sy(pt.y) : kTop + ph;
      o += "<circle class=\"pt\" data-series=\"" + escape(s.name) + "\" data-" + escape(s.x_attr) + "=\"" +
           exact_number(pt.x) + "\" data-" + escape(s.y_attr) + "=\"" + exact_number(pt.y) + "\" cx=\"" + coord(cx) +
           "\" cy=\"" + coord(cy) + "\" r=\"3\"><title>" + escape(s.name) + ": " + exact_number(pt.x) + ", " +
           exact_number(pt.y) + "</title></circle>";
    }
    o += "</g>";
  }
  o += "</g>";
  o += "<rect class=\"plot-frame\" x=\"" + coord(kLeft) + "\" y=\"" + coord(kTop) + "\" width=\"" + coord(pw) +
       "\" height=\"" + coord(ph) + "\"/>";

  o += legend;
  o += "</svg>";
  return o;
}

}  // namespace tr::html
