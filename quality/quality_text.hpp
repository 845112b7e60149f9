#pragma once
// `yield` and `spc` on a terminal: aligned tables a shift leader reads (JSON: quality_json.hpp).
#include <string>

#include "quality/filters.hpp"
#include "quality/spc.hpp"
#include "quality/store_query.hpp"
#include "quality/yield.hpp"

namespace tr::quality {

std::string yield_text(const YieldSummary& s, const Filters& f);
std::string spc_text(const std::string& check, const std::string& segment, const SpcSeries& series,
                     const SpcResult& r, const Filters& f);

}  // namespace tr::quality
