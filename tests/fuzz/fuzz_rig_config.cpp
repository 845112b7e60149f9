// Fuzz target: a rig config file's bytes through the reader the program uses (parse_json_text +
// parse_rig_config), then the check of that rig against the default recipe. Any exception other
// than ConfigError, and any sanitizer report, is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/json_reader.hpp"
#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto j = tr::config::parse_json_text(text, "fuzz.json");
    const auto rig = tr::config::parse_rig_config(j, "fuzz.json");
    tr::config::check_rig_against_recipe(rig, tr::config::Recipe{});
  } catch (const tr::config::ConfigError&) {
  }
  return 0;
}
