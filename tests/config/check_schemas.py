#!/usr/bin/env python3
"""Independent check of the JSON Schemas with Debian's python3-jsonschema (draft 2020-12).

  check_schemas.py SOURCE_DIR TUMBLERIG config   generated recipe/rig schemas against fixtures,
                                                 parser-accepted variants and tests/config/invalid
  check_schemas.py SOURCE_DIR TUMBLERIG report   report.schema.json: a sample, its layout pins, and
                                                 the report of a real run on the simulated rig
  check_schemas.py SOURCE_DIR TUMBLERIG dut      dut_record.schema.json: the per-DUT records of a real
                                                 run, mutations of one, and its shared definitions
                                                 against report.schema.json's
The parser's verdicts come from `tumblerig validate`, so schema and parser are compared, not two
copies of the same expectations.
"""
import copy
import json
import os
import shlex
import subprocess
import sys
import tempfile

from jsonschema import Draft202012Validator

SRC, MODE = sys.argv[1], sys.argv[3]
# TUMBLERIG_LAUNCHER: what runs a binary of another architecture (qemu-user in a cross-test).
TUMBLERIG = shlex.split(os.environ.get("TUMBLERIG_LAUNCHER", "")) + [sys.argv[2]]
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL:", msg)


def load(rel):
    with open(os.path.join(SRC, rel), encoding="utf-8") as f:
        return json.load(f)


def validator(name):
    schema = load("config/schemas/" + name)
    Draft202012Validator.check_schema(schema)
    return Draft202012Validator(schema)


def pointers(error):
    """Instance pointers an error (and its oneOf/anyOf branches) names; a missing or unknown key
    counts at the key itself, as the parser reports it."""
    out = set()
    base = "".join("/" + str(p) for p in error.absolute_path)
    out.add(base)
    if error.validator == "required" and isinstance(error.instance, dict):
        out |= {base + "/" + k for k in error.validator_value if k not in error.instance}
    if error.validator == "additionalProperties" and isinstance(error.instance, dict):
        known = error.schema.get("properties", {})
        out |= {base + "/" + k for k in error.instance if k not in known}
    for sub in error.context or []:
        out |= pointers(sub)
    return out


def errors(v, instance):
    return list(v.iter_errors(instance))


def parser(recipe_path, rig_path=None):
    """(accepted, pointers) from `tumblerig validate`."""
    args = TUMBLERIG + ["validate", recipe_path] + (["--rig", rig_path] if rig_path else [])
    r = subprocess.run(args, capture_output=True, text=True)
    ptrs = set()
    for line in r.stderr.splitlines():
        parts = line.split(": ")
        if len(parts) >= 3 and parts[1].startswith("/"):
            ptrs.add(parts[1])
    return r.returncode == 0, ptrs


def json_files(rel):
    d = os.path.join(SRC, rel)
    return sorted(os.path.join(d, f) for f in os.listdir(d) if f.endswith(".json"))


def house_rules(name, closed):
    root = load("config/schemas/" + name)
    if root.get("$schema") != "https://json-schema.org/draft/2020-12/schema":
        fail(name + ": not draft 2020-12")
    if "description" not in root:
        fail(name + ": no description")

    def described(s):
        if "description" in s:
            return True
        ref = s.get("$ref", "")
        target = root
        for part in ref[2:].split("/") if ref.startswith("#/") else []:
            target = target.get(part, {})
        return bool(ref) and "description" in target

    def walk(s, where):
        if not isinstance(s, dict):
            return
        for k, p in s.get("properties", {}).items():
            if not described(p):
                fail(f"{name}: {where}/properties/{k} has no description")
            walk(p, f"{where}/properties/{k}")
        if closed and s.get("type") == "object" and "properties" in s and s.get("additionalProperties") is not False:
            fail(f"{name}: {where} is not closed")
        for k in ("items", "additionalProperties", "propertyNames", "if", "then", "else", "not"):
            walk(s.get(k), f"{where}/{k}")
        for k in ("prefixItems", "allOf", "anyOf", "oneOf"):
            for i, sub in enumerate(s.get(k, [])):
                walk(sub, f"{where}/{k}/{i}")
        for k, d in s.get("$defs", {}).items():
            walk(d, f"{where}/$defs/{k}")

    walk(root, "#")


