#include "sensors/mpu9250.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <spdlog/fmt/fmt.h>

namespace tr::sensors {

namespace reg = mpu9250;
using reg::addr;
using reg::Register;
using namespace std::chrono_literals;

namespace {

constexpr auto kResetTime = 100ms;  // H_RESET to first access (RM; kriswiner waits 100 ms)

std::string who_am_i_guess(uint8_t v) {
  switch (v) {
    case reg::WHO_AM_I_VALUE::MPU6500: return "; 0x70 is an MPU-6500";
    case reg::WHO_AM_I_VALUE::MPU6050: return "; 0x68 is an MPU-6050/6000";
    default: return "; not a known InvenSense part";
  }
}

}  // namespace

Mpu9250::Plan Mpu9250::plan(const AccelSettings& s) {
  Plan p;
  const reg::RangeSetting* range = &checked_range("mpu9250", s, reg::kRanges);

  // rate = 1 kHz / (1 + SMPLRT_DIV): the nearest divider (100 Hz -> 9).
  // Clamped as a double first: a rate far below 1 kHz/256 must not overflow the conversion.
  const double div = std::clamp(std::round(reg::kInternalRateHz / s.rate_hz) - 1, 0.0, 255.0);
  p.smplrt_div = static_cast<uint8_t>(div);
  p.fs_sel = range->fs_sel;
  p.applied.range_g = range->range_g;
  p.applied.odr_hz = reg::kInternalRateHz / (1.0 + p.smplrt_div);
  p.applied.mps2_per_lsb = reg::kStandardGravity / range->lsb_per_g;

  // Accel DLPF nearest to the wanted bandwidth (codes 0..6; 7 repeats 460 Hz).
  const double want = s.bandwidth_hz.value_or(p.applied.odr_hz / 2);
  double best = std::numeric_limits<double>::infinity();
  for (uint8_t c = 0; c < 7; ++c)
    if (std::abs(reg::kAccelDlpfBandwidthHz[c] - want) < best) {
      best = std::abs(reg::kAccelDlpfBandwidthHz[c] - want);
      p.a_dlpfcfg = c;
    }
  p.applied.bandwidth_hz = reg::kAccelDlpfBandwidthHz[p.a_dlpfcfg];
  // SMPLRT_DIV only acts when the gyro DLPF_CFG is 1..6: use the same code, kept in that range.
  p.dlpf_cfg = std::clamp<uint8_t>(p.a_dlpfcfg, 1, 6);
  return p;
}

uint8_t Mpu9250::probe() {
  return probe_who_am_i(*this, dev_, addr(Register::WHO_AM_I),
                        {reg::WHO_AM_I_VALUE::MPU9250, reg::WHO_AM_I_VALUE::MPU9255},
                        "0x71 (MPU-9250) or 0x73 (MPU-9255)", who_am_i_guess);
}

void Mpu9250::reset() {
  with_context(*this, "reset", [&] {
    dev_.write(addr(Register::PWR_MGMT_1), reg::PWR_MGMT_1_BIT::H_RESET);
    clock_.sleep_for(kResetTime);
    if (dev_.read(addr(Register::PWR_MGMT_1)) & reg::PWR_MGMT_1_BIT::H_RESET)
      throw DeviceError(describe() + ": still in reset 100 ms after H_RESET");
    dev_.write(addr(Register::PWR_MGMT_1), reg::PWR_MGMT_1_BIT::CLKSEL_PLL);  // wake, PLL clock
  });
  forget_configuration();
}

Mpu9250::Table Mpu9250::config_table(const Plan& p) {
  using namespace reg;  // the *_BIT namespaces
  const uint8_t config = CONFIG_BIT::FIFO_MODE | p.dlpf_cfg;
  const uint8_t accel_config = static_cast<uint8_t>(p.fs_sel << ACCEL_CONFIG_BIT::FS_SEL_SHIFT);
  const uint8_t int_enable = INT_BIT::RAW_DATA_RDY | INT_BIT::FIFO_OVERFLOW;
  // Order matters: clock and power first, then filters and divider, then interrupts.
  return {{
      // awake (no SLEEP/CYCLE/standby), PLL clock
      {Register::PWR_MGMT_1, PWR_MGMT_1_BIT::CLKSEL_PLL, static_cast<uint8_t>(PWR_MGMT_1_BIT::ALL & ~PWR_MGMT_1_BIT::CLKSEL_PLL)},
      {Register::PWR_MGMT_2, 0, PWR_MGMT_2_BIT::DISABLE_ALL_AXES},  // all accel/gyro axes on
      {Register::CONFIG, config, static_cast<uint8_t>(CONFIG_BIT::USED_MASK & ~config)},
      {Register::SMPLRT_DIV, p.smplrt_div, static_cast<uint8_t>(~p.smplrt_div)},
      {Register::ACCEL_CONFIG, accel_config, static_cast<uint8_t>(ACCEL_CONFIG_BIT::USED_MASK & ~accel_config)},
      {Register::ACCEL_CONFIG2, p.a_dlpfcfg, static_cast<uint8_t>(ACCEL_CONFIG2_BIT::USED_MASK & ~p.a_dlpfcfg)},
      {Register::INT_ENABLE, int_enable, static_cast<uint8_t>(~int_enable)},
  }};
}

std::optional<double> Mpu9250::read_temperature_c() {
  std::array<uint8_t, 2> b{};
  with_context(*this, "reading the temperature", [&] { dev_.read(addr(Register::TEMP_OUT_H), b); });
  return static_cast<int16_t>((b[0] << 8) | b[1]) / 333.87 + 21.0;
}

std::array<uint16_t, 3> Mpu9250::read_offset_words() {
  std::array<uint16_t, 3> w{};
  with_context(*this, "reading accel offset registers", [&] {
    for (unsigned i = 0; i < 3; ++i) {
      std::array<uint8_t, 2> b{};
      dev_.read(addr(reg::kAccelOffsetH[i]), b);
      w[i] = static_cast<uint16_t>((b[0] << 8) | b[1]);
    }
  });
  return w;
}

void Mpu9250::apply_offsets_mps2(const Eigen::Vector3d& bias_mps2) {
  if (!bias_mps2.allFinite()) throw std::invalid_argument(describe() + ": offset bias is not finite");
  const auto old_words = read_offset_words();
  std::array<uint16_t, 3> new_words{};
  for (unsigned i = 0; i < 3; ++i) {
    const int field = static_cast<int16_t>(old_words[i]) >> 1;  // arithmetic: bits [15:1]
    const long delta = std::lround(bias_mps2[static_cast<int>(i)] / reg::kOffsetLsbMps2);
    const long f = field - delta;
    if (f < reg::kOffsetFieldMin || f > reg::kOffsetFieldMax)
      throw std::out_of_range(describe() + ": offset correction of axis " + "xyz"[i] +
                              " does not fit the 15-bit offset register");
    new_words[i] = static_cast<uint16_t>((static_cast<uint32_t>(f) << 1) | (old_words[i] & 1u));
  }
  with_context(*this, "writing accel offset registers", [&] {
    for (unsigned i = 0; i < 3; ++i) {
      dev_.write(addr(reg::kAccelOffsetH[i]), static_cast<uint8_t>(new_words[i] >> 8));
      dev_.write(addr(reg::kAccelOffsetL[i]), static_cast<uint8_t>(new_words[i] & 0xFF));
    }
  });
  if (read_offset_words() != new_words)
    throw DeviceError(describe() + ": accel offset registers do not read back what was written");
}

// Procedure and limits: AN-MPU-9250A-03 as implemented by InvenSense's eMPL (SparkFun
// SparkFun_MPU-9250-DMP_Arduino_Library src/util/inv_mpu.c) and kriswiner/MPU9250; details and
// numbers in mpu9250_registers.hpp.
SelfTestResult Mpu9250::self_test() {
  if (streaming_) throw std::logic_error(describe() + ": self_test() while streaming");
  using namespace reg;  // the *_BIT namespaces and self-test constants
  // Restore order: self-test bits off first, power state last.
  RegisterSnapshot<Register, 9> saved({{
      {Register::ACCEL_CONFIG},
      {Register::ACCEL_CONFIG2},
      {Register::CONFIG},
      {Register::SMPLRT_DIV},
      {Register::INT_ENABLE},
      {Register::FIFO_EN},
      {Register::USER_CTRL, USER_CTRL_BIT::FIFO_RST | USER_CTRL_BIT::SIG_COND_RST},
      {Register::PWR_MGMT_2},
      {Register::PWR_MGMT_1, PWR_MGMT_1_BIT::H_RESET},
  }});
  const auto settle = std::chrono::milliseconds(kSelfTestSettleMs);
  const double test_odr_hz = kInternalRateHz;  // SMPLRT_DIV 0

  auto ready = [&] { return bit_set(dev_, kPolling.status_reg, kPolling.ready_bit); };
  auto read_raw = [&] { return read_xyz(dev_, kPolling.first_output, kPolling.word); };

  SelfTestResult r = run_restoring(*this, dev_, saved, [&] {
    // Test configuration: awake on the PLL, all axes on, FIFO off, data-ready flag on, 1 kHz,
    // 92 Hz DLPF for gyro path (so SMPLRT_DIV acts) and accel, ±2 g with self-test off.
    dev_.write(addr(Register::PWR_MGMT_1), PWR_MGMT_1_BIT::CLKSEL_PLL);
    dev_.write(addr(Register::PWR_MGMT_2), 0);
    dev_.write(addr(Register::FIFO_EN), 0);
    const uint8_t u = dev_.read(addr(Register::USER_CTRL));
    dev_.write(addr(Register::USER_CTRL), static_cast<uint8_t>(u & ~USER_CTRL_BIT::FIFO_EN));
    dev_.write(addr(Register::INT_ENABLE), INT_BIT::RAW_DATA_RDY);
    dev_.write(addr(Register::SMPLRT_DIV), 0);
    dev_.write(addr(Register::CONFIG), kSelfTestDlpfCode);
    dev_.write(addr(Register::ACCEL_CONFIG2), kSelfTestDlpfCode);
    dev_.write(addr(Register::ACCEL_CONFIG), 0);

    clock_.sleep_for(settle);
    const RawMean off = mean_of_samples(*this, clock_, test_odr_hz, 1, kSelfTestSamples, ready, read_raw);
    dev_.write(addr(Register::ACCEL_CONFIG), ACCEL_CONFIG_BIT::SELF_TEST_MASK);  // XA/YA/ZA_ST, ±2 g
    clock_.sleep_for(settle);
    const RawMean on = mean_of_samples(*this, clock_, test_odr_hz, 1, kSelfTestSamples, ready, read_raw);
    dev_.write(addr(Register::ACCEL_CONFIG), 0);

    std::array<uint8_t, 3> codes{};
    dev_.read(addr(Register::SELF_TEST_X_ACCEL), codes);

    SelfTestResult t;
    t.supported = true;
    t.factory_trim = std::array<int, 3>{codes[0], codes[1], codes[2]};
    t.passed = true;
    t.detail = fmt::format("self-test at ±2 g, 1 kHz, 92 Hz DLPF, mean of {} samples off and on; pass: 0.5 ≤ "
                           "response/factory ≤ 1.5 (factory = 2620·1.01^(code−1) LSB), or 225–675 mg if code is 0",
                           kSelfTestSamples);
    const double mps2_per_lsb = kStandardGravity / kSelfTestLsbPerG;
    for (unsigned i = 0; i < 3; ++i) {
      const int k = static_cast<int>(i);
      const double resp = on.lsb[k] - off.lsb[k];
      const double otp = self_test_otp_lsb(codes[i]);
      const double lo = codes[i] ? kSelfTestRatioMin * otp : kSelfTestAbsMinG * kSelfTestLsbPerG;
      const double hi = codes[i] ? kSelfTestRatioMax * otp : kSelfTestAbsMaxG * kSelfTestLsbPerG;
      const bool saturated = on.saturated[i] || off.saturated[i];
      t.saturated[i] = saturated;
      const bool ok = !saturated && resp >= lo && resp <= hi;
      t.response_mps2[k] = resp * mps2_per_lsb;
      t.low_mps2[k] = lo * mps2_per_lsb;
      t.high_mps2[k] = hi * mps2_per_lsb;
      t.passed = t.passed && ok;
      t.detail += fmt::format("; {}: response {:.0f} mg", "xyz"[i], resp / kSelfTestLsbPerG * 1e3);
      if (codes[i])
        t.detail += fmt::format(", factory {:.0f} mg (code {}), ratio {:.2f}", otp / kSelfTestLsbPerG * 1e3,
                                static_cast<unsigned>(codes[i]), resp / otp);
      else
        t.detail += ", no factory code";
      t.detail += fmt::format(", window {:.0f}–{:.0f} mg", lo / kSelfTestLsbPerG * 1e3, hi / kSelfTestLsbPerG * 1e3);
      if (saturated) t.detail += ", output saturated";
      t.detail += ok ? ": pass" : ": FAIL";
    }
    return t;
  });
  // Let the restored filter settle so the next sample is a normal one again.
  clock_.sleep_for(settle);
  r.detail = describe() + ": " + r.detail;
  return r;
}

void Mpu9250::reset_fifo() {
  // Disable, reset (FIFO_RST self-clears), re-enable: the FIFO restarts empty and frame-aligned.
  const uint8_t u = dev_.read(addr(Register::USER_CTRL));
  dev_.write(addr(Register::USER_CTRL),
             static_cast<uint8_t>((u & ~reg::USER_CTRL_BIT::FIFO_EN) | reg::USER_CTRL_BIT::FIFO_RST));
  dev_.read(addr(Register::INT_STATUS));  // drop an overflow flag from before the reset
  dev_.write(addr(Register::USER_CTRL), static_cast<uint8_t>(u | reg::USER_CTRL_BIT::FIFO_EN));
}

void Mpu9250::enable_fifo() {
  dev_.write(addr(Register::FIFO_EN), reg::FIFO_EN_BIT::ACCEL);
  reset_fifo();
  if (dev_.read(addr(Register::FIFO_EN)) != reg::FIFO_EN_BIT::ACCEL ||
      !(dev_.read(addr(Register::USER_CTRL)) & reg::USER_CTRL_BIT::FIFO_EN))
    throw DeviceError(describe() + ": FIFO enable bits do not read back");
}

Accelerometer::StreamRead Mpu9250::drain_fifo(std::vector<Eigen::Vector3d>& out) {
  StreamRead r;
  const uint8_t status = dev_.read(addr(Register::INT_STATUS));
  std::array<uint8_t, 2> c{};
  dev_.read(addr(Register::FIFO_COUNTH), c);  // H first: it latches L
  const std::size_t count = static_cast<std::size_t>((c[0] << 8) | c[1]) & reg::kFifoCountMask;
  // Lost samples: the flag, a count past the last whole frame (a cut frame), or misalignment.
  r.overflowed = (status & reg::INT_BIT::FIFO_OVERFLOW) ||
                 count > reg::kFifoCapacityFrames * reg::kFifoFrameBytes || count % reg::kFifoFrameBytes != 0;
  const std::size_t frames = std::min(count / reg::kFifoFrameBytes, reg::kFifoCapacityFrames);
  out.reserve(out.size() + frames);
  const double k = applied_.mps2_per_lsb;
  std::array<uint8_t, reg::kFifoBurstFrames * reg::kFifoFrameBytes> buf{};
  for (std::size_t done = 0; done < frames;) {
    const std::size_t n = std::min(reg::kFifoBurstFrames, frames - done);
    dev_.read(addr(Register::FIFO_R_W), std::span<uint8_t>(buf.data(), n * reg::kFifoFrameBytes));
    for (std::size_t f = 0; f < n; ++f) {
      const uint8_t* p = &buf[f * reg::kFifoFrameBytes];
      out.emplace_back(be16(p) * k, be16(p + 2) * k, be16(p + 4) * k);
    }
    done += n;
  }
  r.samples = frames;
  if (r.overflowed) reset_fifo();
  return r;
}

void Mpu9250::disable_fifo() {
  const uint8_t u = dev_.read(addr(Register::USER_CTRL));
  dev_.write(addr(Register::USER_CTRL),
             static_cast<uint8_t>((u & ~reg::USER_CTRL_BIT::FIFO_EN) | reg::USER_CTRL_BIT::FIFO_RST));
  dev_.write(addr(Register::FIFO_EN), 0);
}

}  // namespace tr::sensors
