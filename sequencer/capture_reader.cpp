#include "sequencer/capture_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "config/input_file.hpp"

namespace tr::sequencer {

double RecordedDevice::odr_hz() const {
  std::vector<double> dts;
  for (const auto& seg : segments)
    for (const auto& st : seg.stops)
      if (st.samples > 1) dts.push_back((st.t_last_s - st.t_first_s) / double(st.samples - 1));
  if (dts.empty()) return 0;
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  const double dt = dts[dts.size() / 2];
  return dt > 0 ? 1.0 / dt : 0;
}

namespace {

constexpr std::size_t kColumns = 7;
constexpr const char* kColumnNames[kColumns] = {"device", "segment", "angle_deg", "t_s", "ax_mps2", "ay_mps2", "az_mps2"};

// A row split in place; "" when it is one. Fills `cells` with views into `line`.
std::string split_row(std::string_view line, std::array<std::string_view, kColumns>& cells) {
  std::size_t n = 0, start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      if (n == kColumns) return "expected 7 columns, found more";
      cells[n++] = line.substr(start, i - start);
      start = i + 1;
    }
  }
  if (n != kColumns) return "expected 7 columns, found " + std::to_string(n);
  return "";
}

// A finite decimal number (from_chars: no locale, no leading '+' or spaces).
std::optional<double> to_number(std::string_view cell) {
  double v = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ec != std::errc{} || end != cell.data() + cell.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<config::SweepAxis> to_axis(std::string_view cell) {
  for (const auto& s : config::spellings(config::SweepAxis{}))
    if (cell == s.text) return s.value;
  return std::nullopt;
}

// "\"Z\", \"Y\" or \"X\"": the segment labels capture.csv may hold, from their one definition.
std::string axis_choices() {
  const auto all = config::spellings(config::SweepAxis{});
  std::string s;
  for (std::size_t i = 0; i < all.size(); ++i)
    s += (i == 0 ? "\"" : i + 1 == all.size() ? " or \"" : ", \"") + std::string(all[i].text) + "\"";
  return s;
}

struct Row {
  std::string_view device;
  config::SweepAxis axis;
  double angle_deg, t_s;
  Eigen::Vector3d a;
};

// "" and `row` filled, or what is wrong with the row.
std::string parse_row(std::string_view line, Row& row) {
  std::array<std::string_view, kColumns> c;
  if (std::string why = split_row(line, c); !why.empty()) return why;
  row.device = c[0];
  const auto axis = to_axis(c[1]);
  if (!axis) return "column segment: expected " + axis_choices() + ", found \"" + config::elide(c[1], 20) + "\"";
  row.axis = *axis;
  double v[5];
  for (std::size_t k = 0; k < 5; ++k) {
    const auto x = to_number(c[2 + k]);
    if (!x) return std::string("column ") + kColumnNames[2 + k] + ": expected a number, found \"" + config::elide(c[2 + k], 30) + "\"";
    v[k] = *x;
  }
  row.angle_deg = v[0];
  row.t_s = v[1];
  row.a = {v[2], v[3], v[4]};
  return "";
}

// One DUT being read: its finished stops, and the samples of the stop in progress.
struct DeviceReader {
  RecordedDevice rec;
  std::vector<Eigen::Vector3d> samples;  // of the open stop
  bool open = false;
  bool seen = false;  // has rows in the file

  void close_stop() {
    if (!open) return;
    auto& st = rec.segments.back().stops.back();
    st.summary = summarise_stop(st.angle_deg, samples);
    samples.clear();
    open = false;
  }
};

class LineReader {
 public:
  explicit LineReader(std::FILE* f) : f_(f) {}
  // The next line without its end; false at end of file. `ended` says whether it had a '\n';
  // a line longer than the limit sets `too_long` (and what was read is cut to the limit).
  bool next(std::string& line, bool& ended, bool& too_long) {
    line.clear();
    ended = too_long = false;
    int c;
    while ((c = getc_unlocked(f_)) != EOF) {  // one thread reads it: no per-character lock
      if (c == '\n') {
        ended = true;
        return true;
      }
      if (line.size() < kMaxCaptureLineBytes) line.push_back(static_cast<char>(c));
      else too_long = true;
    }
    return !line.empty() || too_long;
  }

 private:
  std::FILE* f_;
};

}  // namespace

