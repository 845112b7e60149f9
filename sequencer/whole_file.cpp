#include "sequencer/whole_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hal/crash_point.hpp"

namespace tr::sequencer {

namespace {

std::string sys_error(const std::string& what) { return what + ": " + std::strerror(errno); }

// Moves tmp to path unless path exists. renameat2(RENAME_NOREPLACE) where the file system has it,
// else link + unlink (also atomic: link fails with EEXIST).
bool move_without_replacing(const std::string& tmp, const std::string& path) {
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, path.c_str(), RENAME_NOREPLACE) == 0) return true;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) return false;
  if (::link(tmp.c_str(), path.c_str()) != 0) return false;
  ::unlink(tmp.c_str());
  return true;
}

void sync_folder(const std::string& dir) {
  // The move itself survives a power cut only once the folder is synced; a failure here loses
  // nothing a kill could (the file is whole either way), so it is not an error.
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_whole_file(const std::string& path, const std::string& text, Replace replace) {
  const std::filesystem::path p(path);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  std::string tmp = dir + "/." + p.filename().string() + ".XXXXXX";
  const int fd = ::mkostemp(tmp.data(), O_CLOEXEC | O_NOFOLLOW);  // O_EXCL is mkostemp's own
  if (fd < 0) throw std::runtime_error(sys_error("cannot create a temporary file for " + path));
  auto fail = [&](const std::string& why) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error(why);
  };
  constexpr size_t kPiece = 16 * 1024;
  for (size_t done = 0; done < text.size();) {
    const ssize_t w = ::write(fd, text.data() + done, std::min(kPiece, text.size() - done));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail(w < 0 ? sys_error("cannot write " + tmp) : "cannot write " + tmp + ": no space written");
    done += static_cast<size_t>(w);
    hal::crash_point(hal::CrashPhase::report);  // the kill test's seam: a half-written temporary
  }
  if (::fchmod(fd, 0644) != 0) fail(sys_error("cannot set the mode of " + tmp));  // mkostemp makes 0600
  if (::fsync(fd) != 0) fail(sys_error("cannot sync " + tmp));
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(sys_error("cannot write " + tmp));
  }
  hal::crash_point(hal::CrashPhase::report);  // whole, not yet in place
  const bool moved = replace == Replace::allowed ? std::rename(tmp.c_str(), path.c_str()) == 0
                                                 : move_without_replacing(tmp, path);
  if (!moved) {
    const std::string why = errno == EEXIST ? path + " exists (another run's output?); not replaced"
                                            : sys_error("cannot move " + tmp + " to " + path);
    ::unlink(tmp.c_str());
    throw std::runtime_error(why);
  }
  sync_folder(dir);
}

}  // namespace tr::sequencer
