#include "quality/yield.hpp"

#include <algorithm>
#include <set>
#include <tuple>
#include <unordered_map>

namespace tr::quality {

namespace {

// Earlier attempt first: by start time, then by the store's row id.
bool earlier(const DutTestRow& a, const DutTestRow& b) {
  return std::tie(a.started_utc, a.id) < std::tie(b.started_utc, b.id);
}

template <class Rows, class Get>
YieldCounts counts_of(const Rows& rows, Get get) {
  YieldCounts c;
  struct Ends {
    const DutTestRow* first;
    const DutTestRow* last;
  };
  std::unordered_map<std::string, Ends> by_serial;
  for (const auto& item : rows) {
    const DutTestRow& r = get(item);
    ++c.tests;
    if (r.outcome == "PASS") {
      ++c.passed;
    } else if (r.outcome == "FAIL") {
      ++c.failed;
    } else {  // ERROR, ABORTED, or an outcome this build does not know: no verdict on the part
      ++c.error;
      if (r.outcome == "ABORTED") ++c.aborted;
    }
    auto [it, fresh] = by_serial.try_emplace(r.serial, Ends{&r, &r});
    if (!fresh) {
      if (earlier(r, *it->second.first)) it->second.first = &r;
      if (earlier(*it->second.last, r)) it->second.last = &r;
    }
  }
  c.tested = static_cast<int64_t>(by_serial.size());
  for (const auto& [serial, e] : by_serial) {
    if (e.first->outcome == "PASS") ++c.first_pass;
    if (e.last->outcome == "PASS") ++c.last_pass;
  }
  if (c.tested > 0) {
    c.fpy = static_cast<double>(c.first_pass) / static_cast<double>(c.tested);
    c.lpy = static_cast<double>(c.last_pass) / static_cast<double>(c.tested);
  }
  return c;
}

}  // namespace

YieldCounts yield_counts(const std::vector<DutTestRow>& rows) {
  return counts_of(rows, [](const DutTestRow& r) -> const DutTestRow& { return r; });
}

std::vector<ParetoEntry> failure_pareto(const std::vector<DutTestRow>& rows) {
  std::map<std::string, int64_t> counts;
  for (const auto& r : rows) {
    // A check failing on two segments of one attempt is one failed attempt of that check.
    const std::set<std::string> once(r.failed_checks.begin(), r.failed_checks.end());
    for (const auto& check : once) ++counts[check];
  }
  std::vector<ParetoEntry> out;
  out.reserve(counts.size());
  for (const auto& [check, n] : counts) out.push_back({check, n});
  std::stable_sort(out.begin(), out.end(), [](const ParetoEntry& a, const ParetoEntry& b) { return a.count > b.count; });
  return out;
}

YieldSummary summarize_yield(const std::vector<DutTestRow>& rows) {
  YieldSummary s;
  s.total = yield_counts(rows);
  s.pareto = failure_pareto(rows);
  std::map<SocketKey, std::vector<const DutTestRow*>> socket_rows;
  std::map<std::string, std::vector<const DutTestRow*>> station_rows;
  for (const auto& r : rows) {
    socket_rows[{r.socket_number, r.socket_label}].push_back(&r);
    station_rows[r.station].push_back(&r);
  }
  const auto deref = [](const DutTestRow* r) -> const DutTestRow& { return *r; };
  for (const auto& [k, v] : socket_rows) s.per_socket[k] = counts_of(v, deref);
  for (const auto& [k, v] : station_rows) s.per_station[k] = counts_of(v, deref);
  return s;
}

}  // namespace tr::quality
