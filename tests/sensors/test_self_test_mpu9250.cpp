// MPU-9250 self-test: InvenSense factory-trim ratio test, restore, error paths.
#include "self_test_fixture.hpp"

// ---------------------------------------------------------------- MPU-9250

TEST(Mpu9250SelfTest, ModelHasNonZeroSeededFactoryCodes) {
  test::ChipBench a(mpu_cfg(), 7), b(mpu_cfg(), 8);
  const auto& ca = a.model<Mpu9250Model>().self_test_codes();
  const auto& cb = b.model<Mpu9250Model>().self_test_codes();
  for (unsigned i = 0; i < 3; ++i) {
    EXPECT_GE(ca[i], 40);
    EXPECT_LE(ca[i], 90);
    EXPECT_EQ(a.model<Mpu9250Model>().peek(mreg::addr(mreg::kSelfTestAccel[i])), ca[i]);
  }
  EXPECT_NE(ca, cb);
  a.bring_up();  // H_RESET reloads the OTP codes
  for (unsigned i = 0; i < 3; ++i) EXPECT_EQ(a.model<Mpu9250Model>().peek(mreg::addr(mreg::kSelfTestAccel[i])), ca[i]);
}

TEST(Mpu9250SelfTest, HealthyModelPassesWithTheResponseInTheWindow) {
  for (uint64_t seed : {1, 7, 42, 1234}) {
    test::ChipBench rig(mpu_cfg(), seed);
    rig.bring_up();
    const auto r = rig.acc->self_test();
    const auto& m = rig.model<Mpu9250Model>();
    EXPECT_TRUE(r.supported);
    EXPECT_TRUE(r.passed) << r.detail;
    const Eigen::Vector3d expected = m.self_test_response_mps2();
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(within(r, k, false)) << k << " " << r.detail;
      // 200-sample means at 1 kHz behind the 92 Hz DLPF (lag-1 0.56, n_eff ≈ 57): σ(on − off) ≈ 6.6 mm/s²
      EXPECT_NEAR(r.response_mps2[k], expected[k], 0.025) << k;
      const double factory = mreg::self_test_otp_lsb(m.self_test_codes()[static_cast<unsigned>(k)]) /
                             mreg::kSelfTestLsbPerG * test::kG;
      EXPECT_NEAR(r.low_mps2[k], 0.5 * factory, 1e-9);
      EXPECT_NEAR(r.high_mps2[k], 1.5 * factory, 1e-9);
    }
    EXPECT_EQ(r.detail.find("FAIL"), std::string::npos) << r.detail;
    EXPECT_NE(r.detail.find("mpu9250 at i2c-1 0x68: self-test at ±2 g"), std::string::npos) << r.detail;
    EXPECT_NE(r.detail.find("x: response"), std::string::npos) << r.detail;
  }
}

TEST(Mpu9250SelfTest, PassesTiltedAndAtAnyConfiguredRange) {
  test::ChipBench rig(mpu_cfg());
  rig.force = {6.0, -3.0, 7.2};
  rig.bring_up({.range_g = 16, .rate_hz = 500, .bandwidth_hz = {}});
  const auto r = rig.acc->self_test();
  EXPECT_TRUE(r.passed) << r.detail;
  const Eigen::Vector3d expected = rig.model<Mpu9250Model>().self_test_response_mps2();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.response_mps2[k], expected[k], 0.01) << k;
}

TEST(Mpu9250SelfTest, DeadActuatorFails) {
  test::ChipBench rig(mpu_cfg());
  rig.bring_up();
  rig.model<Mpu9250Model>().set_self_test_gain(0.0);
  const auto r = rig.acc->self_test();
  EXPECT_TRUE(r.supported);
  EXPECT_FALSE(r.passed);
  for (int k = 0; k < 3; ++k) {
    EXPECT_FALSE(within(r, k, false)) << k;
    EXPECT_NEAR(r.response_mps2[k], 0, 0.01);
  }
  EXPECT_NE(r.detail.find("x: response"), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("ratio 0.00"), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find(": FAIL"), std::string::npos) << r.detail;
}

