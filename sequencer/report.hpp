#pragma once
// report.json: the record written where line software looks for it, never half a file, and never
// lost — when it cannot go where it belongs it goes to a fresh temporary file instead.
#include <memory>
#include <string>

#include "sequencer/record.hpp"
#include "sequencer/sink.hpp"

namespace tr::sequencer {

// Written to a temporary file and moved into place (whole_file.hpp), so a reader never sees half a
// report; never over an existing report.json (that is another run's verdict).
void write_report(const RunRecord& r, const std::string& path);

// Writes the report; when that fails, writes it to a fallback file in the temporary folder instead,
// so the verdicts of a finished run are never lost. Returns the path written ("" if none), and
// appends what went wrong to r.error (the run becomes ERROR: its record is not where it belongs).
std::string write_report_or_say_why(RunRecord& r, const std::string& path);

// report.json at `path`, with the fallback above.
std::unique_ptr<RecordSink> report_json_sink(const std::string& path);

}  // namespace tr::sequencer
