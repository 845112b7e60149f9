// tumblerig: end-of-line screening of MEMS accelerometers on a stepper turntable.
//   tumblerig run RECIPE [--rig RIG.json] [--out DIR [--overwrite]]
//                 (--serial SOCKET=SN ... | --serials FILE | --no-serials | a terminal prompt) [--operator O] [--lot L]
//   tumblerig serve [--rig RIG] [--recipe RECIPE] [--listen ADDR:PORT] [--db LOC]   (the operator panel)
//   tumblerig validate RECIPE [--rig RIG.json]
//   tumblerig analyze CAPTURE.csv --recipe RECIPE [--out DIR]
//   tumblerig limits RECIPE [--parts N] [--false-reject A] [--seed S]
//   tumblerig design RECIPE [--u-fraction F] [--cross-u-fraction F] [--noise-u-fraction F]
//                           [--nack-escape P] [--out FILE] [--name NAME] [--parts N]
//   tumblerig db sync [DIR...] [--db LOC] [--rig RIG]
//   tumblerig yield [--since T] [--station S] [--model M] [--lot L] [--db LOC | --rig RIG] [--json]
//   tumblerig spc CHECK [--segment S] [--last N] [--since T] [--station S] [--model M] [--lot L]
//                 [--db LOC | --rig RIG] [--json]
//   tumblerig probe [--rig RIG] [--recipe RECIPE] | home --rig RIG | jog --rig RIG --axis NAME --deg D
// Exit codes: sequencer/exit_codes.hpp.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>

