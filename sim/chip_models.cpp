#include "sim/chip_models.hpp"

#include <stdexcept>
#include <string>

namespace tr::sim {

namespace {

// A device that is wired in the configuration but not on the bus: every transfer NACKs.
class AbsentChip final : public SimI2cTarget {
 public:
  AbsentChip(std::string bus, uint8_t address) : bus_(std::move(bus)), address_(address) {}
  void on_write(std::span<const uint8_t> bytes) override {
    throw hal::I2cError(bus_, address_, bytes.empty() ? -1 : bytes[0], "no acknowledge (simulated absent device)");
  }
  void on_read(std::span<uint8_t>) override {
    throw hal::I2cError(bus_, address_, -1, "no acknowledge (simulated absent device)");
  }

 private:
  std::string bus_;
  uint8_t address_;
};

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

ErrorParams error_params(const config::SimDeviceConfig& cfg) {
  ErrorParams p;
  p.bias_mps2 = vec(cfg.bias_mps2);
  p.scale_factor = vec(cfg.scale_factor);
  p.misalignment_deg = vec(cfg.misalignment_deg);
  p.cross_axis_pct = cfg.cross_axis_pct;
  p.bias_tempco_mps2_per_c = vec(cfg.bias_tempco_mps2_per_c);
  p.scale_tempco_per_c = vec(cfg.scale_tempco_per_c);
  p.noise_ug_per_rthz = cfg.noise_ug_per_rthz.value_or(cfg.model == config::ChipModel::mpu9250
                                                           ? Mpu9250Model::kDefaultNoiseUgPerRtHz
                                                           : Lsm9ds1Model::kDefaultNoiseUgPerRtHz);
  if (const auto& st = cfg.faults.stuck) {
    p.stuck_axis = st->axis;
    p.stuck_mps2 = st->value_mps2;
  }
  if (const auto& sat = cfg.faults.saturation) {
    p.saturation_axis = sat->axis;
    p.saturation_mps2 = sat->level_mps2;
  }
  return p;
}

std::shared_ptr<SimI2cTarget> make_chip_model(const config::SimDeviceConfig& cfg, const hal::Clock& clock,
                                              ForceFn force, uint64_t seed, const DieThermal& thermal) {
  if (!force) throw std::invalid_argument("make_chip_model: no force source");
  if (cfg.absent) return std::make_shared<AbsentChip>(cfg.bus, cfg.address);
  ErrorModel errors(error_params(cfg), seed);
  switch (cfg.model) {
    case config::ChipModel::mpu9250: {
      auto m = std::make_shared<Mpu9250Model>(clock, std::move(force), std::move(errors), seed, cfg.who_am_i);
      m->set_self_test_gain(cfg.faults.self_test_gain);
      m->set_thermal(thermal);
      return m;
    }
    case config::ChipModel::lsm9ds1: {
      auto m = std::make_shared<Lsm9ds1Model>(clock, std::move(force), std::move(errors), cfg.who_am_i);
      m->set_self_test_gain(cfg.faults.self_test_gain);
      m->set_thermal(thermal);
      return m;
    }
  }
  throw std::invalid_argument("make_chip_model: unknown chip model");
}

}  // namespace tr::sim
