#pragma once
// capture.csv: every sample of every DUT, one row each. The header is a contract with line
// software:  device,segment,angle_deg,t_s,ax_mps2,ay_mps2,az_mps2
// Rows go to the OS after every stop, so a fault or Ctrl-C loses no finished stop. A process killed
// in the middle of a write (SIGKILL, power) may leave its last row cut: a last line without its
// '\n' is a cut row, and read_capture (capture_reader.hpp) ignores it. A write that fails (a full
// disk) is undone back to the last whole stop, so the file then ends on whole rows.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "config/recipe.hpp"
#include "hal/clock.hpp"
#include "sequencer/capture_reader.hpp"  // the reader and kCaptureHeader, for users of both
#include "sequencer/record.hpp"

namespace tr::sequencer {

// The hash of CaptureFileStats: FNV-1a 64, continued from `h` over n more bytes.
uint64_t fnv1a64(const char* data, size_t n, uint64_t h = 0xcbf29ce484222325ULL);

class CaptureWriter {
 public:
  // Creates `path`, which must not exist (O_EXCL: never another run's capture) and is never
  // followed if it is a symlink (O_NOFOLLOW). Throws std::runtime_error.
  explicit CaptureWriter(const std::string& path);
  ~CaptureWriter();
  CaptureWriter(const CaptureWriter&) = delete;
  CaptureWriter& operator=(const CaptureWriter&) = delete;

  // Queues one stop's rows of one DUT.
  void append(const std::string& device, config::SweepAxis segment, double angle_deg,
              const std::vector<hal::Nanos>& t, const std::vector<Eigen::Vector3d>& a);
  // Writes the queued rows to the OS, after each stop; on failure truncates the file back to the
  // last flush and throws.
  void flush();
  // Flushes, syncs to the disk and closes; throws when that fails. The stats are those of the file.
  void close();
  const CaptureFileStats& stats() const { return stats_; }

 private:
  int fd_ = -1;
  std::string path_, pending_;
  CaptureFileStats stats_;
  long long pending_rows_ = 0;
};

}  // namespace tr::sequencer