#include "app/commands.hpp"
#include "sequencer/exit_codes.hpp"
#include "version/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tumblerig: hardware-in-the-loop screening of MEMS accelerometers on a turntable"};
  app.require_subcommand(1);
  app.fallthrough();  // global flags (-q) may follow the subcommand
  tr::app::Options o;
  // The commit as well as the version: a station's binary is built from a checkout, often between
  // releases, and the version alone would not say which code screened the parts.
  app.set_version_flag("--version", std::string("tumblerig ") + tr::version::version() + " (commit " +
                                        tr::version::commit() + ")");
  app.add_flag("-q,--quiet", o.quiet, "Only warnings, errors and the verdict lines");

  auto* run = app.add_subcommand("run", "Run a screening recipe on the rig (built-in simulated rig without --rig)");
  run->add_option("recipe", o.recipe, "Recipe JSON")->required();
  run->add_option("--rig", o.rig, "Rig config JSON (kind sim or linux)");
  run->add_option("--out", o.out, "Output folder (default: a new folder under ./runs/)");
  run->add_flag("--overwrite", o.overwrite,
                "--out holds an earlier run's outputs: move them into DIR/earlier/ (then earlier-2/, ...) first; without it: exit 2");
  run->add_option("--capture-mode", o.capture_mode, "fifo or poll (overrides the recipe's capture.mode)")
      ->check(CLI::IsMember({"poll", "fifo"}));
  run->add_option("--junit", o.junit, "Also write the verdicts as JUnit XML to this file (for CI)");
  run->add_flag("--write-offsets", o.write_offsets,
                "Write the measured offsets into MPU-9250 offset registers and verify them");
  run->add_option("--serial", o.serials, "SOCKET=SERIAL: the serial of the part in a socket (repeatable); socket "
                                         "labels from the rig config's sockets, else the recipe's device ids")
      ->allow_extra_args(false);  // one SOCKET=SN per --serial: a recipe path after it stays the recipe
  run->add_option("--serials", o.serials_file, "CSV file with the header socket,serial and one SOCKET,SERIAL per line");
  run->add_flag("--no-serials", o.no_serials,
                "A lab run: no serials, no per-DUT records (without serials, a terminal is asked, else exit 2)");
  run->add_option("--operator", o.operator_name, "Who runs the station (into report and per-DUT records)");
  run->add_option("--lot", o.lot, "The lot (batch) the parts come from (into report and per-DUT records)");
  run->add_option("--db", o.db, "Results store: a SQLite path or a postgresql:// URI (default: the rig config's store.db)");
  run->add_flag("--retest", o.retest, "Test a serial that already passed (within the recipe's retest.max_attempts)");

  auto* serve = app.add_subcommand(
      "serve", "The operator panel: a local web page to scan serials, Start/Stop runs and see live progress and verdicts");
  serve->add_option("--recipe", o.recipe, "Recipe JSON the panel runs (needed: the fixture map is its devices)");
  serve->add_option("--rig", o.rig, "Rig config JSON (default: the built-in simulated rig)");
  serve->add_option("--listen", o.listen,
                    "ADDR:PORT (default 127.0.0.1:8080); any other address needs a token (rig panel_token or "
                    "TUMBLERIG_PANEL_TOKEN)");
  serve->add_option("--db", o.db, "Results store the runs write to and the shift's yield reads (default: the rig config's store.db)");
  serve->add_option("--capture-mode", o.capture_mode, "fifo or poll (overrides the recipe's capture.mode)")
      ->check(CLI::IsMember({"poll", "fifo"}));

  auto* validate = app.add_subcommand("validate", "Check a recipe (and rig config) without touching the rig");
  validate->add_option("recipe", o.recipe, "Recipe JSON")->required();
  validate->add_option("--rig", o.rig, "Rig config JSON");

  auto* analyze = app.add_subcommand("analyze", "Analyse a recorded capture.csv with a recipe's limits (no rig)");
  analyze->add_option("capture", o.capture, "capture.csv")->required();
  analyze->add_option("--recipe", o.recipe, "Recipe JSON")->required();
  analyze->add_option("--junit", o.junit, "Also write the verdicts as JUnit XML to this file (for CI)");
  analyze->add_option("--out", o.out, "Output folder for report.json (default: a new folder under ./runs/)");
  analyze->add_flag("--overwrite", o.overwrite, "--out holds an earlier report.json: move it into DIR/earlier/ (then earlier-2/, ...) first");

  auto* probe = app.add_subcommand("probe", "Probe every configured bus/address: WHO_AM_I, model, self-test");
  probe->add_option("--rig", o.rig, "Rig config JSON (default: the built-in simulated rig)");
  probe->add_option("--recipe", o.recipe, "Probe this recipe's devices (default: the rig's devices, or a scan)");

  auto* home = app.add_subcommand("home", "Home the table (and flip) axis on the home switch, then disable");
  home->add_option("--rig", o.rig, "Rig config JSON");

  auto* jog = app.add_subcommand("jog", "Home an axis, then move it by --deg and disable");
  jog->add_option("--rig", o.rig, "Rig config JSON");
  jog->add_option("--axis", o.axis, "table or flip")->check(CLI::IsMember({"table", "flip"}));
  jog->add_option("--deg", o.jog_deg, "Relative move in degrees")->required();

  auto* limits = app.add_subcommand(
      "limits", "Propose the paper's checks' limits from a simulated population of in-spec parts (no rig)");
  limits->add_option("recipe", o.recipe, "Recipe JSON")->required();
  limits->add_option("--parts", o.parts, "Uniform in-spec parts per model (default 500)");
  limits->add_option("--false-reject", o.false_reject, "False-reject rate the limits are proposed at (default 0.001)");
  limits->add_option("--seed", o.seed, "Seed of the population (default 2026)");

  auto* design = app.add_subcommand(
      "design", "Choose the stops, samples and rate of least predicted rig time that meet target uncertainties");
  design->add_option("recipe", o.recipe, "Recipe JSON (devices, spec, stillness gate; its schedule is the reference)")
      ->required();
  design->add_option("--rig", o.rig, "Sim rig config JSON (motion limits; default: the built-in simulated rig)");
  design->add_option("--u-fraction", o.design_u_fraction,
                     "u of bias_* and sensitivity_* at most this fraction of the half-tolerance (default 0.01)");
  design->add_option("--cross-u-fraction", o.design_cross_u_fraction,
                     "u of cross_axis_* at most this fraction of its tolerance (default 0.05)");
  design->add_option("--noise-u-fraction", o.design_noise_u_fraction,
                     "u of noise_density_* at most this fraction of the typical density (default 0.05)");
  design->add_option("--nack-escape", o.design_nack_escape,
                     "Largest probability that a chip NACKing 0.1 % of its transfers passes (default 0.001)");
  design->add_option("--out", o.out, "Write the designed recipe here, with limits derived for it");
  design->add_option("--name", o.name, "The designed recipe's name (default: the input's + _designed)");
  design->add_option("--parts", o.parts, "In-spec parts per model for its limits (default 500; 0: keep the input's)");
  design->add_option("--seed", o.seed, "Seed of the limits' population (default 2026)");

  auto* db = app.add_subcommand("db", "The results store");
  db->require_subcommand(1);
  auto* db_sync = db->add_subcommand("sync", "Upload the queued runs (store.pending) into the store and clear them");
  db_sync->add_option("dirs", o.sync_dirs, "Folders holding queued run folders (default: ./runs)");
  db_sync->add_option("--db", o.db, "Results store (default: the rig config's store.db)");
  db_sync->add_option("--rig", o.rig, "Rig config JSON whose store.db to use");
  // yield and spc read the results store; both take the same filters.
  const auto store_filters = [&o](CLI::App* c) {
    c->add_option("--db", o.db, "Results store: a SQLite file or a postgresql:// URI (default: the rig config's store.db)");
    c->add_option("--rig", o.rig, "Rig config JSON whose store.db to read (default: the built-in sim rig's, ./tumblerig.db)");
    c->add_option("--since", o.since, "Only DUT tests started at or after this UTC time (YYYY-MM-DD or YYYY-MM-DDTHH:MM:SSZ)");
    c->add_option("--station", o.station, "Only this station's DUT tests");
    c->add_option("--model", o.model, "Only this device model's DUT tests (mpu9250, lsm9ds1)");
    c->add_option("--lot", o.lot, "Only this lot's DUT tests");
    c->add_flag("--json", o.json, "JSON on stdout instead of the table");
  };
  auto* yield = app.add_subcommand(
      "yield", "Yield from the results store: tested, FPY, LPY, failing checks' Pareto, per socket and station");
  store_filters(yield);
  auto* spc = app.add_subcommand(
      "spc", "SPC of one check over the last N DUT tests: mean, std, Cp/Cpk, I-MR chart, Western Electric rules 1 and 4");
  spc->add_option("check", o.check, "Check name (as in report.json's checks)")->required();
  spc->add_option("--segment", o.segment, "The segment (Z, Y, X, all) of a check measured on several");
  spc->add_option("--last", o.last, "The last N DUT tests with a value (default 100)");
  store_filters(spc);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? tr::sequencer::kExitPass : tr::sequencer::kExitInvalidInput;
  }
  spdlog::set_pattern("%H:%M:%S.%e %^%l%$ %v");
  spdlog::set_level(o.quiet ? spdlog::level::warn : spdlog::level::info);

  if (*run) return tr::app::cmd_run(o);
  if (*serve) return tr::app::cmd_serve(o);
  if (*validate) return tr::app::cmd_validate(o);
  if (*analyze) return tr::app::cmd_analyze(o);
  if (*probe) return tr::app::cmd_probe(o);
  if (*home) return tr::app::cmd_home(o);
  if (*jog) return tr::app::cmd_jog(o);
  if (*limits) return tr::app::cmd_limits(o);
  if (*design) return tr::app::cmd_design(o);
  if (*db_sync) return tr::app::cmd_db_sync(o);
  if (*yield) return tr::app::cmd_yield(o);
  if (*spc) {
    o.segment_given = spc->count("--segment") > 0;
    return tr::app::cmd_spc(o);
  }
  return tr::sequencer::kExitInvalidInput;
}