RecordedCapture read_capture(const std::string& path, const config::Recipe& recipe) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(config::open_input_file(path, 0), &std::fclose);
  return read_capture(f.get(), path, recipe);
}

RecordedCapture read_capture(std::FILE* file, const std::string& path, const config::Recipe& recipe) {
  LineReader lines(file);
  std::string line;
  bool ended = false, too_long = false;
  if (!lines.next(line, ended, too_long))
    throw std::runtime_error(path + ": empty file (expected the header " + kCaptureHeader + ")");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kCaptureHeader) {
    std::string msg = path + ":1: header must be exactly \"" + kCaptureHeader + "\", found \"" + config::elide(line, 80) + "\"";
    if (too_long && line.find('\r') != std::string::npos) msg += " (CR-only line ends? capture.csv has LF or CRLF line ends)";
    throw std::runtime_error(msg);
  }

  // Only the recipe's DUTs are kept; every other name is an error at the end, named.
  std::map<std::string, DeviceReader, std::less<>> by_id;
  std::vector<std::string> order;
  for (const auto& d : recipe.devices) by_id[d.id].rec.id = d.id;
  std::map<std::string, int64_t, std::less<>> unknown;  // name -> rows (at most a few names kept)
  int64_t unknown_rows = 0;
  constexpr std::size_t kUnknownNamesKept = 10;

  RecordedCapture out;
  Row row;
  // A bad row is held back one line: if it is the file's last, it is a cut row (a crash or kill
  // mid-write), ignored; if another line follows it, the file is malformed.
  std::string pending_error;
  int lineno = 1;
  while (lines.next(line, ended, too_long)) {
    ++lineno;
    if (!pending_error.empty()) throw std::runtime_error(pending_error);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() && ended) continue;
    const std::string where = path + ":" + std::to_string(lineno);
    if (too_long) {
      pending_error = where + ": longer than " + std::to_string(kMaxCaptureLineBytes) + " bytes (a row is under 100): \"" +
                      config::elide(line, 60) + "\"";
      continue;
    }
    if (!ended) {  // the last line, without its end: cut while being written
      out.cut_row_line = lineno;
      break;
    }
    if (std::string why = parse_row(line, row); !why.empty()) {
      pending_error = where + ": " + why;
      continue;
    }
    auto it = by_id.find(row.device);
    if (it == by_id.end()) {
      ++unknown_rows;
      if (unknown.size() < kUnknownNamesKept || unknown.count(row.device)) ++unknown[std::string(row.device)];
      continue;
    }
    DeviceReader& d = it->second;
    if (!d.seen) {
      d.seen = true;
      order.push_back(d.rec.id);
    }
    if (!d.rec.error.empty()) continue;  // beyond the recipe already: not kept
    // Rows arrive stop by stop; a new (segment, angle) pair starts a new stop.
    const bool new_segment = d.rec.segments.empty() || d.rec.segments.back().axis != row.axis;
    if (new_segment || std::abs(d.rec.segments.back().stops.back().angle_deg - row.angle_deg) > 1e-9) {
      d.close_stop();
      if (new_segment) {
        if (d.rec.segments.size() >= recipe.segments.size()) {
          d.rec.error = "device \"" + d.rec.id + "\": more segments in the capture than the recipe's " +
                        std::to_string(recipe.segments.size()) + " (from " + where + ")";
          continue;
        }
        d.rec.segments.push_back({row.axis, {}});
      }
      auto& seg = d.rec.segments.back();
      const std::size_t max_stops = recipe.segments[d.rec.segments.size() - 1].angles_deg.size();
      if (seg.stops.size() >= max_stops) {
        d.rec.error = "device \"" + d.rec.id + "\": segment " + config::to_char(seg.axis) + ": more stops in the capture than the recipe's " +
                      std::to_string(max_stops) + " (from " + where + ")";
        continue;
      }
      seg.stops.push_back({row.angle_deg, 0, row.t_s, row.t_s, {}});
      d.open = true;
    }
    auto& st = d.rec.segments.back().stops.back();
    if (st.samples >= recipe.capture.samples) {
      d.rec.error = "device \"" + d.rec.id + "\": segment " + config::to_char(d.rec.segments.back().axis) + " stop " +
                    std::to_string(d.rec.segments.back().stops.size()) + ": more samples in the capture than the recipe's " +
                    std::to_string(recipe.capture.samples) + " (from " + where + ")";
      d.samples.clear();
      d.open = false;
      continue;
    }
    ++st.samples;
    st.t_last_s = row.t_s;
    d.samples.push_back(row.a);
    ++out.rows;
  }
  if (std::ferror(file)) throw std::runtime_error(path + ": read error");
  if (!pending_error.empty()) out.cut_row_line = lineno;  // the bad row was the last: cut

  if (unknown_rows > 0) {
    std::string names;
    for (const auto& [name, n] : unknown)
      names += (names.empty() ? "\"" : ", \"") + config::elide(name, 40) + "\" (" + std::to_string(n) + " rows)";
    if (unknown.size() >= kUnknownNamesKept) names += ", …";
    std::string known;
    for (const auto& d : recipe.devices) known += (known.empty() ? "" : ", ") + d.id;
    throw std::runtime_error(path + ": " + std::to_string(unknown_rows) + " row(s) for device(s) not in the recipe: " + names +
                             "; the recipe's devices are " + config::elide(known, 200));
  }
  for (const auto& id : order) {
    auto& d = by_id.at(id);
    d.close_stop();
    out.devices.push_back(std::move(d.rec));
  }
  return out;
}

