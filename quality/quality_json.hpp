#pragma once
// `yield --json` and `spc --json`: the field names are an interface (README "Yield", "SPC").
#include <nlohmann/json.hpp>

#include "quality/filters.hpp"
#include "quality/spc.hpp"
#include "quality/store_query.hpp"
#include "quality/yield.hpp"

namespace tr::quality {

nlohmann::json yield_json(const YieldSummary& s, const Filters& f);
nlohmann::json spc_json(const std::string& check, const std::string& segment, const SpcSeries& series,
                        const SpcResult& r, const Filters& f);

}  // namespace tr::quality
