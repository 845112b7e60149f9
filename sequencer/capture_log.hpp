#pragma once
// capture.csv: every sample of every DUT, one row each. The header is a contract with line
// software:  device,segment,angle_deg,t_s,ax_mps2,ay_mps2,az_mps2
// Rows are flushed after every stop, so a fault or Ctrl-C loses no finished stop. The reader is
// capture_reader.hpp.
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "config/recipe.hpp"
#include "hal/clock.hpp"
#include "sequencer/capture_reader.hpp"  // the reader, for users of both

namespace tr::sequencer {

class CaptureWriter {
 public:
  explicit CaptureWriter(const std::string& path);  // throws std::runtime_error
  ~CaptureWriter();
  CaptureWriter(const CaptureWriter&) = delete;
  CaptureWriter& operator=(const CaptureWriter&) = delete;

  void append(const std::string& device, config::SweepAxis segment, double angle_deg,
              const std::vector<hal::Nanos>& t, const std::vector<Eigen::Vector3d>& a);
  void flush();  // to the OS, after each stop

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
};

}  // namespace tr::sequencer
