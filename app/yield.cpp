// `tumblerig yield`: first-pass and last-pass yield, the failing checks' Pareto, per socket and
// per station, from the results store (quality/yield.hpp has the definitions).
#include <iostream>

#include <spdlog/spdlog.h>

#include "app/commands.hpp"
#include "app/quality_input.hpp"
#include "quality/quality_json.hpp"
#include "quality/quality_text.hpp"
#include "quality/store_query.hpp"
#include "quality/yield.hpp"
#include "sequencer/exit_codes.hpp"

namespace tr::app {

int cmd_yield(const Options& o) {
  quality::Filters f;
  if (!quality_filters(o, f)) return sequencer::kExitInvalidInput;
  int code = sequencer::kExitPass;
  const auto locator = store_locator(o);
  if (!locator) return sequencer::kExitInvalidInput;
  auto store = open_store_to_read(*locator, code);
  if (!store) return code;
  try {
    const auto rows = quality::fetch_yield_rows(store->session(), f);
    if (rows.empty()) {
      const int64_t all = quality::count_dut_tests(store->session());
      if (all == 0) {
        spdlog::error("the results store {} holds no DUT tests yet", store::redacted(store->locator()));
      } else {
        spdlog::error("none of the {} DUT tests in {} match {}", all, store::redacted(store->locator()),
                      quality::describe(f));
      }
      return sequencer::kExitInvalidInput;
    }
    const auto summary = quality::summarize_yield(rows);
    if (o.json) {
      std::cout << quality::yield_json(summary, f).dump(2) << "\n";
    } else {
      std::cout << quality::yield_text(summary, f);
    }
  } catch (const std::exception& e) {
    spdlog::error("store {}: {}", store::redacted(store->locator()), e.what());
    return sequencer::kExitError;
  }
  return sequencer::kExitPass;
}

}  // namespace tr::app
