#pragma once
// The run record as JSON (config/schemas/report.schema.json): the only place the record is
// serialised, so report.json, a fallback report and any later JSON output agree key for key.
#include <nlohmann/json.hpp>

#include "sequencer/record.hpp"

namespace tr::sequencer {

nlohmann::json to_json(const RunRecord& r);
// One device as report.json's devices[] holds it (the per-DUT record takes its checks from here).
nlohmann::json to_json(const DeviceRecord& d);

}  // namespace tr::sequencer
