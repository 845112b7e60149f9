#pragma once
// The one per-model specification table: the datasheet figures a screening judges against, each
// with the document and section it comes from. Figures a datasheet does not give are marked
// `assumption` and say why the value was chosen; a recipe's "spec" key overrides any of them per
// model and axis (config::SpecOverride), so a line can screen tighter than the datasheet.
#include <array>
#include <string>

#include "config/recipe.hpp"

namespace tr::sensors {

struct SpecFigure {
  std::array<double, 3> value{};  // [x, y, z]; a scalar figure is given on every axis
  const char* source = "";        // document, section and table
  bool assumption = false;        // not in the datasheet: our own choice, see `source`
};

// The self-test window the driver applies (sensors/*_registers.hpp), in the driver's terms.
struct SelfTestWindow {
  double lo = 0, hi = 0;
  const char* units = "";  // "ratio" (MPU-9250: response / factory trim) or "mg" (LSM9DS1)
  const char* source = "";
};

struct DatasheetSpec {
  config::ChipModel model{};
  const char* document = "";
  SpecFigure bias_tol_mg;            // zero-g offset tolerance, ± per axis
  SpecFigure sensitivity_tol_pct;    // sensitivity (scale factor) tolerance, ± per axis
  SpecFigure cross_axis_pct;         // cross-axis sensitivity, ±: the limit of cross_axis_xy|xz (the
                                     // fitted non-orthogonality of the sensing axes; [0] is used)
  SpecFigure noise_density_ug_rthz;  // typical noise density
  SelfTestWindow self_test;
};

const DatasheetSpec& datasheet_spec(config::ChipModel model);

// The datasheet figures with the recipe's overrides for this model applied.
struct EffectiveSpec {
  std::array<double, 3> bias_tol_mg{}, sensitivity_tol_pct{}, noise_density_ug_rthz{};
  double cross_axis_tol_pct = 0;
};
EffectiveSpec effective_spec(config::ChipModel model, const config::SpecConfig& recipe_spec);

}  // namespace tr::sensors
