#include "sequencer/run_folder.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <sys/stat.h>
#include <unistd.h>

namespace tr::sequencer {

namespace fs = std::filesystem;

std::string create_new_folder(const std::string& base) {
  std::error_code ec;
  const fs::path parent = fs::path(base).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create folder " + parent.string() + ": " + ec.message());
  for (int i = 1; i < 10000; ++i) {
    const std::string dir = i == 1 ? base : base + "-" + std::to_string(i);
    if (::mkdir(dir.c_str(), 0755) == 0) return dir;  // exclusive: EEXIST when another run has it
    if (errno != EEXIST) throw std::runtime_error("cannot create output folder " + dir + ": " + std::strerror(errno));
  }
  throw std::runtime_error("cannot create output folder " + base + ": 9999 folders of that name exist");
}

namespace {

// Moves the outputs that exist into a new dir/earlier-N/.
std::string move_aside(const std::string& dir, const std::vector<std::string>& present, std::string* moved_to) {
  std::string aside;
  try {
    aside = create_new_folder(dir + "/earlier");
  } catch (const std::exception& e) {
    return e.what();
  }
  for (const auto& name : present) {
    const std::string from = dir + "/" + name, to = aside + "/" + name;
    if (std::rename(from.c_str(), to.c_str()) != 0)  // rename moves a symlink itself, not its target
      return "cannot move " + from + " aside to " + to + ": " + std::strerror(errno);
  }
  if (moved_to) *moved_to = aside;
  return "";
}

}  // namespace

std::string prepare_output_dir(const std::string& dir, const std::vector<std::string>& outputs, bool overwrite,
                               std::string* moved_to) {
  std::string probe = dir + "/.tumblerig-write-test-XXXXXX";
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) return "cannot write into the output folder " + dir;
  ::close(fd);
  ::unlink(probe.c_str());
  std::vector<std::string> present;
  for (const auto& name : outputs) {
    struct stat st {};
    const std::string p = dir + "/" + name;
    if (::lstat(p.c_str(), &st) != 0) continue;  // lstat: a symlink is in the way as itself
    if (!overwrite) {
      if (S_ISREG(st.st_mode))
        return dir + " holds an earlier run's " + name + "; use --overwrite to move it aside, or another --out";
      if (S_ISLNK(st.st_mode)) return p + " is a symlink; it is not followed (use --overwrite to move it aside)";
      return p + " exists and is not a file; it cannot be written (use --overwrite to move it aside)";
    }
    present.push_back(name);
  }
  return present.empty() ? "" : move_aside(dir, present, moved_to);
}

}  // namespace tr::sequencer
