#include "config/recipe_parser.hpp"

#include <algorithm>
#include <regex>
#include <cmath>
#include <filesystem>

#include "config/gravity.hpp"
#include "config/json_reader.hpp"
#include "config/recipe_fields.hpp"

namespace tr::config {

using nlohmann::json;

int find_stop(const Segment& segment, double angle_deg) {
  for (std::size_t i = 0; i < segment.angles_deg.size(); ++i)
    if (std::abs(segment.angles_deg[i] - angle_deg) < 1e-9) return static_cast<int>(i);
  return -1;
}

namespace {

std::vector<DeviceSpec> parse_devices(const json& arr, const std::string& ptr, Issues& issues) {
  std::vector<DeviceSpec> devices;
  std::vector<std::string> device_ptrs;
  for_each_object(arr, ptr, issues, recipe_table().at("devices"), "a non-empty array of devices",
                  [&](std::size_t, const ObjectReader& d) {
    DeviceSpec dev;
    if (!read_fields(d, device_table(), &dev).empty()) return;
    // Duplicates are checked among well-formed devices only, so one typo gives one message.
    for (std::size_t k = 0; k < devices.size(); ++k) {
      if (devices[k].id == dev.id)
        issues.add(d.child("id"), "duplicate device id \"" + dev.id + "\" (also at " + device_ptrs[k] + ")");
      if (devices[k].bus == dev.bus && devices[k].address == dev.address)
        issues.add(d.child("address"), "two devices at bus \"" + dev.bus + "\" address " +
                                           format_address(dev.address) + " (also " + device_ptrs[k] + ")");
    }
    devices.push_back(dev);
    device_ptrs.push_back(d.pointer());
  });
  return devices;
}

// Reads the stops into seg; false when any is invalid.
bool parse_angles(const json& angles, const std::string& aptr, Issues& issues, Segment& seg) {
  const Field& f = segment_table().at("angles_deg");
  if (!angles.is_array() || angles.size() < f.min_items) {
    issues.expected(aptr,
                    "an array of at least " + std::to_string(f.min_items) +
                        " angles in degrees (a std needs 2 stops)",
                    angles);
    return false;
  }
  bool ok = true;
  std::vector<std::size_t> index_of;  // seg.angles_deg[i] was written at angles_deg[index_of[i]]
  for (std::size_t k = 0; k < angles.size(); ++k) {
    auto a = read_number(angles[k], pointer_append(aptr, k), issues, f.range);
    if (!a) {
      ok = false;
      continue;
    }
    // A stop measured twice would weigh twice in the std over stops. Exact repeats only (to
    // 1e-9°, as find_stop compares): 0 and 360 stay two stops.
    const int first = find_stop(seg, *a);
    if (first >= 0)
      issues.add(pointer_append(aptr, k), "duplicate stop " + format_number(*a) + " (already at index " +
                                              std::to_string(index_of[static_cast<std::size_t>(first)]) +
                                              "); every stop is measured once");
    seg.angles_deg.push_back(*a);
    index_of.push_back(k);
  }
  return ok;
}

std::vector<Segment> parse_segments(const json& arr, const std::string& ptr, Issues& issues) {
  std::vector<Segment> segments;
  for_each_object(arr, ptr, issues, recipe_table().at("segments"), "a non-empty array of segments",
                  [&](std::size_t, const ObjectReader& s) {
    Segment seg;
    bool has_axis = false, ok = true;
    const auto failed = read_fields(
        s, segment_table(), &seg,
        {{"axis",
          [&](const json& v, const std::string& aptr) {
            auto axis = read_value(v, aptr, issues, segment_table().at("axis"));
            if (!axis) return;
            has_axis = true;
            detail::store(seg.axis, *axis);
            // Segments are named by axis in offset_stops and in reports, so each axis appears once.
            for (std::size_t k = 0; k < segments.size(); ++k)
              if (segments[k].axis == seg.axis)
                issues.add(aptr, "axis \"" + axis->get<std::string>() + "\" already swept by " +
                                     pointer_append(ptr, k) + "; each axis may appear in one segment only");
          }},
         {"angles_deg", [&](const json& v, const std::string& aptr) { ok = parse_angles(v, aptr, issues, seg); }}});
    if (!failed.empty()) ok = false;
    // A broken segment keeps its axis (with no stops) for the duplicate and offset_stops checks.
    if (!ok) seg.angles_deg.clear();
    if (has_axis) segments.push_back(std::move(seg));
  });
  return segments;
}

void parse_offset_stops(const json& j, const std::string& ptr, Issues& issues, Recipe& recipe) {
  ObjectReader r(j, ptr, issues, offset_stops_table().keys());
  const auto& axes = offset_stops_table().fields;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const json* v = r.get(axes[k].key);
    if (!v) continue;
    ObjectReader s(*v, r.child(axes[k].key), issues, offset_stop_table().keys());
    if (!s.is_object()) continue;
    OffsetStop stop;
    if (!read_fields(s, offset_stop_table(), &stop).empty()) continue;
    const std::string seg_name(1, to_char(stop.segment));
    const Segment* found = nullptr;
    for (const auto& sg : recipe.segments)
      if (sg.axis == stop.segment) found = &sg;
    if (!found) {
      issues.add(s.child("segment"), "no segment sweeps axis \"" + seg_name + "\" in /segments");
    } else if (!found->angles_deg.empty() && find_stop(*found, stop.angle_deg) < 0) {
      issues.add(s.child("angle_deg"), "expected an angle of the " + seg_name + " segment's schedule, found " +
                                           format_number(stop.angle_deg) + " (not a stop of that segment)");
    }
    recipe.offset_stops[k] = stop;
  }
}


// What a schema cannot check about the calibration model: whether the schedule determines it.
// Each sweep observes the cross term of its own plane (Z: x–y, Y: x–z, X: y–z) and no other:
// "bias+scale+cross" needs the Z and the Y sweep, "bias+scale+cross+yz" the X sweep as well.
// Without a Z and a Y sweep of ≥ 3 stops the 8-parameter fit is not made and the report says why.
// A model the recipe names and the schedule cannot determine is an error; the default model falls
// back to "bias+scale" on such a schedule (so a recipe of stops at multiples of 90° stays valid),
// and the report names it. "auto" chooses among the models the schedule observes, so nothing here.
void check_calibration_model(const json& j, Issues& issues, Recipe& recipe) {
  const CalibrationModel model = recipe.calibration.model;
  if (!has_cross_terms(model)) return;
  const bool written = j.is_object() && j.contains("calibration") && j["calibration"].is_object() &&
                       j["calibration"].contains("model");
  const std::string ptr = "/calibration/model";
  std::string name = "\"";
  name.append(to_string(model)).append("\"");
  const Segment* by_axis[3] = {nullptr, nullptr, nullptr};  // indexed by SweepAxis
  std::size_t stops = 0;
  for (const auto& seg : recipe.segments) {
    if (seg.angles_deg.size() >= 3) by_axis[static_cast<int>(seg.axis)] = &seg;
    stops += seg.angles_deg.size();
  }
  const Segment* z = by_axis[static_cast<int>(SweepAxis::Z)];
  const Segment* y = by_axis[static_cast<int>(SweepAxis::Y)];
  const Segment* x = by_axis[static_cast<int>(SweepAxis::X)];
  if (has_yz_term(model) && !x) {
    issues.add(ptr, name + " (9 parameters) cannot be determined without an X sweep of at least 3 stops: in the Z sweep gravity lies in "
                           "the x–y plane and in the Y sweep in the x–z plane, so f_y·f_z = 0 at every stop and |g| "
                           "is the same whatever the y–z term is; add {\"axis\": \"X\", ...} to /segments or use "
                           "\"bias+scale+cross\" (x–y and x–z) or \"auto\"");
    return;
  }
  if (!z || !y) {
    if (has_yz_term(model))
      issues.add(ptr, name + " (9 parameters) cannot be determined without a Z, a Y and an X sweep of at least 3 stops each");
    // An X sweep with one of Z and Y determines bias and scale but not both x terms: the default
    // falls back as on a schedule without off-axis stops. One plane only: no fit at all, and the
    // report says why.
    else if (!written && x && (z || y))
      recipe.calibration.model = CalibrationModel::bias_scale;
    return;  // the 8-parameter fit is refused with its reason in the report
  }
  std::vector<std::string> why;
  std::vector<const Segment*> planes{z, y};
  if (has_yz_term(model)) planes.push_back(x);
  for (const Segment* seg : planes) {
    bool any = false;
    for (double a : seg->angles_deg) any = any || off_axis(a);
    if (any) continue;
    const SweepPlane p = sweep_plane(seg->axis);
    // Built by appending: GCC 12 at -O3 warns (-Wrestrict, a false positive) on chains of
    // std::string + char.
    std::string w = "the ";
    w.push_back(to_char(seg->axis));
    w.append(" sweep has no stop at least ").append(format_number(kCrossMinOffAxisDeg));
    w.append("° from every multiple of 90° (the ");
    w.push_back("xyz"[p.first]);
    w.append("–");
    w.push_back("xyz"[p.second]);
    w.append(" term needs gravity between two axes)");
    why.push_back(std::move(w));
  }
  const std::size_t need = static_cast<std::size_t>(parameter_count(model)) + 2;
  if (stops < need)
    why.push_back(std::to_string(stops) + " stops for " + std::to_string(parameter_count(model)) +
                  " parameters (needs at least " + std::to_string(need) + ")");
  if (why.empty()) return;
  if (!written) {
    recipe.calibration.model = CalibrationModel::bias_scale;
    return;
  }
  std::string msg = name + " cannot be determined by this schedule: ";
  for (std::size_t k = 0; k < why.size(); ++k) msg.append(k ? "; " : "").append(why[k]);
  issues.add(ptr, msg + "; use \"calibration\": {\"model\": \"bias+scale\"} (or \"auto\") or add such stops");
}

}  // namespace

