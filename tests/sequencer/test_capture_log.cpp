#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sequencer/capture_log.hpp"

using namespace tr;
using namespace tr::sequencer;
namespace fs = std::filesystem;

namespace {
fs::path temp_file(const std::string& name) {
  auto d = fs::temp_directory_path() / ("tumblerig-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  fs::remove(d / name);  // the writer creates its file exclusively
  return d / name;
}
std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), {}};
}
}  // namespace

TEST(CaptureLog, WritesTheContractHeaderAndReadsBackStopsInOrder) {
  const auto p = temp_file("cap.csv");
  {
    CaptureWriter w(p.string());
    using std::chrono::milliseconds;
    w.append("dut1", config::SweepAxis::Z, 0, {milliseconds(10), milliseconds(20)}, {{9.8, 0.1, 0.2}, {9.7, 0.1, 0.2}});
    w.append("dut2", config::SweepAxis::Z, 0, {milliseconds(12)}, {{9.9, 0, 0}});
    w.append("dut1", config::SweepAxis::Z, 15, {milliseconds(1000), milliseconds(1010)}, {{1, 2, 3}, {1, 2, 3}});
    w.append("dut1", config::SweepAxis::Y, 0, {milliseconds(5000)}, {{4, 5, 6}});
    w.flush();
  }
  const auto text = slurp(p);
  EXPECT_EQ(text.substr(0, text.find('\n')), "device,segment,angle_deg,t_s,ax_mps2,ay_mps2,az_mps2");
  EXPECT_NE(text.find("dut1,Z,0,0.010000,9.800000,0.100000,0.200000\n"), std::string::npos);
  config::Recipe r;
  r.capture.samples = 2;
  r.devices = {{"dut1", config::ChipModel::mpu9250, "i2c-1", 0x68}, {"dut2", config::ChipModel::mpu9250, "i2c-1", 0x69}};
  r.segments = {{config::SweepAxis::Z, {0, 15}}, {config::SweepAxis::Y, {0}}};
  const auto devs = read_capture(p.string(), r).devices;
  ASSERT_EQ(devs.size(), 2u);
  EXPECT_EQ(devs[0].id, "dut1");
  ASSERT_EQ(devs[0].segments.size(), 2u);
  EXPECT_EQ(devs[0].segments[0].stops.size(), 2u);
  EXPECT_DOUBLE_EQ(devs[0].segments[0].stops[1].angle_deg, 15);
  EXPECT_EQ(devs[0].segments[0].stops[0].samples, 2);
  EXPECT_DOUBLE_EQ(devs[0].segments[0].stops[0].summary.mean_mps2.x(), 9.75);
  EXPECT_EQ(devs[0].segments[1].axis, config::SweepAxis::Y);
  EXPECT_NEAR(devs[0].odr_hz(), 100.0, 1e-6);
}

TEST(CaptureLog, MalformedFilesAreRejectedWithLineAndColumn) {
  const auto p = temp_file("bad.csv");
  config::Recipe r;
  r.capture.samples = 2;
  r.devices = {{"dut1", config::ChipModel::mpu9250, "i2c-1", 0x68}};
  r.segments = {{config::SweepAxis::Z, {0, 15}}};
  {
    std::ofstream f(p);
    f << "device,segment,angle_deg,t_s,ax_mps2,ay_mps2,az_mps2\n"
      << "dut1,Z,0,0.1,9.8,0,0\n"
      << "dut1,Z,0,0.2,nine,0,0\n"
      << "dut1,Z,15,0.3,9.8,0,0\n";
  }
  try {
    read_capture(p.string(), r);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":3: column ax_mps2: expected a number, found \"nine\""), std::string::npos)
        << e.what();
  }
  {
    std::ofstream f(p);
    f << "device,segment,angle,t,ax,ay,az\n";
  }
  EXPECT_THROW(read_capture(p.string(), r), std::runtime_error);
  {
    std::ofstream f(p);
    f << "device,segment,angle_deg,t_s,ax_mps2,ay_mps2,az_mps2\ndut1,W,0,0,0,0,0\ndut1,Z,0,0,0,0,0\n";
  }
  try {
    read_capture(p.string(), r);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":2: column segment: expected \"Z\", \"Y\" or \"X\", found \"W\""),
              std::string::npos)
        << e.what();
  }
  {  // the third sweep's label is a segment like the others
    std::ofstream f(p);
    f << "device,segment,angle_deg,t_s,ax_mps2,ay_mps2,az_mps2\ndut1,X,0,0,0,0,0\n";
  }
  config::Recipe rx = r;
  rx.segments = {{config::SweepAxis::X, {0}}};
  EXPECT_EQ(read_capture(p.string(), rx).devices[0].segments[0].axis, config::SweepAxis::X);
  EXPECT_THROW(read_capture("/nonexistent/capture.csv", r), std::runtime_error);
}

