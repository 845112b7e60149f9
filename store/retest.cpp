#include "store/retest.hpp"

#include <algorithm>

#include <soci/soci.h>

#include "store/queue.hpp"
#include "store/upload.hpp"

namespace tr::store {

namespace {

// The store holds this DUT record's test: its key (serial, station, socket number, start) is there.
bool already_stored(Store& store, const nlohmann::json& rec) {
  const auto* socket = rec.contains("socket") && rec["socket"].is_object() ? &rec["socket"] : nullptr;
  if (!rec.contains("station") || !rec["station"].is_string() || !rec.contains("started_utc") ||
      !rec["started_utc"].is_string() || !socket || !socket->contains("number") || !(*socket)["number"].is_number_integer())
    return false;
  const std::string serial = rec["serial"].get<std::string>(), station = rec["station"].get<std::string>(),
                    started = rec["started_utc"].get<std::string>();
  const int number = (*socket)["number"].get<int>();
  long long n = 0;
  store.session() << "SELECT COUNT(*) FROM dut_tests WHERE serial = :sn AND station = :st AND socket_number = :n"
                     " AND started_utc = :t",
      soci::use(serial), soci::use(station), soci::use(number), soci::use(started), soci::into(n);
  return n > 0;
}

}  // namespace

std::map<std::string, EarlierTests> earlier_tests(Store* store, const std::vector<std::string>& serials,
                                                  const std::vector<std::string>& queue_roots) {
  std::map<std::string, EarlierTests> out;
  for (const auto& sn : serials) out[sn];
  if (store) {
    for (auto& [sn, e] : out) {
      long long tests = 0, passes = 0;
      std::string last;
      soci::indicator ind = soci::i_ok, last_ind = soci::i_ok;
      store->session() << "SELECT COUNT(*), SUM(CASE WHEN outcome = 'PASS' THEN 1 ELSE 0 END), MAX(started_utc)"
                          " FROM dut_tests WHERE serial = :sn",
          soci::use(sn), soci::into(tests), soci::into(passes, ind), soci::into(last, last_ind);
      e.tests = static_cast<int>(tests);
      e.passed = ind == soci::i_ok && passes > 0;
      if (last_ind == soci::i_ok) e.last_started_utc = last;
    }
  }
  for (const auto& dir : pending_runs(queue_roots)) {
    RunDocuments docs;
    try {
      docs = read_run_folder(dir);
    } catch (const std::exception&) {
      continue;  // db sync will say what is wrong with it; a record it cannot read counts for nothing here
    }
    for (const auto& d : docs.duts) {
      nlohmann::json j = nlohmann::json::parse(d.bytes, nullptr, false);
      if (j.is_discarded() || !j.contains("serial") || !j["serial"].is_string()) continue;
      const auto it = out.find(j["serial"].get<std::string>());
      if (it == out.end()) continue;
      // A station that stopped between the upload's commit and the marker's removal leaves a run
      // that is queued and stored at once: counted once, from the store.
      if (store && already_stored(*store, j)) continue;
      ++it->second.tests;
      if (j.value("outcome", "") == "PASS") it->second.passed = true;
      if (j.contains("started_utc") && j["started_utc"].is_string())
        it->second.last_started_utc = std::max(it->second.last_started_utc, j["started_utc"].get<std::string>());
    }
  }
  return out;
}

}  // namespace tr::store
