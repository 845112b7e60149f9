#include "sim/sim_i2c_bus.hpp"

#include <stdexcept>

#include "sim/error_model.hpp"

namespace tr::sim {

void SimI2cBus::attach(uint8_t address, std::shared_ptr<SimI2cTarget> target) {
  if (address < 0x03 || address > 0x77)
    throw std::invalid_argument("simulated bus " + name_ + ": " + hal::hex8(address) +
                                " is not a usable 7-bit address (0x03..0x77)");
  if (!targets_.emplace(address, std::move(target)).second)
    throw std::invalid_argument("simulated bus " + name_ + ": two devices at address " + hal::hex8(address));
}

void SimI2cBus::set_nack_rate(uint8_t address, double rate, uint64_t seed) {
  if (!(rate >= 0 && rate <= 1)) throw std::invalid_argument("simulated bus " + name_ + ": NACK rate must be in [0, 1]");
  if (rate == 0) intermittent_.erase(address);
  else intermittent_[address] = {rate, seed, 0};
}

void SimI2cBus::transfer(uint8_t address, std::span<const uint8_t> tx, std::span<uint8_t> rx) {
  ++transfers_;
  const int reg = tx.empty() ? -1 : tx[0];
  auto it = targets_.find(address);
  if (it == targets_.end()) throw hal::I2cError(name_, address, reg, "no acknowledge (no device at this address)");
  if (auto n = nacks_.find(address); n != nacks_.end() && n->second > 0) {
    --n->second;
    throw hal::I2cError(name_, address, reg, "no acknowledge (injected fault)");
  }
  if (auto n = intermittent_.find(address); n != intermittent_.end()) {
    Intermittent& f = n->second;
    const uint64_t k = f.count++;
    const double u = static_cast<double>(splitmix64(splitmix64(f.seed) ^ k) >> 11) * (1.0 / 9007199254740992.0);
    if (u < f.rate)
      throw hal::I2cError(name_, address, reg,
                          "no acknowledge (simulated intermittent contact, transfer #" + std::to_string(k) + " to it)");
  }
  if (!tx.empty()) it->second->on_write(tx);
  if (!rx.empty()) it->second->on_read(rx);
}

}  // namespace tr::sim
