#include "rig/stepper_axis.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <spdlog/fmt/fmt.h>

#include "config/rig_config_parser.hpp"
#include "hal/crash_point.hpp"

namespace tr::rig {
namespace {

using namespace std::chrono_literals;

hal::Nanos ceil_ns(double seconds) { return hal::Nanos(static_cast<long long>(std::ceil(seconds * 1e9 - 1e-6))); }

void require(bool ok, const config::StepperAxisConfig& cfg, const std::string& what) {
  if (!ok) throw std::invalid_argument("stepper axis '" + cfg.name + "': " + what);
}

std::string deg(double d) { return fmt::format("{:.4g}°", d); }

bool positive_finite(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

LatenessStats lateness_stats(std::vector<hal::Nanos>& s) {
  LatenessStats st;
  st.count = static_cast<long long>(s.size());
  if (s.empty()) return st;
  std::sort(s.begin(), s.end());
  const auto rank = [&](double p) {
    const auto r = static_cast<size_t>(std::ceil(p * static_cast<double>(s.size())));
    return s[std::clamp<size_t>(r, 1, s.size()) - 1];
  };
  st.p50 = rank(0.50);
  st.p99 = rank(0.99);
  st.max = s.back();
  return st;
}

StepperAxis::StepperAxis(const config::StepperAxisConfig& cfg, hal::Clock& clock,
                         std::unique_ptr<hal::OutputLine> step, std::unique_ptr<hal::OutputLine> dir,
                         std::unique_ptr<hal::OutputLine> enable, std::unique_ptr<hal::InputLine> home)
    : cfg_(cfg), clock_(clock), step_(std::move(step)), dir_(std::move(dir)), enable_(std::move(enable)),
      home_(std::move(home)) {
  require(step_ && dir_ && enable_, cfg_, "STEP, DIR and ENABLE lines are required");
  // The value checks below repeat rules the rig-config reader already applies (its table in
  // config/rig_fields.cpp). They stay because a StepperAxisConfig is plain data that tests and tools
  // also build in code, bypassing the reader, and a bad axis must fail here, before the station
  // touches a line, not at its first move. The step-rate rule itself is config::max_step_rate_hz.
  steps_per_rev_ = cfg_.full_steps_per_rev * cfg_.microsteps * cfg_.gear_ratio;
  require(positive_finite(cfg_.full_steps_per_rev) && cfg_.microsteps >= 1 && positive_finite(cfg_.gear_ratio),
          cfg_, "full_steps_per_rev, microsteps and gear_ratio must be > 0");
  require(positive_finite(cfg_.max_speed_deg_s) && positive_finite(cfg_.accel_deg_s2), cfg_,
          "max_speed_deg_s and accel_deg_s2 must be > 0");
  require(positive_finite(cfg_.step_high_us) && cfg_.dir_setup_us >= 0 && cfg_.enable_settle_ms >= 0, cfg_,
          "step_high_us must be > 0, dir_setup_us and enable_settle_ms >= 0");
  require(cfg_.approach_direction == 1 || cfg_.approach_direction == -1, cfg_, "approach_direction must be +1 or -1");
  require(std::isfinite(cfg_.approach_deg) && cfg_.approach_deg >= 0, cfg_, "approach_deg must be >= 0");
  require(positive_finite(cfg_.max_travel_deg), cfg_, "max_travel_deg must be > 0");
  max_speed_steps_s_ = cfg_.max_speed_deg_s / 360.0 * steps_per_rev_;
  accel_steps_s2_ = cfg_.accel_deg_s2 / 360.0 * steps_per_rev_;
  step_high_ = ceil_ns(cfg_.step_high_us * 1e-6);
  dir_setup_ = ceil_ns(cfg_.dir_setup_us * 1e-6);
  enable_settle_ = ceil_ns(cfg_.enable_settle_ms * 1e-3);
  // The plan check works on step_high_ rounded up to whole nanoseconds, so the rate is checked on
  // that rounded value too.
  config::StepperAxisConfig rounded = cfg_;
  rounded.step_high_us = static_cast<double>(step_high_.count()) * 1e-3;
  require(max_speed_steps_s_ <= config::max_step_rate_hz(rounded), cfg_,
          "max speed " + std::to_string(max_speed_steps_s_) + " steps/s leaves less than 2 × step_high_us between edges");
  if (home_) {
    require(positive_finite(cfg_.home_fast_deg_s) && cfg_.home_fast_deg_s <= cfg_.max_speed_deg_s &&
                positive_finite(cfg_.home_slow_deg_s) && cfg_.home_slow_deg_s <= cfg_.home_fast_deg_s,
            cfg_, "homing needs 0 < home_slow_deg_s <= home_fast_deg_s <= max_speed_deg_s");
    require(positive_finite(cfg_.home_backoff_deg) && positive_finite(cfg_.home_timeout_s), cfg_,
            "home_backoff_deg and home_timeout_s must be > 0");
  }
  // Safe state: outputs off, STEP idle low. DIR is set before the first move.
  enable_->set(false);
  step_->set(false);
}

StepperAxis::~StepperAxis() {
  try {
    disable();
  } catch (...) {
    // A destructor must not throw; the line backend reports its own failure.
  }
}

long long StepperAxis::steps_for_angle(double angle_deg) const {
  return std::llround(angle_deg / 360.0 * steps_per_rev_);
}
double StepperAxis::angle_for_steps(long long steps) const {
  return static_cast<double>(steps) * 360.0 / steps_per_rev_;
}

StepPlanLimits StepperAxis::plan_limits() const {
  return StepPlanLimits{max_speed_steps_s_, accel_steps_s2_, 2 * step_high_};
}

void StepperAxis::set_position_steps(long long steps) {
  position_steps_ = steps;
  homed_ = true;
}

void StepperAxis::enable() {
  if (enabled_) return;
  enable_->set(true);
  enabled_ = true;
  clock_.sleep_for(enable_settle_);
}

void StepperAxis::disable() {
  enable_->set(false);
  enabled_ = false;
}

void StepperAxis::check_soft_limit(long long target_steps) const {
  const double ref_deg = has_home() ? cfg_.home_offset_deg : 0.0;
  const double target_deg = angle_for_steps(target_steps);
  if (std::abs(target_deg - ref_deg) > cfg_.max_travel_deg * (1 + 1e-12))
    throw RigFault("axis '" + cfg_.name + "': target " + deg(target_deg) + " is beyond the soft limit ±" +
                   deg(cfg_.max_travel_deg) + " from home (" + deg(ref_deg) + ")");
}

StepPlan StepperAxis::plan_to_steps(long long target_steps) const {
  return plan_move(target_steps - position_steps_, max_speed_steps_s_, accel_steps_s2_);
}

double StepperAxis::estimate_s(long long target_steps) const {
  const long long n = target_steps - position_steps_;
  if (n == 0) return 0;
  return plan_duration_s(n, max_speed_steps_s_, accel_steps_s2_) + (enabled_ ? 0.0 : hal::to_seconds(enable_settle_));
}

void StepperAxis::check_move_allowed(long long target_steps) const {
  if (has_home() && !homed_)
    throw RigFault("axis '" + cfg_.name + "': must home before moving (it has a home switch)");
  check_soft_limit(target_steps);
}

long long StepperAxis::move_to_steps(long long target_steps) {
  check_move_allowed(target_steps);
  return execute(plan_to_steps(target_steps), {});
}

long long StepperAxis::execute(const StepPlan& plan, const StopPredicate& stop) {
  last_samples_.clear();
  last_lateness_ = {};
  last_plan_ = plan;
  if (plan.t.empty()) return 0;
  check_step_plan(plan, plan_limits());  // before any line toggles

  enable();
  const int d = plan.direction();
  hal::Nanos start = clock_.now();
  if (dir_state_ != d) {
    dir_->set((d > 0) == cfg_.dir_positive_high);
    dir_state_ = d;
    const hal::Nanos t_dir = clock_.now();
    start = std::max(start, t_dir + dir_setup_ - plan.t.front());  // DIR settles before the first edge
  }
  last_move_start_ = start;
  last_samples_.reserve(plan.t.size());

  long long edges = 0;
  bool aborted = false;
  hal::Nanos earliest_rise = start;  // STEP must stay low ≥ step_high between pulses
  for (const hal::Nanos t_k : plan.t) {
    const hal::Nanos deadline = start + t_k;
    clock_.sleep_until(std::max(deadline, earliest_rise));
    step_->set(true);
    const hal::Nanos t_high = clock_.now();
    position_steps_ += d;
    ++edges;
    last_direction_ = d;
    last_samples_.push_back(t_high - deadline);
    clock_.sleep_until(t_high + step_high_);
    step_->set(false);
    earliest_rise = clock_.now() + step_high_;
    hal::crash_point(homed_ ? hal::CrashPhase::move : hal::CrashPhase::homing);  // the kill test's seam
    if (abort_ && abort_->load(std::memory_order_relaxed)) {
      aborted = true;
      break;
    }
    if (stop && stop()) break;
  }
  total_edges_ += edges;
  all_samples_.insert(all_samples_.end(), last_samples_.begin(), last_samples_.end());
  std::vector<hal::Nanos> sorted = last_samples_;
  last_lateness_ = lateness_stats(sorted);
  max_lateness_ = std::max(max_lateness_, last_lateness_.max);
  if (aborted) throw MotionAborted();
  // The move is complete (stopping dead mid-move is worse); now the missed deadlines are a fault.
  const auto limit = std::chrono::duration_cast<hal::Nanos>(std::chrono::duration<double, std::micro>(cfg_.max_lateness_us));
  long long late = 0;
  for (const auto l : last_samples_) late += l > limit ? 1 : 0;
  late_edges_ += late;
  if (late > 0)
    throw RigFault("axis " + cfg_.name + ": " + std::to_string(late) + " of " + std::to_string(edges) +
                   " STEP edges missed their deadline by more than " + std::to_string(cfg_.max_lateness_us) +
                   " us (worst " + std::to_string(last_lateness_.max.count() / 1000) +
                   " us); the motion thread is not keeping real time");
  return edges;
}

bool StepperAxis::home_active() {
  bool rose = false;
  for (int i = 0; i < 1024; ++i) {  // events since the last look; bounded against a chattering line
    const auto e = home_->wait_edge(0ns);
    if (!e) break;
    rose = rose || e->kind == hal::EdgeKind::rising;
  }
  return home_->get() || rose;
}

bool StepperAxis::search(long long max_steps, double speed_steps_s, hal::Nanos deadline, bool want_active,
                         const char* phase) {
  bool found = false, timed_out = false;
  const auto plan = plan_move(max_steps, speed_steps_s, accel_steps_s2_);
  execute(plan, [&] {
    if (home_active() == want_active) return found = true;
    if (clock_.now() > deadline) return timed_out = true;
    return false;
  });
  if (timed_out)
    throw RigFault("axis '" + cfg_.name + "': homing timed out after " + std::to_string(cfg_.home_timeout_s) +
                   " s (" + phase + ")");
  return found;
}

void StepperAxis::home() {
  if (!home_) {
    set_position_steps(0);
    return;
  }
  homed_ = false;
  const hal::Nanos deadline = clock_.now() + ceil_ns(cfg_.home_timeout_s);
  const long long search_steps = static_cast<long long>(std::ceil(1.1 * steps_per_rev_ - 1e-6));
  const double fast = cfg_.home_fast_deg_s / 360.0 * steps_per_rev_;
  const double slow = cfg_.home_slow_deg_s / 360.0 * steps_per_rev_;
  const long long backoff = std::max(1LL, steps_for_angle(cfg_.home_backoff_deg));
  const std::string sw = "axis '" + cfg_.name + "': home switch '" + home_->name() + "' ";

  enable();
  if (home_active() && !search(-search_steps, fast, deadline, false, "moving off the switch"))
    throw RigFault(sw + "still active after 1.1 revolutions in the − direction (stuck or miswired?)");
  if (!search(search_steps, fast, deadline, true, "fast approach"))
    throw RigFault(sw + "not found within 1.1 revolutions");
  execute(plan_move(-backoff, fast, accel_steps_s2_), [&] { return clock_.now() > deadline; });
  if (clock_.now() > deadline)
    throw RigFault("axis '" + cfg_.name + "': homing timed out after " + std::to_string(cfg_.home_timeout_s) +
                   " s (backing off)");
  if (home_active())
    throw RigFault(sw + "still active after backing off " + deg(cfg_.home_backoff_deg) +
                   " (backlash larger than that? increase home_backoff_deg)");
  if (!search(2 * backoff + steps_for_angle(1.0), slow, deadline, true, "slow approach"))
    throw RigFault(sw + "not found again on the slow approach");
  position_steps_ = steps_for_angle(cfg_.home_offset_deg);
  homed_ = true;
}

}  // namespace tr::rig
