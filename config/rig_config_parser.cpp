#include "config/rig_config_parser.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <regex>
#include <stdexcept>

#include "config/json_reader.hpp"
#include "config/recipe_parser.hpp"
#include "config/rig_fields.hpp"

namespace tr::config {

using nlohmann::json;

double steps_per_deg(const StepperAxisConfig& axis) {
  return axis.full_steps_per_rev * axis.microsteps * axis.gear_ratio / 360.0;
}

// A STEP pulse needs its high time and at least as long low, so the top step rate is 1/(2·high).
double max_step_rate_hz(const StepperAxisConfig& axis) { return 1e6 / (2 * axis.step_high_us); }

namespace {
// v rounded down to `digits` significant figures: a limit quoted in a message must not be above
// the real one, and must not read "≤ 0" when it is small (0.0234 deg/s, not 0).
double floor_significant(double v, int digits) {
  if (!(v > 0) || !std::isfinite(v)) return v;
  const double scale = std::pow(10.0, digits - 1 - static_cast<int>(std::floor(std::log10(v))));
  return std::floor(v * scale) / scale;
}
}  // namespace

std::string bus_device_path(const RigConfig& rig, const std::string& bus) {
  for (const auto& [name, path] : rig.buses)
    if (name == bus) return path;
  return "/dev/" + bus;
}

namespace {

std::optional<LineRef> parse_line(const json& j, const std::string& ptr, Issues& issues, bool default_active_low) {
  ObjectReader r(j, ptr, issues, line_table().keys());
  if (!r.is_object()) return std::nullopt;
  LineRef line;
  line.active_low = default_active_low;
  const auto failed = read_fields(r, line_table(), &line);
  // A bad active_low is reported but still leaves a usable line for the distinct-line check.
  bool ok = std::all_of(failed.begin(), failed.end(), [](const std::string& k) { return k == "active_low"; });
  if (ok && !line.offset && !line.name) {
    issues.add(ptr, "expected \"offset\" (line number) or \"name\" (line name) of the GPIO line, found neither");
    ok = false;
  }
  if (!ok) return std::nullopt;
  return line;
}

// lines_required: a linux rig drives real pins, so STEP, DIR and ENABLE must be named.
StepperAxisConfig parse_axis(const json& j, const std::string& ptr, Issues& issues, const std::string& name,
                             bool lines_required) {
  StepperAxisConfig a;
  a.name = name;
  ObjectReader r(j, ptr, issues, axis_table().keys());
  if (!r.is_object()) return a;
  const Need need_line = lines_required ? Need::required : Need::optional;
  auto line = [&](LineRef& into, bool active_low) {
    return [&into, &issues, active_low](const json& v, const std::string& p) {
      if (auto l = parse_line(v, p, issues, active_low)) into = *l;
    };
  };
  std::optional<LineRef> home;
  read_fields(r, axis_table(), &a,
              {{"step", line(a.step, false), need_line},
               {"dir", line(a.dir, false), need_line},
               {"enable", line(a.enable, true), need_line},
               {"home", [&](const json& v, const std::string& p) { home = parse_line(v, p, issues, false); }}});
  if (home) a.home = home;

  // Relations between values (each checked once the values themselves are valid).
  if (a.home_slow_deg_s > a.home_fast_deg_s)
    issues.add(r.child("home_slow_deg_s"), "expected a number ≤ home_fast_deg_s (" + format_number(a.home_fast_deg_s) +
                                               "), found " + format_number(a.home_slow_deg_s));
  if (a.home_fast_deg_s > a.max_speed_deg_s)
    issues.add(r.child("home_fast_deg_s"), "expected a number ≤ max_speed_deg_s (" + format_number(a.max_speed_deg_s) +
                                               "), found " + format_number(a.home_fast_deg_s));
  const double max_rate_hz = a.max_speed_deg_s * steps_per_deg(a);
  const double limit_hz = max_step_rate_hz(a);
  if (max_rate_hz > limit_hz)
    issues.add(r.child("max_speed_deg_s"),
               "expected a speed whose step rate fits step_high_us " + format_number(a.step_high_us) + " (≤ " +
                   format_number(std::floor(limit_hz)) + " steps/s, i.e. ≤ " +
                   format_number(floor_significant(limit_hz / steps_per_deg(a), 4)) + " deg/s), found " +
                   format_number(a.max_speed_deg_s) + " (" + format_number(std::round(max_rate_hz)) + " steps/s)");
  return a;
}

std::vector<SimDeviceConfig> parse_sim_devices(const json& arr, const std::string& ptr, Issues& issues) {
  std::vector<SimDeviceConfig> devices;
  for_each_object(arr, ptr, issues, rig_table().at("devices"), "an array of simulated devices",
                  [&](std::size_t, const ObjectReader& d) {
    SimDeviceConfig dev;
    const auto failed = read_fields(d, sim_device_table(), &dev);
    const auto has = [&](const char* k) { return std::find(failed.begin(), failed.end(), k) != failed.end(); };
    if (has("bus") || has("address")) return;
    for (std::size_t k = 0; k < devices.size(); ++k)
      if (devices[k].bus == dev.bus && devices[k].address == dev.address)
        issues.add(d.child("address"), "two simulated devices at bus \"" + dev.bus + "\" address " +
                                           format_address(dev.address) + " (also " + pointer_append(ptr, k) + ")");
    devices.push_back(dev);
  });
  return devices;
}

std::vector<SocketConfig> parse_sockets(const json& arr, const std::string& ptr, Issues& issues) {
  std::vector<SocketConfig> sockets;
  for_each_object(arr, ptr, issues, rig_table().at("sockets"), "an array of sockets",
                  [&](std::size_t, const ObjectReader& o) {
    SocketConfig s;
    if (!read_fields(o, socket_table(), &s).empty()) return;
    // One chip in two sockets, or two sockets under one name, would put a serial on the wrong part.
    for (std::size_t k = 0; k < sockets.size(); ++k) {
      const std::string also = " (also " + pointer_append(ptr, k) + ")";
      if (sockets[k].bus == s.bus && sockets[k].address == s.address)
        issues.add(o.child("address"), "two sockets at bus \"" + s.bus + "\" address " + format_address(s.address) + also);
      if (sockets[k].label == s.label) issues.add(o.child("label"), "two sockets labelled \"" + s.label + "\"" + also);
      if (sockets[k].number == s.number)
        issues.add(o.child("number"), "two sockets numbered " + std::to_string(s.number) + also);
    }
    sockets.push_back(s);
  });
  return sockets;
}

void parse_buses(const json& b, const std::string& ptr, Issues& issues, RigConfig& rig) {
  // Any bus name is a key, so no unknown-key check here.
  if (!b.is_object()) {
    issues.expected(ptr, "an object {\"i2c-1\": \"/dev/i2c-1\"}", b);
    return;
  }
  const Field& f = rig_table().at("buses");
  for (const auto& [name, path] : b.items()) {
    const std::string bptr = pointer_append(ptr, name);
    auto n = read_name(json(name), bptr, issues);
    if (!path.is_string() || !std::regex_search(path.get_ref<const std::string&>(), std::regex(f.pattern))) {
      issues.expected(bptr, f.expected, path);
      continue;
    }
    if (n) rig.buses.emplace_back(name, path.get<std::string>());
  }
}

}  // namespace

// One GPIO line can do one job: a STEP that is also a flip's STEP, or a home switch shared by two
// axes, makes a rig that moves the wrong axis or homes on the wrong flag.
void check_distinct_lines(const RigConfig& rig, Issues& issues) {
  std::vector<std::pair<std::string, std::string>> seen;  // (line key, pointer)
  auto visit = [&](const std::string& ptr, const LineRef& l) {
    if (!l.offset && !l.name) return;  // sim default wiring, assigned later without overlap
    const std::string key = l.chip + (l.name ? "/name:" + *l.name : "/offset:" + std::to_string(*l.offset));
    for (const auto& [k, where] : seen)
      if (k == key) {
        issues.add(ptr, "this GPIO line (" + l.chip + " " + (l.name ? "\"" + *l.name + "\"" : std::to_string(*l.offset)) +
                            ") is already used at " + where + "; every signal needs a line of its own");
        return;
      }
    seen.emplace_back(key, ptr);
  };
  auto axis = [&](const std::string& ptr, const StepperAxisConfig& a) {
    visit(ptr + "/step", a.step);
    visit(ptr + "/dir", a.dir);
    visit(ptr + "/enable", a.enable);
    if (a.home) visit(ptr + "/home", *a.home);
  };
  axis("/table", rig.table);
  if (rig.flip) axis("/flip", *rig.flip);
}

RigConfig parse_rig_config(const json& j, const std::string& source) {
  Issues issues(source);
  RigConfig rig;
  rig.source = source;
  if (!j.is_object()) {
    issues.expected("", "an object", j);
    issues.throw_if_any();
  }
  const Table& t = rig_table();
  // The kind decides which keys exist; read it first.
  std::optional<json> kind;
  if (auto it = j.find("kind"); it == j.end())
    issues.add("/kind", "required key missing; expected " + missing_expected(t.at("kind")));
  else
    kind = read_value(*it, "/kind", issues, t.at("kind"));
  if (kind) rig.kind = kind->get<std::string>();
  const bool is_linux = kind && rig.kind == "linux";

  // Known keys: both kinds' first, then sim's, then linux's (the order of "expected one of").
  std::vector<std::string> known, other_kind;
  for (const char* pass : {"", "sim", "linux"})
    for (const auto& f : t.fields) {
      if (f.only_kind != pass) continue;
      const bool other = kind && !f.only_kind.empty() && f.only_kind != rig.kind;
      (other ? other_kind : known).push_back(f.key);
    }
  // Keys of the other kind get a specific message instead of "unknown key".
  // Keys of the other kind are reported here and passed to the reader as tolerated, so they are
  // not also "unknown" (no copy of the document: it may be large).
  if (j.is_object())
    for (const auto& k : other_kind)
      if (j.contains(k)) issues.add(pointer_append("", k), "only allowed when kind is \"" + t.at(k).only_kind + "\"");
  ObjectReader top(j, "", issues, known, other_kind);
  const Need linux_need = is_linux ? Need::required : Need::optional;
  if (auto v = read_field(top, t.at("$schema"))) (void)v;
  if (auto v = read_field(top, t.at("station"), linux_need)) t.at("station").assign(&rig, *v);
  if (auto v = read_field(top, t.at("panel_token"))) t.at("panel_token").assign(&rig, *v);
  if (const json* v = top.get("table", linux_need, t.at("table").expected))
    rig.table = parse_axis(*v, "/table", issues, "table", is_linux);
  if (auto v = read_field(top, t.at("changeover"))) t.at("changeover").assign(&rig, *v);
  const bool flip_needed = rig.changeover == Changeover::flip_axis;
  if (const json* v = top.get("flip", flip_needed ? Need::required : Need::optional, t.at("flip").expected))
    rig.flip = parse_axis(*v, "/flip", issues, "flip", is_linux);
  if (const json* v = top.get("buses")) parse_buses(*v, "/buses", issues, rig);
  if (const json* v = top.get("sockets")) rig.sockets = parse_sockets(*v, "/sockets", issues);
  if (const json* v = top.get("store")) {
    ObjectReader r(*v, "/store", issues, store_table().keys());
    read_fields(r, store_table(), &rig.store);
  }
  check_distinct_lines(rig, issues);
  if (!is_linux) {
    rig.sim.devices_from_recipe = !top.get("devices");
    for (const char* key : {"seed", "gravity_mps2", "devices", "sim"}) {
      const Field& f = t.at(key);
      if (f.key == "devices") {
        if (const json* v = top.get("devices")) rig.sim.devices = parse_sim_devices(*v, "/devices", issues);
      } else if (f.key == "sim") {
        if (const json* v = top.get("sim")) {
          ObjectReader r(*v, "/sim", issues, sim_world_table().keys());
          read_fields(r, sim_world_table(), &rig.sim);
        }
      } else if (auto v = read_field(top, f)) {
        f.assign(&rig, *v);
      }
    }
  }
  issues.throw_if_any();
  return rig;
}

RigConfig load_rig_config(const std::string& path) { return parse_rig_config(load_json_file(path), path); }

RigConfig default_sim_rig() {
  RigConfig rig;
  rig.source = "<built-in>";
  rig.kind = "sim";
  rig.sim.devices_from_recipe = true;
  return rig;
}

DutSocket dut_socket(const RigConfig& rig, const Recipe& recipe, std::size_t device) {
  const DeviceSpec& d = recipe.devices.at(device);
  if (rig.sockets.empty()) return {d.id, static_cast<int>(device) + 1};
  for (const auto& s : rig.sockets)
    if (s.bus == d.bus && s.address == d.address) return {s.label, s.number};
  // check_rig_against_recipe() refuses such a pair before anything asks.
  throw std::logic_error("recipe device " + d.id + " sits in no socket of " + rig.source);
}

void check_rig_against_recipe(const RigConfig& rig, const Recipe& recipe) {
  std::vector<ConfigIssue> issues;
  if (!rig.sockets.empty())
    for (std::size_t i = 0; i < recipe.devices.size(); ++i) {
      const DeviceSpec& d = recipe.devices[i];
      const bool seated = std::any_of(rig.sockets.begin(), rig.sockets.end(), [&](const SocketConfig& s) {
        return s.bus == d.bus && s.address == d.address;
      });
      if (!seated)
        issues.push_back({recipe.source, pointer_append("/devices", i),
                          "no socket at bus \"" + d.bus + "\" address " + format_address(d.address) + " in " +
                              rig.source + "'s sockets (every device needs a socket, so its serial has a place)"});
    }
  if (rig.changeover == Changeover::flip_axis && !rig.flip)
    issues.push_back({rig.source, "/flip", "required key missing; changeover \"flip_axis\" needs a flip axis"});

  if (rig.kind == "sim" && !rig.sim.devices_from_recipe) {
    for (std::size_t i = 0; i < recipe.devices.size(); ++i) {
      const DeviceSpec& d = recipe.devices[i];
      const std::string where = "bus \"" + d.bus + "\" address " + format_address(d.address);
      bool found = false;
      for (std::size_t k = 0; k < rig.sim.devices.size(); ++k) {
        const SimDeviceConfig& s = rig.sim.devices[k];
        if (s.bus != d.bus || s.address != d.address) continue;
        found = true;
        if (s.model != d.model)
          issues.push_back({rig.source, pointer_append(pointer_append("/devices", k), "model"),
                            "expected \"" + to_string(d.model) + "\" (recipe device \"" + d.id + "\" at " + where +
                                " in " + recipe.source + "), found \"" + to_string(s.model) +
                                "\"; simulate a wrong chip with who_am_i instead"});
      }
      if (!found)
        issues.push_back({recipe.source, pointer_append("/devices", i),
                          "no simulated device at " + where + " in " + rig.source +
                              " (add it to the rig's devices, or drop the rig's devices list to simulate the recipe's)"});
    }
  }

  const StepperAxisConfig& t = rig.table;
  for (std::size_t s = 0; s < recipe.segments.size(); ++s) {
    const auto& angles = recipe.segments[s].angles_deg;
    for (std::size_t k = 0; k < angles.size(); ++k) {
      // The turntable reaches a stop directly or via target − approach_direction·approach_deg
      // (rig/turntable.cpp): both points must lie within the travel.
      const double overshoot = angles[k] - t.approach_direction * t.approach_deg;
      const double reach = std::max(std::abs(angles[k] - t.home_offset_deg), std::abs(overshoot - t.home_offset_deg));
      if (reach > t.max_travel_deg)
        issues.push_back({recipe.source,
                          pointer_append(pointer_append(pointer_append("/segments", s), "angles_deg"), k),
                          "expected an angle within the table's travel (max_travel_deg " +
                              format_number(t.max_travel_deg) + " from home at " + format_number(t.home_offset_deg) +
                              "°, including approach_deg " + format_number(t.approach_deg) + " in " + rig.source +
                              "), found " + format_number(angles[k])});
    }
  }

  // The flip axis turns the DUTs between segments: to 0° for a Z segment, to 90° for a Y segment
  // (rig/changeover.cpp). Like every axis move (rig/turntable.cpp waypoints) it may first go past
  // the target by approach_deg against approach_direction, then come back, so both the target and
  // target − approach_direction·approach_deg must lie within max_travel_deg of home.
  // The flip turns the fixture about the DUTs' x axis (sim/sweep_geometry.hpp), which keeps x in
  // the vertical plane: no flip angle puts it along the rotation axis, so an X segment needs the
  // operator's remount.
  if (rig.changeover == Changeover::flip_axis)
    for (std::size_t s = 0; s < recipe.segments.size(); ++s)
      if (recipe.segments[s].axis == SweepAxis::X)
        issues.push_back({recipe.source, pointer_append(pointer_append("/segments", s), "axis"),
                          "expected no X segment with the flip-axis changeover of " + rig.source +
                              " (the flip turns the fixture about the DUTs' x axis, so it cannot put x along the "
                              "rotation axis); use \"changeover\": \"remount\" for an X sweep"});
  if (rig.changeover == Changeover::flip_axis && rig.flip) {
    const StepperAxisConfig& f = *rig.flip;
    for (const SweepAxis axis : {SweepAxis::Z, SweepAxis::Y}) {  // X: refused above
      std::optional<std::size_t> segment;
      for (std::size_t s = 0; s < recipe.segments.size() && !segment; ++s)
        if (recipe.segments[s].axis == axis) segment = s;
      if (!segment) continue;  // the flip never goes there for this recipe
      const double target = axis == SweepAxis::Y ? 90.0 : 0.0;
      const double overshoot = target - f.approach_direction * f.approach_deg;
      const double need = std::max(std::abs(target - f.home_offset_deg), std::abs(overshoot - f.home_offset_deg));
      if (need > f.max_travel_deg)
        issues.push_back({rig.source, "/flip/max_travel_deg",
                          "expected a travel of at least " + format_number(need) + " from home at " +
                              format_number(f.home_offset_deg) + "° so the flip axis reaches " +
                              format_number(target) + "° for the " + std::string(1, to_char(axis)) + " segment " +
                              pointer_append("/segments", *segment) + " in " + recipe.source +
                              " (approach_deg " + format_number(f.approach_deg) + " against approach_direction " +
                              (f.approach_direction > 0 ? "+1" : "-1") + " overshoots to " +
                              format_number(overshoot) + "°), found " + format_number(f.max_travel_deg)});
    }
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
}

}  // namespace tr::config
