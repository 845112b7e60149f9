#pragma once
// A run's folder holds one run's outputs only. A new folder is created exclusively (mkdir fails
// when it exists, and the next suffix is tried), so two runs started in the same second never
// share one. An existing folder (--out) with an earlier run's outputs in it is refused, or with
// --overwrite those outputs are first moved aside into DIR/earlier/ (then earlier-2/, …): a
// report.json in a run's folder is always the verdict of the capture.csv beside it (README "Run
// folders").
#include <string>
#include <vector>

namespace tr::sequencer {

// What a screening run writes into its folder; analyze writes only the report.
inline const std::vector<std::string> kRunOutputs = {"report.json", "report.html", "capture.csv", "duts"};
inline const std::vector<std::string> kAnalysisOutputs = {"report.json", "report.html"};

// Creates `base`, else base-2, base-3, …: the first that did not exist (parents as needed).
// Returns the folder created; throws std::runtime_error when none can be.
std::string create_new_folder(const std::string& base);

// "" when `dir` exists, files can be created in it, and none of `outputs` is there; else what is
// wrong (checked before anything moves). With `overwrite`, outputs that are there (files,
// symlinks — moved, never followed — or folders) are first moved into a new dir/earlier/ (else
// earlier-2/, earlier-3/, … as create_new_folder); the return value then says what went wrong
// moving them, if anything.
std::string prepare_output_dir(const std::string& dir, const std::vector<std::string>& outputs, bool overwrite,
                               std::string* moved_to = nullptr);

}  // namespace tr::sequencer
