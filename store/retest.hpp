#pragma once
// The retest policy's question (issue 11 item 4), asked before anything moves: how often has each
// serial been tested, and has it passed? Counted from the store's dut_tests and from the station's
// queue (runs not uploaded yet are tests too), so a queued pass still blocks a second test. A queued
// test the store already holds (the upload committed, the station stopped before clearing the
// marker) counts once.
#include <map>
#include <string>
#include <vector>

#include "store/store.hpp"

namespace tr::store {

struct EarlierTests {
  int tests = 0;
  bool passed = false;  // one of them was a PASS
  std::string last_started_utc;  // the latest one's start (ISO 8601 UTC, whole seconds); "" = none
};

// `store` may be null (the store could not be reached): then only the queue under `queue_roots` counts.
std::map<std::string, EarlierTests> earlier_tests(Store* store, const std::vector<std::string>& serials,
                                                  const std::vector<std::string>& queue_roots);

}  // namespace tr::store
