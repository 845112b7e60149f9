#pragma once
// ST LSM9DS1 accelerometer/gyroscope block: the registers, bits and constants the driver uses (the
// chip model has its own table, sim/lsm9ds1_regs.hpp).
// Source: datasheet DocID025715; tests/sensors/test_register_map_lsm9ds1.cpp pins every register
// and field below to it. No register numbers in .cpp files.
#include <array>
#include <cstddef>
#include <cstdint>

namespace tr::sensors::lsm9ds1 {

enum class Register : uint8_t {
  WHO_AM_I = 0x0F,
  CTRL_REG1_G = 0x10,
  OUT_TEMP_L = 0x15,  // little-endian int16 (12 bits sign-extended): T = OUT_TEMP / 16 + 25 °C (Table 5)
  STATUS_REG_MIRROR = 0x17,  // same content as STATUS_REG
  CTRL_REG5_XL = 0x1F,
  CTRL_REG6_XL = 0x20,
  CTRL_REG7_XL = 0x21,
  CTRL_REG8 = 0x22,
  CTRL_REG9 = 0x23,
  CTRL_REG10 = 0x24,  // self-test: [2] ST_G, [0] ST_XL
  STATUS_REG = 0x27,
  OUT_X_L_XL = 0x28,  // ..OUT_Z_H_XL = 0x2D, little-endian int16 x, y, z (BLE = 0)
  OUT_Z_H_XL = 0x2D,
  FIFO_CTRL = 0x2E,
  FIFO_SRC = 0x2F,
};
constexpr uint8_t addr(Register r) { return static_cast<uint8_t>(r); }

constexpr uint8_t kWhoAmI = 0x68;
// Other values a part at an LSM9DS1 address may answer with at 0x0F, for error messages.
namespace OTHER_WHO_AM_I {
constexpr uint8_t LSM9DS1_MAG = 0x3D;  // the magnetometer die: wrong address
constexpr uint8_t LSM6DS3 = 0x69;      // other ST parts, from their datasheets
constexpr uint8_t LSM6DSL = 0x6A;
constexpr uint8_t LSM6DSO = 0x6C;
}  // namespace OTHER_WHO_AM_I

namespace CTRL_REG1_G_BIT {
constexpr uint8_t ODR_G_MASK = 0xE0;  // 0 = gyro power-down: the accel runs alone at ODR_XL
}
namespace CTRL_REG5_XL_BIT {
constexpr uint8_t DEC_MASK = 0xC0;
constexpr uint8_t XYZ_EN = 0x38;  // Zen | Yen | Xen
constexpr uint8_t RESET_VALUE = 0x38;
}  // namespace CTRL_REG5_XL_BIT
namespace CTRL_REG6_XL_BIT {
constexpr uint8_t ODR_MASK = 0xE0;  // [7:5]
constexpr unsigned ODR_SHIFT = 5;
constexpr uint8_t FS_MASK = 0x18;   // [4:3]  00 = 2 g, 01 = 16 g, 10 = 4 g, 11 = 8 g (not monotonic)
constexpr unsigned FS_SHIFT = 3;
constexpr uint8_t BW_SCAL_ODR = 1u << 2;  // 1 = bandwidth from BW_XL, 0 = chosen by ODR
constexpr uint8_t BW_XL_MASK = 0x03;
}  // namespace CTRL_REG6_XL_BIT
namespace CTRL_REG8_BIT {
constexpr uint8_t BOOT = 1u << 7;        // self-clearing
constexpr uint8_t BDU = 1u << 6;
constexpr uint8_t IF_ADD_INC = 1u << 2;  // register pointer auto-increments on bursts
constexpr uint8_t BLE = 1u << 1;         // 0 = little-endian output
constexpr uint8_t SW_RESET = 1u << 0;    // self-clearing
constexpr uint8_t RESET_VALUE = IF_ADD_INC;
}  // namespace CTRL_REG8_BIT
namespace CTRL_REG9_BIT {
constexpr uint8_t FIFO_EN = 1u << 1;
constexpr uint8_t STOP_ON_FTH = 1u << 0;
}  // namespace CTRL_REG9_BIT
namespace CTRL_REG10_BIT {
constexpr uint8_t ST_XL = 1u << 0;
constexpr uint8_t ST_G = 1u << 2;
}  // namespace CTRL_REG10_BIT
namespace STATUS_BIT {
constexpr uint8_t XLDA = 1u << 0;
}
namespace FIFO_CTRL_BIT {
constexpr uint8_t FMODE_MASK = 0xE0;
constexpr unsigned FMODE_SHIFT = 5;
constexpr uint8_t FMODE_BYPASS = 0;
constexpr uint8_t FMODE_FIFO = 1;        // stop collecting when full
constexpr uint8_t FMODE_CONT_TO_FIFO = 3;
constexpr uint8_t FMODE_BYPASS_TO_CONT = 4;
constexpr uint8_t FMODE_CONTINUOUS = 6;  // overwrite the oldest sample when full
constexpr uint8_t FTH_MASK = 0x1F;
constexpr uint8_t ALL = 0xFF;
}  // namespace FIFO_CTRL_BIT
namespace FIFO_SRC_BIT {
constexpr uint8_t FTH = 1u << 7;
constexpr uint8_t OVRN = 1u << 6;
constexpr uint8_t FSS_MASK = 0x3F;  // unread samples, 0..32
}  // namespace FIFO_SRC_BIT

constexpr double kStandardGravity = 9.80665;

// Full-scale ranges: FS_XL code and sensitivity (datasheet: 0.732 mg/LSB at 16 g; the Linux table's
// 0.488 disagrees with the datasheet).
struct RangeSetting {
  double range_g;
  uint8_t fs_xl;
  double mg_per_lsb;
};
constexpr std::array<RangeSetting, 4> kRanges{{
    {2, 0b00, 0.061}, {4, 0b10, 0.122}, {8, 0b11, 0.244}, {16, 0b01, 0.732}}};

// ODR_XL codes 1..6 (0 = power-down). No 100 Hz.
constexpr std::array<double, 7> kOdrXlHz{0, 10, 50, 119, 238, 476, 952};
// With the gyro on, the accel runs at the gyro ODR (CTRL_REG1_G ODR_G codes 1..6).
constexpr std::array<double, 7> kOdrGHz{0, 14.9, 59.5, 119, 238, 476, 952};
// Anti-aliasing filter BW_XL codes (used when BW_SCAL_ODR = 1).
constexpr std::array<double, 4> kBwXlHz{408, 211, 105, 50};
// With BW_SCAL_ODR = 0 the bandwidth follows the ODR: 952 -> 408, 476 -> 211, 238 -> 105,
// lower rates -> 50 Hz.
constexpr double auto_bandwidth_hz(double odr_hz) {
  return odr_hz >= 952 ? 408 : odr_hz >= 476 ? 211 : odr_hz >= 238 ? 105 : 50;
}

// FIFO: 32 samples; with only the accelerometer on, one FIFO level is one accel sample, read through
// OUT_X_L_XL..OUT_Z_H_XL (reading OUT_Z_H_XL moves the next sample in).
constexpr std::size_t kFifoCapacitySamples = 32;
struct FifoSample {
  uint8_t x_l, x_h, y_l, y_h, z_l, z_h;
};
static_assert(sizeof(FifoSample) == 6, "LSM9DS1 accel output/FIFO sample is 6 bytes");
static_assert(addr(Register::OUT_Z_H_XL) - addr(Register::OUT_X_L_XL) + 1 == sizeof(FifoSample));

// Accelerometer self-test, as ST's own example does it (STMicroelectronics/STMems_Standard_C_drivers
// lsm9ds1_STdC/examples/lsm9ds1_self_test.c): ±2 g, ODR 50 Hz with the gyro off, wait 200 ms,
// discard the first sample, average 5 with ST_XL off, set ST_XL, wait 200 ms, discard one, average 5;
// pass if 70 mg ≤ |on − off| ≤ 1500 mg on every axis. Datasheet DocID025715 defines the output
// change as the absolute value of OUTPUT(ST on) − OUTPUT(ST off) in the same way; the limits are
// ST's example's.
constexpr double kSelfTestMinMg = 70, kSelfTestMaxMg = 1500;
constexpr uint8_t kSelfTestOdrCode = 2;  // 50 Hz
constexpr unsigned kSelfTestSamples = 5;
constexpr unsigned kSelfTestDiscard = 1;
constexpr unsigned kSelfTestSettleMs = 200;

}  // namespace tr::sensors::lsm9ds1
