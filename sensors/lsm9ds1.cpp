#include "sensors/lsm9ds1.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <spdlog/fmt/fmt.h>

namespace tr::sensors {

namespace reg = lsm9ds1;
using reg::addr;
using reg::Register;
using namespace std::chrono_literals;

namespace {

// SW_RESET to registers usable again. The datasheet gives no figure for SW_RESET; the boot
// (BOOT) sequence takes up to ~20 ms, so that is waited, then SW_RESET must read back as 0.
constexpr auto kResetTime = 20ms;

std::string who_am_i_guess(uint8_t v) {
  switch (v) {
    case reg::OTHER_WHO_AM_I::LSM9DS1_MAG: return "; 0x3d is the LSM9DS1 magnetometer (wrong address?)";
    case reg::OTHER_WHO_AM_I::LSM6DS3: return "; 0x69 looks like an LSM6DS3/LSM6DS33";
    case reg::OTHER_WHO_AM_I::LSM6DSL: return "; 0x6a looks like an LSM6DSL/LSM6DSM";
    case reg::OTHER_WHO_AM_I::LSM6DSO: return "; 0x6c looks like an LSM6DSO";
    default: return "; not a known ST part";
  }
}

// Index of the table entry nearest to `want`; a tie goes to the higher value, so a capture never
// runs slower (or filters narrower) than asked.
template <std::size_t N>
uint8_t nearest(const std::array<double, N>& table, std::size_t first, double want) {
  std::size_t best = first;
  for (std::size_t i = first; i < N; ++i) {
    const double d = std::abs(table[i] - want), d_best = std::abs(table[best] - want);
    if (d < d_best || (d == d_best && table[i] > table[best])) best = i;
  }
  return static_cast<uint8_t>(best);
}

}  // namespace

Lsm9ds1::Plan Lsm9ds1::plan(const AccelSettings& s) {
  Plan p;
  const reg::RangeSetting* range = &checked_range("lsm9ds1", s, reg::kRanges);
  p.fs_xl = range->fs_xl;
  p.odr_xl = nearest(reg::kOdrXlHz, 1, s.rate_hz);  // code 0 is power-down
  p.applied.range_g = range->range_g;
  p.applied.odr_hz = reg::kOdrXlHz[p.odr_xl];
  p.applied.mps2_per_lsb = range->mg_per_lsb * 1e-3 * reg::kStandardGravity;
  p.bw_xl = nearest(reg::kBwXlHz, 0, s.bandwidth_hz.value_or(p.applied.odr_hz / 2));
  p.applied.bandwidth_hz = reg::kBwXlHz[p.bw_xl];
  return p;
}

uint8_t Lsm9ds1::probe() {
  return probe_who_am_i(*this, dev_, addr(Register::WHO_AM_I), {reg::kWhoAmI},
                        "0x68 (LSM9DS1 accelerometer/gyroscope)", who_am_i_guess);
}

void Lsm9ds1::reset() {
  with_context(*this, "reset", [&] {
    // IF_ADD_INC is written with SW_RESET so bursts work even if the reset did not happen.
    dev_.write(addr(Register::CTRL_REG8), reg::CTRL_REG8_BIT::SW_RESET | reg::CTRL_REG8_BIT::IF_ADD_INC);
    clock_.sleep_for(kResetTime);
    const uint8_t c8 = dev_.read(addr(Register::CTRL_REG8));
    if (c8 & reg::CTRL_REG8_BIT::SW_RESET) throw DeviceError(describe() + ": still in reset 20 ms after SW_RESET");
    if (!(c8 & reg::CTRL_REG8_BIT::IF_ADD_INC))
      dev_.write(addr(Register::CTRL_REG8), static_cast<uint8_t>(c8 | reg::CTRL_REG8_BIT::IF_ADD_INC));
  });
  forget_configuration();
}

Lsm9ds1::Table Lsm9ds1::config_table(const Plan& p) {
  using namespace reg::CTRL_REG6_XL_BIT;
  const auto c6 = static_cast<uint8_t>((p.odr_xl << ODR_SHIFT) | (p.fs_xl << FS_SHIFT) | BW_SCAL_ODR | p.bw_xl);
  return {{
      // Auto-increment for bursts, block data update, little-endian outputs.
      {Register::CTRL_REG8, reg::CTRL_REG8_BIT::IF_ADD_INC | reg::CTRL_REG8_BIT::BDU,
       reg::CTRL_REG8_BIT::BLE | reg::CTRL_REG8_BIT::SW_RESET | reg::CTRL_REG8_BIT::BOOT},
      {Register::CTRL_REG1_G, 0, reg::CTRL_REG1_G_BIT::ODR_G_MASK},  // gyro off: accel-only mode
      {Register::CTRL_REG5_XL, reg::CTRL_REG5_XL_BIT::XYZ_EN, reg::CTRL_REG5_XL_BIT::DEC_MASK},
      {Register::CTRL_REG6_XL, c6, static_cast<uint8_t>(~c6)},
  }};
}

// Procedure and limits: ST's lsm9ds1_self_test.c (STMicroelectronics/STMems_Standard_C_drivers,
// lsm9ds1_STdC/examples); see lsm9ds1_registers.hpp.
std::optional<double> Lsm9ds1::read_temperature_c() {
  std::array<uint8_t, 2> b{};
  with_context(*this, "reading the temperature", [&] { dev_.read(addr(Register::OUT_TEMP_L), b); });
  return static_cast<int16_t>(b[0] | (b[1] << 8)) / 16.0 + 25.0;
}

SelfTestResult Lsm9ds1::self_test() {
  if (streaming_) throw std::logic_error(describe() + ": self_test() while streaming");
  using namespace reg;
  // Restore order: self-test off first, then FIFO, axes, rate/range, gyro, interface.
  RegisterSnapshot<Register, 6> saved({{
      {Register::CTRL_REG10},
      {Register::CTRL_REG9},
      {Register::CTRL_REG5_XL},
      {Register::CTRL_REG6_XL},
      {Register::CTRL_REG1_G},
      {Register::CTRL_REG8, static_cast<uint8_t>(CTRL_REG8_BIT::SW_RESET | CTRL_REG8_BIT::BOOT)},
  }});
  const auto settle = std::chrono::milliseconds(kSelfTestSettleMs);
  const double odr_hz = kOdrXlHz[kSelfTestOdrCode];
  const double mg_per_lsb = kRanges[0].mg_per_lsb;  // ±2 g
  static_assert(kRanges[0].range_g == 2 && kRanges[0].fs_xl == 0);

  auto ready = [&] { return bit_set(dev_, kPolling.status_reg, kPolling.ready_bit); };
  auto read_raw = [&] { return read_xyz(dev_, kPolling.first_output, kPolling.word); };

  SelfTestResult r = run_restoring(*this, dev_, saved, [&] {
    // Test configuration: auto-increment, BDU, little-endian; FIFO off; all axes, no decimation;
    // gyro off so the accel runs at ODR_XL; 50 Hz, ±2 g, bandwidth from the ODR; self-test off.
    const uint8_t c8 = dev_.read(addr(Register::CTRL_REG8));
    dev_.write(addr(Register::CTRL_REG8),
               static_cast<uint8_t>((c8 | CTRL_REG8_BIT::IF_ADD_INC | CTRL_REG8_BIT::BDU) &
                                    ~(CTRL_REG8_BIT::BLE | CTRL_REG8_BIT::SW_RESET | CTRL_REG8_BIT::BOOT)));
    const uint8_t c9 = dev_.read(addr(Register::CTRL_REG9));
    dev_.write(addr(Register::CTRL_REG9),
               static_cast<uint8_t>(c9 & ~(CTRL_REG9_BIT::FIFO_EN | CTRL_REG9_BIT::STOP_ON_FTH)));
    dev_.write(addr(Register::CTRL_REG5_XL), CTRL_REG5_XL_BIT::XYZ_EN);
    dev_.write(addr(Register::CTRL_REG1_G), 0);
    dev_.write(addr(Register::CTRL_REG6_XL), static_cast<uint8_t>(kSelfTestOdrCode << CTRL_REG6_XL_BIT::ODR_SHIFT));
    dev_.write(addr(Register::CTRL_REG10), 0);

    clock_.sleep_for(settle);
    const RawMean off = mean_of_samples(*this, clock_, odr_hz, kSelfTestDiscard, kSelfTestSamples, ready, read_raw);
    dev_.write(addr(Register::CTRL_REG10), CTRL_REG10_BIT::ST_XL);
    clock_.sleep_for(settle);
    const RawMean on = mean_of_samples(*this, clock_, odr_hz, kSelfTestDiscard, kSelfTestSamples, ready, read_raw);
    dev_.write(addr(Register::CTRL_REG10), 0);

    SelfTestResult t;
    t.supported = true;
    t.passed = true;
    t.detail = fmt::format("self-test at ±2 g, 50 Hz, mean of {} samples off and on (first {} dropped); pass: "
                           "{:.0f} mg ≤ |on − off| ≤ {:.0f} mg",
                           kSelfTestSamples, kSelfTestDiscard, kSelfTestMinMg, kSelfTestMaxMg);
    const double mps2_per_mg = 1e-3 * kStandardGravity;
    for (unsigned i = 0; i < 3; ++i) {
      const int k = static_cast<int>(i);
      const double resp_mg = (on.lsb[k] - off.lsb[k]) * mg_per_lsb;
      const bool saturated = on.saturated[i] || off.saturated[i];
      t.saturated[i] = saturated;
      const bool ok = !saturated && std::abs(resp_mg) >= kSelfTestMinMg && std::abs(resp_mg) <= kSelfTestMaxMg;
      t.response_mps2[k] = resp_mg * mps2_per_mg;
      t.low_mps2[k] = kSelfTestMinMg * mps2_per_mg;
      t.high_mps2[k] = kSelfTestMaxMg * mps2_per_mg;
      t.passed = t.passed && ok;
      t.detail += fmt::format("; {}: on − off {:+.0f} mg", "xyz"[i], resp_mg);
      if (saturated) t.detail += ", output saturated";
      t.detail += ok ? ": pass" : ": FAIL";
    }
    return t;
  });
  clock_.sleep_for(settle);  // the restored filter settles before the next sample is used
  r.detail = describe() + ": " + r.detail;
  return r;
}

void Lsm9ds1::enable_fifo() {
  using namespace reg::FIFO_CTRL_BIT;
  const auto continuous = static_cast<uint8_t>(FMODE_CONTINUOUS << FMODE_SHIFT);
  dev_.write(addr(Register::FIFO_CTRL), FMODE_BYPASS);  // bypass empties the FIFO
  const uint8_t c9 = dev_.read(addr(Register::CTRL_REG9));
  dev_.write(addr(Register::CTRL_REG9), static_cast<uint8_t>(c9 | reg::CTRL_REG9_BIT::FIFO_EN));
  dev_.write(addr(Register::FIFO_CTRL), continuous);
  if (dev_.read(addr(Register::FIFO_CTRL)) != continuous ||
      !(dev_.read(addr(Register::CTRL_REG9)) & reg::CTRL_REG9_BIT::FIFO_EN))
    throw DeviceError(describe() + ": FIFO configuration does not read back");
}

Accelerometer::StreamRead Lsm9ds1::drain_fifo(std::vector<Eigen::Vector3d>& out) {
  StreamRead r;
  const uint8_t src = dev_.read(addr(Register::FIFO_SRC));
  const std::size_t n = src & reg::FIFO_SRC_BIT::FSS_MASK;
  if (n > reg::kFifoCapacitySamples)
    throw DeviceError(describe() + ": FIFO_SRC reports " + std::to_string(n) + " samples (at most 32)");
  r.overflowed = (src & reg::FIFO_SRC_BIT::OVRN) != 0;
  out.reserve(out.size() + n);
  for (std::size_t i = 0; i < n; ++i)  // each 6-byte read ending at OUT_Z_H_XL pops one sample
    out.push_back(scaled(read_xyz(dev_, addr(Register::OUT_X_L_XL), le16), applied_.mps2_per_lsb));
  r.samples = n;
  return r;
}

void Lsm9ds1::disable_fifo() {
  dev_.write(addr(Register::FIFO_CTRL), reg::FIFO_CTRL_BIT::FMODE_BYPASS);
  const uint8_t c9 = dev_.read(addr(Register::CTRL_REG9));
  dev_.write(addr(Register::CTRL_REG9), static_cast<uint8_t>(c9 & ~reg::CTRL_REG9_BIT::FIFO_EN));
}

}  // namespace tr::sensors
