#include "station/recipe_design.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "rig/motion_planner.hpp"
#include "sensors/datasheet_spec.hpp"
#include "sensors/lsm9ds1.hpp"
#include "sensors/mpu9250.hpp"
#include "sequencer/calibration.hpp"
#include "sequencer/judging.hpp"
#include "sequencer/lockstep_capture.hpp"
#include "sequencer/screening.hpp"
#include "station/build_station.hpp"

namespace tr::station {

namespace {

constexpr double kUg = 9.80665e-6;  // m/s² per µg
constexpr double kInf = std::numeric_limits<double>::infinity();

sensors::AppliedSettings applied_settings(config::ChipModel model, const config::CaptureSpec& c) {
  sensors::AccelSettings s;
  s.range_g = c.range_g;
  s.rate_hz = c.rate_hz;
  s.bandwidth_hz = c.bandwidth_hz;
  return model == config::ChipModel::mpu9250 ? sensors::Mpu9250::plan(s).applied : sensors::Lsm9ds1::plan(s).applied;
}

std::vector<config::ChipModel> models_of(const config::Recipe& r) {
  std::vector<config::ChipModel> out;
  for (const auto& d : r.devices)
    if (std::find(out.begin(), out.end(), d.model) == out.end()) out.push_back(d.model);
  return out;
}

// Gravity in the sensor frame at a stop (sim/sweep_geometry.hpp, default mount).
Eigen::Vector3d nominal_gravity(config::SweepAxis seg, double angle_deg, double g) {
  const double t = angle_deg * std::numbers::pi / 180.0;
  return g * (seg == config::SweepAxis::Z ? Eigen::Vector3d(std::cos(t), std::sin(t), 0)
                                          : Eigen::Vector3d(std::cos(t), 0, std::sin(t)));
}

// Samples the stillness gate reads per window from every DUT (sequencer/stillness.cpp: the window
// at the recipe's rate, at least 5).
int gate_window_samples(const config::CaptureSpec& c) {
  return std::max(5, static_cast<int>(std::lround(c.still_window_s * c.rate_hz)));
}

// I2C transfers per sample read from the FIFO, a drain every kFifoDrainSamples: MPU-9250
// INT_STATUS + FIFO_COUNT per drain and one burst per kFifoBurstFrames frames; LSM9DS1 FIFO_SRC per
// drain and one 6-byte read per sample (sensors/*.cpp drain_fifo, sequencer/lockstep_capture.cpp).
double transfers_per_sample(config::ChipModel m) {
  const double per_drain = sequencer::kFifoDrainSamples;
  if (m == config::ChipModel::mpu9250)
    return (2 + std::ceil(per_drain / double(sensors::mpu9250::kFifoBurstFrames))) / per_drain;
  return 1 + 1.0 / per_drain;
}

// Time of one move of the table from `from` to `to` steps, by rig/turntable.cpp's approach rule.
struct TableState {
  long long pos = 0;
  bool slack_taken = true;  // homing ends moving in + (the slow approach)
};
double move_s(TableState& s, long long target, const config::StepperAxisConfig& a, double steps_per_rev) {
  const int dir = a.approach_direction;
  const long long over = std::llround(a.approach_deg / 360.0 * steps_per_rev);
  const double v = a.max_speed_deg_s / 360.0 * steps_per_rev, acc = a.accel_deg_s2 / 360.0 * steps_per_rev;
  const long long delta = target - s.pos;
  double t = 0;
  if (delta == 0 && s.slack_taken) return 0;
  if (delta * dir > 0 && (s.slack_taken || std::llabs(delta) >= over)) {
    t = rig::plan_duration_s(delta, v, acc);
  } else {
    const long long via = target - dir * over;
    t = rig::plan_duration_s(via - s.pos, v, acc) + rig::plan_duration_s(target - via, v, acc);
  }
  s.pos = target;
  s.slack_taken = true;
  return t;
}

// The part of the changeover's homing that depends on where the last sweep left the table: the
// fast search in + from there to the home flag (rig/stepper_axis.cpp home()).
double rehome_search_s(const config::Recipe& r, const config::RigConfig& rig) {
  if (rig.changeover != config::Changeover::remount || r.segments.size() < 2) return 0;
  double t = 0;
  for (size_t i = 0; i + 1 < r.segments.size(); ++i) {
    const auto& a = r.segments[i].angles_deg;
    if (a.empty()) continue;
    double to_flag = std::fmod(rig.table.home_offset_deg - a.back(), 360.0);
    if (to_flag < 0) to_flag += 360;
    t += to_flag / rig.table.home_fast_deg_s;
  }
  return t;
}

TimePrediction predict_time(const config::Recipe& r, const config::RigConfig& rig, double fixed_s) {
  TimePrediction t;
  t.fixed_s = fixed_s + rehome_search_s(r, rig);
  const auto& a = rig.table;
  const double steps_per_rev = a.full_steps_per_rev * a.microsteps * a.gear_ratio;
  double slowest_odr = kInf;
  for (auto m : models_of(r)) slowest_odr = std::min(slowest_odr, applied_settings(m, r.capture).odr_hz);
  const bool gate = r.capture.still_window_s > 0;
  for (const auto& seg : r.segments) {
    TableState s;  // every sweep starts homed (remount) or where the flip left the table: at home
    s.pos = std::llround(a.home_offset_deg / 360.0 * steps_per_rev);
    for (double angle : seg.angles_deg) {
      t.moves_s += move_s(s, std::llround(angle / 360.0 * steps_per_rev), a, steps_per_rev);
      t.gate_s += r.capture.settle_s;
      // Two windows when the fixture is still at the first comparison (the lockstep read ends when
      // the slowest DUT has its samples).
      if (gate) t.gate_s += 2.0 * gate_window_samples(r.capture) / slowest_odr;
      t.capture_s += r.capture.samples / slowest_odr;
    }
  }
  t.total_s = t.fixed_s + t.moves_s + t.gate_s + t.capture_s;
  return t;
}

// The checks a run would report for an ideal part of `model` on this schedule, with the u the
// analysis would give: the stop summaries of the noise model through the real analysis.
std::vector<sequencer::Check> synthetic_checks(const config::Recipe& r, config::ChipModel model, double sigma,
                                               double n_eff, const sensors::AppliedSettings& as) {
  std::vector<sequencer::SegmentResult> segs;
  for (const auto& seg : r.segments) {
    sequencer::SegmentResult s;
    s.axis = seg.axis;
    for (double angle : seg.angles_deg) {
      sequencer::StopResult st;
      st.angle_deg = angle;
      st.mean_mps2 = nominal_gravity(seg.axis, angle, r.gravity_mps2);
      st.std_mps2 = Eigen::Vector3d::Constant(sigma);
      st.samples = r.capture.samples;
      st.n_eff = n_eff;
      s.stops.push_back(st);
    }
    segs.push_back(std::move(s));
  }
  sequencer::DeviceRecord d;
  d.spec.id = "design";
  d.spec.model = model;
  d.odr_hz = as.odr_hz;
  d.bandwidth_hz = as.bandwidth_hz;
  d.range_g = as.range_g;
  d.mps2_per_lsb = as.mps2_per_lsb;
  sequencer::analyse_whole_device(d, std::move(segs), r);
  if (!d.error.empty()) return {};
  sequencer::judge_device(d, r);
  // An ideal part that does not pass (an offset without a stop near +g, a fit the stops do not
  // determine) means the schedule cannot screen: no checks, so no candidate.
  if (d.outcome != sequencer::Outcome::pass) return {};
  for (const auto& src : d.analysis.offset_sources)
    if (!src.determined) return {};  // eq. 2 needs a stop near +g for every axis
  return d.checks;
}

bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

}  // namespace

double measure_fixed_s(const config::Recipe& recipe, const config::RigConfig& rig, const std::string& out_dir) {
  sequencer::RunOptions opt;
  opt.out_dir = out_dir;
  opt.progress = false;
  auto st = build_station(rig, recipe);
  const auto rec = sequencer::run_screening(recipe, st, opt);
  if (rec.outcome == sequencer::Outcome::error || rec.outcome == sequencer::Outcome::aborted)
    throw std::runtime_error("the simulated run of " + recipe.name + " that measures the station's fixed time ended " +
                             sequencer::to_string(rec.outcome) + ": " + rec.error);
  // Everything that is not a stop of the schedule: the prediction's per-stop part subtracted from
  // the measured rig time, so that part is predicted the same way for every schedule.
  const TimePrediction per_stop = predict_time(recipe, rig, 0);
  return rec.rig_s - per_stop.total_s;
}

Design predict(const config::Recipe& r, const config::RigConfig& rig, double fixed_s, const DesignTargets& targets) {
  Design d;
  d.choice.samples = r.capture.samples;
  d.choice.rate_hz = r.capture.rate_hz;
  d.choice.bandwidth_hz = r.capture.bandwidth_hz;
  if (!r.segments.empty()) d.choice.angles_deg = r.segments.front().angles_deg;
  d.time = predict_time(r, rig, fixed_s);
  d.meets_targets = true;
  int stops = 0;
  for (const auto& seg : r.segments) stops += static_cast<int>(seg.angles_deg.size());
  for (auto model : models_of(r)) {
    const auto as = applied_settings(model, r.capture);
    const auto es = sensors::effective_spec(model, r.spec);
    ModelPrediction mp;
    mp.model = config::to_string(model);
    mp.odr_hz = as.odr_hz;
    mp.bandwidth_hz = as.bandwidth_hz;
    // The chip's noise: white noise through a first-order low-pass at BW, sampled at the ODR.
    mp.sigma_mps2 = es.noise_density_ug_rthz[0] * kUg * std::sqrt(sequencer::kFirstOrderEnbwFactor * as.bandwidth_hz);
    const double rho = std::exp(-2 * std::numbers::pi * as.bandwidth_hz / as.odr_hz);
    mp.n_eff_per_stop = sequencer::ar1_n_eff(r.capture.samples, rho);
    const int gate_n = r.capture.still_window_s > 0 ? 2 * gate_window_samples(r.capture) : 0;
    mp.transfers = stops * (r.capture.samples + gate_n) * transfers_per_sample(model);
    mp.nack_escape = std::pow(1 - targets.nack_rate, mp.transfers);
    if (mp.nack_escape > targets.nack_escape) d.meets_targets = false;

    const auto checks = synthetic_checks(r, model, mp.sigma_mps2, mp.n_eff_per_stop, as);
    auto add = [&](const std::string& name, double u, double tol, double target) {
      CheckPrediction c{mp.model, name, u, tol, tol > 0 ? u / tol : kInf, target};
      if (!(c.fraction <= target)) d.meets_targets = false;
      d.checks.push_back(c);
    };
    double edge = 0;
    bool found_parameters = false;
    for (const auto& c : checks) {
      if (starts_with(c.name, "bias_") || starts_with(c.name, "sensitivity_") || starts_with(c.name, "cross_axis_")) {
        const bool cross = starts_with(c.name, "cross_axis_");
        const double tol = c.range ? ((*c.range)[1] - (*c.range)[0]) / 2 : 0;
        const double u = std::isfinite(c.value) ? c.u : kInf;
        add(c.name, u, tol, cross ? targets.cross_u_fraction : targets.u_fraction);
        if (!cross) edge += 0.3989 * u / tol;  // ∫ P(reject) over a uniform ±T: u/(T√(2π))
        found_parameters = true;
      }
    }
    if (!found_parameters) d.meets_targets = false;
    // noise_density_*: the per-stop density scatters as the sample std does, for AR(1) noise
    // Var(s)/σ² ≈ (1 + ρ²)/(2n(1 − ρ²)); u is that spread over √stops (sequencer/calibration.cpp).
    const double n = r.capture.samples;
    const double rel = std::sqrt((1 + rho * rho) / (2 * n * (1 - rho * rho))) / std::sqrt(std::max(1, stops));
    for (int k = 0; k < 3; ++k)
      add(std::string("noise_density_") + "xyz"[k], rel * es.noise_density_ug_rthz[k], es.noise_density_ug_rthz[k],
          targets.noise_u_fraction);
    d.edge_false_reject = std::max(d.edge_false_reject, edge);
    d.models.push_back(mp);
  }
  return d;
}

namespace {

config::Recipe with_choice(const config::Recipe& base, const ScheduleChoice& c) {
  config::Recipe r = base;
  r.segments = {{config::SweepAxis::Z, c.angles_deg}, {config::SweepAxis::Y, c.angles_deg}};
  r.capture.samples = c.samples;
  r.capture.rate_hz = c.rate_hz;
  r.capture.bandwidth_hz = c.bandwidth_hz;
  r.offset_stops = {};
  return r;
}

double worst_fraction(const Design& d, const DesignTargets& targets) {
  double w = 0;
  for (const auto& c : d.checks) w = std::max(w, c.fraction / c.target);
  for (const auto& m : d.models) w = std::max(w, m.nack_escape / targets.nack_escape);
  return w;
}

// Candidate stop sets of a sweep (the same for Z and Y): equally spaced from 0°, and the four
// axis-aligned stops (each axis along +g and −g) with one to four of the diagonals between them
// (the non-orthogonality is seen only off the axes).
std::vector<std::vector<double>> candidate_stop_sets() {
  std::vector<std::vector<double>> out;
  for (int n : {4, 5, 6, 7, 8, 9, 10, 12, 16, 18, 24}) {
    std::vector<double> a;
    for (int k = 0; k < n; ++k) a.push_back(std::round(360.0 * k / n * 1e6) / 1e6);
    out.push_back(a);
  }
  const double diag[4] = {45, 135, 225, 315};
  for (int mask = 1; mask < 16; ++mask) {
    std::vector<double> a = {0, 90, 180, 270};
    for (int k = 0; k < 4; ++k)
      if (mask & (1 << k)) a.push_back(diag[k]);
    std::sort(a.begin(), a.end());
    if (std::find(out.begin(), out.end(), a) == out.end()) out.push_back(a);
  }
  return out;
}

// (rate asked, bandwidth asked): the paper's 100 Hz with the default filter, and higher output
// rates behind a ≈ 50 Hz filter (the mean's variance then approaches the white-noise limit
// ND²/(2T) for a capture of T seconds, and the FIFO reads give the bus many more transfers).
const std::vector<std::pair<double, std::optional<double>>>& candidate_rates() {
  static const std::vector<std::pair<double, std::optional<double>>> r{
      {100, std::nullopt}, {200, 50.0}, {500, 50.0}, {1000, 50.0}};
  return r;
}

constexpr int kMaxSamples = 20000;  // per stop: 20 s at 1 kHz

}  // namespace

Design design(const config::Recipe& base, const config::RigConfig& rig, double fixed_s, const DesignTargets& targets) {
  Design best, fallback;
  double best_t = kInf, fallback_w = kInf;
  int considered = 0;
  for (const auto& angles : candidate_stop_sets()) {
    for (const auto& [rate, bw] : candidate_rates()) {
      // Every u falls and the transfers grow with the samples per stop: the least that meets the
      // targets by bisection, in steps of 10 samples.
      ScheduleChoice c{angles, 0, rate, bw};
      auto at = [&](int n) {
        c.samples = n;
        ++considered;
        return predict(with_choice(base, c), rig, fixed_s, targets);
      };
      Design top = at(kMaxSamples);
      if (!top.meets_targets) {
        const double wf = worst_fraction(top, targets);
        if (wf < fallback_w) {
          fallback_w = wf;
          fallback = top;
        }
        continue;
      }
      int lo = 0, hi = kMaxSamples / 10;  // in tens; hi meets the targets
      while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        (at(10 * mid).meets_targets ? hi : lo) = mid;
      }
      Design d = at(10 * hi);
      if (d.time.total_s < best_t) {
        best_t = d.time.total_s;
        best = d;
      }
    }
  }
  Design& out = std::isfinite(best_t) ? best : fallback;
  out.candidates = considered;
  return out;
}

