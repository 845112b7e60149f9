#include "sequencer/screening.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "rig/stepper_axis.hpp"
#include "sequencer/capture_sink.hpp"
#include "sequencer/dut_record.hpp"
#include "sequencer/judging.hpp"
#include "sequencer/offset_registers.hpp"
#include "sequencer/progress.hpp"
#include "sequencer/report.hpp"
#include "sequencer/report_html.hpp"
#include "sequencer/run_folder.hpp"
#include "sequencer/stillness.hpp"
#include "sequencer/utc_time.hpp"

namespace tr::sequencer {

namespace {

struct DutState {
  DeviceRecord record;
  sensors::Accelerometer* driver = nullptr;
  std::vector<SegmentResult> segments;
  bool active = false;  // answered and has not failed since
  long long skipped = 0;
};

// What the motion did over the run (homing included), lateness of every STEP edge against its
// plan. On the simulated clock every lateness is exactly 0.
AxisMotion axis_motion(rig::Turntable& t, std::vector<MoveAtStop> moves) {
  auto& axis = t.axis();
  AxisMotion m;
  m.moves = std::move(moves);
  m.total_edges = axis.total_edges();
  std::vector<hal::Nanos> all = axis.lateness_samples();  // lateness_stats sorts its argument
  m.lateness = rig::lateness_stats(all);
  m.late_edges = axis.late_edges();
  m.max_lateness_us = axis.config().max_lateness_us;
  m.enabled_at_end = axis.enabled();
  return m;
}

class Screening {
 public:
  Screening(const config::Recipe& recipe, Station& st, const RunOptions& opt)
      : recipe_(recipe), st_(st), opt_(opt), mode_(opt.capture_mode.value_or(recipe.capture.mode)), progress_(opt.progress, opt.progress_hook) {
    rec_ = new_record(recipe, st.kind, st.name);
    rec_.seed = st.seed;
    rec_.identity = opt.identity;
    for (const auto& dut : st.duts) {
      DutState d;
      d.record.spec = dut.spec;
      if (auto it = opt.duts.find(dut.spec.id); it != opt.duts.end())
        d.record.identity = it->second;
      else
        d.record.identity = {"", dut.spec.id, static_cast<int>(duts_.size()) + 1, 1};
      d.driver = dut.driver.get();
      duts_.push_back(std::move(d));
    }
    // capture.csv closes first: report.json then names the capture as it stays on disk.
    sinks_.own(std::make_unique<CaptureCsvSink>(opt.out_dir + "/capture.csv"));
    // The per-DUT records before report.json, so the report lists them (or says why not).
    sinks_.own(dut_record_sink(opt.out_dir + "/duts"));
    sinks_.own(report_json_sink(opt.out_dir + "/report.json"));
    sinks_.own(report_html_sink(opt.out_dir + "/report.html"));
    for (auto* s : opt.sinks) sinks_.add(*s);
  }

  RunRecord run() {
    const auto wall0 = std::chrono::steady_clock::now();
    const hal::Nanos rig0 = st_.clock->now();
    rec_.started = wall_now_seconds();
    const bool completed = measure();
    st_.disable_motors();
    progress_.finish();
    rec_.motion = motion();
    analyse(completed);
    judge();
    if (completed && opt_.write_offset_registers) post_steps();
    for (auto& d : duts_) {
      if (mode_ == CaptureMode::poll) d.record.samples_skipped = d.skipped;
      rec_.devices.push_back(std::move(d.record));
    }
    if (completed) conclude();
    rec_.rig_s = hal::to_seconds(st_.clock->now() - rig0);
    rec_.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    rec_.finished = wall_now_seconds();
    sinks_.run_finished(rec_);
    return std::move(rec_);
  }

 private:
  // Prepare, home and sweep: true when every stop was captured; else the run's outcome and error
  // say why not.
  bool measure() {
    try {
      if (opt_.replace_outputs)  // never a stale report beside this run's capture
        for (const auto& name : kRunOutputs) std::remove((opt_.out_dir + "/" + name).c_str());
      sinks_.run_started(rec_);  // before anything moves: no capture file, no run
      prepare();
      home();
      sweep();
      return true;
    } catch (const Aborted&) {
      rec_.outcome = Outcome::aborted;
      rec_.error = "aborted by signal; finished stops are in capture.csv";
    } catch (const rig::MotionAborted&) {
      rec_.outcome = Outcome::aborted;
      rec_.error = "aborted by signal during a move; finished stops are in capture.csv";
    } catch (const std::exception& e) {
      // Whatever broke while a signal asked us to stop (an interrupted prompt, a read cut short)
      // was the interruption: the run was aborted, not faulty.
      const bool by_signal = aborting();
      rec_.outcome = by_signal ? Outcome::aborted : Outcome::error;
      rec_.error = by_signal ? std::string("aborted by signal (") + e.what() + ")" : e.what();
    }
    return false;
  }

