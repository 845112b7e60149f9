#include "sequencer/junit.hpp"

#include <sstream>
#include <stdexcept>

#include <spdlog/fmt/fmt.h>

#include "hal/i2c.hpp"
#include "sequencer/whole_file.hpp"

namespace tr::sequencer {

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  return o;
}

std::string num(double v) { return fmt::format("{:.6g}", v); }

}  // namespace

std::string to_junit_xml(const RunRecord& r) {
  int tests = 0, failures = 0, errors = 0;
  std::ostringstream suites;
  for (const auto& d : r.devices) {
    int t = 0, f = 0, e = 0;
    std::ostringstream cases;
    const std::string cls = esc(d.spec.id);
    if (d.outcome == Outcome::error || d.outcome == Outcome::aborted) {
      ++t;
      ++e;
      cases << "    <testcase classname=\"" << cls << "\" name=\"screening\"><error message=\""
            << esc(d.error.empty() ? to_string(d.outcome) : d.error) << "\"/></testcase>\n";
    }
    for (const auto& c : d.checks) {
      ++t;
      cases << "    <testcase classname=\"" << cls << "\" name=\""
            << esc(c.segment.empty() ? c.name : c.name + "[" + c.segment + "]") << "\">";
      if (!c.passed) {
        ++f;
        const std::string limit = c.range ? "[" + num((*c.range)[0]) + ", " + num((*c.range)[1]) + "]" : num(c.limit);
        cases << "<failure message=\""
              << esc(c.message.empty() ? num(c.value) + " " + c.units + " not " + c.comparison + " " + limit : c.message)
              << "\"/>";
      }
      cases << "</testcase>\n";
    }
    tests += t;
    failures += f;
    errors += e;
    suites << "  <testsuite name=\"" << esc(d.spec.id + " " + config::to_string(d.spec.model) + " " + d.spec.bus + " " +
                                              hal::hex8(d.spec.address))
           << "\" tests=\"" << t << "\" failures=\"" << f << "\" errors=\"" << e << "\">\n"
           << cases.str() << "  </testsuite>\n";
  }
  if (!r.error.empty()) {  // a station-level problem is an error of its own
    ++tests;
    ++errors;
    suites << "  <testsuite name=\"station\" tests=\"1\" failures=\"0\" errors=\"1\">\n"
           << "    <testcase classname=\"station\" name=\"run\"><error message=\"" << esc(r.error)
           << "\"/></testcase>\n  </testsuite>\n";
  }
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites name=\"tumblerig " << esc(r.recipe_name) << "\" tests=\"" << tests << "\" failures=\"" << failures
    << "\" errors=\"" << errors << "\" time=\"" << num(r.wall_s) << "\">\n"
    << suites.str() << "</testsuites>\n";
  return o.str();
}

void write_junit(const RunRecord& r, const std::string& path) {
  write_whole_file(path, to_junit_xml(r), Replace::allowed);  // never half a file for CI to parse
}

std::unique_ptr<RecordSink> junit_sink(const std::string& path) {
  return std::make_unique<FileSink>("JUnit XML", path, [](RunRecord& r, const std::string& p) { write_junit(r, p); });
}

}  // namespace tr::sequencer
