#include "app/serials.hpp"

#include <algorithm>
#include <istream>
#include <ostream>
#include <regex>

#include "config/input_file.hpp"
#include "config/rig_config_parser.hpp"

namespace tr::app {

namespace {

struct Socket {
  std::string device, label;
  int number = 0;
};

std::string trim(std::string s) {
  const auto is_space = [](unsigned char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_space(s.back())) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && is_space(s[i])) ++i;
  return s.substr(i);
}

std::string in_quotes(const std::string& s) { return "\"" + config::elide(s) + "\""; }

std::string labels(const std::vector<Socket>& sockets) {
  std::string out;
  for (const auto& s : sockets) out += (out.empty() ? "" : ", ") + s.label;
  return out;
}

// label -> serial from --serials FILE: a header "socket,serial", then one "LABEL,SERIAL" per line.
std::vector<std::pair<std::string, std::string>> read_serials_file(const std::string& path) {
  std::string text;
  try {
    text = config::read_input_file(path, 1u << 20);
  } catch (const std::exception& e) {
    throw SerialError(std::string("--serials: ") + e.what());
  }
  std::vector<std::pair<std::string, std::string>> rows;
  std::size_t line_no = 0, pos = 0;
  bool header = false;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    const auto comma = line.find(',');
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos)
      throw SerialError(where + "expected two fields \"socket,serial\", found " + in_quotes(line));
    const std::string a = trim(line.substr(0, comma)), b = trim(line.substr(comma + 1));
    if (!header) {
      if (a != "socket" || b != "serial")
        throw SerialError(where + "expected the header \"socket,serial\", found " + in_quotes(line));
      header = true;
      continue;
    }
    rows.emplace_back(a, b);
  }
  if (!header) throw SerialError(path + ": empty; expected the header \"socket,serial\" and one row per socket");
  return rows;
}

}  // namespace

std::string serial_problem(const config::Recipe& recipe, const std::string& socket, const std::string& serial) {
  const std::string head = "socket " + socket + ": serial " + in_quotes(serial);
  if (serial.empty()) return "socket " + socket + ": empty serial";
  // The serial names the part's record file (duts/<serial>.<start>.json): a name, never a path.
  static const std::regex kFileSafe("[A-Za-z0-9_-][A-Za-z0-9._-]{0,63}");
  if (!std::regex_match(serial, kFileSafe))
    return head + " is not a serial: expected 1 to 64 of A-Z a-z 0-9 . _ - (not starting with '.')";
  if (const auto& p = recipe.dut.serial_pattern; p && !std::regex_match(serial, std::regex(*p)))
    return head + " does not match the recipe's dut.serial_pattern \"" + *p + "\" (" + recipe.source + ")";
  return "";
}

std::map<std::string, sequencer::DutIdentity> assign_serials(const config::Recipe& recipe, const config::RigConfig& rig,
                                                             const SerialSources& src, const Prompt& prompt) {
  std::vector<Socket> sockets;
  for (std::size_t i = 0; i < recipe.devices.size(); ++i) {
    const auto s = config::dut_socket(rig, recipe, i);
    sockets.push_back({recipe.devices[i].id, s.label, s.number});
  }
  std::sort(sockets.begin(), sockets.end(), [](const Socket& a, const Socket& b) { return a.number < b.number; });

  std::map<std::string, sequencer::DutIdentity> out;
  if (src.none) {
    if (!src.pairs.empty() || !src.file.empty())
      throw SerialError("--no-serials with --serial or --serials: a lab run has no serials, a production run needs them");
    for (const auto& s : sockets) out[s.device] = {"", s.label, s.number, 1};
    return out;
  }

  // Given serials by socket label: the file's rows, then the options'; a socket given twice is a
  // mix-up (which part is which?), not an override.
  std::map<std::string, std::string> given;
  auto give = [&](const std::string& label, const std::string& serial, const std::string& from) {
    if (std::none_of(sockets.begin(), sockets.end(), [&](const Socket& s) { return s.label == label; }))
      throw SerialError(from + ": no socket " + in_quotes(label) + " in use; the sockets are " + labels(sockets));
    if (!given.emplace(label, serial).second)
      throw SerialError(from + ": socket " + label + " has a serial already (" + in_quotes(given[label]) + ")");
  };
  if (!src.file.empty())
    for (const auto& [label, serial] : read_serials_file(src.file)) give(label, serial, "--serials " + src.file);
  for (const auto& p : src.pairs) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0)
      throw SerialError("--serial " + in_quotes(p) + ": expected SOCKET=SERIAL, e.g. --serial " + sockets.front().label +
                        "=SN0001");
    give(p.substr(0, eq), p.substr(eq + 1), "--serial " + in_quotes(p));
  }

  // Every given serial is checked before the operator is asked for the rest.
  for (const auto& [label, serial] : given)
    if (const std::string why = serial_problem(recipe, label, serial); !why.empty()) throw SerialError(why);

  std::map<std::string, std::string> socket_of_serial;  // duplicates within the fixture
  auto check_unique = [&](const std::string& label, const std::string& serial) -> std::string {
    if (auto it = socket_of_serial.find(serial); it != socket_of_serial.end() && it->second != label)
      return "socket " + label + ": serial " + in_quotes(serial) + " is already the serial of socket " + it->second +
             " (a duplicate in one fixture)";
    return "";
  };
  for (const auto& [label, serial] : given) {
    if (const std::string why = check_unique(label, serial); !why.empty()) throw SerialError(why);
    socket_of_serial[serial] = label;
  }

  std::vector<const Socket*> missing;
  for (const auto& s : sockets)
    if (!given.count(s.label)) missing.push_back(&s);
  if (!missing.empty() && !prompt.in) {
    std::string names;
    for (const auto* s : missing) names += (names.empty() ? "" : ", ") + s->label;
    throw SerialError("no serial for socket(s) " + names + " and no terminal to ask on: give --serial SOCKET=SN "
                      "(repeatable) or --serials FILE, or --no-serials for a lab run");
  }
  // At the terminal, one socket after the other; a misread or duplicate scan is said and asked again.
  for (const auto* s : missing) {
    while (true) {
      *prompt.out << "serial for socket " << s->label << " (" << s->device << "): " << std::flush;
      std::string line;
      if (!std::getline(*prompt.in, line))
        throw SerialError("no serial for socket " + s->label + ": input ended at the prompt");
      const std::string serial = trim(line);
      std::string why = serial_problem(recipe, s->label, serial);
      if (why.empty()) why = check_unique(s->label, serial);
      if (why.empty()) {
        given[s->label] = serial;
        socket_of_serial[serial] = s->label;
        break;
      }
      *prompt.out << why << "; scan again\n";
    }
  }
  for (const auto& s : sockets) out[s.device] = {given.at(s.label), s.label, s.number, 1};
  return out;
}

}  // namespace tr::app