def expect_valid(v, instance, what):
    for e in errors(v, instance):
        fail(f"{what}: {'/'.join(map(str, e.absolute_path))}: {e.message}")


# Rules only the parser checks (uniqueness, cross-references, derived rates); the schema documents
# them in descriptions and must accept these files.
CANNOT_EXPRESS = {
    "recipe_duplicate_id.json", "recipe_duplicate_address.json", "recipe_offset_stop_not_in_schedule.json",
    "recipe_duplicate_axis.json", "recipe_duplicate_stop.json", "rig_duplicate_device.json", "rig_step_rate.json",
}
# Rules across keys (exactly one of gravity_mps2 and site) that a schema states at the document's
# root (oneOf), while the parser names the key: the schema must reject them there.
AT_ROOT = {"recipe_gravity_and_site.json"}


def no_duplicate_keys(pairs):
    keys = [k for k, _ in pairs]
    if len(keys) != len(set(keys)):
        raise ValueError("duplicate key")
    return dict(pairs)


def check_config():
    recipe_v, rig_v = validator("recipe.schema.json"), validator("rig.schema.json")
    house_rules("recipe.schema.json", True)
    house_rules("rig.schema.json", True)
    paper = os.path.join(SRC, "fixtures/recipes/paper_procedure.json")

    recipes, rigs = json_files("fixtures/recipes"), json_files("fixtures/rigs")
    if len(recipes) < 2 or len(rigs) < 3:
        fail("fixtures missing")
    for f in recipes:
        expect_valid(recipe_v, json.load(open(f)), f)
    for f in rigs:
        expect_valid(rig_v, json.load(open(f)), f)

    with tempfile.TemporaryDirectory() as tmp:
        def write(doc, name):
            path = os.path.join(tmp, name)
            with open(path, "w", encoding="utf-8") as f:
                json.dump(doc, f, ensure_ascii=False)
            return path

        # Documents the parser accepts validate too.
        r = json.load(open(paper))
        r["devices"][0]["address"] = 104
        r["devices"][1]["address"] = "0X6A"
        r["capture"].update({"range_g": 16, "bandwidth_hz": 44, "settle_s": 0, "samples": 2.0})
        r["limits"].update({"g_norm_corrected_mean_tol_mps2": 0.05, "offset_abs_max_mps2": 1})
        r["offset_stops"] = {"x": {"segment": "Y", "angle_deg": 90}}
        r["segments"][0]["angles_deg"] = [-720, 720, 0.5]
        # validate also checks the stops against the rig's travel: give the bounds room.
        wide = write({"kind": "sim", "table": {"max_travel_deg": 1000}}, "wide.json")
        ok, ptrs = parser(write(r, "variant.json"), wide)
        if not ok:
            fail(f"parser rejects the recipe variant at {ptrs}")
        expect_valid(recipe_v, r, "recipe variant")
        for i, rig in enumerate([
                {"kind": "sim"},
                {"kind": "sim", "station": "x", "changeover": "remount", "seed": 0, "gravity_mps2": 9.5,
                 "devices": [{"bus": "i2c-1", "address": 3, "model": "lsm9ds1", "who_am_i": 255}],
                 "table": {"home": {"name": "HOME"}}, "sim": {}},
                {"kind": "linux", "station": "s", "table": {"step": {"offset": 1}, "dir": {"name": "D"},
                                                            "enable": {"chip": "gpiochip2", "offset": 0}},
                 "buses": {}}]):
            path = write(rig, f"rig{i}.json")
            # A sim rig with its own devices must simulate the recipe's: give it a matching recipe.
            rr = copy.deepcopy(r)
            rr["segments"][0]["angles_deg"] = [-700, 700, 0.5]
            rr["devices"] = [{"id": "d", "model": "lsm9ds1", "bus": "i2c-1", "address": 3}]
            ok, ptrs = parser(write(rr, "for_rig.json"), path)
            if not ok:
                fail(f"parser rejects rig variant {i} at {ptrs}")
            expect_valid(rig_v, rig, f"rig variant {i}")

        # The recipe name is a folder name: schema pattern and parser agree on every case.
        base = json.load(open(paper))
        for name in ["a", "paper_procedure", "EOL-8dut.v2", "...", ".hidden", "x..", "n" * 64, "x/../y", "..", ".",
                     "", "a b", "/abs", "a\\b", "µ", "..\n", "ok\n", "n" * 65]:
            doc = dict(base, name=name)
            ok, _ = parser(write(doc, "name.json"))
            errs = errors(recipe_v, doc)
            if (not errs) != ok:
                fail(f"name {name!r}: parser {'accepts' if ok else 'rejects'}, schema "
                     f"{'accepts' if not errs else 'rejects'}")
            for e in errs:
                if list(e.absolute_path) != ["name"]:
                    fail(f"name {name!r}: schema issue at {list(e.absolute_path)}")

    # Every invalid example: the schema rejects it at the places the parser names, or (for rules a
    # schema cannot express) accepts it.
    for path in json_files("tests/config/invalid"):
        name = os.path.basename(path)
        try:
            doc = json.load(open(path, encoding="utf-8"), object_pairs_hook=no_duplicate_keys)
        except ValueError:
            continue  # not JSON or duplicate keys: load_json_file's job, tested in C++
        is_rig = name.startswith("rig_")
        ok, ptrs = parser(paper, path) if is_rig else parser(path)
        if ok or not ptrs:
            fail(f"{name}: parser accepts it")
            continue
        errs = errors(rig_v if is_rig else recipe_v, doc)
        if name in CANNOT_EXPRESS:
            for e in errs:
                fail(f"{name}: schema rejects what it cannot express: {e.message}")
            continue
        if not errs:
            fail(f"{name}: schema accepts what the parser rejects")
            continue
        places = set().union(*(pointers(e) for e in errs))
        if name in AT_ROOT:
            if "" not in places:
                fail(f"{name}: schema has no issue at the root (it has {sorted(places)})")
            continue
        for p in ptrs:
            if p not in places:
                fail(f"{name}: schema has no issue at {p} (it has {sorted(places)})")


