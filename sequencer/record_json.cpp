#include "sequencer/record_json.hpp"

#include <cstdio>
#include <map>

#include "hal/i2c.hpp"
#include "sequencer/utc_time.hpp"
#include "version/version.hpp"

namespace tr::sequencer {

namespace {

using nlohmann::json;

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json mean_std_json(const MeanStd& m) { return {{"mean", m.mean}, {"std", m.std}}; }
std::string axis_name(config::SweepAxis a) { return std::string(1, config::to_char(a)); }

json lateness_json(const rig::LatenessStats& s) {
  auto us = [](hal::Nanos n) { return static_cast<double>(n.count()) / 1000.0; };
  return {{"count", s.count}, {"p50", us(s.p50)}, {"p99", us(s.p99)}, {"max", us(s.max)}};
}

json axis_json(const AxisMotion& a) {
  json moves = json::array();
  for (const auto& m : a.moves)
    moves.push_back({{"segment", axis_name(m.segment)},
                     {"angle_deg", m.angle_deg},
                     {"steps", m.move.steps},
                     {"edges", m.move.edges},
                     {"duration_s", m.move.duration_s},
                     {"lateness_us", lateness_json(m.move.lateness)}});
  return {{"moves", std::move(moves)},
          {"total_edges", a.total_edges},
          {"lateness_us", lateness_json(a.lateness)},
          {"late_edges", a.late_edges},
          {"max_lateness_us", a.max_lateness_us},
          {"enabled_at_end", a.enabled_at_end}};
}

json motion_json(const std::optional<MotionRecord>& m) {
  json j = json::object();
  if (!m) return j;
  j["clock"] = m->virtual_clock ? "virtual" : "monotonic";
  if (!m->realtime.empty()) j["realtime"] = m->realtime;
  j["table"] = axis_json(m->table);
  if (m->flip) j["flip"] = axis_json(*m->flip);
  return j;
}

json rig_check_json(const RigCheckRecord& rc) {
  json stops = json::array();
  for (const auto& s : rc.stops)
    stops.push_back({{"segment", axis_name(s.segment)}, {"angle_deg", s.angle_deg}, {"error_deg", s.error_deg}, {"duts", s.duts}});
  return {{"name", "table_angle_from_duts"}, {"limit_deg", rc.limit_deg},        {"stops", std::move(stops)},
          {"max_abs_error_deg", rc.max_abs_error_deg}, {"worst_segment", axis_name(rc.worst_segment)},
          {"worst_angle_deg", rc.worst_angle_deg}, {"passed", rc.passed}, {"detail", rc.detail}};
}

// Next to the fit: bias and scale from the ± pairs, and the noise density at the stops.
void pairs_and_noise(json& j, const CalibrationRecord& cr) {
  json axes = json::array();
  for (const auto& a : cr.pairs) {
    json p = {{"determined", a.determined},
              {"plus", {{"segment", axis_name(a.plus_segment)}, {"angle_deg", a.plus_angle_deg}, {"mean_mps2", a.plus_mps2}}},
              {"minus", {{"segment", axis_name(a.minus_segment)}, {"angle_deg", a.minus_angle_deg}, {"mean_mps2", a.minus_mps2}}}};
    if (a.determined) {
      p["bias_mps2"] = a.bias_mps2;
      p["bias_u_mps2"] = a.bias_u_mps2;
      p["scale_factor"] = a.scale_factor;
      p["scale_factor_u"] = a.scale_u;
    } else {
      p["reason"] = a.reason;
    }
    axes.push_back(std::move(p));
  }
  j["pairs"] = std::move(axes);
  const NoiseEstimate& n = cr.noise;
  json nj = {{"determined", n.determined}, {"bandwidth_hz", n.bandwidth_hz}, {"enbw_hz", n.enbw_hz}, {"stops", n.stops}};
  if (n.determined) {
    nj["density_ug_per_rthz"] = vec3(n.density_ug_rthz);
    nj["density_u_ug_per_rthz"] = vec3(n.density_u_ug_rthz);
  } else {
    nj["reason"] = n.reason;
  }
  j["noise"] = std::move(nj);
}

json calibration_json(const CalibrationRecord& cr) {
  const Calibration& c = cr.fit;
  json j = {{"model", config::to_string(c.model)}, {"fitted", c.fitted}};
  // How the model came to be the one used, and the terms the schedule cannot see (added fields).
  json cands = json::array();
  for (const auto& m : c.choice.candidates) {
    json cj = {{"model", config::to_string(m.model)}, {"fitted", m.fitted}, {"dof", m.dof}};
    cj["chi2_dof"] = m.converged && m.chi2_dof > 0 ? json(m.chi2_dof) : json(nullptr);
    if (m.f) cj["f"] = *m.f;
    if (m.p_value) cj["p_value"] = *m.p_value;
    if (!m.reason.empty()) cj["reason"] = m.reason;
    cands.push_back(std::move(cj));
  }
  j["model_choice"] = {{"requested", config::to_string(c.choice.requested)}, {"candidates", std::move(cands)},
                       {"reason", c.choice.reason}};
  j["unobservable"] = c.unobservable;
  if (!c.fitted) {
    j["reason"] = c.reason;
    pairs_and_noise(j, cr);
    return j;
  }
  j["bias_mps2"] = vec3(c.bias_mps2);
  j["bias_u_mps2"] = vec3(c.bias_u_mps2);
  j["scale_factor"] = vec3(c.scale_factor);
  j["scale_factor_u"] = vec3(c.scale_u);
  if (config::has_cross_terms(c.model)) {
    j["cross_axis_pct"] = {{"xy", 100 * c.cross_axis[0]}, {"xz", 100 * c.cross_axis[1]}};
    j["cross_axis_u_pct"] = {{"xy", 100 * c.cross_axis_u[0]}, {"xz", 100 * c.cross_axis_u[1]}};
    if (config::has_yz_term(c.model)) {
      j["cross_axis_pct"]["yz"] = 100 * c.cross_axis[2];
      j["cross_axis_u_pct"]["yz"] = 100 * c.cross_axis_u[2];
    }
  }
  j["residual_std_mps2"] = c.residual_std_mps2;
  j["iterations"] = c.iterations;
  pairs_and_noise(j, cr);
  j["segments"] = json::array();
  for (const auto& s : cr.segments)
    j["segments"].push_back({{"axis", axis_name(s.axis)},
                             {"g_norm_calibrated", mean_std_json(s.g_norm_calibrated)},
                             {"g_norm_calibrated_mps2", s.g_norm_calibrated_mps2}});
  return j;
}

json offset_registers_json(const OffsetRegisterRecord& o) {
  json j = {{"written", o.written}};
  if (!o.reason.empty()) j["reason"] = o.reason;
  if (!o.error.empty()) j["error"] = o.error;
  if (o.written) j["volatile"] = true;  // the registers reset at power-off; line software re-applies them
  if (o.verify) {
    const auto& v = *o.verify;
    j["verify"] = {{"segment", axis_name(v.segment)},         {"angle_deg", v.angle_deg},
                   {"expected_mps2", vec3(v.expected_mps2)},  {"measured_mps2", vec3(v.measured_mps2)},
                   {"residual_mps2", v.residual_mps2},        {"tolerance_mps2", v.tolerance_mps2},
                   {"passed", v.passed}};
  }
  if (o.written) {
    j["bias_source"] = o.bias_source;
    j["bias_mps2"] = vec3(o.bias_mps2);
    j["written_mps2"] = vec3(o.written_mps2);
    j["lsb_mps2"] = o.lsb_mps2;
  }
  if (o.verify_bias) {
    const auto& b = *o.verify_bias;
    json pos = json::array();
    for (const auto& p : b.positions)
      pos.push_back({{"segment", axis_name(p.segment)}, {"angle_deg", p.angle_deg}, {"measured_mps2", vec3(p.measured_mps2)},
                     {"u_mps2", vec3(p.u_mps2)}, {"samples", p.samples}});
    json axes = json::array();
    for (int k = 0; k < 3; ++k)
      axes.push_back({{"angles_deg", b.axis_angles_deg[k]},
                      {"along_gravity", b.along_gravity[k]}});
    j["verify_bias"] = {{"positions", std::move(pos)},
                        {"axes", std::move(axes)},
                        {"residual_bias_mps2", vec3(b.residual_bias_mps2)},
                        {"residual_bias_u_mps2", vec3(b.residual_bias_u_mps2)},
                        {"tolerance_mps2", vec3(b.tolerance_mps2)},
                        {"passed", b.passed}};
  }
  return j;
}

json offset_source_json(const OffsetSource& s) {
  return {{"segment", axis_name(s.segment)},
          {"angle_deg", s.angle_deg},
          {"source", !s.determined          ? "undetermined: " + undetermined_offset(s)
                     : s.explicit_in_recipe ? std::string("recipe")
                                            : std::string("strongest reading")}};
}

json segment_json(const SegmentResult& seg) {
  json stops = json::array();
  for (const auto& st : seg.stops) {
    stops.push_back({{"angle_deg", st.angle_deg},
                     {"mean_mps2", vec3(st.mean_mps2)},
                     {"std_mps2", vec3(st.std_mps2)},
                     {"g_norm_mps2", st.g_norm_mps2},
                     {"g_norm_corrected_mps2", st.g_norm_corrected_mps2},
                     {"samples", st.samples},
                     {"n_eff", st.n_eff > 0 ? st.n_eff : static_cast<double>(st.samples)}});
    if (st.settle_s) stops.back()["settle_s"] = *st.settle_s;
    if (st.temperature_c) stops.back()["temperature_c"] = *st.temperature_c;
  }
  return {{"axis", axis_name(seg.axis)},
          {"stops", std::move(stops)},
          {"g_norm", mean_std_json(seg.g_norm)},
          {"g_norm_corrected", mean_std_json(seg.g_norm_corrected)}};
}

json check_json(const Check& c) {
  json j = {{"name", c.name},
            {"segment", c.segment.empty() ? json(nullptr) : json(c.segment)},
            {"value", c.value},
            {"limit", c.range ? json::array({(*c.range)[0], (*c.range)[1]}) : json(c.limit)},
            {"units", c.units},
            {"comparison", c.comparison},
            {"passed", c.passed},
            {"u", c.u},
            {"marginal", c.marginal}};
  if (!c.message.empty()) j["message"] = c.message;
  return j;
}

json device_json(const DeviceRecord& d) {
  json j;
  j["id"] = d.spec.id;
  j["model"] = config::to_string(d.spec.model);
  j["bus"] = d.spec.bus;
  j["address"] = hal::hex8(d.spec.address);
  if (!d.identity.socket_label.empty()) {
    j["serial"] = d.identity.serial.empty() ? json(nullptr) : json(d.identity.serial);
    j["socket"] = {{"label", d.identity.socket_label}, {"number", d.identity.socket_number}};
    j["attempt"] = d.identity.attempt;
  }
  if (d.who_am_i) j["who_am_i"] = hal::hex8(*d.who_am_i);
  j["outcome"] = to_string(d.outcome);
  if (!d.error.empty()) j["error"] = d.error;
  j["odr_hz"] = d.odr_hz;
  j["bandwidth_hz"] = d.bandwidth_hz;
  j["range_g"] = d.range_g;
  const auto& a = d.analysis;
  j["offsets_mps2"] = vec3(a.offsets_mps2);
  j["offsets_u_mps2"] = vec3(a.offsets_u_mps2);
  j["offset_stops"] = json::array();
  for (const auto& s : a.offset_sources) j["offset_stops"].push_back(offset_source_json(s));
  j["segments"] = json::array();
  for (const auto& seg : a.segments) j["segments"].push_back(segment_json(seg));
  j["checks"] = json::array();
  for (const auto& c : d.checks) j["checks"].push_back(check_json(c));
  j["marginal"] = d.marginal();
  if (d.calibration) j["calibration"] = calibration_json(*d.calibration);
  if (d.offset_registers) j["offset_registers"] = offset_registers_json(*d.offset_registers);
  if (d.samples_skipped) j["samples_skipped"] = *d.samples_skipped;
  if (d.self_test)
    j["self_test"] = {{"supported", d.self_test->supported},          {"passed", d.self_test->passed},
                      {"response_mps2", vec3(d.self_test->response_mps2)}, {"low_mps2", vec3(d.self_test->low_mps2)},
                      {"high_mps2", vec3(d.self_test->high_mps2)},      {"detail", d.self_test->detail}};
  if (d.self_test && d.self_test->factory_trim) j["self_test"]["factory_trim"] = *d.self_test->factory_trim;
  return j;
}

// The batch at a glance, for the line: counts, yield, and per model the spread of the offsets
// over the fixture (a shift of the whole batch is a process or a fixture problem, not a part's).
json summary_json(const std::vector<DeviceRecord>& devices) {
  int pass = 0, fail = 0, error = 0, marginal = 0;
  std::map<std::string, std::vector<Eigen::Vector3d>> offsets;
  for (const auto& d : devices) {
    pass += d.outcome == Outcome::pass;
    fail += d.outcome == Outcome::fail;
    error += d.outcome == Outcome::error || d.outcome == Outcome::aborted;
    marginal += d.marginal();
    if (d.analysed && d.outcome != Outcome::error) offsets[config::to_string(d.spec.model)].push_back(d.analysis.offsets_mps2);
  }
  json j = {{"duts", devices.size()}, {"pass", pass}, {"fail", fail}, {"error", error}, {"marginal", marginal}};
  j["yield"] = pass + fail > 0 ? json(double(pass) / double(pass + fail)) : json(nullptr);
  j["models"] = json::object();
  for (const auto& [model, v] : offsets) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sd = Eigen::Vector3d::Zero();
    for (const auto& o : v) mean += o;
    mean /= double(v.size());
    if (v.size() > 1) {
      for (const auto& o : v) sd += (o - mean).cwiseAbs2();
      sd = (sd / double(v.size() - 1)).cwiseSqrt();
    }
    j["models"][model] = {{"duts", v.size()}, {"offsets_mean_mps2", vec3(mean)}, {"offsets_std_mps2", vec3(sd)}};
  }
  return j;
}

}  // namespace

