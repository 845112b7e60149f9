#include "sequencer/capture_log.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

#include "hal/crash_point.hpp"

namespace tr::sequencer {

uint64_t fnv1a64(const char* data, size_t n, uint64_t h) {
  for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 0x100000001b3ULL;
  return h;
}

CaptureWriter::CaptureWriter(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  stats_.fnv1a64 = fnv1a64(nullptr, 0);
  pending_ = std::string(kCaptureHeader) + "\n";
  flush();
}

CaptureWriter::~CaptureWriter() {
  if (fd_ >= 0) ::close(fd_);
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
  pending_.reserve(pending_.size() + a.size() * (head.size() + 48));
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
    pending_ += head;
    pending_.append(row, q);
  }
  pending_rows_ += static_cast<long long>(a.size());
}

void CaptureWriter::flush() {
  if (pending_.empty()) return;
  if (fd_ < 0) throw std::runtime_error("cannot write " + path_ + ": closed");
  // In pieces of a few rows' worth, as stdio would: a kill between two pieces leaves a cut row
  // (the kill test's seam sits there).
  constexpr size_t kPiece = 16 * 1024;
  size_t done = 0;
  while (done < pending_.size()) {
    const size_t n = std::min(kPiece, pending_.size() - done);
    const ssize_t w = ::write(fd_, pending_.data() + done, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string why = w < 0 ? std::strerror(errno) : "no space written";
      // Undo the stop's partial rows: the file ends on the last whole stop again.
      if (::ftruncate(fd_, stats_.bytes) != 0 || ::lseek(fd_, stats_.bytes, SEEK_SET) < 0) {
        ::close(fd_);
        fd_ = -1;
      }
      pending_.clear();
      pending_rows_ = 0;
      throw std::runtime_error("cannot write " + path_ + ": " + why);
    }
    done += static_cast<size_t>(w);
    if (done < pending_.size()) hal::crash_point(hal::CrashPhase::capture_write);
  }
  stats_.bytes += static_cast<long long>(pending_.size());
  stats_.rows += pending_rows_;
  stats_.fnv1a64 = fnv1a64(pending_.data(), pending_.size(), stats_.fnv1a64);
  pending_.clear();
  pending_rows_ = 0;
}

void CaptureWriter::close() {
  if (fd_ < 0) return;
  flush();
  const bool synced = ::fsync(fd_) == 0;
  const std::string why = synced ? "" : std::strerror(errno);
  ::close(fd_);
  fd_ = -1;
  if (!synced) throw std::runtime_error("cannot sync " + path_ + ": " + why);
}

double RecordedDevice::odr_hz() const {
  std::vector<double> dts;
  for (const auto& seg : segments)
    for (const auto& st : seg.stops)
      if (st.t_s.size() > 1) dts.push_back((st.t_s.back() - st.t_s.front()) / double(st.t_s.size() - 1));
  if (dts.empty()) return 0;
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  const double dt = dts[dts.size() / 2];
  return dt > 0 ? 1.0 / dt : 0;
}

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double number(const std::string& cell, const std::string& where, const char* column) {
  try {
    size_t used = 0;
    const double v = std::stod(cell, &used);
    if (used == cell.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(where + ": column " + column + ": expected a number, found \"" + cell + "\"");
}

}  // namespace

std::string check_against_recipe(const RecordedDevice& d, const config::Recipe& r) {
  const std::string who = "device \"" + d.id + "\": ";
  if (d.segments.size() != r.segments.size())
    return who + std::to_string(d.segments.size()) + " segment(s) in the capture, the recipe has " +
           std::to_string(r.segments.size());
  for (size_t s = 0; s < r.segments.size(); ++s) {
    const auto& want = r.segments[s];
    const auto& got = d.segments[s];
    const std::string seg = std::string("segment ") + config::to_char(want.axis);
    if (got.axis != want.axis)
      return who + "segment " + std::to_string(s + 1) + " is " + config::to_char(got.axis) + " in the capture, " +
             config::to_char(want.axis) + " in the recipe";
    if (got.stops.size() != want.angles_deg.size())
      return who + seg + ": " + std::to_string(got.stops.size()) + " stop(s) in the capture, the recipe has " +
             std::to_string(want.angles_deg.size()) + " (an incomplete capture)";
    for (size_t k = 0; k < got.stops.size(); ++k) {
      if (std::abs(got.stops[k].angle_deg - want.angles_deg[k]) > 1e-6)
        return who + seg + " stop " + std::to_string(k + 1) + ": angle " + std::to_string(got.stops[k].angle_deg) +
               " in the capture, " + std::to_string(want.angles_deg[k]) + " in the recipe";
      if (static_cast<int>(got.stops[k].a_mps2.size()) != r.capture.samples)
        return who + seg + " stop " + std::to_string(k + 1) + ": " + std::to_string(got.stops[k].a_mps2.size()) +
               " samples in the capture, the recipe asks for " + std::to_string(r.capture.samples);
    }
  }
  return "";
}

std::vector<RecordedDevice> read_capture(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open capture " + path);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file (expected the header " + kCaptureHeader + ")");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kCaptureHeader)
    throw std::runtime_error(path + ":1: header must be exactly \"" + kCaptureHeader + "\", found \"" + line + "\"");
  std::vector<RecordedDevice> devices;
  for (int lineno = 2; std::getline(in, line); ++lineno) {
    // No '\n' after the last line: the writer was killed mid-row (capture_log.hpp). A cut row is
    // not data; the stop it belonged to is then short, and judged as incomplete.
    if (in.eof()) break;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(lineno);
    const auto cells = split(line);
    if (cells.size() != 7) throw std::runtime_error(where + ": expected 7 columns, found " + std::to_string(cells.size()));
    if (cells[1] != "Z" && cells[1] != "Y")
      throw std::runtime_error(where + ": column segment: expected \"Z\" or \"Y\", found \"" + cells[1] + "\"");
    const auto axis = cells[1] == "Z" ? config::SweepAxis::Z : config::SweepAxis::Y;
    const double angle = number(cells[2], where, "angle_deg");
    const double t = number(cells[3], where, "t_s");
    const Eigen::Vector3d a(number(cells[4], where, "ax_mps2"), number(cells[5], where, "ay_mps2"),
                            number(cells[6], where, "az_mps2"));
    auto dev = std::find_if(devices.begin(), devices.end(), [&](const auto& d) { return d.id == cells[0]; });
    if (dev == devices.end()) {
      devices.push_back({cells[0], {}});
      dev = devices.end() - 1;
    }
    // Rows arrive stop by stop; a new (segment, angle) pair starts a new stop.
    if (dev->segments.empty() || dev->segments.back().axis != axis) dev->segments.push_back({axis, {}});
    auto& stops = dev->segments.back().stops;
    if (stops.empty() || std::abs(stops.back().angle_deg - angle) > 1e-9) stops.push_back({angle, {}, {}});
    stops.back().t_s.push_back(t);
    stops.back().a_mps2.push_back(a);
  }
  return devices;
}

}  // namespace tr::sequencer
