#include "sequencer/offset_registers.hpp"

#include <chrono>
#include <cmath>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "sensors/mpu9250_registers.hpp"
#include "sequencer/lockstep_capture.hpp"

namespace tr::sequencer {

double offset_register_lsb_mps2() { return sensors::mpu9250::kOffsetLsbMps2; }

Eigen::Vector3d offset_register_rounded_mps2(const Eigen::Vector3d& bias_mps2) {
  const double lsb = offset_register_lsb_mps2();
  Eigen::Vector3d r;
  for (int k = 0; k < 3; ++k) r[k] = static_cast<double>(std::lround(bias_mps2[k] / lsb)) * lsb;  // as the driver rounds
  return r;
}

namespace {

struct Active {
  OffsetTarget t;
  OffsetRegisterRecord rec;
  bool ok = true;
};

void fail(Active& a, const std::string& why) {
  a.ok = false;
  a.rec.error = why;
  a.t.record->outcome = Outcome::error;
  a.t.record->error = "writing offset registers: " + why;
}

// One lockstep re-capture of every DUT still going; a DUT that fails it is an ERROR.
std::vector<StopResult> capture(std::vector<Active>& act, hal::Clock& clock, int n, double angle,
                                const std::atomic<bool>* abort) {
  std::vector<sensors::Accelerometer*> drivers;
  std::vector<size_t> who;
  for (size_t i = 0; i < act.size(); ++i)
    if (act[i].ok) {
      drivers.push_back(act[i].t.driver);
      who.push_back(i);
    }
  std::vector<StopResult> out(act.size());
  if (drivers.empty()) return out;
  const auto got = capture_stop(clock, drivers, n, CaptureMode::poll, abort);
  for (size_t j = 0; j < got.size(); ++j) {
    if (!got[j].error.empty())
      fail(act[who[j]], got[j].error);
    else
      out[who[j]] = summarise_stop(angle, got[j].a_mps2);
  }
  return out;
}

void add_check(DeviceRecord& d, Check c) {
  d.checks.push_back(c);
  if (!c.passed && d.outcome == Outcome::pass) d.outcome = Outcome::fail;
}

}  // namespace

void write_and_verify_offsets(const std::vector<OffsetTarget>& targets, hal::Clock& clock, rig::Turntable& table,
                              config::SweepAxis orientation, const config::Recipe& recipe,
                              const std::atomic<bool>* abort) {
  const double lsb = offset_register_lsb_mps2();
  std::vector<Active> act;
  for (const auto& t : targets) {
    DeviceRecord& d = *t.record;
    OffsetRegisterRecord rec;
    if (!t.driver->has_offset_registers()) {
      rec.reason = config::to_string(d.spec.model) + " has no accelerometer offset registers; subtract calibration.bias_mps2 in software";
      d.offset_registers = rec;
      continue;
    }
    const auto& segs = d.analysis.segments;
    if (segs.empty() || segs.back().stops.empty()) continue;
    if (!d.calibration || !d.calibration->fit.fitted) {
      rec.reason = "no calibration fit (" + (d.calibration ? d.calibration->fit.reason : std::string("not calibrated")) +
                   "): the eq. 2 offsets hold b + (s-1)*g, not the bias, so nothing was written";
      d.offset_registers = rec;
      continue;
    }
    act.push_back({t, std::move(rec), true});
  }
  if (act.empty()) return;
  const int n = std::max(50, recipe.capture.samples / 5);
  const std::array<double, 4> angles{0.0, 180.0, 90.0, 270.0};  // the verification positions

  // A bias the table cannot verify is not written: every position must be within the soft limit.
  try {
    for (double ang : angles) table.check_reachable(ang);
  } catch (const std::exception& e) {
    for (auto& a : act) {
      fail(a, std::string("the verification positions (0, 90, 180, 270 deg) are out of the table's reach, nothing written: ") + e.what());
      a.t.record->offset_registers = a.rec;
    }
    return;
  }

  // 1. Write the fitted bias.
  for (auto& a : act) {
    const Calibration& c = a.t.record->calibration->fit;
    a.rec.bias_source = "calibration";
    a.rec.bias_mps2 = c.bias_mps2;
    a.rec.written_mps2 = offset_register_rounded_mps2(c.bias_mps2);
    a.rec.lsb_mps2 = lsb;
    try {
      a.t.driver->apply_offsets_mps2(c.bias_mps2);
      a.rec.written = true;
    } catch (const std::exception& e) {
      fail(a, e.what());
    }
  }

  try {
    // 2. The write took: a re-capture at the last stop, where the table still stands.
    const auto& last_seg = act.front().t.record->analysis.segments.back();
    const double last_angle = last_seg.stops.back().angle_deg;
    const auto same = capture(act, clock, n, last_angle, abort);
    for (size_t i = 0; i < act.size(); ++i) {
      auto& a = act[i];
      if (!a.ok) continue;
      DeviceRecord& d = *a.t.record;
      const StopResult& last = d.analysis.segments.back().stops.back();
      OffsetVerification v;
      v.segment = d.analysis.segments.back().axis;
      v.angle_deg = last.angle_deg;
      v.expected_mps2 = last.mean_mps2 - a.rec.written_mps2;
      v.measured_mps2 = same[i].mean_mps2;
      v.residual_mps2 = (v.measured_mps2 - v.expected_mps2).norm();
      v.tolerance_mps2 = kOffsetVerifyTolMps2;
      v.passed = v.residual_mps2 <= kOffsetVerifyTolMps2;
      a.rec.verify = v;
      Check c;
      c.name = "offset_register_residual";
      c.segment = std::string(1, config::to_char(v.segment));
      c.value = v.residual_mps2;
      c.limit = kOffsetVerifyTolMps2;
      c.passed = v.passed;
      add_check(d, c);
    }

    // 3. The residual bias, from antipodal positions: the sweep plane's first axis (x, or y in the
    // X orientation) at 0/180, the other in-plane axis at 90/270, the rotation axis (0 g) from all four.
    const config::SweepPlane plane = config::sweep_plane(orientation);
    const int k1 = plane.first, k2 = plane.second, kr = plane.about;
    std::vector<std::vector<StopResult>> at;  // [position][dut]
    for (double ang : angles) {
      table.move_to(ang);
      settle(clock, recipe.capture.settle_s, abort);
      at.push_back(capture(act, clock, n, ang, abort));
    }
    for (size_t i = 0; i < act.size(); ++i) {
      auto& a = act[i];
      if (!a.ok) continue;
      DeviceRecord& d = *a.t.record;
      BiasVerification bv;
      std::array<Eigen::Vector3d, 4> m, u;
      for (size_t p = 0; p < angles.size(); ++p) {
        const StopResult& s = at[p][i];
        m[p] = s.mean_mps2;
        u[p] = mean_u_mps2(s);  // std / √n_eff
        bv.positions.push_back({orientation, angles[p], m[p], u[p], s.samples});
      }
      auto pair = [&](int k, size_t p, size_t q) {
        bv.residual_bias_mps2[k] = 0.5 * (m[p][k] + m[q][k]);
        bv.residual_bias_u_mps2[k] = 0.5 * std::hypot(u[p][k], u[q][k]);
        bv.axis_angles_deg[k] = {angles[p], angles[q]};
        bv.along_gravity[k] = true;
      };
      pair(k1, 0, 1);
      pair(k2, 2, 3);
      bv.residual_bias_mps2[kr] = 0.25 * (m[0][kr] + m[1][kr] + m[2][kr] + m[3][kr]);
      bv.residual_bias_u_mps2[kr] =
          0.25 * std::sqrt(u[0][kr] * u[0][kr] + u[1][kr] * u[1][kr] + u[2][kr] * u[2][kr] + u[3][kr] * u[3][kr]);
      bv.axis_angles_deg[kr] = {angles.begin(), angles.end()};
      bv.along_gravity[kr] = false;
      const Calibration& c = d.calibration->fit;
      bv.passed = true;
      for (int k = 0; k < 3; ++k) {
        // The residual measured carries the re-capture's noise and the fit's own uncertainty.
        bv.residual_bias_u_mps2[k] = std::hypot(bv.residual_bias_u_mps2[k], c.bias_u_mps2[k]);
        bv.tolerance_mps2[k] = 2.0 * bv.residual_bias_u_mps2[k] + lsb;
        Check ch;
        ch.name = std::string("offset_register_residual_bias_") + "xyz"[k];
        ch.segment = "all";
        ch.value = std::abs(bv.residual_bias_mps2[k]);
        ch.limit = bv.tolerance_mps2[k];
        ch.u = bv.residual_bias_u_mps2[k];
        ch.passed = ch.value <= ch.limit;
        ch.marginal = std::abs(ch.value - ch.limit) <= 2 * ch.u;
        bv.passed = bv.passed && ch.passed;
        add_check(d, ch);
      }
      spdlog::info("{}: offset registers written ({:.4f}, {:.4f}, {:.4f}) m/s^2, residual bias ({:.4f}, {:.4f}, {:.4f}) m/s^2",
                   d.spec.id, a.rec.written_mps2[0], a.rec.written_mps2[1], a.rec.written_mps2[2],
                   bv.residual_bias_mps2[0], bv.residual_bias_mps2[1], bv.residual_bias_mps2[2]);
      a.rec.verify_bias = std::move(bv);
    }
  } catch (const std::exception& e) {  // a table fault or an abort while verifying: no verification
    for (auto& a : act)
      if (a.ok) fail(a, std::string("verifying: ") + e.what());
  }
  for (auto& a : act) a.t.record->offset_registers = a.rec;
}

}  // namespace tr::sequencer
