// Fuzz target: capture.csv bytes through `analyze`'s path: the streamed reader against a small
// two-DUT recipe, then the analysis and judging of whatever it kept (arbitrary finite numbers:
// 1e308, -0, denormals). A malformed capture may throw std::runtime_error from the reader; the
// analysis must never throw, and any sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "config/json_reader.hpp"
#include "config/recipe_parser.hpp"
#include "sequencer/capture_reader.hpp"
#include "sequencer/recorded_analysis.hpp"

namespace {

// Small enough that a fuzzer can write a whole DUT (2 × 4 stops × 3 samples) and reach the
// analysis, with both chip models.
const tr::config::Recipe& recipe() {
  static const tr::config::Recipe r = tr::config::parse_recipe(tr::config::parse_json_text(R"({
    "name": "fuzz",
    "devices": [{"id": "a", "model": "mpu9250", "bus": "i2c-1", "address": "0x68"},
                {"id": "b", "model": "lsm9ds1", "bus": "i2c-1", "address": "0x6a"}],
    "gravity_mps2": 9.81,
    "segments": [{"axis": "Z", "angles_deg": [0, 90, 180, 270]}, {"axis": "Y", "angles_deg": [0, 90, 180, 270]}],
    "capture": {"samples": 3, "rate_hz": 100},
    "limits": {"g_norm_std_max_mps2": 0.9, "g_norm_corrected_std_max_mps2": 0.4}
  })", "fuzz-recipe"), "fuzz-recipe");
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // fmemopen cannot open an empty buffer on every libc: give it one byte it will not read.
  static char empty = 0;
  std::FILE* f = size ? fmemopen(const_cast<uint8_t*>(data), size, "rb") : fmemopen(&empty, 1, "rb");
  if (!f) std::abort();
  if (!size) std::fgetc(f);
  tr::sequencer::RecordedCapture cap;
  bool read = false;
  try {
    cap = tr::sequencer::read_capture(f, "fuzz.csv", recipe());
    read = true;
  } catch (const std::runtime_error&) {
  }
  std::fclose(f);
  if (read) (void)tr::sequencer::analyse_recorded(recipe(), cap.devices, "fuzz.csv");
  return 0;
}
