#include "sim/lsm9ds1_model.hpp"

#include "sim/lsm9ds1_regs.hpp"

namespace tr::sim {

namespace reg = lsm9ds1_regs;

Lsm9ds1Model::Lsm9ds1Model(const hal::Clock& clock, ForceFn force, ErrorModel errors,
                           std::optional<uint8_t> who_am_i)
    : clock_(clock), force_(std::move(force)), errors_(std::move(errors)),
      who_am_i_(who_am_i.value_or(reg::WHO_AM_I_VALUE)) {
  power_on_reset(clock_.now());
}

void Lsm9ds1Model::power_on_reset(hal::Nanos now) {
  regs_.fill(0);
  regs_[reg::WHO_AM_I] = who_am_i_;
  regs_[reg::CTRL_REG5_XL] = reg::CTRL_REG5_XL_RESET;
  regs_[reg::CTRL_REG8] = reg::CTRL_REG8_RESET;
  fifo_clear();
  xlda_ = false;
  latest_ = {};
  retime(now);
}

double Lsm9ds1Model::bandwidth_hz() const {
  const uint8_t c6 = regs_[reg::CTRL_REG6_XL];
  if (c6 & reg::CTRL_REG6_XL_BW_SCAL_ODR) return reg::kBwXlHz[c6 & reg::CTRL_REG6_XL_BW_XL];
  return reg::auto_bandwidth_hz(odr_hz());
}

void Lsm9ds1Model::retime(hal::Nanos now) {
  const uint8_t c6 = regs_[reg::CTRL_REG6_XL];
  const unsigned odr_xl = (c6 & reg::CTRL_REG6_XL_ODR_XL) >> reg::CTRL_REG6_XL_ODR_XL_SHIFT;
  const unsigned odr_g = (regs_[reg::CTRL_REG1_G] & reg::CTRL_REG1_G_ODR_G) >> reg::CTRL_REG1_G_ODR_G_SHIFT;
  // With the gyro on, both run at the gyro ODR; code 7 is not a rate (treated as power-down).
  double odr = 0;
  if (odr_g != 0) odr = odr_g < reg::kOdrGHz.size() ? reg::kOdrGHz[odr_g] : 0;
  else odr = odr_xl < reg::kOdrXlHz.size() ? reg::kOdrXlHz[odr_xl] : 0;
  const bool restarted = odr != timeline_.odr_hz();
  if (restarted) {
    if (odr > 0) timeline_.start(now, odr);
    else timeline_.stop(now);
    produced_ = 0;
  }
  const uint8_t fs = (c6 & reg::CTRL_REG6_XL_FS_XL) >> reg::CTRL_REG6_XL_FS_XL_SHIFT;
  lsb_mps2_ = reg::kMgPerLsbByFs[fs] * 1e-3 * reg::kStandardGravity;
  sigma_mps2_ = errors_.noise_sigma_mps2(bandwidth_hz());
  // The accelerometer converts at the ODR behind its analogue anti-aliasing filter (BW_XL, or the
  // ODR's own bandwidth with BW_SCAL_ODR = 0): modelled as the single pole at that bandwidth
  // sampled at the ODR (internal rate = ODR, no decimation). A rate, filter or σ change restarts it.
  if (odr > 0 && (restarted || !noise_.same(odr, 1, bandwidth_hz(), sigma_mps2_)))
    noise_.start(errors_.seed(), noise_runs_++, odr, 1, bandwidth_hz(), sigma_mps2_,
                 restarted ? 0 : timeline_.count_at(now));
}

Eigen::Vector3d Lsm9ds1Model::self_test_response_mps2() const {
  return st_gain_ * 1e-3 * reg::kStandardGravity *
         Eigen::Vector3d(kTypicalSelfTestMg[0], kTypicalSelfTestMg[1], kTypicalSelfTestMg[2]);
}

Eigen::Vector3d Lsm9ds1Model::self_test_force_mps2() const {
  if (!(regs_[reg::CTRL_REG10] & reg::CTRL_REG10_ST_XL)) return Eigen::Vector3d::Zero();
  return errors_.params().scale_factor.cwiseProduct(self_test_response_mps2());
}

std::array<int16_t, 3> Lsm9ds1Model::sample(uint64_t n) const {
  const hal::Nanos t = timeline_.time_of(n);
  const Eigen::Vector3d f = force_(t);
  return quantize(errors_.apply_faults(errors_.sense(f, timeline_.global_index(n), 0.0) +
                                       errors_.thermal_mps2(f, thermal_.at(t)) + noise_.at(n) +
                                       self_test_force_mps2()),
                  lsb_mps2_);
}

uint8_t Lsm9ds1Model::fifo_mode() const {
  return (regs_[reg::FIFO_CTRL] & reg::FIFO_CTRL_FMODE) >> reg::FIFO_CTRL_FMODE_SHIFT;
}

bool Lsm9ds1Model::fifo_collecting() const {
  // Bypass-to-continuous waits for an interrupt event that the model does not have: it stays empty.
  const uint8_t m = fifo_mode();
  return (regs_[reg::CTRL_REG9] & reg::CTRL_REG9_FIFO_EN) &&
         (m == reg::FMODE_FIFO || m == reg::FMODE_CONTINUOUS ||
          m == reg::FMODE_CONT_TO_FIFO);
}

void Lsm9ds1Model::catch_up(hal::Nanos now) {
  const uint64_t latest = timeline_.count_at(now);
  if (latest <= produced_) return;
  const bool fifo = fifo_collecting();
  const bool stop_when_full = fifo_mode() == reg::FMODE_FIFO;
  uint64_t first = produced_ + 1;
  // Compute only what can still be seen: the latest sample, or the last 33 in continuous mode
  // (one more than the FIFO holds, so an overrun is still flagged).
  if (!fifo) first = latest;
  else if (!stop_when_full && latest - first + 1 > reg::kFifoSamples + 1)
    first = latest - reg::kFifoSamples;
  for (uint64_t n = first; n <= latest; ++n) {
    if (fifo && stop_when_full && fifo_count_ == fifo_.size()) {
      overrun_ = true;  // FIFO mode stops collecting when full: these samples are lost
      n = latest;
    }
    latest_ = sample(n);
    if (fifo) fifo_push(latest_);
  }
  xlda_ = true;
  produced_ = latest;
}

void Lsm9ds1Model::fifo_push(const std::array<int16_t, 3>& raw) {
  if (fifo_count_ == fifo_.size()) {
    overrun_ = true;
    if (fifo_mode() == reg::FMODE_FIFO) return;
    fifo_head_ = (fifo_head_ + 1) % fifo_.size();  // continuous: the oldest is overwritten
    --fifo_count_;
  }
  fifo_[(fifo_head_ + fifo_count_) % fifo_.size()] = raw;
  ++fifo_count_;
}

void Lsm9ds1Model::fifo_clear() {
  fifo_head_ = fifo_count_ = 0;
  overrun_ = false;
}

void Lsm9ds1Model::begin_transaction() {
  const hal::Nanos now = clock_.now();
  catch_up(now);
  const double code = std::round((thermal_.at(now) - reg::kTempOffsetC) * reg::kTempLsbPerC);
  const auto word = static_cast<uint16_t>(static_cast<int16_t>(std::clamp(code, -2048.0, 2047.0)));
  regs_[reg::OUT_TEMP_L] = static_cast<uint8_t>(word & 0xFF);
  regs_[reg::OUT_TEMP_H] = static_cast<uint8_t>(word >> 8);
}

uint8_t Lsm9ds1Model::read_byte(uint8_t r) {
  if (r >= reg::OUT_X_L_XL && r <= reg::OUT_Z_H_XL) {
    // With the FIFO running the output registers show its oldest sample; reading OUT_Z_H_XL
    // moves the next one in.
    const bool from_fifo = fifo_collecting() && fifo_count_ > 0;
    const auto& s = from_fifo ? fifo_[fifo_head_] : latest_;
    const unsigned i = r - reg::OUT_X_L_XL;
    const auto word = static_cast<uint16_t>(s[i / 2]);
    const bool big_endian = regs_[reg::CTRL_REG8] & reg::CTRL_REG8_BLE;
    const bool high = (i % 2 == 1) != big_endian;
    const auto v = static_cast<uint8_t>(high ? word >> 8 : word & 0xFF);
    xlda_ = false;
    if (from_fifo && r == reg::OUT_Z_H_XL) {
      fifo_head_ = (fifo_head_ + 1) % fifo_.size();
      --fifo_count_;
      overrun_ = false;  // OVRN: "full and at least one sample overwritten"; no longer full
    }
    return v;
  }
  switch (r) {
    case reg::STATUS_REG:
    case reg::STATUS_REG_0x17: return xlda_ ? reg::STATUS_XLDA : 0;
    case reg::FIFO_SRC: {
      const unsigned fth = regs_[reg::FIFO_CTRL] & reg::FIFO_CTRL_FTH;
      uint8_t v = static_cast<uint8_t>(fifo_count_ & reg::FIFO_SRC_FSS);
      if (overrun_) v |= reg::FIFO_SRC_OVRN;
      if (fifo_count_ >= fth) v |= reg::FIFO_SRC_FTH;
      return v;
    }
    default: return regs_[r];
  }
}

void Lsm9ds1Model::write_byte(uint8_t r, uint8_t v) {
  const hal::Nanos now = clock_.now();
  if (r >= reg::OUT_X_L_XL && r <= reg::OUT_Z_H_XL) return;
  switch (r) {
    case reg::WHO_AM_I:
    case reg::STATUS_REG:
    case reg::STATUS_REG_0x17:
    case reg::FIFO_SRC: return;  // read-only
    case reg::CTRL_REG8:
      if (v & reg::CTRL_REG8_SW_RESET) return power_on_reset(now);
      regs_[r] = v & static_cast<uint8_t>(~(reg::CTRL_REG8_SW_RESET | reg::CTRL_REG8_BOOT));
      return;
    case reg::CTRL_REG1_G:
    case reg::CTRL_REG6_XL:
      regs_[r] = v;
      return retime(now);
    case reg::FIFO_CTRL:
    case reg::CTRL_REG9:
      regs_[r] = v;
      if (!fifo_collecting()) fifo_clear();  // bypass (or FIFO off) empties the FIFO
      return;
    default: regs_[r] = v;
  }
}

uint8_t Lsm9ds1Model::next_pointer(uint8_t r) const {
  const bool inc = regs_[reg::CTRL_REG8] & reg::CTRL_REG8_IF_ADD_INC;
  return inc ? static_cast<uint8_t>(r + 1) : r;
}

}  // namespace tr::sim
