#include "sequencer/lockstep_capture.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "hal/crash_point.hpp"

namespace tr::sequencer {

namespace {

struct Slot {
  sensors::Accelerometer* dut;
  hal::Nanos period;
  hal::Nanos due;
  hal::Nanos last_sample;
  DutCapture* out;
  bool done = false;
};

bool aborted(const std::atomic<bool>* abort) { return abort && abort->load(std::memory_order_relaxed); }

// A data-ready that does not come within this many sample periods is a device fault.
constexpr int kMissedPeriodsLimit = 10;

// The DUT due first among those not done (null when all are), once it is due.
Slot* next_due(hal::Clock& clock, std::vector<Slot>& slots, const std::atomic<bool>* abort) {
  Slot* next = nullptr;
  for (auto& s : slots)
    if (!s.done && (!next || s.due < next->due)) next = &s;
  if (!next) return nullptr;
  if (aborted(abort)) throw Aborted();
  hal::crash_point(hal::CrashPhase::capture);  // the kill test's seam
  clock.sleep_until(next->due);
  return next;
}

void capture_polled(hal::Clock& clock, std::vector<Slot>& slots, int samples, const std::atomic<bool>* abort) {
  while (Slot* next = next_due(clock, slots, abort)) {
    Slot& s = *next;
    try {
      const hal::Nanos now = clock.now();
      if (s.dut->data_ready()) {
        s.out->a_mps2.push_back(s.dut->read_mps2());
        s.out->t.push_back(now);
        s.last_sample = now;
        s.due = std::max(s.due + s.period, now + s.period / 2);
        if (static_cast<int>(s.out->a_mps2.size()) >= samples) s.done = true;
      } else {
        if (now - s.last_sample > kMissedPeriodsLimit * s.period)
          throw sensors::DeviceError(s.dut->describe() + ": no data-ready for " + std::to_string(kMissedPeriodsLimit) +
                                     " sample periods");
        s.due = now + std::max(s.period / 20, hal::Nanos(50'000));
      }
    } catch (const std::exception& e) {
      s.out->error = e.what();
      s.done = true;
    }
  }
}

void capture_fifo(hal::Clock& clock, std::vector<Slot>& slots, int samples, const std::atomic<bool>* abort) {
  std::vector<std::vector<Eigen::Vector3d>> buf(slots.size());
  std::vector<hal::Nanos> start(slots.size());
  for (size_t i = 0; i < slots.size(); ++i) {
    try {
      slots[i].dut->start_stream();
      start[i] = clock.now();
    } catch (const std::exception& e) {
      slots[i].out->error = e.what();
      slots[i].done = true;
    }
  }
  // Drain each FIFO every kFifoDrainSamples (at most half full: far from overflow); a short capture
  // (the stillness gate's windows) as soon as it can be complete.
  auto drain_every = [](const Slot& s) {
    const auto cap = static_cast<int64_t>(s.dut->fifo_capacity_samples());
    return std::max<int64_t>(1, std::min<int64_t>(cap / 2, kFifoDrainSamples));
  };
  for (auto& s : slots) s.due = clock.now() + s.period * std::clamp<int64_t>(samples, 1, drain_every(s));
  while (Slot* next = next_due(clock, slots, abort)) {
    Slot& s = *next;
    const size_t i = static_cast<size_t>(&s - slots.data());
    try {
      const auto r = s.dut->read_stream(buf[i]);
      if (r.overflowed)
        throw sensors::DeviceError(s.dut->describe() + ": FIFO overflow, samples lost (drained too late)");
      if (r.samples > 0) s.last_sample = clock.now();
      if (static_cast<int>(buf[i].size()) >= samples) {
        s.done = true;
      } else {
        if (clock.now() - std::max(s.last_sample, start[i]) > kMissedPeriodsLimit * s.period)
          throw sensors::DeviceError(s.dut->describe() + ": FIFO not filling");
        const int64_t missing = samples - static_cast<int64_t>(buf[i].size());
        s.due = clock.now() + s.period * std::clamp<int64_t>(missing, 1, drain_every(s));
      }
    } catch (const std::exception& e) {
      s.out->error = e.what();
      s.done = true;
    }
  }
  for (size_t i = 0; i < slots.size(); ++i) {
    try {
      slots[i].dut->stop_stream();
    } catch (const std::exception& e) {
      if (slots[i].out->error.empty()) slots[i].out->error = e.what();
    }
    if (!slots[i].out->error.empty()) continue;
    buf[i].resize(std::min<size_t>(buf[i].size(), static_cast<size_t>(samples)));
    // FIFO samples carry no timestamps: they are evenly spaced at the ODR from the stream start.
    for (size_t k = 0; k < buf[i].size(); ++k) slots[i].out->t.push_back(start[i] + slots[i].period * int64_t(k + 1));
    slots[i].out->a_mps2 = std::move(buf[i]);
  }
}

}  // namespace

std::vector<DutCapture> capture_stop(hal::Clock& clock, const std::vector<sensors::Accelerometer*>& duts,
                                     int samples, CaptureMode mode, const std::atomic<bool>* abort) {
  std::vector<DutCapture> out(duts.size());
  std::vector<Slot> slots;
  const hal::Nanos t0 = clock.now();
  for (size_t i = 0; i < duts.size(); ++i) {
    const double odr = duts[i]->applied().odr_hz;
    const auto period = hal::from_seconds(1.0 / (odr > 0 ? odr : 1.0));
    out[i].t.reserve(samples);
    out[i].a_mps2.reserve(samples);
    slots.push_back({duts[i], period, t0, t0, &out[i]});
  }
  if (mode == CaptureMode::fifo) {
    capture_fifo(clock, slots, samples, abort);
  } else {
    capture_polled(clock, slots, samples, abort);
    // The chip produced a sample every period between the first and the last read: whatever was
    // not read in between came and went unseen (counted over the whole stop, so fractions add up).
    for (size_t i = 0; i < out.size(); ++i) {
      const auto& t = out[i].t;
      if (t.size() < 2 || !out[i].error.empty()) continue;
      const double periods = double((t.back() - t.front()).count()) / double(slots[i].period.count());
      out[i].skipped = std::max<long long>(0, std::llround(periods) + 1 - static_cast<long long>(t.size()));
    }
  }
  return out;
}

void settle(hal::Clock& clock, double settle_s, const std::atomic<bool>* abort) {
  const hal::Nanos end = clock.now() + hal::from_seconds(settle_s);
  constexpr hal::Nanos slice = std::chrono::milliseconds(50);
  while (clock.now() < end) {
    if (abort && abort->load()) throw Aborted();
    clock.sleep_until(std::min(end, clock.now() + slice));
  }
}

}  // namespace tr::sequencer