TEST(Mpu9250SelfTest, TripleResponseFails) {
  test::ChipBench rig(mpu_cfg());
  rig.bring_up();
  auto& m = rig.model<Mpu9250Model>();
  m.set_self_test_gain(3.0);
  const auto r = rig.acc->self_test();
  EXPECT_FALSE(r.passed) << r.detail;
  for (int k = 0; k < 2; ++k) {  // x and y: about 3× the factory value (z may saturate on top of 1 g)
    EXPECT_GT(r.response_mps2[k], r.high_mps2[k]) << k;
    EXPECT_NEAR(r.response_mps2[k], m.self_test_response_mps2()[k], 0.01) << k;
  }
  EXPECT_NE(r.detail.find(": FAIL"), std::string::npos) << r.detail;
}

TEST(Mpu9250SelfTest, OneAxisFailingIsNamed) {
  // Only the y axis broken: a scale factor of 0 on y (a dead axis) also removes its self-test
  // response, since the model's response goes through the scale factor.
  auto cfg = mpu_cfg();
  cfg.scale_factor = {1.0, 0.0, 1.0};
  test::ChipBench rig(cfg);
  rig.bring_up();
  const auto r = rig.acc->self_test();
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(within(r, 0, false));
  EXPECT_FALSE(within(r, 1, false));
  EXPECT_TRUE(within(r, 2, false));
  const auto y = r.detail.find("y: response");
  ASSERT_NE(y, std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("FAIL", y), std::string::npos) << r.detail;
  EXPECT_EQ(r.detail.find("FAIL"), r.detail.find("FAIL", y)) << r.detail;  // x did not fail
}

TEST(Mpu9250SelfTest, ConfigurationIsRestored) {
  test::ChipBench rig(mpu_cfg());
  const auto applied = rig.bring_up({.range_g = 4, .rate_hz = 200, .bandwidth_hz = {}});
  auto& drv = dynamic_cast<sensors::Mpu9250&>(*rig.acc);
  drv.apply_offsets_mps2({0.1, -0.2, 0.05});
  rig.force = {0.3, -0.4, 9.7};
  // The first sample after configure() can be one converted before it, at the old range (the
  // model keeps the output registers until the next conversion, as the chip does): skip it.
  rig.next_sample();
  const Eigen::Vector3d before = rig.mean_of(50);
  const auto regs = snapshot(rig.model<Mpu9250Model>(), kMpuWatched);

  const auto r = rig.acc->self_test();
  ASSERT_TRUE(r.passed) << r.detail;

  EXPECT_EQ(snapshot(rig.model<Mpu9250Model>(), kMpuWatched), regs);
  EXPECT_EQ(rig.model<Mpu9250Model>().peek(mreg::addr(mreg::Register::ACCEL_CONFIG)) &
                mreg::ACCEL_CONFIG_BIT::SELF_TEST_MASK,
            0);
  EXPECT_NO_THROW(drv.verify_configuration());
  EXPECT_EQ(rig.acc->applied().odr_hz, applied.odr_hz);
  EXPECT_DOUBLE_EQ(rig.model<Mpu9250Model>().odr_hz(), applied.odr_hz);
  EXPECT_DOUBLE_EQ(rig.model<Mpu9250Model>().mps2_per_lsb(), applied.mps2_per_lsb);
  // Data-ready and the reading are normal again: no self-test force left in the output.
  EXPECT_TRUE(rig.acc->data_ready());
  const Eigen::Vector3d first = rig.acc->read_mps2();
  const Eigen::Vector3d after = rig.mean_of(50);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(first[k], before[k], 0.1) << k;
    EXPECT_NEAR(after[k], before[k], 0.02) << k;
  }
  // Streaming still works after the test.
  rig.acc->start_stream();
  rig.clock.advance(100ms);
  std::vector<Eigen::Vector3d> out;
  const auto s = rig.acc->read_stream(out);
  EXPECT_EQ(s.samples, 20u);
  EXPECT_FALSE(s.overflowed);
  EXPECT_NEAR(out.back().z(), before.z(), 0.2);  // one sample: σ ≈ 35 mm/s²
}

