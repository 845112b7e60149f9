#pragma once
// Reading a recorded capture.csv back (`tumblerig analyze`), streamed: each stop is reduced to its
// summary (mean, std, n_eff, sample interval) as soon as its last row is read, and rows beyond what
// the recipe can hold are not kept, so memory stays flat in the file's size. A capture cut by a
// crash (its last row without a line end, or garbled) loses that row only; a DUT with fewer stops
// than the recipe is then an ERROR of its own, and the whole DUTs are still judged.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "config/recipe.hpp"
#include "sequencer/analysis.hpp"

namespace tr::sequencer {

// The header line of capture.csv: a contract with line software (see capture_log.hpp).
inline constexpr const char* kCaptureHeader = "device,segment,angle_deg,t_s,ax_mps2,ay_mps2,az_mps2";

// One stop of one DUT as recorded: its summary, as summarise_stop() gives it from the samples.
struct RecordedStop {
  double angle_deg = 0;
  int samples = 0;
  double t_first_s = 0, t_last_s = 0;
  StopResult summary;
};
struct RecordedSegment {
  config::SweepAxis axis = config::SweepAxis::Z;
  std::vector<RecordedStop> stops;
};
struct RecordedDevice {
  std::string id;
  std::vector<RecordedSegment> segments;
  // Set when the DUT's rows go beyond the recipe (more segments, stops or samples than it has):
  // its later rows were not kept, and it is not judged.
  std::string error;
  double odr_hz() const;  // median sample interval of the stops, inverted
};

struct RecordedCapture {
  std::vector<RecordedDevice> devices;  // in order of first appearance
  // A last row that was cut (no line end, or not a whole row): ignored. 0 when none.
  int cut_row_line = 0;
  int64_t rows = 0;  // data rows kept and read
};

// The longest row accepted: a real row is under 100 bytes.
inline constexpr std::size_t kMaxCaptureLineBytes = 4096;

// Reads `path` against `recipe`: rows for a device not in the recipe, a malformed row (other than
// a cut last one) or a line longer than kMaxCaptureLineBytes throw std::runtime_error naming file,
// line and what was expected (one line, long content elided). The file must be a regular file.
RecordedCapture read_capture(const std::string& path, const config::Recipe& recipe);
// The same from an open stream; `path` is what messages call it (the fuzz target reads memory).
RecordedCapture read_capture(std::FILE* file, const std::string& path, const config::Recipe& recipe);

// "" when the recorded device has exactly the recipe's segments, stops and samples; else what
// differs (an incomplete or edited capture must not be judged as if it were whole).
std::string check_against_recipe(const RecordedDevice& d, const config::Recipe& r);

}  // namespace tr::sequencer
