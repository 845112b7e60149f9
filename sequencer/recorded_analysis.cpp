#include "sequencer/recorded_analysis.hpp"

#include <algorithm>
#include <chrono>

#include "sensors/lsm9ds1.hpp"
#include "sensors/mpu9250.hpp"
#include "sequencer/judging.hpp"

namespace tr::sequencer {

namespace {

// The chip filter a run with this recipe configured: the drivers' own choice (capture.csv does not
// record it), so noise_density is judged on a recorded capture as it was in the run.
// (and its resolution, which saturation_* needs).
sensors::AppliedSettings planned_settings(config::ChipModel model, const config::CaptureSpec& c) {
  sensors::AccelSettings want;
  want.range_g = c.range_g;
  want.rate_hz = c.rate_hz;
  want.bandwidth_hz = c.bandwidth_hz;
  try {
    return model == config::ChipModel::mpu9250 ? sensors::Mpu9250::plan(want).applied
                                               : sensors::Lsm9ds1::plan(want).applied;
  } catch (const std::exception&) {
    sensors::AppliedSettings none;
    none.bandwidth_hz = 0;  // noise_density then says the bandwidth is not known
    none.mps2_per_lsb = 0;  // and saturation_* is left out
    return none;
  }
}

std::vector<SegmentResult> stop_results(const RecordedDevice& rec) {
  std::vector<SegmentResult> segs;
  for (const auto& rs : rec.segments) {
    SegmentResult seg;
    seg.axis = rs.axis;
    for (const auto& st : rs.stops) seg.stops.push_back(st.summary);
    segs.push_back(std::move(seg));
  }
  return segs;
}

DeviceRecord device_from_capture(const config::DeviceSpec& spec, const std::vector<RecordedDevice>& recorded,
                                 const config::Recipe& recipe, const std::string& capture_path) {
  DeviceRecord d;
  d.spec = spec;
  d.range_g = recipe.capture.range_g;
  auto it = std::find_if(recorded.begin(), recorded.end(), [&](const auto& x) { return x.id == spec.id; });
  if (it == recorded.end()) {
    d.error = "no rows for this device in " + capture_path;
    return d;
  }
  // A DUT whose capture is not whole (it failed mid-run, or the file was cut or edited) is not
  // judged as if it were.
  if (std::string why = check_against_recipe(*it, recipe); !why.empty()) {
    d.error = std::move(why);
    return d;
  }
  d.odr_hz = it->odr_hz();
  const auto planned = planned_settings(spec.model, recipe.capture);
  d.bandwidth_hz = planned.bandwidth_hz;
  d.mps2_per_lsb = planned.mps2_per_lsb;
  analyse_whole_device(d, stop_results(*it), recipe);
  judge_device(d, recipe);
  return d;
}

}  // namespace

RunRecord analyse_recorded(const config::Recipe& recipe, const std::vector<RecordedDevice>& recorded,
                           const std::string& capture_path) {
  const auto t0 = std::chrono::steady_clock::now();
  RunRecord r = new_record(recipe, "recorded", capture_path);  // no rig: the figures come from a file
  for (const auto& spec : recipe.devices) r.devices.push_back(device_from_capture(spec, recorded, recipe, capture_path));
  conclude_run(r);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace tr::sequencer
