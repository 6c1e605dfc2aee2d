#include "plumb_io/trc.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "text_util.h"

namespace plumb_io {

namespace {

using detail::trim;

std::vector<std::string> cells_of(const std::string& line) {
  if (line.find('\t') != std::string::npos) return detail::split(line, '\t');
  return detail::split_ws(line);
}

bool blank(const std::string& line) { return trim(line).empty(); }

}  // namespace

MarkerData read_trc(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  return parse_trc(in, path);
}

MarkerData parse_trc(std::istream& in, const std::string& name) {
  MarkerData md;
  md.source = name;
  md.format = "trc";
  auto warn = [&](size_t line, const std::string& msg) { md.warnings.push_back({name, line, msg}); };

  std::string line;
  size_t lineno = 0;
  auto next_nonblank = [&](const char* what) {
    while (detail::get_line(in, &line)) {
      ++lineno;
      if (!blank(line)) return;
    }
    throw InputError(name, lineno, std::string("unexpected end of file: missing the ") + what);
  };

  // 1. PathFileType line.
  next_nonblank("PathFileType line");
  if (!detail::starts_with(detail::lower(trim(line)), "pathfiletype"))
    throw InputError(name, lineno, "not a TRC file: the first line does not start with PathFileType");

  // 2-3. Keys and values.
  next_nonblank("header keys row (DataRate, CameraRate, NumFrames, ...)");
  const size_t keys_line = lineno;
  std::vector<std::string> keys = cells_of(line);
  next_nonblank("header values row");
  const size_t values_line = lineno;
  std::vector<std::string> values = cells_of(line);
  std::map<std::string, std::string> header, key_name;
  for (size_t i = 0; i < keys.size(); ++i) {
    const std::string k = detail::lower(trim(keys[i]));
    if (k.empty()) continue;
    header[k] = i < values.size() ? trim(values[i]) : std::string();
    key_name[k] = trim(keys[i]);
  }
  if (!header.count("datarate") && !header.count("numframes"))
    throw InputError(name, keys_line, "TRC header row has no DataRate / NumFrames keys");
  auto header_number = [&](const char* key, double* out) {
    auto it = header.find(key);
    if (it == header.end() || it->second.empty()) return false;
    if (!detail::parse_number(it->second, out))
      throw InputError(name, values_line, "header value of " + key_name[key] + " is not a number: '" +
                                              it->second + "'");
    return true;
  };
  double rate = 0, num_frames = -1, num_markers = -1, orig_start = 1;
  header_number("datarate", &rate);
  if (!(rate > 0)) header_number("camerarate", &rate);
  header_number("numframes", &num_frames);
  header_number("nummarkers", &num_markers);
  header_number("origdatastartframe", &orig_start);
  md.rate_hz = rate > 0 ? rate : 0;
  md.units = header.count("units") ? header["units"] : std::string();
  if (md.units.empty()) {
    warn(values_line, "no Units in the header: assuming mm");
    md.units = "mm";
  }
  md.metres_per_unit = metres_per_length_unit(md.units);
  if (md.metres_per_unit == 0)
    throw InputError(name, values_line, "unknown length unit '" + md.units + "'");

  // 4. Frame# Time labels.
  next_nonblank("Frame#/Time/labels row");
  const size_t labels_line = lineno;
  {
    std::vector<std::string> cells = cells_of(line);
    if (cells.size() < 2 || !detail::starts_with(detail::lower(trim(cells[0])), "frame"))
      throw InputError(name, lineno, "expected the 'Frame# Time <labels>' row");
    for (size_t i = 2; i < cells.size(); ++i) {
      std::string l = trim(cells[i]);
      if (!l.empty()) md.labels.push_back(l);
    }
  }
  const size_t n = md.labels.size();
  // Header counts are compared and printed as the doubles they were read as:
  // casting one beyond size_t (NumMarkers 4.5e19, found by fuzz_trc) is UB.
  const auto as_text = [](double v) {
    std::ostringstream os;
    os << std::setprecision(17) << v;
    return os.str();
  };
  if (num_markers >= 0 && num_markers != static_cast<double>(n))
    warn(labels_line, "NumMarkers says " + as_text(num_markers) + " but the file labels " +
                          std::to_string(n) + " markers: using the labels");

  // 5. X1 Y1 Z1 row.
  next_nonblank("X1 Y1 Z1 ... row");
  {
    std::vector<std::string> cells = detail::split_ws(line);
    if (cells.empty() || (cells[0][0] != 'X' && cells[0][0] != 'x'))
      throw InputError(name, lineno, "expected the 'X1 Y1 Z1 ...' coordinate row");
    if (cells.size() != 3 * n)
      warn(lineno, "the coordinate row names " + std::to_string(cells.size()) + " columns for " + std::to_string(n) +
                       " markers");
  }

  // Data rows.
  const size_t expected = 2 + 3 * n;
  while (detail::get_line(in, &line)) {
    ++lineno;
    if (blank(line)) continue;
    std::vector<std::string> cells = cells_of(line);
    // Trailing empty cells (a trailing tab) beyond the expected count are fine.
    while (cells.size() > expected && trim(cells.back()).empty()) cells.pop_back();
    if (cells.size() != expected)
      throw InputError(name, lineno, "expected " + std::to_string(expected) + " values (Frame#, Time and 3 x " +
                                         std::to_string(n) + " coordinates), found " + std::to_string(cells.size()));
    double frame_no = 0, t = NAN;
    if (!detail::parse_number(cells[0], &frame_no))
      throw InputError(name, lineno, "Frame# '" + trim(cells[0]) + "' is not a number");
    if (!trim(cells[1]).empty() && !detail::parse_number(cells[1], &t))
      throw InputError(name, lineno, "Time '" + trim(cells[1]) + "' is not a number");
    if (md.times_s.empty())  // a Frame# beyond size_t (or NaN) counts as 0, like a negative one
      md.first_frame = frame_no >= 0 && frame_no < static_cast<double>(std::numeric_limits<size_t>::max())
                           ? static_cast<size_t>(frame_no) : 0;
    if (std::isnan(t)) t = md.rate_hz > 0 ? static_cast<double>(md.times_s.size()) / md.rate_hz : NAN;
    md.times_s.push_back(t);
    for (size_t m = 0; m < n; ++m) {
      Vec3 p;
      bool missing = false;
      for (int k = 0; k < 3; ++k) {
        const std::string& c = cells[2 + 3 * m + static_cast<size_t>(k)];
        double v = NAN;
        if (trim(c).empty()) {
          missing = true;
        } else if (!detail::parse_number(c, &v)) {
          throw InputError(name, lineno, "marker " + md.labels[m] + " coordinate " + "XYZ"[k] + ": '" + trim(c) +
                                             "' is not a number");
        }
        if (!std::isfinite(v)) missing = true;
        p[k] = v;
      }
      if (missing) p.setConstant(NAN);
      md.positions.push_back(p);
    }
  }
  if (num_frames >= 0 && num_frames != static_cast<double>(md.times_s.size()))
    warn(values_line, "NumFrames says " + as_text(num_frames) + " but the file has " +
                          std::to_string(md.times_s.size()) + " frame rows: using the rows");
  if (!(md.rate_hz > 0) && md.times_s.size() >= 2) {
    double dt = (md.times_s.back() - md.times_s.front()) / static_cast<double>(md.times_s.size() - 1);
    if (dt > 0) md.rate_hz = 1.0 / dt;
    warn(values_line, "no DataRate: estimated from the Time column");
  }
  (void)orig_start;

  plumb_axis up = PLUMB_AXIS_Y;
  if (guess_up_axis(md, &up)) {
    md.up_axis = up;
    md.up_source = "guessed from marker extents (TRC declares no vertical axis)";
  } else {
    md.up_axis = PLUMB_AXIS_Y;
    md.up_source = "default Y (OpenSim convention; no marker to guess from)";
  }
  return md;
}

}  // namespace plumb_io
