#include "quality/store_query.hpp"

#include <algorithm>
#include <unordered_map>

#include <soci/soci.h>

namespace tr::quality {

namespace {

// Rows per round trip when a query returns many (yield over 100 000 DUT tests).
constexpr size_t kBatch = 5000;

void bind(soci::statement& st, std::vector<std::string>& values) {
  for (auto& v : values) st.exchange(soci::use(v));
}

}  // namespace

std::vector<DutTestRow> fetch_yield_rows(soci::session& sql, const Filters& f) {
  WhereClause w = where_clause(f);
  std::vector<DutTestRow> rows;
  std::unordered_map<int64_t, size_t> at;  // dut_tests.id -> index in rows
  {
    std::vector<long long> id(kBatch);
    std::vector<int> socket_number(kBatch);
    std::vector<std::string> serial(kBatch), station(kBatch), socket_label(kBatch), started(kBatch), outcome(kBatch);
    soci::statement st(sql);
    st.exchange(soci::into(id));
    st.exchange(soci::into(serial));
    st.exchange(soci::into(station));
    st.exchange(soci::into(socket_label));
    st.exchange(soci::into(socket_number));
    st.exchange(soci::into(started));
    st.exchange(soci::into(outcome));
    bind(st, w.values);
    st.alloc();
    st.prepare("SELECT d.id, d.serial, d.station, d.socket_label, d.socket_number, d.started_utc, d.outcome "
               "FROM dut_tests d WHERE 1 = 1" + w.sql);
    st.define_and_bind();
    if (st.execute(true)) {
      do {
        for (size_t i = 0; i < id.size(); ++i) {
          at.emplace(id[i], rows.size());
          rows.push_back({id[i], serial[i], station[i], socket_label[i], socket_number[i], started[i], outcome[i], {}});
        }
      } while (st.fetch());
    }
  }
  {
    std::vector<long long> id(kBatch);
    std::vector<std::string> check(kBatch);
    soci::statement st(sql);
    st.exchange(soci::into(id));
    st.exchange(soci::into(check));
    bind(st, w.values);
    st.alloc();
    // A PASS has no failed check, so only the other tests' measurements are read: found through
    // the (dut_test_id, ...) unique index instead of a scan of every measurement (24 per test).
    st.prepare("SELECT m.dut_test_id, m.check_name FROM dut_tests d JOIN measurements m ON m.dut_test_id = d.id "
               "WHERE d.outcome <> 'PASS' AND m.passed = 0" + w.sql);
    st.define_and_bind();
    if (st.execute(true)) {
      do {
        for (size_t i = 0; i < id.size(); ++i) {
          const auto it = at.find(id[i]);
          if (it != at.end()) rows[it->second].failed_checks.push_back(check[i]);
        }
      } while (st.fetch());
    }
  }
  return rows;
}

int64_t count_dut_tests(soci::session& sql) {
  long long n = 0;
  sql << "SELECT COUNT(*) FROM dut_tests", soci::into(n);
  return n;
}

namespace {

std::vector<std::string> strings(soci::session& sql, const std::string& query) {
  std::vector<std::string> out;
  soci::rowset<std::string> rs = (sql.prepare << query);
  for (const auto& s : rs) out.push_back(s);
  return out;
}

}  // namespace

std::vector<std::string> check_names(soci::session& sql) {
  return strings(sql, "SELECT DISTINCT check_name FROM measurements ORDER BY check_name");
}

std::vector<std::string> check_segments(soci::session& sql, const std::string& check) {
  // A check has one to four segments among 100 000 rows: a loose index scan that steps from one
  // segment to the next through the (check_name, segment) index, one probe per segment, instead
  // of DISTINCT over every row of the check. The same SQL on SQLite and PostgreSQL.
  soci::rowset<std::string> rs =
      (sql.prepare << "WITH RECURSIVE s(seg) AS ("
                      " SELECT MIN(segment) FROM measurements WHERE check_name = :c1"
                      " UNION ALL"
                      " SELECT (SELECT MIN(segment) FROM measurements WHERE check_name = :c2 AND segment > s.seg)"
                      " FROM s WHERE s.seg IS NOT NULL)"
                      " SELECT seg FROM s WHERE seg IS NOT NULL",
       soci::use(check, "c1"), soci::use(check, "c2"));
  std::vector<std::string> out;
  for (const auto& s : rs) out.push_back(s);
  return out;
}

SpcSeries fetch_spc_series(soci::session& sql, const std::string& check, const std::string& segment, int64_t last,
                           const Filters& f) {
  WhereClause w = where_clause(f);
  std::string c = check, s = segment;
  long long n = last;
  SpcSeries out;
  {
    soci::row r;
    soci::statement st(sql);
    st.exchange(soci::into(r));
    st.exchange(soci::use(c));
    st.exchange(soci::use(s));
    bind(st, w.values);
    st.exchange(soci::use(n));
    st.alloc();
    // From dut_tests in start order (its started_utc index), each test's one measurement found by
    // the unique (dut_test_id, check_name, segment) key, so the newest N end the walk.
    st.prepare("SELECT d.id, d.serial, d.started_utc, m.value, m.limit_low, m.limit_high, m.comparison, m.units "
               "FROM dut_tests d JOIN measurements m ON m.dut_test_id = d.id AND m.check_name = :c AND m.segment = :s "
               "WHERE m.value IS NOT NULL" + w.sql + " ORDER BY d.started_utc DESC, d.id DESC LIMIT :n");
    st.define_and_bind();
    std::vector<SpcLimits> lims;
    if (st.execute(true)) {
      do {
        // Integer columns come back as int or long long depending on backend and width.
        const long long id = r.get_properties(0).get_data_type() == soci::dt_integer
                                 ? static_cast<long long>(r.get<int>(0))
                                 : r.get<long long>(0);
        out.points.push_back({id, r.get<std::string>(1), r.get<std::string>(2), r.get<double>(3)});
        SpcLimits l;
        if (r.get_indicator(4) == soci::i_ok) l.low = r.get<double>(4);
        if (r.get_indicator(5) == soci::i_ok) l.high = r.get<double>(5);
        if (lims.empty()) {
          out.comparison = r.get<std::string>(6);
          out.units = r.get<std::string>(7);
        }
        lims.push_back(l);
      } while (st.fetch());
    }
    if (!lims.empty()) {
      out.limits = lims.front();
      for (const auto& l : lims)
        if (l.low != out.limits.low || l.high != out.limits.high) out.limits_vary = true;
    }
  }
  std::reverse(out.points.begin(), out.points.end());
  {
    soci::statement st(sql);
    long long nulls = 0;
    st.exchange(soci::into(nulls));
    st.exchange(soci::use(c));
    st.exchange(soci::use(s));
    bind(st, w.values);
    st.alloc();
    st.prepare("SELECT COUNT(*) FROM measurements m JOIN dut_tests d ON d.id = m.dut_test_id "
               "WHERE m.check_name = :c AND m.segment = :s AND m.value IS NULL" + w.sql);
    st.define_and_bind();
    st.execute(true);
    out.null_values = nulls;
  }
  return out;
}

}  // namespace tr::quality
