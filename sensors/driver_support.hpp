#pragma once
// What both register-level drivers share: the PX4-style configuration table ({reg, set, clear},
// applied read-modify-write and verified by reading back), the configure/verify shape built on it
// (TableDriver), the WHO_AM_I probe, and the wrapping of transfer errors into DeviceError with the
// device and the operation named, so a NACK is never read as a zero.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include "hal/i2c.hpp"
#include "sensors/accelerometer.hpp"

namespace tr::sensors {

template <class Reg>
struct RegisterSetting {
  Reg reg;
  uint8_t set;    // bits that must read 1
  uint8_t clear;  // bits that must read 0 (others are left as they are)
};

template <class Reg>
struct RegisterMismatch {
  RegisterSetting<Reg> setting;
  uint8_t found;
};

// Read-modify-writes every entry.
template <class Reg>
void apply(hal::I2cDevice& dev, std::span<const RegisterSetting<Reg>> table) {
  for (const auto& e : table) {
    const auto r = static_cast<uint8_t>(e.reg);
    const uint8_t cur = dev.read(r);
    dev.write(r, static_cast<uint8_t>((cur | e.set) & ~e.clear));
  }
}

// Reads every entry back; returns the first that does not hold.
template <class Reg>
std::optional<RegisterMismatch<Reg>> find_mismatch(hal::I2cDevice& dev, std::span<const RegisterSetting<Reg>> table) {
  for (const auto& e : table) {
    const uint8_t v = dev.read(static_cast<uint8_t>(e.reg));
    if ((v & (e.set | e.clear)) != e.set) return RegisterMismatch<Reg>{e, v};
  }
  return std::nullopt;
}

template <class Reg>
std::optional<RegisterMismatch<Reg>> apply_and_verify(hal::I2cDevice& dev, std::span<const RegisterSetting<Reg>> table) {
  apply(dev, table);
  return find_mismatch(dev, table);
}

template <class Reg>
std::string describe_mismatch(const RegisterMismatch<Reg>& m) {
  return "register " + hal::hex8(static_cast<uint8_t>(m.setting.reg)) + " reads " + hal::hex8(m.found) +
         " after configuration (bits " + hal::hex8(m.setting.set) + " must be set, " +
         hal::hex8(m.setting.clear) + " clear)";
}

// Runs `f`; a transfer error becomes DeviceError("<describe()>: <doing>: <I2C error>"). No retry, on
// purpose: the I2C error names the bus, address and register of the failed transaction, and a
// production screening must not hide an intermittent contact (the sequencer makes the DUT ERROR).
template <class F>
decltype(auto) with_context(const Accelerometer& dev, const char* doing, F&& f) {
  try {
    return f();
  } catch (const hal::I2cError& e) {
    throw DeviceError(dev.describe() + ": " + doing + ": " + e.what());
  }
}

inline int16_t be16(const uint8_t* p) { return static_cast<int16_t>((p[0] << 8) | p[1]); }
inline int16_t le16(const uint8_t* p) { return static_cast<int16_t>((p[1] << 8) | p[0]); }

// One status read: whether `bit` of `reg` is set.
inline bool bit_set(hal::I2cDevice& dev, uint8_t reg, uint8_t bit) { return (dev.read(reg) & bit) != 0; }
// The three 16-bit outputs x, y, z from `first` on (one 6-byte burst), each decoded by `word`.
inline std::array<int16_t, 3> read_xyz(hal::I2cDevice& dev, uint8_t first, int16_t (*word)(const uint8_t*)) {
  std::array<uint8_t, 6> b{};
  dev.read(first, b);
  return {word(&b[0]), word(&b[2]), word(&b[4])};
}
inline Eigen::Vector3d scaled(const std::array<int16_t, 3>& raw, double k) { return {raw[0] * k, raw[1] * k, raw[2] * k}; }

inline bool valid_positive(double v) { return std::isfinite(v) && v > 0; }

// The entry of `ranges` (each with a `range_g`) for the request, after checking the request:
// throws std::invalid_argument naming `chip` for a range not in the table or a non-positive rate
// or bandwidth.
template <class Ranges>
const auto& checked_range(const char* chip, const AccelSettings& s, const Ranges& ranges) {
  const auto it = std::find_if(ranges.begin(), ranges.end(), [&](const auto& r) { return r.range_g == s.range_g; });
  if (it == ranges.end())
    throw std::invalid_argument(std::string(chip) + ": range ±" + std::to_string(s.range_g) +
                                " g not supported (2, 4, 8 or 16)");
  if (!valid_positive(s.rate_hz)) throw std::invalid_argument(std::string(chip) + ": rate must be a positive number of Hz");
  if (s.bandwidth_hz && !valid_positive(*s.bandwidth_hz))
    throw std::invalid_argument(std::string(chip) + ": bandwidth must be a positive number of Hz");
  return *it;
}

// Reads WHO_AM_I at `reg` and returns it when it is one of `accepted`; otherwise throws DeviceError
// with what was expected and, from `guess`, what the value suggests.
template <class Guess>
uint8_t probe_who_am_i(const Accelerometer& a, hal::I2cDevice& dev, uint8_t reg, std::initializer_list<uint8_t> accepted,
                       const char* expected, Guess&& guess) {
  uint8_t v = 0;
  try {
    v = dev.read(reg);
  } catch (const hal::I2cError& e) {
    throw DeviceError(a.describe() + ": no device acknowledged (" + e.what() + ")");
  }
  if (std::find(accepted.begin(), accepted.end(), v) != accepted.end()) return v;
  const std::string hint = v == 0x00 || v == 0xFF ? "; the bus reads a constant, not a chip register" : guess(v);
  throw DeviceError(a.describe() + ": WHO_AM_I (register " + hal::hex8(reg) + ") reads " + hal::hex8(v) + ", expected " +
                    expected + hint);
}

// Where a chip says a new sample is ready and where the sample is, for polling.
struct PollingLayout {
  uint8_t status_reg;
  uint8_t ready_bit;
  const char* reading_status;  // "reading STATUS_REG", for error messages
  uint8_t first_output;        // x, y, z as 16-bit words from here on
  int16_t (*word)(const uint8_t*);
};

// The configure/verify/poll shape of a register-level driver. `Driver` provides
//   static Plan plan(const AccelSettings&)   the chip settings for a request (pure; Plan::applied),
//   static Table config_table(const Plan&)   what configure() writes and verify_configuration() re-reads,
//   static constexpr kStreamOff              settings that keep streaming off until start_stream():
//                                            written and checked by configure() only,
//   static constexpr PollingLayout kPolling  for data_ready() and read_mps2(),
//   static constexpr kFifoCapacitySamples,
//   enable_fifo(), drain_fifo(out), disable_fifo()   the chip's part of streaming (may be private:
//                                            the driver befriends TableDriver).
template <class Driver, class Plan, class Reg>
class TableDriver : public Accelerometer {
 public:
  void start_stream() override {
    require_configured("start_stream()");
    with_context(*this, "starting the FIFO", [&] { driver().enable_fifo(); });
    streaming_ = true;
  }
  StreamRead read_stream(std::vector<Eigen::Vector3d>& out) override {
    if (!streaming_) throw std::logic_error(describe() + ": read_stream() without start_stream()");
    return with_context(*this, "reading the FIFO", [&] { return driver().drain_fifo(out); });
  }
  void stop_stream() override {
    with_context(*this, "stopping the FIFO", [&] { driver().disable_fifo(); });
    streaming_ = false;
  }
  std::size_t fifo_capacity_samples() const override { return Driver::kFifoCapacitySamples; }

