#pragma once
// A simulated I2C bus: a table of simulated chips keyed by 7-bit address. An unknown address
// NACKs (I2cError, as a real adapter's -ENXIO/-EREMOTEIO); two chips at one address is a
// configuration error at start-up. Faults can be injected for driver error-path tests.
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>

#include "hal/i2c.hpp"

namespace tr::sim {

// What a simulated chip implements: the bytes of one transaction, as the chip sees them.
class SimI2cTarget {
 public:
  virtual ~SimI2cTarget() = default;
  // Bytes written after the address (for register chips: pointer, then data bytes).
  virtual void on_write(std::span<const uint8_t> bytes) = 0;
  // Bytes read after a (repeated) start, continuing from the chip's register pointer.
  virtual void on_read(std::span<uint8_t> out) = 0;
};

class SimI2cBus final : public hal::I2cBus {
 public:
  explicit SimI2cBus(std::string name) : name_(std::move(name)) {}

  // Throws std::invalid_argument if the address is taken or not a 7-bit address.
  void attach(uint8_t address, std::shared_ptr<SimI2cTarget> target);

  void transfer(uint8_t address, std::span<const uint8_t> tx, std::span<uint8_t> rx) override;
  std::string name() const override { return name_; }

  // Fault injection: the next `count` transfers to `address` NACK.
  void inject_nacks(uint8_t address, unsigned count) { nacks_[address] += count; }
  // Fault injection, an intermittent contact: each transfer to `address` NACKs with probability
  // `rate`, decided counter-based like the noise: transfer k (counted per address from 0) NACKs when
  // the SplitMix64 uniform of (seed, k) is below `rate`. The same run repeats its NACKs exactly.
  void set_nack_rate(uint8_t address, double rate, uint64_t seed);
  uint64_t transfers() const { return transfers_; }

 private:
  std::string name_;
  std::map<uint8_t, std::shared_ptr<SimI2cTarget>> targets_;
  std::map<uint8_t, unsigned> nacks_;
  struct Intermittent {
    double rate = 0;
    uint64_t seed = 0;
    uint64_t count = 0;  // transfers to this address so far
  };
  std::map<uint8_t, Intermittent> intermittent_;
  uint64_t transfers_ = 0;
};

}  // namespace tr::sim