SAMPLE_REPORT = json.loads(r"""{
  "tool": {"name": "tumblerig", "version": "0.1.0", "commit": "c3beb52e5c0b"},
  "recipe": "paper_procedure", "recipe_file": "fixtures/recipes/paper_procedure.json",
  "rig": {"kind": "sim", "station": "sim-station", "seed": 2019},
  "outcome": "FAIL",
  "timing": {"rig_s": 812.5, "wall_s": 3.2},
  "devices": [{
    "id": "mpu", "model": "mpu9250", "bus": "i2c-1", "address": "0x68", "outcome": "FAIL",
    "odr_hz": 100, "bandwidth_hz": 44, "range_g": 2,
    "offsets_mps2": [0.34, 0.288, 0.275],
    "offset_stops": [{"segment": "Z", "angle_deg": 90}, {"segment": "Z", "angle_deg": 0}, {"segment": "Y", "angle_deg": 0}],
    "segments": [{
      "axis": "Z",
      "stops": [{"angle_deg": 0, "mean_mps2": [0.34, 9.9, 0.27], "std_mps2": [0.01, 0.01, 0.02],
                 "g_norm_mps2": 9.91, "g_norm_corrected_mps2": 9.81, "samples": 500,
                 "n_eff": 431.2}],
      "g_norm": {"mean": 9.9, "std": 0.3}, "g_norm_corrected": {"mean": 9.812, "std": 0.01}
    }],
    "checks": [{"name": "g_norm_std", "segment": "Z", "value": 0.3, "limit": 0.5, "units": "m/s^2",
                "comparison": "<=", "passed": true},
               {"name": "g_norm_corrected_std", "segment": "all", "value": 0.07, "limit": 0.06, "units": "m/s^2",
                "comparison": "<=", "passed": false}]
  }, {
    "id": "lsm", "model": "lsm9ds1", "bus": "i2c-1", "address": "0x6a", "outcome": "ERROR",
    "error": "WHO_AM_I 0x00, expected 0x68", "odr_hz": null, "bandwidth_hz": null, "range_g": null,
    "offsets_mps2": [null, null, null],
    "offset_stops": [{"segment": "Z", "angle_deg": 90}, {"segment": "Z", "angle_deg": 0}, {"segment": "Y", "angle_deg": 0}],
    "segments": [], "checks": []
  }]
}""")

