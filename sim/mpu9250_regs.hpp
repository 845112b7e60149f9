#pragma once
// The simulated MPU-9250's own register table, typed from InvenSense RM-MPU-9250A-00 rev 1.6
// (§3 Register Map, §4 Register Descriptions). The model decodes with these and never with the
// driver's sensors/mpu9250_registers.hpp, so a wrong constant on one side shows up as a driver
// that cannot talk to the model; tests/sensors/test_register_map_mpu9250.cpp pins both tables to
// the datasheet.
#include <array>
#include <cstddef>
#include <cstdint>

namespace tr::sim::mpu9250_regs {

// Addresses.
constexpr uint8_t SELF_TEST_X_ACCEL = 0x0D;
constexpr uint8_t SELF_TEST_Y_ACCEL = 0x0E;
constexpr uint8_t SELF_TEST_Z_ACCEL = 0x0F;
constexpr uint8_t SMPLRT_DIV = 0x19;
constexpr uint8_t CONFIG = 0x1A;
constexpr uint8_t GYRO_CONFIG = 0x1B;
constexpr uint8_t ACCEL_CONFIG = 0x1C;
constexpr uint8_t ACCEL_CONFIG2 = 0x1D;
constexpr uint8_t FIFO_EN = 0x23;
constexpr uint8_t INT_ENABLE = 0x38;
constexpr uint8_t INT_STATUS = 0x3A;
constexpr uint8_t ACCEL_XOUT_H = 0x3B;  // X H, X L, Y H, Y L, Z H, Z L
constexpr uint8_t ACCEL_ZOUT_L = 0x40;
// Die temperature, big-endian int16: T = TEMP_OUT / 333.87 + 21 °C (RM-MPU-9250A-00 §4.23, with
// RoomTemp_Offset 0; PS §3.4.2: 333.87 LSB/°C).
constexpr uint8_t TEMP_OUT_H = 0x41;
constexpr uint8_t TEMP_OUT_L = 0x42;
constexpr double kTempLsbPerC = 333.87, kTempOffsetC = 21.0;
constexpr uint8_t USER_CTRL = 0x6A;
constexpr uint8_t PWR_MGMT_1 = 0x6B;
constexpr uint8_t PWR_MGMT_2 = 0x6C;
constexpr uint8_t FIFO_COUNTH = 0x72;
constexpr uint8_t FIFO_COUNTL = 0x73;
constexpr uint8_t FIFO_R_W = 0x74;
constexpr uint8_t WHO_AM_I = 0x75;
constexpr uint8_t XA_OFFSET_H = 0x77;
constexpr uint8_t XA_OFFSET_L = 0x78;
constexpr uint8_t YA_OFFSET_H = 0x7A;
constexpr uint8_t YA_OFFSET_L = 0x7B;
constexpr uint8_t ZA_OFFSET_H = 0x7D;
constexpr uint8_t ZA_OFFSET_L = 0x7E;

constexpr std::array<uint8_t, 3> kSelfTestAccel{SELF_TEST_X_ACCEL, SELF_TEST_Y_ACCEL, SELF_TEST_Z_ACCEL};
constexpr std::array<uint8_t, 3> kAccelOffsetH{XA_OFFSET_H, YA_OFFSET_H, ZA_OFFSET_H};
constexpr std::array<uint8_t, 3> kAccelOffsetL{XA_OFFSET_L, YA_OFFSET_L, ZA_OFFSET_L};

// Reset values: 0x00 everywhere except these.
constexpr uint8_t PWR_MGMT_1_RESET = 0x01;
constexpr uint8_t WHO_AM_I_MPU9250 = 0x71;

// CONFIG
constexpr uint8_t CONFIG_FIFO_MODE = 0x40;  // 1: FIFO stops accepting data when full
constexpr uint8_t CONFIG_DLPF_CFG = 0x07;
// ACCEL_CONFIG
constexpr uint8_t ACCEL_CONFIG_XA_ST = 0x80;
constexpr uint8_t ACCEL_CONFIG_YA_ST = 0x40;
constexpr uint8_t ACCEL_CONFIG_ZA_ST = 0x20;
constexpr std::array<uint8_t, 3> kSelfTestBit{ACCEL_CONFIG_XA_ST, ACCEL_CONFIG_YA_ST, ACCEL_CONFIG_ZA_ST};
constexpr uint8_t ACCEL_CONFIG_FS_SEL = 0x18;
constexpr unsigned ACCEL_CONFIG_FS_SEL_SHIFT = 3;
// ACCEL_CONFIG2
constexpr uint8_t ACCEL_CONFIG2_FCHOICE_B = 0x08;
constexpr uint8_t ACCEL_CONFIG2_A_DLPFCFG = 0x07;
// FIFO_EN
constexpr uint8_t FIFO_EN_ACCEL = 0x08;
// INT_ENABLE / INT_STATUS
constexpr uint8_t INT_FIFO_OVERFLOW = 0x10;
constexpr uint8_t INT_RAW_DATA_RDY = 0x01;
// USER_CTRL
constexpr uint8_t USER_CTRL_FIFO_EN = 0x40;
constexpr uint8_t USER_CTRL_FIFO_RST = 0x04;
constexpr uint8_t USER_CTRL_SIG_COND_RST = 0x01;
// PWR_MGMT_1
constexpr uint8_t PWR_MGMT_1_H_RESET = 0x80;
constexpr uint8_t PWR_MGMT_1_SLEEP = 0x40;
// FIFO_COUNTH holds count bits [12:8] in its bits [4:0].
constexpr uint8_t FIFO_COUNTH_MASK = 0x1F;

// Field encodings.
constexpr std::array<double, 4> kLsbPerG{16384, 8192, 4096, 2048};  // by ACCEL_FS_SEL: ±2, 4, 8, 16 g
constexpr std::array<double, 8> kAccelDlpfHz{460, 184, 92, 41, 20, 10, 5, 460};  // by A_DLPFCFG
constexpr double kFchoiceBypassHz = 1130;
constexpr double kInternalRateHz = 1000;  // sample rate = 1 kHz / (1 + SMPLRT_DIV) with the DLPF on
constexpr std::size_t kFifoBytes = 512;
constexpr std::size_t kFifoAccelFrameBytes = 6;
// XA/YA/ZA_OFFSET: 15-bit two's complement in [15:1] of H<<8 | L, 0.98 mg (1/1024 g) per unit.
constexpr double kOffsetG = 1.0 / 1024.0;

constexpr double kStandardGravity = 9.80665;

// Self-test: the factory response for SELF_TEST_x code c is 2620 · 1.01^(c − 1) LSB at ±2 g
// (AN-MPU-9250A-03 as InvenSense's eMPL applies it); code 0 means none was programmed.
constexpr double kSelfTestLsbPerG = 16384;
inline double self_test_factory_lsb(uint8_t code) {
  if (code == 0) return 0;
  double v = 2620;
  for (unsigned i = 1; i < code; ++i) v *= 1.01;
  return v;
}

}  // namespace tr::sim::mpu9250_regs
