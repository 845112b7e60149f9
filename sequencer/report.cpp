#include "sequencer/report.hpp"

#include <cstdio>
#include <stdexcept>

#include <unistd.h>

#include "sequencer/record_json.hpp"
#include "sequencer/whole_file.hpp"

namespace tr::sequencer {

void write_report(const RunRecord& r, const std::string& path) {
  write_whole_file(path, to_json(r).dump(2) + "\n", Replace::never);
}

std::string write_report_or_say_why(RunRecord& r, const std::string& path) {
  try {
    write_report(r, path);
    r.written_to = path;
    return path;
  } catch (const std::exception& e) {
    // ERROR: the record is not where line software looks for it (an abort stays an abort).
    if (r.outcome != Outcome::aborted) r.outcome = Outcome::error;
    const std::string before = r.error;
    const std::string why = (before.empty() ? "" : before + "; ") + e.what();
    char name[] = "/tmp/tumblerig-report-XXXXXX.json";
    const int fd = ::mkstemps(name, 5);  // a fresh file of our own: no symlink games in /tmp
    if (fd >= 0) {
      r.error = why + "; report written to " + name;
      const std::string text = to_json(r).dump(2) + "\n";
      const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
      ::close(fd);
      if (ok) {
        r.written_to = name;
        return name;
      }
      std::remove(name);
    }
    r.error = why + "; the report could not be written anywhere, it follows on stderr";
    std::fprintf(stderr, "%s\n", to_json(r).dump(2).c_str());  // the last place left
    r.written_to.clear();
    return "";
  }
}

std::unique_ptr<RecordSink> report_json_sink(const std::string& path) {
  return std::make_unique<FileSink>("report.json", path, [](RunRecord& r, const std::string& p) { write_report_or_say_why(r, p); });
}

}  // namespace tr::sequencer
