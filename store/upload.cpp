#include "store/upload.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <soci/soci.h>

#include "config/sha256.hpp"

namespace tr::store {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw StoreError("store: cannot read " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A nullable value bound to a statement: the indicator says NULL when the document has none.
struct Text {
  std::string v;
  soci::indicator ind = soci::i_null;
  explicit Text(const json& j) {
    if (j.is_string()) v = j.get<std::string>(), ind = soci::i_ok;
  }
};
struct Real {
  double v = 0;
  soci::indicator ind = soci::i_null;
  void set(const json& j) {
    if (j.is_number()) v = j.get<double>(), ind = soci::i_ok;
    else v = 0, ind = soci::i_null;
  }
};

std::string str(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_string()) throw StoreError(std::string("store: document lacks \"") + key + "\"");
  return it->get<std::string>();
}

long long execute(soci::statement& st) {
  st.execute(true);
  return st.get_affected_rows();
}

}  // namespace

RunDocuments read_run_folder(const std::string& dir) {
  RunDocuments docs;
  const fs::path root(dir);
  docs.folder = fs::path(dir).lexically_normal().filename().string();
  if (docs.folder.empty()) docs.folder = fs::path(dir).lexically_normal().parent_path().filename().string();
  try {
    docs.report = json::parse(read_file(root / "report.json"));
  } catch (const json::exception& e) {
    throw StoreError("store: " + (root / "report.json").string() + ": " + e.what());
  }
  for (const auto& f : docs.report.value("dut_records", json::array()))
    docs.duts.push_back({f.get<std::string>(), read_file(root / f.get<std::string>())});
  return docs;
}

std::string run_key(const RunDocuments& docs) {
  return str(docs.report.at("rig"), "station") + "/" + str(docs.report, "started_utc") + "/" + docs.folder;
}

