#pragma once
// The schema's history: migration N takes a database from version N-1 to N. A migration is never
// edited once released (stations in the field have applied it); a change is a new one.
#include <string>
#include <vector>

#include "store/store.hpp"

namespace tr::store {

struct Migration {
  int version;
  std::string what;                     // for schema_migrations' readers and messages
  std::vector<std::string> statements;  // run in order, in the migration's transaction
};

// Every migration in order, its SQL spelled for `backend` (only the auto-increment key differs).
std::vector<Migration> migrations(Backend backend);

}  // namespace tr::store
