#pragma once
// A file that is either whole or not there: report.json and the JUnit XML are written to a fresh
// temporary file beside their place (mkostemp: O_CREAT | O_EXCL, so it is never an existing file
// or a symlink's target, and two runs never share one), synced, and only then moved into place.
// A process killed before the move leaves at most a stray ".NAME.XXXXXX" beside it, never a
// half NAME.
#include <string>

namespace tr::sequencer {

enum class Replace {
  never,    // fail when `path` exists (report.json: a folder's report is its own run's only)
  allowed,  // replace what is there (a CI's JUnit file from the last build)
};

// Throws std::runtime_error saying what failed; the temporary file is then removed.
void write_whole_file(const std::string& path, const std::string& text, Replace replace);

}  // namespace tr::sequencer
