#include "rig/changeover.hpp"

#include <optional>

#include "rig/stepper_axis.hpp"

namespace tr::rig {
namespace {

class RemountChangeover final : public Changeover {
 public:
  RemountChangeover(Turntable& table, Operator& op) : table_(table), op_(op) {}

  void prepare(config::SweepAxis axis) override {
    if (mounted_ == axis) return;
    table_.disable();  // hands in the fixture: the motor is de-energised first
    op_.confirm(remount_instruction(axis));
    mounted_ = axis;
    if (table_.axis().has_home()) table_.home();  // the unpowered table may have been turned
  }
  std::string describe() const override { return "remount by operator"; }

 private:
  Turntable& table_;
  Operator& op_;
  std::optional<config::SweepAxis> mounted_;
};

class FlipChangeover final : public Changeover {
 public:
  explicit FlipChangeover(Turntable& flip) : flip_(flip) {}

  void prepare(config::SweepAxis axis) override {
    // Turning about x never brings x onto the rotation axis (load_rig_config refuses this pairing;
    // here for a caller that built the station by hand).
    if (axis == config::SweepAxis::X)
      throw RigFault("the flip axis turns the fixture about the DUTs' x axis and cannot reach the X sweep "
                     "orientation; use the operator's remount (changeover \"remount\")");
    StepperAxis& a = flip_.axis();
    if (a.has_home() && !a.homed()) flip_.home();
    flip_.move_to(axis == config::SweepAxis::Y ? 90.0 : 0.0);  // no motion when already there
  }
  std::string describe() const override { return "flip axis '" + flip_.axis().name() + "'"; }

 private:
  Turntable& flip_;
};

}  // namespace

std::unique_ptr<Changeover> make_remount_changeover(Turntable& table, Operator& op) {
  return std::make_unique<RemountChangeover>(table, op);
}

std::unique_ptr<Changeover> make_flip_changeover(Turntable& flip_axis) {
  return std::make_unique<FlipChangeover>(flip_axis);
}

}  // namespace tr::rig
