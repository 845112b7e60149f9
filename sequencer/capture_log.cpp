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

}  // namespace tr::sequencer