  bool aborting() const { return opt_.abort && opt_.abort->load(); }

  // Probe, reset and configure every DUT; one that does not answer is an ERROR, the others go on.
  void prepare() {
    for (auto& d : duts_) prepare_dut(d);
    if (std::none_of(duts_.begin(), duts_.end(), [](const DutState& d) { return d.active; }))
      throw std::runtime_error("no DUT of the fixture answered; nothing was moved");
  }

  void prepare_dut(DutState& s) {
    try {
      s.record.who_am_i = s.driver->probe();
      s.driver->reset();
      // The self-test restores the registers it changed; configure() below sets the capture's anyway.
      if (recipe_.spec.self_test) s.record.self_test = s.driver->self_test();
      sensors::AccelSettings want;
      want.range_g = recipe_.capture.range_g;
      want.rate_hz = recipe_.capture.rate_hz;
      want.bandwidth_hz = recipe_.capture.bandwidth_hz;
      const auto applied = s.driver->configure(want);
      s.record.odr_hz = applied.odr_hz;
      s.record.bandwidth_hz = applied.bandwidth_hz;
      s.record.range_g = applied.range_g;
      s.record.mps2_per_lsb = applied.mps2_per_lsb;
      s.active = true;
      spdlog::info("{}: {} ready, ODR {} Hz (asked {}), bandwidth {} Hz, ±{} g", s.record.spec.id, s.driver->describe(),
                   applied.odr_hz, want.rate_hz, applied.bandwidth_hz, applied.range_g);
    } catch (const std::exception& e) {
      fail_dut(s, e.what());
    }
  }

  // A transfer error (NACK, timeout) anywhere in a DUT's screening ends that DUT as ERROR, at once
  // and for good: the drivers do not retry, because a retry would hide an intermittent contact (a
  // socket pin, a cracked joint) that a production line must see and retest. The other DUTs of the
  // fixture go on and are judged as usual.
  void fail_dut(DutState& s, const std::string& why) {
    s.active = false;
    s.record.outcome = Outcome::error;
    s.record.error = why;
    spdlog::error("{}: {}", s.record.spec.id, why);
  }

  void home() {
    // A signal stops the motor at the next step, not at the end of a long move or homing.
    st_.table->set_abort_flag(opt_.abort);
    if (st_.flip) st_.flip->set_abort_flag(opt_.abort);
    spdlog::info("homing the turntable");
    st_.table->home();
  }

  // The stop loop: every segment's stops in schedule order.
  void sweep() {
    int total = 0;
    for (const auto& seg : recipe_.segments) total += static_cast<int>(seg.angles_deg.size());
    int done = 0;
    const hal::Nanos t_first_stop = st_.clock->now();
    for (const auto& seg : recipe_.segments) {
      st_.changeover->prepare(seg.axis);
      for (auto& d : duts_) d.segments.push_back({seg.axis, {}, {}, {}});
      const int n = static_cast<int>(seg.angles_deg.size());
      for (int k = 0; k < n; ++k) {
        if (aborting()) throw Aborted();
        const double angle = seg.angles_deg[k];
        moves_.push_back({seg.axis, angle, st_.table->move_to(angle)});
        const hal::Nanos arrived = st_.clock->now();
        settle(*st_.clock, recipe_.capture.settle_s, opt_.abort);
        wait_for_stillness();
        capture_at(seg.axis, angle, hal::to_seconds(st_.clock->now() - arrived));
        ++done;
        // Rig-time ETA: the stops left at the pace of the stops so far (moves, settling, capture).
        const double elapsed_s = hal::to_seconds(st_.clock->now() - t_first_stop);
        const double remaining_s = elapsed_s / done * (total - done);
        progress_.stop_done(config::to_char(seg.axis), k + 1, n, angle, done, total, remaining_s);
        if (opt_.on_stop) opt_.on_stop(done);
      }
    }
  }