Recipe parse_recipe(const json& j, const std::string& source) {
  Issues issues(source);
  Recipe recipe;
  recipe.source = source;
  recipe.name = std::filesystem::path(source).stem().string();
  ObjectReader top(j, "", issues, recipe_table().keys());
  if (!top.is_object()) issues.throw_if_any();
  // g_local: exactly one of the recipe's own figure and the site's normal gravity, so gravity_mps2 is
  // required only without a site (reported in table order like any required key).
  const bool has_site = j.is_object() && j.contains("site");
  const Field& gravity_field = *std::find_if(recipe_table().fields.begin(), recipe_table().fields.end(),
                                             [](const Field& f) { return f.key == "gravity_mps2"; });
  read_fields(top, recipe_table(), &recipe,
              {{"gravity_mps2",
                [&](const json& v, const std::string& p) {
                  if (auto g = read_value(v, p, issues, gravity_field)) recipe.gravity_mps2 = g->get<double>();
                },
                has_site ? Need::optional : Need::required},
               {"devices", [&](const json& v, const std::string& p) { recipe.devices = parse_devices(v, p, issues); }},
               {"segments",
                [&](const json& v, const std::string& p) { recipe.segments = parse_segments(v, p, issues); }},
               {"offset_stops",
                [&](const json& v, const std::string& p) { parse_offset_stops(v, p, issues, recipe); }},
               {"site", [&](const json& v, const std::string& p) {
                  ObjectReader s(v, p, issues, site_table().keys());
                  if (!s.is_object()) return;
                  Site site;
                  if (read_fields(s, site_table(), &site).empty()) recipe.site = site;
                }}});
  if (has_site && j.contains("gravity_mps2"))
    issues.add("/site", "expected either gravity_mps2 or site, found both (which g would eq. 2 use?)");
  if (has_site && j.contains("gravity_u_mps2"))
    issues.add("/gravity_u_mps2", "expected no gravity_u_mps2 with site (the normal-gravity formula's u is its own)");
  if (recipe.site) {
    recipe.gravity_mps2 = somigliana_gravity_mps2(recipe.site->latitude_deg, recipe.site->height_m);
    recipe.gravity_u_mps2 = kNormalGravityUMps2;
    recipe.gravity_source = GravitySource::somigliana;
  }
  check_calibration_model(j, issues, recipe);
  if (recipe.dut.serial_pattern) {
    try {
      (void)std::regex(*recipe.dut.serial_pattern);
    } catch (const std::regex_error& e) {
      issues.add("/dut/serial_pattern", "expected an ECMAScript regular expression, found \"" +
                                            *recipe.dut.serial_pattern + "\" (" + e.what() + ")");
    }
  }
  issues.throw_if_any();
  return recipe;
}

Recipe load_recipe(const std::string& path) { return parse_recipe(load_json_file(path), path); }

}  // namespace tr::config
