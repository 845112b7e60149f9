#pragma once
// What the commands that read the results store (`yield`, `spc`) start from: the store, opened
// without creating one, and the command line's filters.
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "quality/filters.hpp"
#include "store/store.hpp"

namespace tr::app {

// The store at `locator`, or null after printing one line to stderr and setting `exit_code`:
// a SQLite file that does not exist is invalid input (2) rather than a new empty store created
// by a read; a database that cannot be reached is an error (3).
std::unique_ptr<store::Store> open_store_to_read(const std::string& locator, int& exit_code);

// --since, --station, --model, --lot; false after printing why --since is not a time (exit 2).
bool quality_filters(const Options& o, quality::Filters& f);

}  // namespace tr::app
