#include "sequencer/capture_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tr::sequencer {

CaptureWriter::CaptureWriter(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot create " + path);
  std::fprintf(f_, "%s\n", kCaptureHeader);
  flush();
}

CaptureWriter::~CaptureWriter() {
  if (f_) std::fclose(f_);
}

namespace {
// std::to_chars: the CSV is the bulk of a run's output, and printf's locale-aware formatting was
// most of the simulated run's time.
char* put_fixed(char* p, char* end, double v, int precision) {
  return std::to_chars(p, end, v, std::chars_format::fixed, precision).ptr;
}
}  // namespace

void CaptureWriter::append(const std::string& device, config::SweepAxis segment, double angle_deg,
                           const std::vector<hal::Nanos>& t, const std::vector<Eigen::Vector3d>& a) {
  char prefix[96];
  char* p = prefix;
  char* const pend = prefix + sizeof prefix;
  p = std::to_chars(p, pend, angle_deg).ptr;  // shortest round trip: analyze sees the recipe's angle
  std::string head = device + ',' + config::to_char(segment) + ',' + std::string(prefix, p) + ',';
  std::string block;
  block.reserve(a.size() * (head.size() + 48));
  char row[160];
  for (size_t i = 0; i < a.size(); ++i) {
    char* q = row;
    char* const end = row + sizeof row;
    q = put_fixed(q, end, i < t.size() ? hal::to_seconds(t[i]) : 0.0, 6);
    for (int k = 0; k < 3; ++k) {
      *q++ = ',';
      q = put_fixed(q, end, a[i][k], 6);
    }
    *q++ = '\n';
    block += head;
    block.append(row, q);
  }
  if (std::fwrite(block.data(), 1, block.size(), f_) != block.size()) throw std::runtime_error("cannot write " + path_);
}

void CaptureWriter::flush() {
  if (std::fflush(f_) != 0) throw std::runtime_error("cannot write " + path_);
}

}  // namespace tr::sequencer
