#pragma once
// The canonical text of a JSON input file, so its hash names its content and not its layout: two
// recipes that differ only in whitespace, key order or number spelling (1.0 vs 1.00) get one hash.
// Canonical = the document as the config reader parses it (load_json_file), re-serialised by
// nlohmann::json::dump() without indentation: no whitespace between tokens, object keys sorted by
// their UTF-8 bytes, strings in UTF-8 with only the escapes JSON requires, integers in decimal and
// other numbers in their shortest round-trip form. README "DUT identity" says how to reproduce it
// (Python: json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False)).
#include <string>

namespace tr::config {

// Throws what load_json_file throws (the recipe and rig config were read with it already).
std::string canonical_json_file(const std::string& path);

}  // namespace tr::config
