#pragma once
// Input files a user names on the command line (recipes, rig configs, captures) are checked before
// they are read: a regular file, of bounded size. A directory, /dev/zero or a FIFO is refused with
// a message that says what it is, instead of "not valid JSON" or memory growing without bound.
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tr::config {

// JSON configs are hand-written and small (the largest fixture is a few kB): 16 MiB is far above
// any real one and far below what would hurt a station.
inline constexpr std::uint64_t kMaxJsonFileBytes = 16u << 20;
// Containers nested deeper than this are refused while parsing, before any recursive walk or
// copy could exhaust the stack (a real recipe nests 4 deep).
inline constexpr int kMaxJsonDepth = 64;

class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Opens `path` for reading and checks that it is a regular file of at most `max_bytes` (0: no
// size limit, for streamed inputs). Throws InputFileError "PATH: <why>" otherwise. The caller owns
// the FILE*.
std::FILE* open_input_file(const std::string& path, std::uint64_t max_bytes);

// The whole content of a checked input file (at most max_bytes; a file that grows past it while
// being read is refused too).
std::string read_input_file(const std::string& path, std::uint64_t max_bytes);

// `s` cut to at most `max` bytes (on a UTF-8 boundary) with "…" and the omitted length, so a
// message stays one short line whatever the input: "abc… (9.6 MB more)". Control characters
// (CR, tabs, NUL) are shown as escapes.
std::string elide(std::string_view s, std::size_t max = 60);

}  // namespace tr::config