nlohmann::ordered_json designed_recipe_json(const nlohmann::ordered_json& base_json, const Design& d,
                                            const std::string& name, const std::optional<nlohmann::ordered_json>& limits) {
  // Whole numbers as integers, as a person writes a recipe.
  auto num = [](double v) { return v == std::round(v) ? nlohmann::ordered_json(std::llround(v)) : nlohmann::ordered_json(v); };
  nlohmann::ordered_json angles = nlohmann::ordered_json::array();
  for (double a : d.choice.angles_deg) angles.push_back(num(a));
  nlohmann::ordered_json j = base_json;
  j["name"] = name;
  j["segments"] = nlohmann::ordered_json::array({{{"axis", "Z"}, {"angles_deg", angles}},
                                                 {{"axis", "Y"}, {"angles_deg", angles}}});
  nlohmann::ordered_json cap = j.contains("capture") ? j["capture"] : nlohmann::ordered_json::object();
  cap["samples"] = d.choice.samples;
  cap["rate_hz"] = num(d.choice.rate_hz);
  if (d.choice.bandwidth_hz) cap["bandwidth_hz"] = num(*d.choice.bandwidth_hz);
  else cap.erase("bandwidth_hz");
  j["capture"] = cap;
  j.erase("offset_stops");
  if (limits) j["limits"] = *limits;
  return j;
}

}  // namespace tr::station

namespace tr::station {

std::string recipe_text(const nlohmann::ordered_json& j) {
  // One key per line, and one line per device and per segment (the fixtures' layout).
  std::string out = "{\n";
  size_t i = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++i) {
    out += "  \"" + it.key() + "\": ";
    if (it->is_array() && !it->empty() && it->front().is_object()) {
      out += "[\n";
      for (size_t k = 0; k < it->size(); ++k) out += "    " + (*it)[k].dump() + (k + 1 < it->size() ? ",\n" : "\n");
      out += "  ]";
    } else {
      out += it->dump();
    }
    out += i + 1 < j.size() ? ",\n" : "\n";
  }
  return out + "}\n";
}

}  // namespace tr::station
