#include "config/key_reference.hpp"

#include <stdexcept>

namespace tr::config {

namespace {

// Markdown table cells: a '|' would end the cell.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string list(const std::vector<std::string>& items, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? sep : "") + items[i];
  return s;
}

std::string type_of(const Field& f) {
  switch (f.type) {
    case Type::number: return "number";
    case Type::integer: return "integer";
    case Type::unsigned_integer: return "unsigned integer";
    case Type::boolean: return "true/false";
    case Type::name: return "name";
    case Type::string: return "string";
    case Type::choice: return "choice";
    case Type::vec3: return "[x, y, z]";
    case Type::cross3: return "[[0, xy, xz], [yx, 0, yz], [zx, zy, 0]]";
    case Type::i2c_address: return "I2C address";
    case Type::byte: return "byte";
    case Type::object: return "`" + f.table->name + "`";
    case Type::array: return f.table ? "array of `" + f.table->name + "`" : "array of numbers";
    case Type::map: return "object of name → path";
  }
  return {};
}

std::string allowed(const Field& f) {
  auto range = [](const Range& r) {
    std::string s;
    if (r.min) s += (r.min_exclusive ? "> " : "≥ ") + format_number(*r.min);
    if (r.min && r.max) s += ", ";
    if (r.max) s += (r.max_exclusive ? "< " : "≤ ") + format_number(*r.max);
    return s;
  };
  switch (f.type) {
    case Type::number:
    case Type::vec3: return range(f.range);
    case Type::cross3: return "off-diagonal " + range(f.range) + ", diagonal 0";
    case Type::integer: {
      if (f.values.empty()) return range(f.range);
      std::vector<std::string> v;
      for (double x : f.values) v.push_back(format_number(x));
      return list(v, ", ");
    }
    case Type::choice: {
      std::vector<std::string> v;
      for (const auto& c : f.choices) v.push_back("`\"" + c + "\"`");
      return list(v, " or ");
    }
    case Type::name: return "1–64 of `A-Z a-z 0-9 _ . -`";
    case Type::i2c_address: return "0x03..0x77, `\"0x68\"` or `104`";
    case Type::byte: return "0..255, `\"0x71\"` or `113`";
    case Type::array: {
      std::string s = f.min_items ? "at least " + std::to_string(f.min_items) : "";
      if (f.max_items) s += (s.empty() ? "" : ", ") + std::string("at most ") + std::to_string(f.max_items);
      if (!f.table) s += (s.empty() ? "" : "; ") + range(f.range);
      return s;
    }
    case Type::string: return f.min_length ? "non-empty" : f.pattern.empty() ? "" : f.expected;
    case Type::map: return f.expected;
    default: return "";
  }
}

std::string default_of(const Table& t, const Field& f) {
  if (f.required) return "**required**";
  if (!f.default_text.empty()) return f.default_text;
  if (!t.default_of) return "";
  const nlohmann::json d = t.default_of(f);
  if (d.is_null()) return "";
  if (d.is_number()) return "`" + format_number(d.get<double>()) + "`";
  if (d.is_array()) {
    std::vector<std::string> v;
    for (const auto& e : d) v.push_back(format_number(e.get<double>()));
    return "`[" + list(v, ", ") + "]`";
  }
  return "`" + d.dump() + "`";
}

}  // namespace

std::string key_reference(const std::vector<const Table*>& tables) {
  std::string s;
  for (const Table* t : tables) {
    s += "\n#### `" + t->name + "`\n\n" + t->description + "\n\n";
    s += "| key | type | unit | allowed | default | description |\n|---|---|---|---|---|---|\n";
    for (const Field& f : t->fields) {
      std::string key = "`" + f.key + "`";
      if (!f.only_kind.empty()) key += " (" + f.only_kind + ")";
      s += "| " + key + " | " + cell(type_of(f)) + " | " + f.unit + " | " + cell(allowed(f)) + " | " +
           cell(default_of(*t, f)) + " | " + cell(f.description) + " |\n";
    }
  }
  return s + "\n";
}

std::string replace_section(const std::string& document, const std::string& name, const std::string& body) {
  const std::string begin = "<!-- keys:" + name + " begin", end = "<!-- keys:" + name + " end -->";
  const auto b = document.find(begin);
  const auto e = document.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b)
    throw std::invalid_argument("no \"" + begin + " ... -->\" / \"" + end + "\" markers");
  const auto b_end = document.find("-->", b) + 3;
  return document.substr(0, b_end) + "\n" + body + document.substr(e);
}

}  // namespace tr::config
