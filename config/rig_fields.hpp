#pragma once
// The rig config format, described once (see fields.hpp). rig_config_parser.cpp reads with these
// tables; the schema and README are generated from them.
#include "config/fields.hpp"

namespace tr::config {

const Table& rig_table();         // top-level keys of both kinds (Field::only_kind marks one-kind keys)
const Table& axis_table();        // table / flip
const Table& line_table();        // a GPIO line
const Table& sim_device_table();  // devices[] of a sim rig
const Table& sim_faults_table();  // devices[].faults
const Table& stuck_fault_table();       // devices[].faults.stuck
const Table& saturation_fault_table();  // devices[].faults.saturation
const Table& sim_world_table();   // the "sim" object
const Table& socket_table();      // sockets[]: the fixture's device positions
const Table& store_table();       // store: the results database

// Every rig table, in the order the README lists them.
std::vector<const Table*> rig_tables();

}  // namespace tr::config