std::string check_against_recipe(const RecordedDevice& d, const config::Recipe& r) {
  if (!d.error.empty()) return d.error;
  const std::string who = "device \"" + d.id + "\": ";
  if (d.segments.size() != r.segments.size())
    return who + std::to_string(d.segments.size()) + " segment(s) in the capture, the recipe has " +
           std::to_string(r.segments.size());
  for (size_t s = 0; s < r.segments.size(); ++s) {
    const auto& want = r.segments[s];
    const auto& got = d.segments[s];
    const std::string seg = std::string("segment ") + config::to_char(want.axis);
    if (got.axis != want.axis)
      return who + "segment " + std::to_string(s + 1) + " is " + config::to_char(got.axis) + " in the capture, " +
             config::to_char(want.axis) + " in the recipe";
    if (got.stops.size() != want.angles_deg.size())
      return who + seg + ": " + std::to_string(got.stops.size()) + " stop(s) in the capture, the recipe has " +
             std::to_string(want.angles_deg.size()) + " (an incomplete capture)";
    for (size_t k = 0; k < got.stops.size(); ++k) {
      if (std::abs(got.stops[k].angle_deg - want.angles_deg[k]) > 1e-6)
        return who + seg + " stop " + std::to_string(k + 1) + ": angle " + std::to_string(got.stops[k].angle_deg) +
               " in the capture, " + std::to_string(want.angles_deg[k]) + " in the recipe";
      if (got.stops[k].samples != r.capture.samples)
        return who + seg + " stop " + std::to_string(k + 1) + ": " + std::to_string(got.stops[k].samples) +
               " samples in the capture, the recipe asks for " + std::to_string(r.capture.samples);
    }
  }
  return "";
}

}  // namespace tr::sequencer
