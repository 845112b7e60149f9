// `tumblerig spc CHECK`: mean, std, Cp/Cpk, the I-MR chart and Western Electric rules 1 and 4 of
// one check over the last N DUT tests in the results store (quality/spc.hpp has the definitions).
#include <algorithm>
#include <iostream>

#include <spdlog/spdlog.h>

#include "app/commands.hpp"
#include "app/quality_input.hpp"
#include "quality/quality_json.hpp"
#include "quality/quality_text.hpp"
#include "quality/spc.hpp"
#include "quality/store_query.hpp"
#include "sequencer/exit_codes.hpp"

namespace tr::app {

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + (s.empty() ? std::string("''") : s);
  return out;
}

}  // namespace

int cmd_spc(const Options& o) {
  quality::Filters f;
  if (!quality_filters(o, f)) return sequencer::kExitInvalidInput;
  if (o.last < 2) {
    spdlog::error("--last {}: SPC needs at least 2 parts (one moving range)", o.last);
    return sequencer::kExitInvalidInput;
  }
  int code = sequencer::kExitPass;
  const auto locator = store_locator(o);
  if (!locator) return sequencer::kExitInvalidInput;
  auto store = open_store_to_read(*locator, code);
  if (!store) return code;
  const std::string where = store::redacted(store->locator());
  try {
    auto& sql = store->session();
    if (quality::count_dut_tests(sql) == 0) {
      spdlog::error("the results store {} holds no DUT tests yet", where);
      return sequencer::kExitInvalidInput;
    }
    const auto segments = quality::check_segments(sql, o.check);
    if (segments.empty()) {
      spdlog::error("unknown check '{}' in {}; its checks: {}", o.check, where, joined(quality::check_names(sql)));
      return sequencer::kExitInvalidInput;
    }
    std::string segment = o.segment;
    if (!o.segment_given) {
      // A check measured per segment (Z, Y, X) is three processes: the caller says which.
      if (segments.size() > 1) {
        spdlog::error("check '{}' was measured on segments {}: choose one with --segment", o.check, joined(segments));
        return sequencer::kExitInvalidInput;
      }
      segment = segments.front();
    } else if (std::find(segments.begin(), segments.end(), segment) == segments.end()) {
      spdlog::error("check '{}' has no segment '{}'; its segments: {}", o.check, segment, joined(segments));
      return sequencer::kExitInvalidInput;
    }
    const auto series = quality::fetch_spc_series(sql, o.check, segment, o.last, f);
    if (series.points.size() < 2) {
      spdlog::error("check '{}'{} has {} value(s) matching {}: SPC needs at least 2", o.check,
                    segment.empty() ? "" : " segment " + segment, series.points.size(),
                    quality::describe(f).empty() ? "the store" : quality::describe(f));
      return sequencer::kExitInvalidInput;
    }
    std::vector<double> values;
    values.reserve(series.points.size());
    for (const auto& p : series.points) values.push_back(p.value);
    const auto r = quality::compute_spc(values, series.limits);
    if (o.json) {
      std::cout << quality::spc_json(o.check, segment, series, r, f).dump(2) << "\n";
    } else {
      std::cout << quality::spc_text(o.check, segment, series, r, f);
    }
  } catch (const std::exception& e) {
    spdlog::error("store {}: {}", where, e.what());
    return sequencer::kExitError;
  }
  return sequencer::kExitPass;
}

}  // namespace tr::app
