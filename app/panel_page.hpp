#pragma once
// The operator panel's HTML (`tumblerig serve`): one page with inline CSS and JS, and the two
// fragments the page swaps in when a run ends (verdicts per socket, the last runs). Every piece of
// text that comes from input (serials, DUT ids, socket labels, check messages, folder names) goes
// through html::escape (html/escape.hpp: the one escaping rule of every page, report.html's too),
// on the server: the page's script only sets numbers and textContent.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tr::app {

struct PanelSocket {
  std::string label, device, model;
  int number = 0;
};

struct PanelInfo {
  std::string station, recipe_name, recipe_file, rig_file, part_number;
  std::string serial_pattern;  // the recipe's dut.serial_pattern; "" = none
  std::vector<PanelSocket> sockets;  // in socket-number order: the order a scanner fills them
};

// One finished (or refused, or aborted) run as its report.json says.
struct PanelRun {
  std::string folder;  // the run folder's name under runs/ (links are /runs/<folder>/...)
  nlohmann::json report;  // null when report.json is missing or unreadable
  bool has_report_html = false;
};

std::string panel_page(const PanelInfo& info, const std::vector<PanelRun>& last_runs, const std::string& yield_html);
// Large PASS/FAIL per socket, with each failing check and its message; "" without a run.
std::string verdicts_fragment(const PanelRun* run);
std::string runs_fragment(const std::vector<PanelRun>& runs);

}  // namespace tr::app