  bool data_ready() override {
    constexpr const PollingLayout& l = Driver::kPolling;
    return with_context(*this, l.reading_status, [&] { return bit_set(dev_, l.status_reg, l.ready_bit); });
  }
  Eigen::Vector3d read_mps2() override {
    constexpr const PollingLayout& l = Driver::kPolling;
    require_configured("read_mps2()");
    return with_context(*this, "reading accelerometer output",
                        [&] { return scaled(read_xyz(dev_, l.first_output, l.word), applied_.mps2_per_lsb); });
  }

  AppliedSettings configure(const AccelSettings& s) override {
    const Plan p = Driver::plan(s);
    const auto table = Driver::config_table(p);
    const std::span<const RegisterSetting<Reg>> stream_off(Driver::kStreamOff);
    with_context(*this, "configure", [&] {
      apply<Reg>(dev_, table);
      apply<Reg>(dev_, stream_off);
      auto m = find_mismatch<Reg>(dev_, table);
      if (!m) m = find_mismatch<Reg>(dev_, stream_off);
      if (m) throw DeviceError(describe() + ": " + describe_mismatch(*m));
    });
    plan_ = p;
    applied_ = p.applied;
    streaming_ = false;
    return applied_;
  }
  const AppliedSettings& applied() const override { return applied_; }

  // Re-reads the configuration table (not kStreamOff) and throws DeviceError when a register no
  // longer holds what configure() wrote: a brown-out or spurious reset shows up here.
  void verify_configuration() {
    require_configured("verify_configuration()");
    const auto table = Driver::config_table(plan_);
    with_context(*this, "verifying configuration", [&] {
      if (auto m = find_mismatch<Reg>(dev_, table)) throw DeviceError(describe() + ": " + describe_mismatch(*m));
    });
  }

 protected:
  TableDriver(hal::I2cDevice dev, hal::Clock& clock) : Accelerometer(dev, clock) {}
  void require_configured(const char* what) const {
    if (applied_.mps2_per_lsb <= 0) throw std::logic_error(describe() + ": " + what + " before configure()");
  }
  void forget_configuration() {  // after a reset
    applied_ = {};
    streaming_ = false;
  }