D0 = ("devices", 0)
MUTATIONS = [  # (pointer that must get an issue, path to the parent, key, new value or None to delete)
    ("/tool/version", ("tool",), "version", None),
    ("/tool/commit", ("tool",), "commit", None),
    ("/recipe", (), "recipe", {"name": "x"}),
    ("/recipe_file", (), "recipe_file", None),
    ("/rig/station", ("rig",), "station", None),
    ("/rig/kind", ("rig",), "kind", "replay"),
    ("/rig/seed", ("rig",), "seed", -1),
    ("/outcome", (), "outcome", "OK"),
    ("/error", (), "error", 5),
    ("/timing/wall_s", ("timing",), "wall_s", None),
    ("/devices/0/address", D0, "address", 104),
    ("/devices/0/outcome", D0, "outcome", "ABORTED"),
    ("/devices/0/model", D0, "model", "bmi160"),
    ("/devices/0/offsets_mps2", D0, "offsets_mps2", [1, 2]),
    ("/devices/0/offset_stops/1/angle_deg", D0 + ("offset_stops", 1), "angle_deg", None),
    ("/devices/0/range_g", D0, "range_g", None),
    ("/devices/0/segments/0/axis", D0 + ("segments", 0), "axis", "W"),
    ("/devices/0/segments/0/g_norm_corrected/std", D0 + ("segments", 0, "g_norm_corrected"), "std", None),
    ("/devices/0/segments/0/stops/0/samples", D0 + ("segments", 0, "stops", 0), "samples", 1.5),
    ("/devices/0/segments/0/stops/0/std_mps2", D0 + ("segments", 0, "stops", 0), "std_mps2", 0.1),
    ("/devices/0/checks/0/segment", D0 + ("checks", 0), "segment", "Z+Y"),
    ("/devices/0/checks/0/passed", D0 + ("checks", 0), "passed", "yes"),
    ("/devices/0/checks/1/units", D0 + ("checks", 1), "units", None),
    ("/devices/0/checks/1/comparison", D0 + ("checks", 1), "comparison", "le"),
]


def check_report():
    v = validator("report.schema.json")
    house_rules("report.schema.json", False)
    expect_valid(v, SAMPLE_REPORT, "sample report")
    extended = copy.deepcopy(SAMPLE_REPORT)  # the report will be extended: additional properties are fine
    extended["operator"] = "anna"
    extended["devices"][0]["serial"] = "A123"
    extended["devices"][0]["segments"][0]["stops"][0]["temperature_c"] = 24.5
    expect_valid(v, extended, "extended report")
    analyzed = copy.deepcopy(SAMPLE_REPORT)  # `tumblerig analyze`: no rig, the capture file as station
    analyzed["rig"] = {"kind": "recorded", "station": "runs/x/capture.csv"}
    expect_valid(v, analyzed, "analyzed report")
    for pointer, parent, key, value in MUTATIONS:
        r = copy.deepcopy(SAMPLE_REPORT)
        obj = r
        for p in parent:
            obj = obj[p]
        if value is None:
            del obj[key]
        else:
            obj[key] = value
        places = set().union(set(), *(pointers(e) for e in errors(v, r)))
        if pointer not in places:
            fail(f"report mutation: no issue at {pointer} (issues at {sorted(places)})")
    # The report of a real run (the default screening on the simulated rig).
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        r = subprocess.run(TUMBLERIG + ["run", os.path.join(SRC, "fixtures/recipes/eol_8dut.json"), "--out", out, "-q",
                                        "--no-serials"],
                           capture_output=True, text=True, stdin=subprocess.DEVNULL)
        if r.returncode not in (0, 1):
            fail(f"tumblerig run exited {r.returncode}: {r.stderr}")
        else:
            expect_valid(v, json.load(open(os.path.join(out, "report.json"))), "report.json of a run")


