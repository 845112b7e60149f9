#pragma once
// The recipe format, described once (see fields.hpp): every key, its type, unit, range, default and
// description. recipe_parser.cpp reads with these tables; the schema and README are generated.
#include "config/fields.hpp"

namespace tr::config {

const Table& recipe_table();       // the document
const Table& device_table();       // devices[]
const Table& segment_table();      // segments[]
const Table& capture_table();      // capture
const Table& limits_table();       // limits
const Table& calibration_table(); // calibration: model
const Table& spec_table();         // spec: method, noise_k, per-model overrides
const Table& spec_mpu9250_table(); // spec.mpu9250
const Table& spec_lsm9ds1_table(); // spec.lsm9ds1
const Table& offset_stops_table(); // offset_stops: x, y, z
const Table& site_table();         // site: latitude_deg, height_m
const Table& offset_stop_table();  // offset_stops.x and its siblings
const Table& dut_table();          // dut: serial_pattern, part_number
const Table& retest_table();       // retest: max_attempts

// Every recipe table, in the order the README lists them.
std::vector<const Table*> recipe_tables();

}  // namespace tr::config