json to_json(const DeviceRecord& d) { return device_json(d); }

json to_json(const RunRecord& r) {
  json j;
  j["tool"] = {{"name", "tumblerig"}, {"version", tr::version::version()}, {"commit", tr::version::commit()}};
  j["recipe"] = r.recipe_name;
  j["recipe_file"] = r.recipe_file;
  j["rig"] = {{"kind", r.rig_kind}, {"station", r.station}};
  if (r.seed) j["rig"]["seed"] = *r.seed;
  const auto or_null = [](const std::string& v) { return v.empty() ? json(nullptr) : json(v); };
  if (!r.identity.recipe_sha256.empty()) {  // a screening run (analyze has no station, operator or lot)
    j["operator"] = or_null(r.identity.operator_name);
    j["lot"] = or_null(r.identity.lot);
    j["part_number"] = or_null(r.identity.part_number);
    j["inputs"] = {{"recipe_sha256", r.identity.recipe_sha256},
                   {"rig_config", r.identity.rig_file},
                   {"rig_config_sha256", r.identity.rig_sha256 ? json(*r.identity.rig_sha256) : json(nullptr)}};
  }
  if (r.started) j["started_utc"] = iso8601_utc(*r.started);
  if (r.finished) j["finished_utc"] = iso8601_utc(*r.finished);
  j["gravity"] = {{"value_mps2", r.gravity.value_mps2},
                  {"source", config::to_string(r.gravity.source)},
                  {"u_mps2", r.gravity.u_mps2}};
  if (r.gravity.site)
    j["gravity"]["site"] = {{"latitude_deg", r.gravity.site->latitude_deg}, {"height_m", r.gravity.site->height_m}};
  j["outcome"] = to_string(r.outcome);
  if (!r.error.empty()) j["error"] = r.error;
  j["timing"] = {{"rig_s", r.rig_s}, {"wall_s", r.wall_s}};
  j["motion"] = motion_json(r.motion);
  if (r.rig_check) j["rig_check"] = rig_check_json(*r.rig_check);
  if (r.capture) {
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(r.capture->fnv1a64));
    j["capture"] = {{"file", r.capture->file}, {"rows", r.capture->rows}, {"bytes", r.capture->bytes}, {"fnv1a64", hash}};
  }
  if (!r.dut_records.empty()) j["dut_records"] = r.dut_records;
  if (r.store) {
    j["store"] = {{"status", r.store->status}, {"db", r.store->db.empty() ? json(nullptr) : json(r.store->db)}};
    if (!r.store->error.empty()) j["store"]["error"] = r.store->error;
    if (r.store->status == "written") j["store"]["dut_tests"] = r.store->dut_tests;
  }
  j["summary"] = summary_json(r.devices);
  j["devices"] = json::array();
  for (const auto& d : r.devices) j["devices"].push_back(device_json(d));
  return j;
}

}  // namespace tr::sequencer
