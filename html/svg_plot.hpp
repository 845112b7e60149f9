#pragma once
// A small x–y plot as inline SVG: axes with round-number ticks, labels, series drawn as markers
// and/or a polyline, horizontal reference lines and bands, and a legend. The SVG has a viewBox
// and no fixed pixel size, so it scales with the page, prints sharp and stays readable zoomed.
//
// Every marker carries its exact value in data attributes (data-<x_attr>, data-<y_attr>, with the
// shortest text that reads back as the same double), so a test can compare a drawn point with the
// figure in report.json; all text is escaped (html/escape.hpp).
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tr::html {

struct PlotPoint {
  double x = 0, y = 0;
};

struct PlotSeries {
  std::string name;   // in the legend and as data-series on each marker
  std::string color;  // a CSS colour from the program (never from input)
  std::vector<PlotPoint> points;
  bool markers = true;  // a <circle> per point, each with its data attributes
  bool line = false;    // a polyline through the points in order
  bool dashed = false;
  std::string x_attr = "x", y_attr = "y";  // data-<x_attr>, data-<y_attr> on the markers
};

// A horizontal line (a reference value) or, with `half_width`, a band y ± half_width.
struct PlotLevel {
  std::string name;
  std::string color;
  double y = 0;
  double half_width = 0;  // 0: a line
};

struct Plot {
  std::string id;      // data-plot on the <svg> (what the plot shows: "g-norm", "axis-means", …)
  std::string title;   // above the plot area
  std::string x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotLevel> levels;           // drawn under the series
  std::optional<std::pair<double, double>> x_range, y_range;  // else from the data (and levels)
  std::optional<double> x_tick_step;       // else round-number ticks
  std::vector<std::pair<std::string, std::string>> attributes;  // more data-* on the <svg> (escaped)
  double width = 640, height = 320;        // the viewBox, in SVG user units
};

// The plot as one <svg> element.
std::string svg(const Plot& p);

// Round-number ticks (1, 2, 5 × 10^k) covering [lo, hi] with about `target` intervals.
std::vector<double> nice_ticks(double lo, double hi, int target);

// The shortest decimal text that reads back as exactly `v` ("9.80665", "1e-05", "nan").
std::string exact_number(double v);

}  // namespace tr::html
