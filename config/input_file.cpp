#include "config/input_file.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tr::config {

namespace {

std::string kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a pipe (FIFO)";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

std::string human_bytes(std::uint64_t n) {
  char buf[32];
  if (n >= (1u << 20)) std::snprintf(buf, sizeof buf, "%.1f MiB", double(n) / double(1u << 20));
  else if (n >= 1024) std::snprintf(buf, sizeof buf, "%.1f KiB", double(n) / 1024.0);
  else std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(n));
  return buf;
}

}  // namespace

std::FILE* open_input_file(const std::string& path, std::uint64_t max_bytes) {
  // O_NONBLOCK: opening a FIFO with no writer must not hang before we can refuse it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int e = errno;
    throw InputFileError(path + ": cannot open (" + std::strerror(e) + ")");
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const std::string what = ::fstat(fd, &st) != 0 ? std::string("cannot stat") : kind_of(st.st_mode);
    ::close(fd);
    throw InputFileError(path + ": is " + what + ", expected a regular file");
  }
  if (max_bytes && static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw InputFileError(path + ": " + human_bytes(static_cast<std::uint64_t>(st.st_size)) +
                         ", larger than the limit of " + human_bytes(max_bytes) + " for this kind of file");
  }
  // Back to blocking reads for a regular file (O_NONBLOCK has no effect on them, but be plain).
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::FILE* f = ::fdopen(fd, "rb");
  if (!f) {
    ::close(fd);
    throw InputFileError(path + ": cannot open (out of memory)");
  }
  return f;
}

std::string read_input_file(const std::string& path, std::uint64_t max_bytes) {
  std::FILE* f = open_input_file(path, max_bytes);
  std::string text;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    text.append(buf, n);
    if (max_bytes && text.size() > max_bytes) {
      std::fclose(f);
      throw InputFileError(path + ": grew past the limit of " + human_bytes(max_bytes) + " while being read");
    }
  }
  const bool failed = std::ferror(f);
  std::fclose(f);
  if (failed) throw InputFileError(path + ": read error");
  return text;
}

std::string elide(std::string_view s, std::size_t max) {
  std::string out;
  std::size_t i = 0;
  for (; i < s.size() && out.size() < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\r') out += "\\r";
    else if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\x%02x", c);
      out += esc;
    } else out += static_cast<char>(c);
  }
  // Do not end inside a UTF-8 sequence: drop continuation bytes back to a lead byte.
  if (i < s.size()) {
    while (i > 0 && i < s.size() && (static_cast<unsigned char>(s[i]) & 0xC0) == 0x80) {
      --i;
      out.pop_back();
    }
    out += "… (" + human_bytes(s.size() - i) + " more)";
  }
  return out;
}

}  // namespace tr::config
