#pragma once
// This shift's yield on the operator panel: the results store's DUT tests of this station since
// midnight UTC, computed by the same code as `tumblerig yield --station S --since TODAY`
// (quality/yield.hpp), as an HTML fragment the page shows under the last runs.
#include <string>

namespace tr::app {

// `locator` is the store the panel's runs write to (--db, else the rig config's store.db). A store
// that does not exist yet, or cannot be reached, is said in the fragment; it never stops the panel.
std::string shift_yield_fragment(const std::string& locator, const std::string& station);

}  // namespace tr::app
