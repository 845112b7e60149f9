#include "station/population.hpp"

#include <algorithm>
#include <deque>
#include <map>

#include "config/rig_config_parser.hpp"
#include "sensors/datasheet_spec.hpp"
#include "sequencer/screening.hpp"
#include "sim/error_model.hpp"
#include "station/build_station.hpp"

namespace tr::station {

namespace {

constexpr double kMg = 9.80665e-3;  // m/s² per mg

}  // namespace

double population_uniform(uint64_t seed, uint64_t k) {
  return static_cast<double>(sim::splitmix64(sim::splitmix64(seed) ^ (k * 0x100000001b3ULL)) >> 11) * (2.0 / 9007199254740992.0) -
         1.0;
}

Part draw_in_spec(config::ChipModel model, const config::SpecConfig& spec, uint64_t seed, uint64_t index, int corner) {
  const auto e = sensors::effective_spec(model, spec);
  // 16 draws per part, so part `index` is the same whatever else is drawn.
  auto u = [&](unsigned k) { return population_uniform(seed, index * 16 + k); };
  Part p;
  p.device.model = model;
  for (int k = 0; k < 3; ++k) {
    double ub = u(3 * k), us = u(3 * k + 1);
    if (corner >= 0) {  // 99 % of the tolerance: in spec, whatever the fit's last digit
      ub = ((corner >> (3 + k)) & 1 ? 1 : -1) * 0.99;
      us = ((corner >> k) & 1 ? 1 : -1) * 0.99;
    }
    p.device.bias_mps2[k] = ub * e.bias_tol_mg[k] * kMg;
    p.device.scale_factor[k] = 1 + us * e.sensitivity_tol_pct[k] / 100;
    p.device.misalignment_deg[k] = 0.2 * u(3 * k + 2);
  }
  // Cross-axis terms C_ij within ±tol/2 each, so every pair's non-orthogonality (≈ C_ij + C_ji,
  // what the fit sees and cross_axis_* judges) lies within the datasheet's ±tol. The y–z pair too,
  // though no Z+Y schedule can observe it. None at the corners (bias and scale only).
  if (corner < 0)
    for (unsigned c = 0; c < 6; ++c) p.device.cross_axis_pct[c] = 0.5 * e.cross_axis_tol_pct * u(9 + c);
  p.detail = corner >= 0 ? "corner " + std::to_string(corner) : "uniform";
  return p;
}

PopulationResult screen_population(const config::Recipe& recipe, const std::vector<Part>& parts, uint64_t seed,
                                   const std::string& out_dir, const std::function<void(size_t, size_t)>& progress) {
  std::map<config::ChipModel, std::deque<size_t>> queue;  // part indices waiting, per model
  for (size_t i = 0; i < parts.size(); ++i) queue[parts[i].device.model].push_back(i);
  PopulationResult result;
  result.parts.reserve(parts.size());
  size_t done = 0;
  while (std::any_of(queue.begin(), queue.end(), [](const auto& q) { return !q.second.empty(); })) {
    auto rig = config::default_sim_rig();
    rig.sim.seed = seed + static_cast<uint64_t>(result.runs);
    rig.sim.devices_from_recipe = false;
    config::Recipe r = recipe;
    r.devices.clear();
    std::vector<size_t> in_run;
    for (const auto& socket : recipe.devices) {
      auto& q = queue[socket.model];
      if (q.empty()) continue;
      const size_t i = q.front();
      q.pop_front();
      config::SimDeviceConfig d = parts[i].device;
      d.bus = socket.bus;
      d.address = socket.address;
      rig.sim.devices.push_back(d);
      r.devices.push_back(socket);
      in_run.push_back(i);
    }
    if (in_run.empty()) break;  // parts of a model the recipe has no socket for
    sequencer::RunOptions opt;
    opt.out_dir = out_dir;
    opt.replace_outputs = true;  // one scratch folder for every run
    opt.progress = false;
    auto st = build_station(rig, r);
    auto rec = sequencer::run_screening(r, st, opt);
    ++result.runs;
    result.rig_s.push_back(rec.rig_s);
    result.rig_errors += rec.rig_check && !rec.rig_check->passed;
    for (size_t k = 0; k < in_run.size() && k < rec.devices.size(); ++k)
      result.parts.push_back(ScreenedPart{parts[in_run[k]], std::move(rec.devices[k])});
    done += in_run.size();
    if (progress) progress(done, parts.size());
  }
  return result;
}

}  // namespace tr::station
