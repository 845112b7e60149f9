#pragma once
// DUT identity before anything moves (issue 11): every socket in use gets a serial, from
// --serial SOCKET=SN, --serials FILE (CSV "socket,serial"), or the operator at a terminal (a barcode
// scanner types the serial and Enter, socket after socket). Serials are checked against the
// recipe's dut.serial_pattern and against each other; lab runs say --no-serials instead.
#include <iosfwd>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/recipe.hpp"
#include "config/rig_config.hpp"
#include "sequencer/record.hpp"

namespace tr::app {

// A serial source or serial that cannot be used; the run stops before anything moves (exit 2).
class SerialError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SerialSources {
  std::vector<std::string> pairs;  // --serial SOCKET=SN, in order
  std::string file;                // --serials FILE ("" = none)
  bool none = false;               // --no-serials
};

// The operator at a terminal, for the sockets the options left without a serial.
struct Prompt {
  std::istream* in = nullptr;  // null: no terminal, a missing serial is an error
  std::ostream* out = nullptr;
};

// Per recipe device id: its socket and serial (empty with --no-serials). Throws SerialError.
std::map<std::string, sequencer::DutIdentity> assign_serials(const config::Recipe& recipe, const config::RigConfig& rig,
                                                             const SerialSources& src, const Prompt& prompt);

// "" when `serial` may be used for a part of `recipe`; else why not (names socket, serial, pattern).
std::string serial_problem(const config::Recipe& recipe, const std::string& socket, const std::string& serial);

}  // namespace tr::app
