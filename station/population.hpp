#pragma once
// Simulated populations of parts screened through the real sequencer and drivers on the simulated
// rig: the evidence behind the fixtures' limits (`tumblerig limits`) and behind the screening-power
// benchmark (tools/tumblerig_screening_power). A part is a simulated device entry (bias, scale,
// cross-axis, noise, faults) and what it is: in spec, or which one defect it carries.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "config/recipe.hpp"
#include "config/rig_config.hpp"
#include "sequencer/record.hpp"

namespace tr::station {

struct Part {
  config::SimDeviceConfig device;  // model and errors; bus and address are the socket's
  std::string kind = "in_spec";    // "in_spec", or the defect: "bias", "sensitivity", ...
  std::string detail;              // the defect's size, e.g. "bias_y -1.2x tol"
  // The check a screening must fail this part on ("bias_y"); "ERROR" when the part must end as an
  // ERROR (a chip that does not answer reliably); empty for an in-spec part, which must PASS.
  std::string expected;
};

// Counter-based uniform in [-1, 1): the same (seed, k) always draws the same value, so a population
// is reproducible part by part whatever the batch it is screened in.
double population_uniform(uint64_t seed, uint64_t k);

// A part drawn uniformly inside the recipe's effective specification (the datasheet with the recipe's
// overrides): bias within ±tol, sensitivity within ±tol, cross-axis terms within ±tol/2 each (so
// each pair's non-orthogonality is within ±tol), datasheet noise, mounting misalignment within ±0.2°.
// `corner` ≥ 0 instead puts bias and sensitivity at 99 % of ±tol with the sign pattern of its bits.
Part draw_in_spec(config::ChipModel model, const config::SpecConfig& spec, uint64_t seed, uint64_t index,
                  int corner = -1);

struct ScreenedPart {
  Part part;
  sequencer::DeviceRecord record;
};
struct PopulationResult {
  std::vector<ScreenedPart> parts;
  int runs = 0;
  int rig_errors = 0;  // runs whose rig check (the fixture's table-angle measurement) failed
  std::vector<double> rig_s;  // each run's rig time, in run order
};

// Screens `parts` on the simulated rig with `recipe`: each run fills the recipe's sockets with the
// next parts of the socket's model (sockets left empty are dropped from that run). `out_dir` receives
// each run's outputs in turn. `progress(done, total)` after every run.
PopulationResult screen_population(const config::Recipe& recipe, const std::vector<Part>& parts, uint64_t seed,
                                   const std::string& out_dir,
                                   const std::function<void(size_t, size_t)>& progress = {});

}  // namespace tr::station
