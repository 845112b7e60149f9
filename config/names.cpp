// Spellings of the enums as they appear in recipes, rig configs and reports.
#include "config/recipe.hpp"

namespace tr::config {

std::string to_string(GravitySource g) {
  for (const auto& s : spellings(g))
    if (s.value == g) return s.text;
  return "?";
}

std::string to_string(ChipModel m) {
  for (const auto& s : spellings(m))
    if (s.value == m) return s.text;
  return "?";
}

std::string to_string(CalibrationModel m) {
  for (const auto& s : spellings(m))
    if (s.value == m) return s.text;
  return "?";
}

int parameter_count(CalibrationModel m) {
  switch (m) {
    case CalibrationModel::bias_scale: return 6;
    case CalibrationModel::bias_scale_cross: return 8;
    case CalibrationModel::bias_scale_cross_yz: return 9;
    case CalibrationModel::automatic: return 0;
  }
  return 0;
}

char to_char(SweepAxis a) {
  for (const auto& s : spellings(a))
    if (s.value == a) return s.text[0];
  return '?';
}

}  // namespace tr::config
