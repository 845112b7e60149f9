#include "sequencer/dut_record.hpp"

#include <filesystem>
#include <stdexcept>

#include "sequencer/record_json.hpp"
#include "sequencer/utc_time.hpp"
#include "sequencer/whole_file.hpp"
#include "version/version.hpp"

namespace tr::sequencer {

using nlohmann::json;

namespace {
json or_null(const std::string& v) { return v.empty() ? json(nullptr) : json(v); }
}  // namespace

std::string dut_record_name(const RunRecord& r, const DeviceRecord& d) {
  return d.identity.serial + "." + file_stamp_utc(r.started.value()) + ".json";
}

json dut_record_json(const RunRecord& r, const DeviceRecord& d) {
  // The device's part of the report, so checks, calibration and self-test read exactly as there.
  const json dev = to_json(d);
  json j;
  j["record"] = "tumblerig DUT test";
  j["record_version"] = 1;
  j["serial"] = d.identity.serial;
  j["part_number"] = or_null(r.identity.part_number);
  j["station"] = r.station;
  j["socket"] = {{"label", d.identity.socket_label}, {"number", d.identity.socket_number}};
  j["operator"] = or_null(r.identity.operator_name);
  j["lot"] = or_null(r.identity.lot);
  j["attempt"] = d.identity.attempt;
  if (!d.identity.attempt_confirmed) j["attempt_confirmed"] = false;
  j["started_utc"] = iso8601_utc(r.started.value());
  j["finished_utc"] = r.finished ? json(iso8601_utc(*r.finished)) : json(nullptr);
  j["outcome"] = to_string(d.outcome);
  if (!d.error.empty()) j["error"] = d.error;
  j["marginal"] = d.marginal();
  j["run_outcome"] = to_string(r.outcome);
  j["device"] = {{"id", d.spec.id}, {"model", dev["model"]}, {"bus", d.spec.bus}, {"address", dev["address"]}};
  j["chip"] = {{"who_am_i", dev.contains("who_am_i") ? dev["who_am_i"] : json(nullptr)},
               {"factory_trim", d.self_test && d.self_test->factory_trim ? json(*d.self_test->factory_trim)
                                                                          : json(nullptr)}};
  j["checks"] = dev["checks"];
  j["calibration"] = dev.contains("calibration") ? dev["calibration"] : json(nullptr);
  j["self_test"] = dev.contains("self_test") ? dev["self_test"] : json(nullptr);
  j["tool"] = {{"name", "tumblerig"}, {"version", tr::version::version()}, {"commit", tr::version::commit()}};
  j["recipe"] = {{"name", r.recipe_name}, {"file", r.recipe_file}, {"sha256", r.identity.recipe_sha256}};
  j["rig_config"] = {{"file", r.identity.rig_file},
                     {"sha256", r.identity.rig_sha256 ? json(*r.identity.rig_sha256) : json(nullptr)}};
  return j;
}

namespace {

class DutRecordSink : public RecordSink {
 public:
  explicit DutRecordSink(std::string dir) : dir_(std::move(dir)) {}
  std::string name() const override { return "per-DUT records"; }

  void run_finished(RunRecord& r) override {
    if (!r.started) return;  // no screening ran
    std::string failed;
    for (const auto& d : r.devices) {
      if (d.identity.serial.empty()) continue;
      const std::string name = dut_record_name(r, d);
      try {
        std::error_code ec;
        std::filesystem::create_directory(dir_, ec);
        if (ec) throw std::runtime_error("cannot create " + dir_ + ": " + ec.message());
        write_whole_file(dir_ + "/" + name, dut_record_json(r, d).dump(2) + "\n", Replace::never);
        r.dut_records.push_back(std::filesystem::path(dir_).filename().string() + "/" + name);
      } catch (const std::exception& e) {
        failed += (failed.empty() ? "" : "; ") + std::string(e.what());
      }
    }
    if (failed.empty()) return;
    if (r.outcome != Outcome::aborted) r.outcome = Outcome::error;
    r.error += (r.error.empty() ? "" : "; ") + std::string("per-DUT record not written: ") + failed;
    throw std::runtime_error(failed);
  }

 private:
  std::string dir_;
};

}  // namespace

std::unique_ptr<RecordSink> dut_record_sink(const std::string& dir) { return std::make_unique<DutRecordSink>(dir); }

}  // namespace tr::sequencer
