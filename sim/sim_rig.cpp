#include "sim/sim_rig.hpp"

#include <stdexcept>

#include "sim/chip_models.hpp"
#include "sim/error_model.hpp"
#include "sim/sweep_geometry.hpp"

namespace tr::sim {

namespace {

void default_offsets(config::StepperAxisConfig& a, unsigned base) {
  if (!a.step.offset && !a.step.name) a.step.offset = base;
  if (!a.dir.offset && !a.dir.name) a.dir.offset = base + 1;
  if (!a.enable.offset && !a.enable.name) a.enable.offset = base + 2;
  // A simulated axis always has its home switch unless the config places none explicitly.
  if (!a.home) a.home = config::LineRef{.chip = a.step.chip, .offset = base + 3, .name = {}, .active_low = false};
  else if (!a.home->offset && !a.home->name) a.home->offset = base + 3;
}

double uniform(uint64_t seed, uint64_t k, unsigned axis) {
  // [-1, 1) from the same counter-based generator as the noise.
  const uint64_t x = splitmix64(seed ^ splitmix64(k * 0x9E3779B97F4A7C15ull + axis + 1));
  return static_cast<double>(x >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

}  // namespace

config::SimDeviceConfig typical_device(const config::DeviceSpec& spec, uint64_t seed, unsigned index) {
  config::SimDeviceConfig d;
  d.bus = spec.bus;
  d.address = spec.address;
  d.model = spec.model;
  constexpr double mg = 9.80665e-3;
  const std::array<double, 3> tol_mg = spec.model == config::ChipModel::mpu9250 ? std::array<double, 3>{60, 60, 80}
                                                                                 : std::array<double, 3>{90, 90, 90};
  const uint64_t k = 1000 + index;
  for (unsigned a = 0; a < 3; ++a) {
    d.bias_mps2[a] = 0.5 * tol_mg[a] * mg * uniform(seed, k, a);
    d.scale_factor[a] = 1.0 + 0.005 * uniform(seed, k, 3 + a);
    d.misalignment_deg[a] = 0.2 * uniform(seed, k, 6 + a);
  }
  // Cross-axis terms within ±0.25 % each, so the non-orthogonality stays within ±0.5 %.
  for (unsigned c = 0; c < 6; ++c) d.cross_axis_pct[c] = 0.25 * uniform(seed, k, 9 + c);
  // Tempcos within a third of the MPU-9250's datasheet figures (PS-MPU-9250A-01 rev 1.0 Table 2:
  // zero-g ±1.5 mg/°C, sensitivity ±0.026 %/°C; the LSM9DS1's datasheet gives neither): a typical
  // part, not a corner.
  for (unsigned a = 0; a < 3; ++a) {
    d.bias_tempco_mps2_per_c[a] = 0.5 * mg * uniform(seed, k, 15 + a);
    d.scale_tempco_per_c[a] = 0.0001 * uniform(seed, k, 18 + a);
  }
  return d;
}

SimRig::SimRig(const config::RigConfig& rig, const config::Recipe& recipe)
    : gpio_(clock_, "sim-gpio", kSimGpioLines), table_axis_(rig.table) {
  if (rig.kind != "sim") throw std::invalid_argument("SimRig needs a rig config of kind \"sim\"");
  g_ = rig.sim.gravity_mps2.value_or(recipe.gravity_mps2);
  default_offsets(table_axis_, 0);
  table_ = std::make_unique<SimStepperModel>(gpio_, SimStepperWiring::from_config(table_axis_), table_axis_, rig.sim);
  if (rig.changeover == config::Changeover::flip_axis && rig.flip) {
    flip_axis_ = *rig.flip;
    default_offsets(*flip_axis_, 4);
    config::SimWorldConfig flip_world = rig.sim;
    // The flip plate rests a little below its home flag, so homing in + finds it at once.
    flip_world.initial_angle_deg = flip_axis_->home_offset_deg - 15.0;
    flip_ = std::make_unique<SimStepperModel>(gpio_, SimStepperWiring::from_config(*flip_axis_), *flip_axis_, flip_world);
  }

  if (rig.sim.devices_from_recipe) {
    for (unsigned i = 0; i < recipe.devices.size(); ++i) devices_.push_back(typical_device(recipe.devices[i], rig.sim.seed, i));
  } else {
    devices_ = rig.sim.devices;
  }
  for (unsigned i = 0; i < devices_.size(); ++i) {
    const auto& d = devices_[i];
    auto& b = buses_[d.bus];
    if (!b) b = std::make_unique<SimI2cBus>(d.bus);
    ForceFn force = [this](hal::Nanos t) {
      // Z and Y as the flip angle they always were (bit for bit: the recorded goldens rest on it).
      if (flip_ || mount_ != config::SweepAxis::X) return specific_force(table_->angle_deg(t), fixture_flip_deg(t), g_);
      return specific_force(table_->angle_deg(t), mount_, g_);
    };
    const uint64_t seed = splitmix64(rig.sim.seed * 1000003ull + i);
    b->attach(d.address, make_chip_model(d, clock_, std::move(force), seed,
                                         DieThermal{rig.sim.ambient_c, rig.sim.die_warmup_c, rig.sim.die_warmup_tau_s}));
    // An intermittent contact NACKs on the bus, where a real adapter reports it (-EREMOTEIO/-ENXIO).
    if (d.faults.nack_rate > 0) b->set_nack_rate(d.address, d.faults.nack_rate, seed ^ 0x4AC4ull);
  }
  // Buses the recipe names but no simulated device is on: present, and every address NACKs.
  for (const auto& spec : recipe.devices) {
    auto& b = buses_[spec.bus];
    if (!b) b = std::make_unique<SimI2cBus>(spec.bus);
  }
}

SimI2cBus& SimRig::bus(const std::string& name) {
  auto it = buses_.find(name);
  if (it == buses_.end()) throw std::out_of_range("simulated rig has no I2C bus \"" + name + "\"");
  return *it->second;
}

double SimRig::fixture_flip_deg(hal::Nanos t) const {
  // The flip axis frame is the fixture orientation: 0 deg = Z sweep, 90 deg = Y sweep.
  return flip_ ? flip_->angle_deg(t) : mount_ == config::SweepAxis::Y ? 90.0 : 0.0;
}

}  // namespace tr::sim
