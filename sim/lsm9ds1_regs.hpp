#pragma once
// The simulated LSM9DS1's own register table (accelerometer/gyroscope block), typed from ST's
// LSM9DS1 datasheet DocID025715 (§6 Register mapping, §7 Accelerometer and gyroscope register
// description). The model decodes with these and never with the driver's
// sensors/lsm9ds1_registers.hpp; tests/sensors/test_register_map_lsm9ds1.cpp pins both tables to
// the datasheet.
#include <array>
#include <cstddef>
#include <cstdint>

namespace tr::sim::lsm9ds1_regs {

// Addresses.
constexpr uint8_t WHO_AM_I = 0x0F;
constexpr uint8_t CTRL_REG1_G = 0x10;
constexpr uint8_t STATUS_REG_0x17 = 0x17;  // same content as STATUS_REG at 0x27
constexpr uint8_t CTRL_REG5_XL = 0x1F;
constexpr uint8_t CTRL_REG6_XL = 0x20;
constexpr uint8_t CTRL_REG7_XL = 0x21;
constexpr uint8_t CTRL_REG8 = 0x22;
constexpr uint8_t CTRL_REG9 = 0x23;
constexpr uint8_t CTRL_REG10 = 0x24;
constexpr uint8_t STATUS_REG = 0x27;
constexpr uint8_t OUT_X_L_XL = 0x28;  // X L, X H, Y L, Y H, Z L, Z H
constexpr uint8_t OUT_Z_H_XL = 0x2D;
// Die temperature, little-endian, 16 LSB/°C, 0 at 25 °C (DocID025715 Table 5; 12-bit,
// sign-extended into the 16 bits).
constexpr uint8_t OUT_TEMP_L = 0x15;
constexpr uint8_t OUT_TEMP_H = 0x16;
constexpr double kTempLsbPerC = 16.0, kTempOffsetC = 25.0;
constexpr uint8_t FIFO_CTRL = 0x2E;
constexpr uint8_t FIFO_SRC = 0x2F;

// Reset values: 0x00 except these.
constexpr uint8_t WHO_AM_I_VALUE = 0x68;
constexpr uint8_t CTRL_REG5_XL_RESET = 0x38;
constexpr uint8_t CTRL_REG8_RESET = 0x04;

// CTRL_REG1_G
constexpr uint8_t CTRL_REG1_G_ODR_G = 0xE0;
constexpr unsigned CTRL_REG1_G_ODR_G_SHIFT = 5;
// CTRL_REG6_XL
constexpr uint8_t CTRL_REG6_XL_ODR_XL = 0xE0;
constexpr unsigned CTRL_REG6_XL_ODR_XL_SHIFT = 5;
constexpr uint8_t CTRL_REG6_XL_FS_XL = 0x18;
constexpr unsigned CTRL_REG6_XL_FS_XL_SHIFT = 3;
constexpr uint8_t CTRL_REG6_XL_BW_SCAL_ODR = 0x04;
constexpr uint8_t CTRL_REG6_XL_BW_XL = 0x03;
// CTRL_REG8
constexpr uint8_t CTRL_REG8_BOOT = 0x80;
constexpr uint8_t CTRL_REG8_IF_ADD_INC = 0x04;
constexpr uint8_t CTRL_REG8_BLE = 0x02;
constexpr uint8_t CTRL_REG8_SW_RESET = 0x01;
// CTRL_REG9
constexpr uint8_t CTRL_REG9_FIFO_EN = 0x02;
// CTRL_REG10
constexpr uint8_t CTRL_REG10_ST_XL = 0x01;
// STATUS_REG
constexpr uint8_t STATUS_XLDA = 0x01;
// FIFO_CTRL
constexpr uint8_t FIFO_CTRL_FMODE = 0xE0;
constexpr unsigned FIFO_CTRL_FMODE_SHIFT = 5;
constexpr uint8_t FIFO_CTRL_FTH = 0x1F;
constexpr uint8_t FMODE_BYPASS = 0b000;
constexpr uint8_t FMODE_FIFO = 0b001;
constexpr uint8_t FMODE_CONT_TO_FIFO = 0b011;
constexpr uint8_t FMODE_BYPASS_TO_CONT = 0b100;
constexpr uint8_t FMODE_CONTINUOUS = 0b110;
// FIFO_SRC
constexpr uint8_t FIFO_SRC_FTH = 0x80;
constexpr uint8_t FIFO_SRC_OVRN = 0x40;
constexpr uint8_t FIFO_SRC_FSS = 0x3F;

// Field encodings.
constexpr std::array<double, 4> kMgPerLsbByFs{0.061, 0.732, 0.122, 0.244};  // FS_XL 00 ±2, 01 ±16, 10 ±4, 11 ±8 g
constexpr std::array<double, 7> kOdrXlHz{0, 10, 50, 119, 238, 476, 952};    // ODR_XL 0 = power-down
constexpr std::array<double, 7> kOdrGHz{0, 14.9, 59.5, 119, 238, 476, 952};  // ODR_G 0 = power-down
constexpr std::array<double, 4> kBwXlHz{408, 211, 105, 50};                  // BW_XL, with BW_SCAL_ODR = 1
// With BW_SCAL_ODR = 0 the anti-aliasing bandwidth follows the ODR.
constexpr double auto_bandwidth_hz(double odr_hz) {
  return odr_hz >= 952 ? 408 : odr_hz >= 476 ? 211 : odr_hz >= 238 ? 105 : 50;
}
constexpr std::size_t kFifoSamples = 32;

constexpr double kStandardGravity = 9.80665;

}  // namespace tr::sim::lsm9ds1_regs
