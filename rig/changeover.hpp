#pragma once
// Changing the fixture between sweeps (Z axis along the rotation axis, then Y, then X): either the
// operator remounts the DUTs, or a second stepper axis flips the fixture by 90 degrees. The flip
// turns the fixture about the DUTs' x axis, so it reaches the Z and Y orientations only: an X
// sweep needs the operator (load_rig_config refuses a flip rig for a recipe with one).
#include <functional>
#include <memory>
#include <string>

#include "config/recipe.hpp"
#include "rig/turntable.hpp"

namespace tr::rig {

// Someone who can do what the machine cannot. A station asks on the terminal; the simulated
// operator confirms at once. In sim the DUTs are turned by the station's wrapper around the remount
// changeover (station/build_station.cpp), not by the operator.
class Operator {
 public:
  virtual ~Operator() = default;
  // Blocks until the operator confirms `instruction` was done; throws RigFault if refused.
  virtual void confirm(const std::string& instruction) = 0;
};

class Changeover {
 public:
  virtual ~Changeover() = default;
  // Puts the fixture into the orientation for sweeps about `axis`. Idempotent.
  virtual void prepare(config::SweepAxis axis) = 0;
  virtual std::string describe() const = 0;  // "remount by operator" | "flip axis 'flip'"
};

// The exact instruction the remount changeover gives the operator for `axis`.
inline std::string remount_instruction(config::SweepAxis axis) {
  std::string s = "Remount the fixture with the DUTs' ";
  s.push_back(config::to_char(axis));
  return s + " axis along the rotation axis (table motor is off)";
}

// The motor must be disabled while a person's hands are in the fixture: the changeover
// de-energises the table before asking.
// The first prepare() always asks (the mounted orientation is not known). After the operator
// confirms, a table with a home switch is homed again: with the motor off it may have been turned.
std::unique_ptr<Changeover> make_remount_changeover(Turntable& table, Operator& op);
// flip angle 0 deg = Z sweep orientation, 90 deg = Y sweep orientation; prepare(X) throws RigFault.
// The flip axis is homed on first use if it has a home switch (else its power-up position is 0°).
std::unique_ptr<Changeover> make_flip_changeover(Turntable& flip_axis);

}  // namespace tr::rig