  AppliedSettings applied_;
  Plan plan_;
  bool streaming_ = false;

 private:
  Driver& driver() { return static_cast<Driver&>(*this); }
};

// Registers a procedure (self-test) changes: read before, written back after in the listed order,
// then read back. `never_write` bits (self-clearing commands such as resets) are masked off.
template <class Reg>
struct SavedRegister {
  Reg reg;
  uint8_t never_write = 0;
};

template <class Reg, std::size_t N>
class RegisterSnapshot {
 public:
  explicit RegisterSnapshot(const std::array<SavedRegister<Reg>, N>& regs) : regs_(regs) {}
  void save(hal::I2cDevice& dev) {
    for (std::size_t i = 0; i < N; ++i) values_[i] = dev.read(static_cast<uint8_t>(regs_[i].reg));
    saved_ = true;
  }
  bool saved() const { return saved_; }
  void restore(hal::I2cDevice& dev) const {
    for (std::size_t i = 0; i < N; ++i)
      dev.write(static_cast<uint8_t>(regs_[i].reg), static_cast<uint8_t>(values_[i] & ~regs_[i].never_write));
  }
  // The first register that does not read back what was saved: "register 0x1c reads 0xe0, was 0x00".
  std::optional<std::string> mismatch(hal::I2cDevice& dev) const {
    for (std::size_t i = 0; i < N; ++i) {
      const uint8_t want = values_[i] & ~regs_[i].never_write;
      const uint8_t v = dev.read(static_cast<uint8_t>(regs_[i].reg));
      if (v != want)
        return "register " + hal::hex8(static_cast<uint8_t>(regs_[i].reg)) + " reads " + hal::hex8(v) + ", was " +
               hal::hex8(want);
    }
    return std::nullopt;
  }

 private:
  std::array<SavedRegister<Reg>, N> regs_;
  std::array<uint8_t, N> values_{};
  bool saved_ = false;
};

// Saves `snapshot`, runs `body` (which changes the chip and returns the result), restores and
// verifies. On any failure the registers are restored best-effort before the error propagates; a
// transfer error becomes DeviceError("<describe()>: self-test: <I2C error>").
template <class Reg, std::size_t N, class F>
SelfTestResult run_restoring(const Accelerometer& a, hal::I2cDevice& dev, RegisterSnapshot<Reg, N>& snapshot,
                             F&& body) {
  try {
    snapshot.save(dev);
    SelfTestResult r = body();
    snapshot.restore(dev);
    if (auto m = snapshot.mismatch(dev))
      throw DeviceError(a.describe() + ": self-test: configuration not restored: " + *m);
    return r;
  } catch (...) {
    if (snapshot.saved()) {
      try {
        snapshot.restore(dev);
      } catch (...) {  // the original error is the one to report
      }
    }
    try {
      throw;
    } catch (const hal::I2cError& e) {
      throw DeviceError(a.describe() + ": self-test: " + e.what());
    }
  }
}

// Mean of `n` fresh samples (raw LSB) after dropping `discard`, each waited for with `ready()`
// (one status read) polled on the clock every period/4; `read()` returns the three raw outputs.
// `saturated[i]` says an axis hit the int16 limits (its mean is then not a measurement).
struct RawMean {
  Eigen::Vector3d lsb = Eigen::Vector3d::Zero();
  std::array<bool, 3> saturated{};
};
template <class Ready, class Read>
RawMean mean_of_samples(const Accelerometer& a, hal::Clock& clock, double odr_hz, unsigned discard, unsigned n,
                        Ready&& ready, Read&& read) {
  const auto period = hal::from_seconds(1.0 / odr_hz);
  const auto poll = std::max(period / 4, hal::Nanos(std::chrono::microseconds(100)));
  const auto timeout = period * 10 + std::chrono::milliseconds(10);
  RawMean m;
  for (unsigned i = 0; i < discard + n; ++i) {
    const hal::Nanos deadline = clock.now() + timeout;
    while (!ready()) {
      if (clock.now() >= deadline)
        throw DeviceError(a.describe() + ": self-test: no data-ready within " +
                          std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()) +
                          " ms at " + std::to_string(static_cast<int>(odr_hz)) + " Hz");
      clock.sleep_for(poll);
    }
    const std::array<int16_t, 3> raw = read();
    if (i < discard) continue;
    for (unsigned k = 0; k < 3; ++k) {
      m.lsb[k] += raw[k];
      if (raw[k] == std::numeric_limits<int16_t>::max() || raw[k] == std::numeric_limits<int16_t>::min())
        m.saturated[k] = true;
    }
  }
  m.lsb /= n;
  return m;
}

}  // namespace tr::sensors
