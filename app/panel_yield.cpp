#include "app/panel_yield.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "html/escape.hpp"
#include "quality/store_query.hpp"
#include "quality/yield.hpp"
#include "sequencer/utc_time.hpp"
#include "store/store.hpp"

namespace tr::app {

namespace {

std::string percent(double v) { return fmt::format("{:.1f} %", 100 * v); }

}  // namespace

std::string shift_yield_fragment(const std::string& locator, const std::string& station) {
  // The shift is the UTC day: the same --since a test engineer would type for today.
  const std::string since = sequencer::iso8601_utc(sequencer::wall_now_seconds()).substr(0, 10) + "T00:00:00Z";
  const std::string heading = "<h3>This shift's yield</h3><p class=\"muted\">station " + html::escape(station) +
                              ", DUT tests since " + since + " (as <code>tumblerig yield --station " +
                              html::escape(station) + " --since " + since.substr(0, 10) + "</code>)</p>";
  try {
    const store::Locator loc = store::parse_locator(locator);
    if (loc.backend == store::Backend::sqlite && !std::filesystem::is_regular_file(loc.text))
      return heading + "<p id=\"yield-none\">No results stored yet (" + html::escape(loc.text) + ").</p>";
    const auto db = store::Store::open(locator);
    const auto rows = quality::fetch_yield_rows(db->session(), {since, station, "", ""});
    if (rows.empty()) return heading + "<p id=\"yield-none\">No DUT tests stored in this shift yet.</p>";
    const auto y = quality::summarize_yield(rows);
    const auto& t = y.total;
    std::string out = heading + "<table id=\"yield-table\"><tr><th>tested</th><th>tests</th><th>passed</th>"
                                "<th>failed</th><th>error</th><th>FPY</th><th>LPY</th></tr><tr>";
    out += fmt::format("<td data-k=\"tested\">{}</td><td data-k=\"tests\">{}</td><td data-k=\"passed\">{}</td>"
                       "<td data-k=\"failed\">{}</td><td data-k=\"error\">{}</td><td data-k=\"fpy\" data-v=\"{}\">{}</td>"
                       "<td data-k=\"lpy\" data-v=\"{}\">{}</td></tr></table>",
                       t.tested, t.tests, t.passed, t.failed, t.error, t.fpy, percent(t.fpy), t.lpy, percent(t.lpy));
    if (!y.pareto.empty()) {
      out += "<p>Failing most: ";
      for (std::size_t i = 0; i < y.pareto.size() && i < 3; ++i)
        out += (i ? ", " : "") + html::escape(y.pareto[i].check) + " (" + std::to_string(y.pareto[i].count) + ")";
      out += "</p>";
    }
    return out;
  } catch (const std::exception& e) {
    return heading + "<p id=\"yield-error\" class=\"muted\">The results store cannot be read: " + html::escape(e.what()) +
           "</p>";
  }
}

}  // namespace tr::app
