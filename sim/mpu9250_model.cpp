#include "sim/mpu9250_model.hpp"

#include <algorithm>

#include "sim/mpu9250_regs.hpp"

namespace tr::sim {

namespace reg = mpu9250_regs;

namespace {
constexpr std::size_t kFifoFrames = reg::kFifoBytes / reg::kFifoAccelFrameBytes;  // 85 whole frames
}  // namespace

Mpu9250Model::Mpu9250Model(const hal::Clock& clock, ForceFn force, ErrorModel errors, uint64_t seed,
                           std::optional<uint8_t> who_am_i)
    : clock_(clock), force_(std::move(force)), errors_(std::move(errors)),
      who_am_i_(who_am_i.value_or(reg::WHO_AM_I_MPU9250)) {
  // Factory trim: a few hundred units (≈ ±0.2 g) per axis, as real parts show; bit 0 (temperature
  // compensation) set on x and seed-dependent on y, z, so a driver that drops it is caught.
  const uint64_t h = splitmix64(seed ^ 0x0FF5E7ull);
  for (unsigned i = 0; i < 3; ++i) {
    const int field = static_cast<int>((h >> (16 * i)) % 401) - 200;
    const unsigned bit0 = i == 0 ? 1u : static_cast<unsigned>((h >> (48 + i)) & 1u);
    factory_[i] = static_cast<uint16_t>((field * 2) | static_cast<int>(bit0));
  }
  const uint64_t st = splitmix64(seed ^ 0x5E1F7E57ull);
  for (unsigned i = 0; i < 3; ++i) {
    st_codes_[i] = static_cast<uint8_t>(40 + (st >> (8 * i)) % 51);                          // 40..90
    st_spread_[static_cast<int>(i)] = 0.9 + 0.2 * static_cast<double>((st >> (24 + 10 * i)) & 1023) / 1023.0;
  }
  power_on_reset(clock_.now());
}

void Mpu9250Model::power_on_reset(hal::Nanos now) {
  regs_.fill(0);  // RM: every register resets to 0x00 except PWR_MGMT_1 and WHO_AM_I
  regs_[reg::PWR_MGMT_1] = reg::PWR_MGMT_1_RESET;
  regs_[reg::WHO_AM_I] = who_am_i_;
  for (unsigned i = 0; i < 3; ++i)  // OTP self-test codes
    regs_[reg::kSelfTestAccel[i]] = st_codes_[i];
  for (unsigned i = 0; i < 3; ++i) {  // the offset registers reload the OTP trim, not 0x00
    regs_[reg::kAccelOffsetH[i]] = static_cast<uint8_t>(factory_[i] >> 8);
    regs_[reg::kAccelOffsetL[i]] = static_cast<uint8_t>(factory_[i] & 0xFF);
  }
  fifo_clear();
  data_ready_ = fifo_overflow_ = false;
  retime(now);
}

double Mpu9250Model::bandwidth_hz() const {
  const uint8_t c2 = regs_[reg::ACCEL_CONFIG2];
  if (c2 & reg::ACCEL_CONFIG2_FCHOICE_B) return reg::kFchoiceBypassHz;
  return reg::kAccelDlpfHz[c2 & reg::ACCEL_CONFIG2_A_DLPFCFG];
}

void Mpu9250Model::retime(hal::Nanos now) {
  const bool awake = !(regs_[reg::PWR_MGMT_1] & reg::PWR_MGMT_1_SLEEP);
  // SMPLRT_DIV only acts with the DLPF on (0 < DLPF_CFG < 7). Otherwise the chip samples at
  // 8 kHz and refreshes accel data at 1 kHz; the model simplifies that to a 1 kHz sample rate.
  const uint8_t dlpf = regs_[reg::CONFIG] & reg::CONFIG_DLPF_CFG;
  const double div = (dlpf >= 1 && dlpf <= 6) ? regs_[reg::SMPLRT_DIV] : 0;
  const double odr = awake ? reg::kInternalRateHz / (1.0 + div) : 0.0;
  const bool restarted = odr != timeline_.odr_hz();
  if (restarted) {
    if (odr > 0) timeline_.start(now, odr);
    else timeline_.stop(now);
    produced_ = 0;
  }
  const uint8_t fs = (regs_[reg::ACCEL_CONFIG] & reg::ACCEL_CONFIG_FS_SEL) >> reg::ACCEL_CONFIG_FS_SEL_SHIFT;
  lsb_mps2_ = reg::kStandardGravity / reg::kLsbPerG[fs];
  sigma_mps2_ = errors_.noise_sigma_mps2(bandwidth_hz());
  // The accelerometer DLPF runs at the 1 kHz internal rate; the output register takes every
  // (1 + SMPLRT_DIV)-th filter output. A rate, filter or σ change restarts the noise.
  const auto decimation = static_cast<unsigned>(1 + div);
  if (odr > 0 && (restarted || !noise_.same(reg::kInternalRateHz, decimation, bandwidth_hz(), sigma_mps2_)))
    noise_.start(errors_.seed(), noise_runs_++, reg::kInternalRateHz, decimation, bandwidth_hz(), sigma_mps2_,
                 restarted ? 0 : timeline_.count_at(now));
}

Eigen::Vector3d Mpu9250Model::offset_correction_mps2() const {
  // The chip adds the 15-bit field (bits [15:1], 1/1024 g) to the output. The configured bias is
  // the bias seen with the factory trim in place, so only the change from the trim shows.
  Eigen::Vector3d c;
  for (unsigned i = 0; i < 3; ++i) {
    const auto word = static_cast<int16_t>((regs_[reg::kAccelOffsetH[i]] << 8) | regs_[reg::kAccelOffsetL[i]]);
    const int field = word >> 1, trim = static_cast<int16_t>(factory_[i]) >> 1;
    c[i] = (field - trim) * reg::kOffsetG * reg::kStandardGravity;
  }
  return c;
}

Eigen::Vector3d Mpu9250Model::self_test_response_mps2() const {
  Eigen::Vector3d r;
  for (unsigned i = 0; i < 3; ++i) {
    const int k = static_cast<int>(i);
    r[k] = st_gain_ * st_spread_[k] * reg::self_test_factory_lsb(st_codes_[i]) / reg::kSelfTestLsbPerG *
           reg::kStandardGravity;
  }
  return r;
}

Eigen::Vector3d Mpu9250Model::self_test_force_mps2() const {
  const uint8_t c = regs_[reg::ACCEL_CONFIG];
  if (!(c & (reg::ACCEL_CONFIG_XA_ST | reg::ACCEL_CONFIG_YA_ST | reg::ACCEL_CONFIG_ZA_ST)))
    return Eigen::Vector3d::Zero();
  Eigen::Vector3d f = self_test_response_mps2();
  for (unsigned i = 0; i < 3; ++i)
    if (!(c & reg::kSelfTestBit[i])) f[static_cast<int>(i)] = 0;
  return errors_.params().scale_factor.cwiseProduct(f);
}

std::array<int16_t, 3> Mpu9250Model::sample(uint64_t n) const {
  const hal::Nanos t = timeline_.time_of(n);
  const Eigen::Vector3d f = force_(t);
  return quantize(errors_.apply_faults(errors_.sense(f, timeline_.global_index(n), 0.0) +
                                       errors_.thermal_mps2(f, thermal_.at(t)) + noise_.at(n) +
                                       offset_correction_mps2() + self_test_force_mps2()),
                  lsb_mps2_);
}

bool Mpu9250Model::fifo_collecting() const {
  return (regs_[reg::USER_CTRL] & reg::USER_CTRL_FIFO_EN) &&
         (regs_[reg::FIFO_EN] & reg::FIFO_EN_ACCEL);
}

void Mpu9250Model::catch_up(hal::Nanos now) {
  const uint64_t latest = timeline_.count_at(now);
  if (latest <= produced_) return;
  const bool fifo = fifo_collecting();
  const bool stop_when_full = regs_[reg::CONFIG] & reg::CONFIG_FIFO_MODE;
  uint64_t first = produced_ + 1;
  // Only samples that can still be seen are computed: without the FIFO just the latest; in
  // overwrite mode the last 86 frames (516 bytes, so the overflow still happens as it would).
  if (!fifo) first = latest;
  else if (!stop_when_full && latest - first + 1 > kFifoFrames + 1)
    first = latest - kFifoFrames;
  std::array<int16_t, 3> raw{};
  for (uint64_t n = first; n <= latest; ++n) {
    if (fifo && stop_when_full && fifo_size_ == fifo_.size()) {
      fifo_overflow_ = true;  // full: the rest cannot enter; only the output registers need the latest
      n = latest;
    }
    raw = sample(n);
    if (fifo) fifo_push(raw);
  }
  for (unsigned i = 0; i < 3; ++i) {
    regs_[reg::ACCEL_XOUT_H + 2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(raw[i]) >> 8);
    regs_[reg::ACCEL_XOUT_H + 2 * i + 1] = static_cast<uint8_t>(raw[i] & 0xFF);
  }
  data_ready_ = true;
  produced_ = latest;
}

void Mpu9250Model::fifo_push(const std::array<int16_t, 3>& raw) {
  const bool stop_when_full = regs_[reg::CONFIG] & reg::CONFIG_FIFO_MODE;
  for (unsigned i = 0; i < reg::kFifoAccelFrameBytes; ++i) {
    const auto word = static_cast<uint16_t>(raw[i / 2]);
    const auto byte = static_cast<uint8_t>(i % 2 == 0 ? word >> 8 : word & 0xFF);
    // The FIFO is written byte by byte: a frame can be cut at the 512-byte boundary, which is why
    // an overflowed FIFO loses frame alignment on the real chip too.
    if (fifo_size_ == fifo_.size()) {
      fifo_overflow_ = true;
      if (stop_when_full) continue;
      fifo_head_ = (fifo_head_ + 1) % fifo_.size();
      --fifo_size_;
    }
    fifo_[(fifo_head_ + fifo_size_) % fifo_.size()] = byte;
    ++fifo_size_;
  }
}

void Mpu9250Model::fifo_clear() { fifo_head_ = fifo_size_ = 0; }

void Mpu9250Model::begin_transaction() {
  const hal::Nanos now = clock_.now();
  catch_up(now);
  const double code = std::round((thermal_.at(now) - reg::kTempOffsetC) * reg::kTempLsbPerC);
  const auto word = static_cast<uint16_t>(static_cast<int16_t>(std::clamp(code, -32768.0, 32767.0)));
  regs_[reg::TEMP_OUT_H] = static_cast<uint8_t>(word >> 8);
  regs_[reg::TEMP_OUT_L] = static_cast<uint8_t>(word & 0xFF);
}

uint8_t Mpu9250Model::read_byte(uint8_t r) {
  switch (r) {
    case reg::INT_STATUS: {
      const uint8_t en = regs_[reg::INT_ENABLE];
      uint8_t v = 0;
      if (data_ready_ && (en & reg::INT_RAW_DATA_RDY)) v |= reg::INT_RAW_DATA_RDY;
      if (fifo_overflow_ && (en & reg::INT_FIFO_OVERFLOW)) v |= reg::INT_FIFO_OVERFLOW;
      data_ready_ = fifo_overflow_ = false;  // read-to-clear
      return v;
    }
    case reg::FIFO_COUNTH:
      count_latch_ = static_cast<uint16_t>(fifo_size_);
      return static_cast<uint8_t>((count_latch_ >> 8) & reg::FIFO_COUNTH_MASK);
    case reg::FIFO_COUNTL: return static_cast<uint8_t>(count_latch_ & 0xFF);
    case reg::FIFO_R_W: {
      if (fifo_size_ == 0) return 0xFF;  // reading an empty FIFO returns junk, never a sample
      const uint8_t b = fifo_[fifo_head_];
      fifo_head_ = (fifo_head_ + 1) % fifo_.size();
      --fifo_size_;
      return b;
    }
    default: return regs_[r];
  }
}

void Mpu9250Model::write_byte(uint8_t r, uint8_t v) {
  const hal::Nanos now = clock_.now();
  switch (r) {
    case reg::WHO_AM_I:
    case reg::INT_STATUS:
    case reg::FIFO_COUNTH:
    case reg::FIFO_COUNTL:
    case reg::FIFO_R_W: return;  // read-only here
    case reg::PWR_MGMT_1:
      if (v & reg::PWR_MGMT_1_H_RESET) return power_on_reset(now);
      regs_[r] = v;
      return retime(now);
    case reg::USER_CTRL:
      if (v & reg::USER_CTRL_FIFO_RST) fifo_clear();
      regs_[r] = v & static_cast<uint8_t>(~(reg::USER_CTRL_FIFO_RST | reg::USER_CTRL_SIG_COND_RST));
      return;
    case reg::SMPLRT_DIV:
    case reg::CONFIG:
    case reg::ACCEL_CONFIG:
    case reg::ACCEL_CONFIG2:
      regs_[r] = v;
      return retime(now);
    default:
      if (r >= reg::ACCEL_XOUT_H && r <= reg::ACCEL_ZOUT_L) return;
      regs_[r] = v;
  }
}

uint8_t Mpu9250Model::next_pointer(uint8_t r) const {
  return r == reg::FIFO_R_W ? r : static_cast<uint8_t>(r + 1);
}

}  // namespace tr::sim