TEST(CaptureLog, CheckAgainstRecipeNamesWhatDiffers) {
  config::Recipe r;
  r.capture.samples = 2;
  r.segments = {{config::SweepAxis::Z, {0, 90}}};
  RecordedDevice d{"dut1", {{config::SweepAxis::Z, {{0, 2, 0, 0.01, {}}, {90, 2, 1, 1.01, {}}}}}, ""};
  EXPECT_EQ(check_against_recipe(d, r), "");
  auto wrong_angle = d;
  wrong_angle.segments[0].stops[1].angle_deg = 91;
  EXPECT_NE(check_against_recipe(wrong_angle, r).find("stop 2: angle 91"), std::string::npos);
  auto short_stop = d;
  short_stop.segments[0].stops[0].samples = 1;
  EXPECT_EQ(check_against_recipe(short_stop, r),
            "device \"dut1\": segment Z stop 1: 1 samples in the capture, the recipe asks for 2");
  auto wrong_axis = d;
  wrong_axis.segments[0].axis = config::SweepAxis::Y;
  EXPECT_NE(check_against_recipe(wrong_axis, r).find("segment 1 is Y in the capture, Z in the recipe"), std::string::npos);
  auto missing = d;
  missing.segments[0].stops.pop_back();
  EXPECT_NE(check_against_recipe(missing, r).find("1 stop(s) in the capture, the recipe has 2 (an incomplete capture)"),
            std::string::npos);
}

// The writer's count of what it wrote is the file: report.json carries it (README "Run folders").
TEST(CaptureLog, TheWritersStatsAreThoseOfTheFile) {
  const auto p = temp_file("stats.csv");
  CaptureWriter w(p.string());
  using std::chrono::milliseconds;
  w.append("dut1", config::SweepAxis::Z, 0, {milliseconds(10), milliseconds(20)}, {{9.8, 0.1, 0.2}, {9.7, 0.1, 0.2}});
  w.flush();
  w.append("dut1", config::SweepAxis::Z, 15, {milliseconds(30)}, {{1, 2, 3}});
  w.close();
  const auto text = slurp(p);
  EXPECT_EQ(w.stats().rows, 3);
  EXPECT_EQ(w.stats().bytes, static_cast<long long>(text.size()));
  EXPECT_EQ(w.stats().fnv1a64, fnv1a64(text.data(), text.size()));
  EXPECT_NE(w.stats().fnv1a64, fnv1a64(text.data(), text.size() - 1));
}

// A last line without its '\n' is a row cut by a kill mid-write: not data, not an error.
TEST(CaptureLog, ACutLastRowIsIgnored) {
  const auto p = temp_file("cut.csv");
  {
    std::ofstream f(p);
    f << "device,segment,angle_deg,t_s,ax_mps2,ay_mps2,az_mps2\n"
      << "dut1,Z,0,0.1,9.8,0,0\n"
      << "dut1,Z,0,0.2,9.8,0,0\n"
      << "dut1,Z,0,0.3,9.";
  }
  config::Recipe r;
  r.capture.samples = 3;
  r.devices = {{"dut1", config::ChipModel::mpu9250, "i2c-1", 0x68}};
  r.segments = {{config::SweepAxis::Z, {0}}};
  const auto cap = read_capture(p.string(), r);
  EXPECT_EQ(cap.cut_row_line, 4);
  const auto& devs = cap.devices;
  ASSERT_EQ(devs.size(), 1u);
  ASSERT_EQ(devs[0].segments.size(), 1u);
  EXPECT_EQ(devs[0].segments[0].stops[0].samples, 2);
  EXPECT_NE(check_against_recipe(devs[0], r).find("2 samples in the capture, the recipe asks for 3"), std::string::npos);
}
