#include "quality/filters.hpp"

#include <cctype>
#include <stdexcept>

namespace tr::quality {

namespace {

bool digits(const std::string& s, size_t pos, size_t n) {
  if (pos + n > s.size()) return false;
  for (size_t i = pos; i < pos + n; ++i)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  return true;
}

int num(const std::string& s, size_t pos, size_t n) { return std::stoi(s.substr(pos, n)); }

}  // namespace

std::string normalize_since(const std::string& text) {
  const std::string why = "--since '" + text + "': expected YYYY-MM-DD or YYYY-MM-DDTHH:MM:SSZ (UTC)";
  std::string t = text;
  if (t.size() == 10) t += "T00:00:00Z";
  if (t.size() != 20 || !digits(t, 0, 4) || t[4] != '-' || !digits(t, 5, 2) || t[7] != '-' || !digits(t, 8, 2) ||
      t[10] != 'T' || !digits(t, 11, 2) || t[13] != ':' || !digits(t, 14, 2) || t[16] != ':' || !digits(t, 17, 2) ||
      t[19] != 'Z')
    throw std::invalid_argument(why);
  const int y = num(t, 0, 4), mo = num(t, 5, 2), d = num(t, 8, 2), h = num(t, 11, 2), mi = num(t, 14, 2),
            s = num(t, 17, 2);
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (mo < 1 || mo > 12 || d < 1 || d > kDays[mo - 1] + ((mo == 2 && leap) ? 1 : 0) || h > 23 || mi > 59 || s > 59)
    throw std::invalid_argument("--since '" + text + "': no such UTC date and time");
  return t;
}

WhereClause where_clause(const Filters& f) {
  WhereClause w;
  const auto add = [&w](const std::string& cond, const std::string& v) {
    if (v.empty()) return;
    w.sql += " AND " + cond;
    w.values.push_back(v);
  };
  add("d.started_utc >= :since", f.since);
  add("d.station = :station", f.station);
  add("d.model = :model", f.model);
  add("d.lot = :lot", f.lot);
  return w;
}

std::string describe(const Filters& f) {
  std::string out;
  const auto add = [&out](const char* what, const std::string& v) {
    if (v.empty()) return;
    out += (out.empty() ? "" : ", ") + std::string(what) + " " + v;
  };
  add("since", f.since);
  add("station", f.station);
  add("model", f.model);
  add("lot", f.lot);
  return out;
}

}  // namespace tr::quality