def check_dut_record():
    v = validator("dut_record.schema.json")
    house_rules("dut_record.schema.json", False)
    # The check, calibration and self-test definitions are the report's: copies that must not drift.
    dut, report = load("config/schemas/dut_record.schema.json"), load("config/schemas/report.schema.json")
    dev = report["properties"]["devices"]["items"]["properties"]
    for key in ("checks", "socket", "attempt"):
        if dut["properties"][key] != dev[key]:
            fail(f"dut_record.schema.json: {key} differs from report.schema.json's devices[].{key}")
    for key in ("calibration", "self_test"):
        if dut["properties"][key]["anyOf"][1] != dev[key]:
            fail(f"dut_record.schema.json: {key} differs from report.schema.json's devices[].{key}")
    if dut["properties"]["tool"] != report["properties"]["tool"]:
        fail("dut_record.schema.json: tool differs from report.schema.json's")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        serials = []
        for i in range(1, 9):
            serials += ["--serial", f"dut{i}=SN{i:04d}"]
        r = subprocess.run(TUMBLERIG + ["run", os.path.join(SRC, "fixtures/recipes/eol_8dut.json"), "--out", out, "-q",
                                        "--operator", "anna", "--lot", "L1",
                                        "--db", os.path.join(tmp, "store.db")] + serials,
                           capture_output=True, text=True, stdin=subprocess.DEVNULL)
        if r.returncode != 0:
            fail(f"tumblerig run exited {r.returncode}: {r.stderr}")
            return
        expect_valid(validator("report.schema.json"), json.load(open(os.path.join(out, "report.json"))),
                     "report.json of a run with serials")
        names = sorted(os.listdir(os.path.join(out, "duts")))
        if len(names) != 8:
            fail(f"expected 8 per-DUT records, found {names}")
        records = [json.load(open(os.path.join(out, "duts", n))) for n in names]
        for n, rec in zip(names, records):
            expect_valid(v, rec, "duts/" + n)
        rec = records[0]
        for pointer, key, value in [("/serial", "serial", "a/b"), ("/serial", "serial", None),
                                    ("/socket/number", ("socket", "number"), 0), ("/attempt", "attempt", 0),
                                    ("/started_utc", "started_utc", "2026-12-12 10:15"),
                                    ("/recipe/sha256", ("recipe", "sha256"), "ABC"),
                                    ("/outcome", "outcome", "ABORTED"), ("/checks/0/passed", ("checks", 0, "passed"), "y"),
                                    ("/chip/who_am_i", ("chip", "who_am_i"), "71"), ("/marginal", "marginal", None)]:
            m = copy.deepcopy(rec)
            obj, path = m, key if isinstance(key, tuple) else (key,)
            for p in path[:-1]:
                obj = obj[p]
            if value is None:
                del obj[path[-1]]
            else:
                obj[path[-1]] = value
            places = set().union(set(), *(pointers(e) for e in errors(v, m)))
            if pointer not in places:
                fail(f"dut record mutation: no issue at {pointer} (issues at {sorted(places)})")


{"config": check_config, "report": check_report, "dut": check_dut_record}[MODE]()
print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
