#pragma once
// Progress of a long run: on a terminal one line rewritten in place (segment, stop i/N, angle,
// rig-time ETA); otherwise (CI, pipes) one plain log line per stop. The same numbers also go to a
// hook (the operator panel's live view, `tumblerig serve`), whether or not the terminal shows them.
#include <cstdio>
#include <functional>
#include <string>

namespace tr::sequencer {

// One finished stop: where the run is and how much rig time it still needs.
struct StopProgress {
  char segment = 'Z';  // the sweep's axis
  int index = 0, count = 0;  // this stop of the segment's, 1-based
  double angle_deg = 0;  // the table angle of the stop
  int done = 0, total = 0;  // stops done of all segments'
  double eta_s = 0;  // predicted rig time left
};
// Called on the sequencer's thread after each stop: it must return quickly (copy, notify).
using ProgressHook = std::function<void(const StopProgress&)>;

class Progress {
 public:
  explicit Progress(bool enabled = true, ProgressHook hook = {});
  ~Progress();
  void stop_done(char segment, int index, int count, double angle_deg, int done, int total, double eta_s);
  void finish();

 private:
  bool enabled_;
  ProgressHook hook_;
  bool tty_;
  bool open_line_ = false;
};

}  // namespace tr::sequencer
