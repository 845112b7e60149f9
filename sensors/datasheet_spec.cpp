#include "sensors/datasheet_spec.hpp"

#include "sensors/lsm9ds1_registers.hpp"
#include "sensors/mpu9250_registers.hpp"

namespace tr::sensors {

namespace {

const DatasheetSpec kMpu9250{
    config::ChipModel::mpu9250,
    "InvenSense PS-MPU-9250A-01 rev 1.0 (01/17/2014)",
    {{60, 60, 80}, "PS-MPU-9250A-01 rev 1.0 §3.2 Table 2, zero-g initial calibration tolerance (component level)"},
    {{3, 3, 3}, "PS-MPU-9250A-01 rev 1.0 §3.2 Table 2, sensitivity initial tolerance (component level)"},
    {{2, 2, 2}, "PS-MPU-9250A-01 rev 1.0 §3.2 Table 2, cross-axis sensitivity ±2 %; judged against the fitted "
                "non-orthogonality of the x–y and x–z sensing axes (cross_axis_xy|xz), which is C_ij + C_ji to "
                "first order"},
    {{300, 300, 300}, "PS-MPU-9250A-01 rev 1.0 §3.2 Table 2, noise power spectral density (low-noise mode); "
                      "RM-MPU-9250A-00 rev 1.6 ACCEL_CONFIG2 table gives the same 300 µg/√Hz for every DLPF setting"},
    {mpu9250::kSelfTestRatioMin, mpu9250::kSelfTestRatioMax, "ratio",
     "AN-MPU-9250A-03 rev 1.0 as InvenSense's eMPL driver applies it (inv_mpu.c accel_6500_self_test, criterion A: "
     "0.5 ≤ response / factory trim ≤ 1.5; criterion B without a trim code: 225..675 mg); PS §4.12 defers to the AN"},
};

const DatasheetSpec kLsm9ds1{
    config::ChipModel::lsm9ds1,
    "ST LSM9DS1 datasheet DocID025715 Rev 2",
    {{90, 90, 90}, "DocID025715 Rev 2 §2.1 Table 3, LA_TyOff typical zero-g offset accuracy (after soldering; "
                   "\"typical specifications are not guaranteed\")"},
    {{3, 3, 3}, "ASSUMPTION: DocID025715 Rev 2 Table 3 gives no sensitivity tolerance; ±3 % is taken from the "
                "MPU-9250 (PS-MPU-9250A-01 Table 2) so both parts are screened alike; set spec.lsm9ds1 from a "
                "population of good parts or ST's confirmation",
     true},
    {{2, 2, 2}, "ASSUMPTION: DocID025715 Rev 2 Table 3 gives no cross-axis sensitivity; ±2 % is taken from the "
                "MPU-9250 (PS-MPU-9250A-01 Table 2) so both parts are screened alike; set "
                "spec.lsm9ds1.cross_axis_tol_pct from a population of good parts or ST's confirmation",
     true},
    {{200, 200, 200}, "ASSUMPTION: DocID025715 Rev 2 gives no noise density; 200 µg/√Hz is a placeholder bracketed "
                      "by ST's LSM6DS-class parts (70..110 µg/√Hz) and the MPU-9250 (300 µg/√Hz); measure it",
     true},
    {lsm9ds1::kSelfTestMinMg, lsm9ds1::kSelfTestMaxMg, "mg",
     "ST's driver example STMems_Standard_C_drivers lsm9ds1_STdC/examples/lsm9ds1_self_test.c (min/max_st_xl_limit, "
     "±2 g, ODR 50 Hz); DocID025715 Table 3 gives no self-test window"},
};

}  // namespace

const DatasheetSpec& datasheet_spec(config::ChipModel model) {
  return model == config::ChipModel::mpu9250 ? kMpu9250 : kLsm9ds1;
}

EffectiveSpec effective_spec(config::ChipModel model, const config::SpecConfig& recipe_spec) {
  const DatasheetSpec& ds = datasheet_spec(model);
  const config::SpecOverride& o = model == config::ChipModel::mpu9250 ? recipe_spec.mpu9250 : recipe_spec.lsm9ds1;
  EffectiveSpec e;
  auto apply = [](std::array<double, 3>& out, const SpecFigure& base, const std::optional<std::array<double, 3>>& over) {
    out = over ? *over : base.value;
  };
  apply(e.bias_tol_mg, ds.bias_tol_mg, o.bias_tol_mg);
  apply(e.sensitivity_tol_pct, ds.sensitivity_tol_pct, o.sensitivity_tol_pct);
  apply(e.noise_density_ug_rthz, ds.noise_density_ug_rthz, o.noise_density_ug_rthz);
  e.cross_axis_tol_pct = o.cross_axis_tol_pct.value_or(ds.cross_axis_pct.value[0]);
  return e;
}

}  // namespace tr::sensors
