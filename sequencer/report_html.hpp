#pragma once
// report.html: the run record as a page a person reads, beside report.json in every run folder
// (`run` and `analyze`). One self-contained file (inline CSS, no scripts, no network): the fixture
// as a grid of sockets coloured by verdict, the rig check and the motion, and per DUT its failed
// checks first, the paper's plots per sweep (|g| raw, after eq. 3 and after the full calibration,
// against g_local and the tolerance band; the per-axis stop means with the model's curve) and then
// every check. Plots are SVG (html/svg_plot.hpp) whose markers carry the record's exact values;
// every text from input is escaped (html/escape.hpp).
#include <memory>
#include <string>

#include "sequencer/record.hpp"
#include "sequencer/sink.hpp"

namespace tr::sequencer {

// The page.
std::string report_html(const RunRecord& r);

// Written whole (whole_file.hpp), never over an existing file. Throws std::runtime_error.
void write_report_html(const RunRecord& r, const std::string& path);

// report.html at `path`; a failure is listed in the record's output_errors (the verdicts are in
// report.json, which is written first).
std::unique_ptr<RecordSink> report_html_sink(const std::string& path);

}  // namespace tr::sequencer
