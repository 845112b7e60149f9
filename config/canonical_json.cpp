#include "config/canonical_json.hpp"

#include "config/json_reader.hpp"

namespace tr::config {

std::string canonical_json_file(const std::string& path) { return load_json_file(path).dump(); }

}  // namespace tr::config
