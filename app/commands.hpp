#pragma once
// The subcommands of the tumblerig CLI; each returns the process exit code (sequencer/exit_codes.hpp).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/serials.hpp"
#include "config/rig_config.hpp"
#include "sequencer/exit_codes.hpp"
#include "sequencer/progress.hpp"
#include "sequencer/record.hpp"

namespace tr::app {

struct Options {
  std::string recipe, rig, out, capture, capture_mode, axis = "table";
  double jog_deg = 0;
  std::string junit;  // also write the verdicts as JUnit XML here
  bool quiet = false, write_offsets = false;
  bool overwrite = false;  // --out: move an earlier run's outputs aside instead of refusing
  // limits: uniform in-spec parts per model, the false-reject rate the proposal is made at, the draw
  int parts = 500;
  double false_reject = 0.001;
  uint64_t seed = 2026;
  // design: target uncertainties (fractions of the tolerance) and the designed recipe's name
  double design_u_fraction = 0.01, design_cross_u_fraction = 0.05, design_noise_u_fraction = 0.05;
  double design_nack_escape = 1e-3;
  std::string name;
  // run: DUT identity (app/serials.hpp) and who screens which lot
  std::vector<std::string> serials;  // --serial SOCKET=SN, repeatable
  std::string serials_file;          // --serials FILE
  bool no_serials = false;           // --no-serials: a lab run
  std::string operator_name, lot;
  // run, db sync: --db below overrides the rig config's store.db
  bool retest = false;                 // run: test a serial that already passed
  std::vector<std::string> sync_dirs;  // db sync: where queued run folders are (default ./runs)
  // yield, spc: the results store and which of its DUT tests (lot above is a filter too)
  std::string db;  // --db: a SQLite path or a postgresql:// URI ("" = the default store)
  std::string since, station, model;
  bool json = false;
  std::string check, segment;  // spc
  bool segment_given = false;  // --segment '' names the record's null segment
  int64_t last = 100;          // spc --last N
  std::string listen = "127.0.0.1:8080";  // serve: ADDR:PORT
};

// The screening run that `tumblerig run` and the operator panel (`tumblerig serve`) both make: load
// and check the inputs, give every socket its serial, create the run folder, build the station,
// run the sequencer, write the outputs. One function, so the panel writes exactly what `run` writes.
struct ScreeningHooks {
  std::function<void(const std::string& dir)> folder_ready;  // the run folder exists; nothing moved yet
  sequencer::ProgressHook progress;                            // after every stop
};
struct ScreeningResult {
  std::string refused;  // why nothing was moved (invalid input, serials, output folder): exit 2
  std::string dir;      // the run folder
  std::optional<sequencer::RunRecord> record;
  int exit_code = sequencer::kExitInvalidInput;
};
ScreeningResult screen_fixture(const Options& o, const Prompt& prompt, const ScreeningHooks& hooks);

int cmd_run(const Options& o);
int cmd_serve(const Options& o);
// The results store a run writes to: --db, else the rig config's store.db.
std::string store_locator(const Options& o, const config::RigConfig& rig);  // app/panel_server.cpp
// The same for the commands that only read or sync the store (db sync, yield, spc): --db, else the
// store.db of --rig's config, else the built-in sim rig's (./tumblerig.db). nullopt, with the
// config's error printed, when --rig cannot be loaded.
std::optional<std::string> store_locator(const Options& o);
int cmd_validate(const Options& o);
int cmd_analyze(const Options& o);
int cmd_probe(const Options& o);
int cmd_home(const Options& o);
int cmd_jog(const Options& o);
int cmd_limits(const Options& o);
int cmd_design(const Options& o);
int cmd_db_sync(const Options& o);
int cmd_yield(const Options& o);
int cmd_spc(const Options& o);

}  // namespace tr::app