UploadCounts upload_run(Store& store, const RunDocuments& docs) {
  UploadCounts n;
  soci::session& sql = store.session();
  try {
    const json& rep = docs.report;
    const std::string key = run_key(docs), station = str(rep.at("rig"), "station");
    const std::string recipe = str(rep, "recipe"), recipe_sha = str(rep.at("inputs"), "recipe_sha256");
    Text rig_sha(rep.at("inputs").value("rig_config_sha256", json())), op(rep.value("operator", json())),
        lot(rep.value("lot", json())), part(rep.value("part_number", json()));
    const std::string version = str(rep.at("tool"), "version"), started = str(rep, "started_utc");
    const std::string finished = rep.contains("finished_utc") ? str(rep, "finished_utc") : started;
    const std::string outcome = str(rep, "outcome");

    // The per-stop |g| of each device, by recipe device id, from the report.
    std::map<std::string, const json*> device_by_id;
    for (const auto& d : rep.at("devices")) device_by_id[d.at("id").get<std::string>()] = &d;

    WriteTransaction tx(store);
    {
      soci::statement st = (sql.prepare << "INSERT INTO runs (run_key, station, recipe_name, recipe_sha256, rig_sha256,"
                                           " tool_version, operator, lot, part_number, started_utc, finished_utc, outcome)"
                                           " VALUES (:k, :s, :r, :rs, :gs, :v, :o, :l, :p, :t0, :t1, :out)"
                                           " ON CONFLICT (run_key) DO NOTHING",
                            soci::use(key), soci::use(station), soci::use(recipe), soci::use(recipe_sha),
                            soci::use(rig_sha.v, rig_sha.ind), soci::use(version), soci::use(op.v, op.ind),
                            soci::use(lot.v, lot.ind), soci::use(part.v, part.ind), soci::use(started),
                            soci::use(finished), soci::use(outcome));
      n.runs = execute(st);
    }
    long long run_id = 0;
    sql << "SELECT id FROM runs WHERE run_key = :k", soci::use(key), soci::into(run_id);

    // Measurement and stop statements prepared once, their bound variables refilled per row.
    long long dut_test_id = 0;
    std::string m_name, m_segment, m_comparison, m_units;
    Real m_value, m_low, m_high, m_u;
    int m_passed = 0, m_marginal = 0;
    soci::statement ins_m =
        (sql.prepare << "INSERT INTO measurements (dut_test_id, check_name, segment, value, limit_low, limit_high,"
                        " comparison, units, u, passed, marginal)"
                        " VALUES (:id, :n, :s, :v, :lo, :hi, :c, :un, :u, :p, :m)"
                        " ON CONFLICT (dut_test_id, check_name, segment) DO NOTHING",
         soci::use(dut_test_id), soci::use(m_name), soci::use(m_segment), soci::use(m_value.v, m_value.ind),
         soci::use(m_low.v, m_low.ind), soci::use(m_high.v, m_high.ind), soci::use(m_comparison), soci::use(m_units),
         soci::use(m_u.v, m_u.ind), soci::use(m_passed), soci::use(m_marginal));
    std::string s_segment;
    double s_angle = 0, s_g = 0;
    soci::statement ins_s = (sql.prepare << "INSERT INTO stops (dut_test_id, segment, angle_deg, g_norm_mps2)"
                                            " VALUES (:id, :s, :a, :g) ON CONFLICT (dut_test_id, segment, angle_deg) DO NOTHING",
                             soci::use(dut_test_id), soci::use(s_segment), soci::use(s_angle), soci::use(s_g));

    for (const DutDocument& doc : docs.duts) {
      json d;
      try {
        d = json::parse(doc.bytes);
      } catch (const json::exception& e) {
        throw StoreError("store: " + doc.file + ": " + e.what());
      }
      const std::string serial = str(d, "serial"), model = str(d.at("device"), "model"), device_id = str(d.at("device"), "id");
      Text d_part(d.value("part_number", json())), d_op(d.value("operator", json())), d_lot(d.value("lot", json()));
      const std::string socket_label = str(d.at("socket"), "label");
      const int socket_number = d.at("socket").at("number").get<int>(), attempt = d.at("attempt").get<int>();
      const std::string d_started = str(d, "started_utc");
      const std::string d_finished = d.value("finished_utc", json()).is_string() ? str(d, "finished_utc") : finished;
      const std::string d_outcome = str(d, "outcome");
      const int d_marginal = d.value("marginal", false) ? 1 : 0;
      const std::string sha = config::sha256_hex(doc.bytes);
      {
        soci::statement st =
            (sql.prepare << "INSERT INTO dut_tests (run_id, serial, part_number, model, device_id, station, socket_label,"
                            " socket_number, operator, lot, attempt, started_utc, finished_utc, outcome, marginal, record_sha256)"
                            " VALUES (:r, :sn, :p, :m, :d, :st, :sl, :sk, :o, :l, :a, :t0, :t1, :out, :mg, :h)"
                            " ON CONFLICT (serial, station, socket_number, started_utc) DO NOTHING",
             soci::use(run_id), soci::use(serial), soci::use(d_part.v, d_part.ind), soci::use(model),
             soci::use(device_id), soci::use(station), soci::use(socket_label), soci::use(socket_number),
             soci::use(d_op.v, d_op.ind), soci::use(d_lot.v, d_lot.ind), soci::use(attempt), soci::use(d_started),
             soci::use(d_finished), soci::use(d_outcome), soci::use(d_marginal), soci::use(sha));
        n.dut_tests += execute(st);
      }
      std::string stored_sha;
      sql << "SELECT id, record_sha256 FROM dut_tests WHERE serial = :sn AND station = :st AND socket_number = :sk"
             " AND started_utc = :t0",
          soci::use(serial), soci::use(station), soci::use(socket_number), soci::use(d_started), soci::into(dut_test_id),
          soci::into(stored_sha);
      // The unique key names one physical test. A row under it from another record is another test
      // (two starts in one second, possible only on a simulated rig): never merge into it nor drop
      // this one silently; the whole run stays queued with the reason.
      if (stored_sha != sha)
        throw StoreError("store: " + doc.file + ": a different DUT test of serial " + serial + " at station " + station +
                         ", socket " + std::to_string(socket_number) + ", started " + d_started +
                         " is already stored (the key serial, station, socket, start); this run was not uploaded");

      for (const json& c : d.at("checks")) {
        m_name = str(c, "name");
        m_segment = c.value("segment", json()).is_string() ? c.at("segment").get<std::string>() : "";
        m_comparison = str(c, "comparison");
        m_units = str(c, "units");
        m_value.set(c.value("value", json()));
        m_u.set(c.value("u", json()));
        const json& lim = c.value("limit", json());
        m_low.set(json());
        m_high.set(json());
        if (m_comparison == "in" && lim.is_array() && lim.size() == 2) m_low.set(lim[0]), m_high.set(lim[1]);
        else if (m_comparison == ">=") m_low.set(lim);
        else if (m_comparison == "<=") m_high.set(lim);
        m_passed = c.value("passed", false) ? 1 : 0;
        m_marginal = c.value("marginal", false) ? 1 : 0;
        n.measurements += execute(ins_m);
      }
      // eq. 1 at every stop, when the report holds the device's segments.
      if (const auto it = device_by_id.find(device_id); it != device_by_id.end())
        for (const json& seg : it->second->value("segments", json::array()))
          for (const json& stop : seg.value("stops", json::array())) {
            if (!stop.value("g_norm_mps2", json()).is_number()) continue;  // not computable: no row
            s_segment = str(seg, "axis");
            s_angle = stop.at("angle_deg").get<double>();
            s_g = stop.at("g_norm_mps2").get<double>();
            n.stops += execute(ins_s);
          }
    }
    tx.commit();
  } catch (const StoreError&) {
    throw;
  } catch (const std::exception& e) {
    throw StoreError("store " + redacted(store.locator()) + ": upload failed, nothing written: " + e.what());
  }
  return n;
}

}  // namespace tr::store