TEST(Mpu9250SelfTest, UnconfiguredChipIsLeftAsReset) {
  test::ChipBench rig(mpu_cfg());
  rig.acc->probe();
  rig.acc->reset();
  const auto regs = snapshot(rig.model<Mpu9250Model>(), kMpuWatched);
  const auto r = rig.acc->self_test();
  EXPECT_TRUE(r.passed) << r.detail;
  EXPECT_EQ(snapshot(rig.model<Mpu9250Model>(), kMpuWatched), regs);
  EXPECT_THROW(rig.acc->read_mps2(), std::logic_error);  // still needs configure()
}

TEST(Mpu9250SelfTest, SleepsOnlyOnTheRigClock) {
  test::ChipBench rig(mpu_cfg());
  rig.bring_up();
  const hal::Nanos t0 = rig.clock.now();
  const auto wall0 = std::chrono::steady_clock::now();
  rig.acc->self_test();
  const double virtual_s = hal::to_seconds(rig.clock.now() - t0);
  // 3 settles of 200 ms and 2 × 201 samples at 1 kHz.
  EXPECT_GE(virtual_s, 0.6 + 0.4);
  EXPECT_LE(virtual_s, 1.1);
  EXPECT_LT(std::chrono::steady_clock::now() - wall0, 0.5s);  // no real waiting
}

TEST(Mpu9250SelfTest, RefusedWhileStreaming) {
  test::ChipBench rig(mpu_cfg());
  rig.bring_up();
  rig.acc->start_stream();
  EXPECT_THROW(rig.acc->self_test(), std::logic_error);
}

TEST(Mpu9250SelfTest, NoDataReadyIsDeviceErrorAndRestores) {
  FaultRig f(mpu_cfg());
  f.rig.bring_up();
  const auto regs = snapshot(f.rig.model<Mpu9250Model>(), kMpuWatched);
  f.fault.read_as_zero(mreg::addr(mreg::Register::INT_STATUS));
  const auto msg = message_of([&] { f.rig.acc->self_test(); });
  EXPECT_NE(msg.find("mpu9250 at i2c-1 0x68: self-test: no data-ready"), std::string::npos) << msg;
  EXPECT_THROW(f.rig.acc->self_test(), DeviceError);
  EXPECT_EQ(snapshot(f.rig.model<Mpu9250Model>(), kMpuWatched), regs);
}

TEST(Mpu9250SelfTest, NackAtEveryTransferThrowsAndRestores) {
  uint64_t total = 0;
  {
    FaultRig f(mpu_cfg(0));
    f.rig.bring_up();
    f.fault.count_from_here();
    ASSERT_TRUE(f.rig.acc->self_test().passed);
    total = f.fault.count();
  }
  RecordProperty("transfers", static_cast<int>(total));
  ASSERT_GT(total, 400u);
  for (uint64_t k = 0; k < total; ++k) {
    FaultRig f(mpu_cfg(0));
    f.rig.bring_up();
    const auto regs = snapshot(f.rig.model<Mpu9250Model>(), kMpuWatched);
    f.fault.arm(k);
    const auto msg = message_of([&] {
      try {
        f.rig.acc->self_test();
      } catch (const DeviceError&) {
        throw;
      } catch (const std::exception& e) {
        throw std::runtime_error(std::string("not a DeviceError: ") + e.what());
      }
    });
    ASSERT_EQ(f.fault.injected(), 1u) << k;
    ASSERT_NE(msg.find("mpu9250 at i2c-1 0x68: self-test: I2C i2c-1 address 0x68"), std::string::npos)
        << k << ": " << msg;
    ASSERT_EQ(snapshot(f.rig.model<Mpu9250Model>(), kMpuWatched), regs) << "transfer " << k;
  }
}