  // The stillness gate (sequencer/stillness.hpp) over the active DUTs; NotStill ends the run ERROR.
  void wait_for_stillness() {
    if (recipe_.capture.still_window_s <= 0) return;
    std::vector<sensors::Accelerometer*> drivers;
    std::vector<NoiseModel> models;
    for (auto& d : duts_) {
      if (!d.active) continue;
      // The DUT's noise at rest: its sample std at the last stop it captured (none before the first).
      Eigen::Vector3d rest = Eigen::Vector3d::Zero();
      for (const auto& seg : d.segments)
        if (!seg.stops.empty()) rest = seg.stops.back().std_mps2;
      drivers.push_back(d.driver);
      models.push_back(first_order_noise(rest, d.record.bandwidth_hz, d.record.odr_hz,
                                         d.record.range_g * 9.80665 / 32768.0));
    }
    wait_until_still(*st_.clock, drivers, models, recipe_.capture.rate_hz,
                     {recipe_.capture.still_window_s, recipe_.capture.still_timeout_s}, mode_, opt_.abort);
  }

  // One stop: every active DUT in lockstep; its samples go to the sinks, its summary to its segment.
  void capture_at(config::SweepAxis axis, double angle, double settled_s) {
    std::vector<sensors::Accelerometer*> drivers;
    std::vector<DutState*> who;
    for (auto& d : duts_)
      if (d.active) {
        drivers.push_back(d.driver);
        who.push_back(&d);
      }
    const auto got = capture_stop(*st_.clock, drivers, recipe_.capture.samples, mode_, opt_.abort);
    for (size_t i = 0; i < got.size(); ++i) {
      DutState& d = *who[i];
      if (!got[i].error.empty()) {
        fail_dut(d, got[i].error);
        continue;
      }
      sinks_.stop_samples({d.record, axis, angle, got[i].t, got[i].a_mps2});
      if (got[i].skipped > 0) {
        d.skipped += got[i].skipped;
        spdlog::warn("{}: {} samples skipped at {} deg (polling fell behind the data rate)", d.record.spec.id,
                     got[i].skipped, angle);
      }
      d.segments.back().stops.push_back(summarise_stop(angle, got[i].a_mps2));
      d.segments.back().stops.back().settle_s = settled_s;
      try {  // after the capture, so the read costs the stop nothing; a failed read is a failed DUT
        d.segments.back().stops.back().temperature_c = d.driver->read_temperature_c();
      } catch (const std::exception& e) {
        fail_dut(d, e.what());
        continue;
      }
    }
    sinks_.stop_done();
  }

  MotionRecord motion() {
    MotionRecord m;
    m.virtual_clock = st_.clock->is_virtual();
    m.realtime = st_.realtime;
    m.table = axis_motion(*st_.table, std::move(moves_));
    if (st_.flip) m.flip = axis_motion(*st_.flip, {});
    return m;
  }

  // Whole DUTs are analysed and calibrated; partial data is reported as measured.
  void analyse(bool completed) {
    for (auto& d : duts_) {
      if (completed && d.active)
        analyse_whole_device(d.record, std::move(d.segments), recipe_);
      else
        analyse_partial_device(d.record, d.segments, recipe_, rec_.error);
    }
  }

  void judge() {
    for (auto& d : duts_) judge_device(d.record, recipe_);
  }

  // After the verdicts: the measured offsets into the offset registers, verified by re-measuring.
  void post_steps() {
    std::vector<OffsetTarget> targets;
    for (auto& d : duts_)
      if (d.active && d.record.outcome != Outcome::error) targets.push_back({&d.record, d.driver});
    // The verification turns the table to antipodal positions in the last sweep's orientation.
    write_and_verify_offsets(targets, *st_.clock, *st_.table, recipe_.segments.back().axis, recipe_, opt_.abort);
    st_.disable_motors();
  }

  void conclude() {
    conclude_run(rec_);
    if (aborting()) {  // interrupted while verifying offset registers
      rec_.outcome = Outcome::aborted;
      rec_.error = "aborted by signal after the screening, while verifying offset registers";
    }
  }

  const config::Recipe& recipe_;
  Station& st_;
  const RunOptions& opt_;
  const CaptureMode mode_;
  Progress progress_;
  RunRecord rec_;
  std::vector<DutState> duts_;
  std::vector<MoveAtStop> moves_;
  Sinks sinks_;
};

}  // namespace

RunRecord run_screening(const config::Recipe& recipe, Station& station, const RunOptions& opt) {
  return Screening(recipe, station, opt).run();
}

}  // namespace tr::sequencer
