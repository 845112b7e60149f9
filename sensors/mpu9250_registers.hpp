#pragma once
// InvenSense MPU-9250 accel/gyro die: the registers, bits and constants the driver uses (the chip
// model has its own table, sim/mpu9250_regs.hpp). Source: RM-MPU-9250A-00 rev 1.6;
// tests/sensors/test_register_map_mpu9250.cpp pins every register and field below to it.
// Register numbers live only here (no literals in .cpp files).
#include <array>
#include <cstddef>
#include <cstdint>

namespace tr::sensors::mpu9250 {

enum class Register : uint8_t {
  SELF_TEST_X_ACCEL = 0x0D,  // factory self-test codes (OTP), one byte per axis; 0 = not programmed
  SELF_TEST_Y_ACCEL = 0x0E,
  SELF_TEST_Z_ACCEL = 0x0F,
  SMPLRT_DIV = 0x19,
  CONFIG = 0x1A,
  GYRO_CONFIG = 0x1B,
  ACCEL_CONFIG = 0x1C,
  ACCEL_CONFIG2 = 0x1D,
  FIFO_EN = 0x23,
  INT_ENABLE = 0x38,
  INT_STATUS = 0x3A,
  ACCEL_XOUT_H = 0x3B,  // ..ACCEL_ZOUT_L = 0x40, big-endian int16 x, y, z
  ACCEL_ZOUT_L = 0x40,
  TEMP_OUT_H = 0x41,  // big-endian int16: T = TEMP_OUT / 333.87 + 21 °C (PS rev 1.0 §3.4.2, RM §4.23)
  USER_CTRL = 0x6A,
  PWR_MGMT_1 = 0x6B,
  PWR_MGMT_2 = 0x6C,
  FIFO_COUNTH = 0x72,  // reading H latches H and L
  FIFO_COUNTL = 0x73,
  FIFO_R_W = 0x74,     // burst reads pop successive FIFO bytes; the pointer does not advance
  WHO_AM_I = 0x75,
  XA_OFFSET_H = 0x77,  // accel offset words: stride 3, not 2 (RM; i2cdevlib PR #455)
  XA_OFFSET_L = 0x78,
  YA_OFFSET_H = 0x7A,
  YA_OFFSET_L = 0x7B,
  ZA_OFFSET_H = 0x7D,
  ZA_OFFSET_L = 0x7E,
};
constexpr uint8_t addr(Register r) { return static_cast<uint8_t>(r); }

namespace CONFIG_BIT {
constexpr uint8_t USED_MASK = 0x7F;     // bit 7 reserved
constexpr uint8_t FIFO_MODE = 1u << 6;  // 1 = stop writing when full, 0 = overwrite oldest
constexpr uint8_t DLPF_CFG_MASK = 0x07;
}  // namespace CONFIG_BIT

namespace ACCEL_CONFIG_BIT {
constexpr uint8_t USED_MASK = 0xF8;  // [2:0] reserved
constexpr uint8_t SELF_TEST_MASK = 0xE0;  // XA_ST | YA_ST | ZA_ST
constexpr uint8_t XA_ST = 1u << 7;
constexpr uint8_t YA_ST = 1u << 6;
constexpr uint8_t ZA_ST = 1u << 5;
constexpr uint8_t FS_SEL_MASK = 0x18;  // [4:3]
constexpr unsigned FS_SEL_SHIFT = 3;
}  // namespace ACCEL_CONFIG_BIT

namespace ACCEL_CONFIG2_BIT {
constexpr uint8_t USED_MASK = 0x0F;
constexpr uint8_t FCHOICE_B = 1u << 3;  // 1 = bypass the DLPF (1.13 kHz BW, 4 kHz rate)
constexpr uint8_t A_DLPFCFG_MASK = 0x07;
}  // namespace ACCEL_CONFIG2_BIT

namespace FIFO_EN_BIT {
constexpr uint8_t ACCEL = 1u << 3;  // 6 bytes per sample: XH XL YH YL ZH ZL
constexpr uint8_t ALL = 0xFF;       // TEMP, GYRO x/y/z, ACCEL, SLV2..0
}
namespace PWR_MGMT_2_BIT {
constexpr uint8_t DISABLE_ALL_AXES = 0x3F;  // DIS_XA..DIS_ZG
}

namespace INT_BIT {  // INT_ENABLE and INT_STATUS share the layout
constexpr uint8_t FIFO_OVERFLOW = 1u << 4;
constexpr uint8_t RAW_DATA_RDY = 1u << 0;
}  // namespace INT_BIT

namespace USER_CTRL_BIT {
constexpr uint8_t FIFO_EN = 1u << 6;
constexpr uint8_t FIFO_RST = 1u << 2;      // self-clearing
constexpr uint8_t SIG_COND_RST = 1u << 0;  // self-clearing
}  // namespace USER_CTRL_BIT

namespace PWR_MGMT_1_BIT {
constexpr uint8_t H_RESET = 1u << 7;  // self-clearing
constexpr uint8_t SLEEP = 1u << 6;
constexpr uint8_t CLKSEL_MASK = 0x07;
constexpr uint8_t CLKSEL_PLL = 0x01;
constexpr uint8_t ALL = 0xFF;
constexpr uint8_t RESET_VALUE = 0x01;  // RM: 0x01 (OTP-dependent)
}  // namespace PWR_MGMT_1_BIT

// WHO_AM_I values at register 0x75 (as Linux's inv_mpu_iio.h lists them).
namespace WHO_AM_I_VALUE {
constexpr uint8_t MPU9250 = 0x71;
constexpr uint8_t MPU9255 = 0x73;  // same accel/gyro register map: accepted (see Mpu9250::probe)
constexpr uint8_t MPU6500 = 0x70;
constexpr uint8_t MPU6050 = 0x68;
}  // namespace WHO_AM_I_VALUE

constexpr double kStandardGravity = 9.80665;  // m/s² per g, for LSB conversion

// Full-scale ranges: FS_SEL code and sensitivity.
struct RangeSetting {
  double range_g;
  uint8_t fs_sel;
  double lsb_per_g;
};
constexpr std::array<RangeSetting, 4> kRanges{{
    {2, 0, 16384}, {4, 1, 8192}, {8, 2, 4096}, {16, 3, 2048}}};

// Accel DLPF at the 1 kHz internal rate: A_DLPFCFG code -> -3 dB bandwidth (RM values; the Product
// Spec lists 218/218/99/45/21/10/5/420). Code 7 repeats 460 Hz.
constexpr std::array<double, 8> kAccelDlpfBandwidthHz{460, 184, 92, 41, 20, 10, 5, 460};
constexpr double kFchoiceBypassBandwidthHz = 1130;
constexpr double kInternalRateHz = 1000;  // with DLPF on; rate = 1 kHz / (1 + SMPLRT_DIV)

// FIFO: 512 bytes, accel-only frames of 6 bytes (big-endian, as the output registers).
constexpr std::size_t kFifoSizeBytes = 512;
struct FifoFrame {
  uint8_t x_h, x_l, y_h, y_l, z_h, z_l;
};
static_assert(sizeof(FifoFrame) == 6, "MPU-9250 accel FIFO frame is 6 bytes");
constexpr std::size_t kFifoFrameBytes = sizeof(FifoFrame);
constexpr std::size_t kFifoCapacityFrames = kFifoSizeBytes / kFifoFrameBytes;  // 85 (510 bytes)
// Bursts of whole frames no longer than 32 bytes, so an SMBus I2C-block-only adapter works.
constexpr std::size_t kFifoBurstFrames = 32 / kFifoFrameBytes;  // 5 frames = 30 bytes
static_assert(kFifoBurstFrames * kFifoFrameBytes <= 32);
constexpr uint16_t kFifoCountMask = 0x1FFF;  // 13-bit count

// Accel offset registers: 15-bit two's complement in bits [15:1] of the big-endian word, 0.98 mg
// (1/1024 g) per unit at any FS_SEL; bit 0 is reserved (temperature compensation): preserve it.
constexpr std::array<Register, 3> kAccelOffsetH{Register::XA_OFFSET_H, Register::YA_OFFSET_H,
                                                Register::ZA_OFFSET_H};
constexpr std::array<Register, 3> kAccelOffsetL{Register::XA_OFFSET_L, Register::YA_OFFSET_L,
                                                Register::ZA_OFFSET_L};
static_assert(addr(Register::YA_OFFSET_H) - addr(Register::XA_OFFSET_H) == 3 &&
                  addr(Register::ZA_OFFSET_H) - addr(Register::YA_OFFSET_H) == 3,
              "offset words have a stride of 3");
constexpr double kOffsetLsbG = 1.0 / 1024.0;
constexpr double kOffsetLsbMps2 = kOffsetLsbG * kStandardGravity;
constexpr int kOffsetFieldMin = -16384, kOffsetFieldMax = 16383;

// Accelerometer self-test. The procedure is InvenSense's AN-MPU-9250A-03 "MPU-9250 Accelerometer,
// Gyroscope and Compass Self-Test Implementation" rev 1.0 (the Product Spec PS-MPU-9250A-01 §4.12
// defers the limits to it). The numbers below are as InvenSense's eMPL driver implements it
// (SparkFun_MPU-9250-DMP_Arduino_Library src/util/inv_mpu.c: the MPU6500 `test` struct,
// mpu_6500_st_tb, get_st_6500_biases, accel_6500_self_test), and as kriswiner/MPU9250
// MPU9250BasicAHRS.ino (MPU9250SelfTest) does it:
//   * test settings: ±2 g, 1 kHz (SMPLRT_DIV 0), DLPF 92 Hz (CONFIG and ACCEL_CONFIG2 code 2),
//     200 ms to settle after each change, 200 samples averaged with self-test off and on;
//   * self-test response STR = mean(on) − mean(off) per axis, in LSB at ±2 g;
//   * factory value ST_OTP = 2620 / 2^FS · 1.01^(code − 1) LSB (FS = 0 here), code = SELF_TEST_x;
//   * criterion A (code ≠ 0): pass if 0.5 ≤ STR / ST_OTP ≤ 1.5 (eMPL: |STR/ST_OTP − 1| ≤ 0.5);
//   * criterion B (code = 0, no factory value): pass if 225 mg ≤ STR ≤ 675 mg.
// eMPL also has a criterion C (|zero-g offset| ≤ 500 mg with z vertical); it depends on the
// orientation and is a bias check, which the screening measures properly, so it is not applied.
constexpr std::array<Register, 3> kSelfTestAccel{Register::SELF_TEST_X_ACCEL, Register::SELF_TEST_Y_ACCEL,
                                                 Register::SELF_TEST_Z_ACCEL};
constexpr std::array<uint8_t, 3> kSelfTestAxisBit{ACCEL_CONFIG_BIT::XA_ST, ACCEL_CONFIG_BIT::YA_ST,
                                                  ACCEL_CONFIG_BIT::ZA_ST};
constexpr double kSelfTestOtpBaseLsb = 2620;  // at ±2 g (FS_SEL 0)
constexpr double kSelfTestOtpStep = 1.01;
constexpr double kSelfTestRatioMin = 0.5, kSelfTestRatioMax = 1.5;      // criterion A
constexpr double kSelfTestAbsMinG = 0.225, kSelfTestAbsMaxG = 0.675;    // criterion B
constexpr double kSelfTestLsbPerG = 16384;                              // the test runs at ±2 g
constexpr uint8_t kSelfTestDlpfCode = 2;                                // 92 Hz, 1 kHz rate
constexpr unsigned kSelfTestSamples = 200;
constexpr unsigned kSelfTestSettleMs = 200;
// Expected response for a factory code, in LSB at ±2 g (code 0 has none: returns 0).
inline double self_test_otp_lsb(uint8_t code) {
  if (code == 0) return 0;
  double v = kSelfTestOtpBaseLsb;
  for (unsigned i = 1; i < code; ++i) v *= kSelfTestOtpStep;
  return v;
}

}  // namespace tr::sensors::mpu9250
