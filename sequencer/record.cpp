#include "sequencer/record.hpp"

#include <algorithm>

namespace tr::sequencer {

std::string to_string(Outcome o) {
  switch (o) {
    case Outcome::pass: return "PASS";
    case Outcome::fail: return "FAIL";
    case Outcome::error: return "ERROR";
    case Outcome::aborted: return "ABORTED";
  }
  return "ERROR";
}

bool DeviceRecord::marginal() const {
  return std::any_of(checks.begin(), checks.end(), [](const Check& c) { return c.marginal; });
}

RunRecord new_record(const config::Recipe& recipe, std::string rig_kind, std::string station) {
  RunRecord r;
  r.recipe_name = recipe.name;
  r.recipe_file = recipe.source;
  r.gravity = {recipe.gravity_mps2, recipe.gravity_source, recipe.gravity_u_mps2, recipe.site};
  r.rig_kind = std::move(rig_kind);
  r.station = std::move(station);
  return r;
}

Outcome run_outcome(const std::vector<DeviceRecord>& devices) {
  if (devices.empty()) return Outcome::error;
  bool fail = false;
  for (const auto& d : devices) {
    if (d.outcome == Outcome::error || d.outcome == Outcome::aborted) return Outcome::error;
    if (d.outcome == Outcome::fail) fail = true;
  }
  return fail ? Outcome::fail : Outcome::pass;
}

}  // namespace tr::sequencer
