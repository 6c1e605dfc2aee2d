#include "plumb_io/opensim_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "text_util.h"

namespace plumb_io {

using detail::lower;
using detail::trim;

int OpenSimTable::find(const std::string& c) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == c) return static_cast<int>(i);
  for (size_t i = 0; i < columns.size(); ++i)
    if (detail::iequals(columns[i], c)) return static_cast<int>(i);
  return -1;
}

const std::vector<double>& OpenSimTable::column(const std::string& c) const {
  int i = find(c);
  if (i < 0) throw InputError(source, 0, "no column '" + c + "'");
  return data[static_cast<size_t>(i)];
}

const std::vector<double>& OpenSimTable::times() const {
  int i = find("time");
  if (i < 0) i = 0;
  if (data.empty()) throw InputError(source, 0, "table has no columns");
  return data[static_cast<size_t>(i)];
}

double OpenSimTable::rate_hz() const {
  auto it = header.find("DataRate");
  double r = 0;
  if (it != header.end() && detail::parse_number(it->second, &r) && r > 0) return r;
  if (row_count() < 2) return 0;
  // Mean step: printed times (0, 0.0017, 0.0033, 0.005, ...) make single steps unreliable.
  const auto& t = times();
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  return dt > 0 ? 1.0 / dt : 0;
}

OpenSimTable read_opensim_table(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  return parse_opensim_table(in, path);
}

OpenSimTable parse_opensim_table(std::istream& in, const std::string& name) {
  OpenSimTable t;
  t.source = name;
  std::string line;
  size_t lineno = 0;
  bool ended = false;
  double declared_rows = -1, declared_cols = -1;
  size_t rows_line = 0, cols_line = 0;
  bool first = true;
  while (detail::get_line(in, &line)) {
    ++lineno;
    const std::string s = trim(line);
    if (lower(s) == "endheader") {
      ended = true;
      break;
    }
    if (s.empty()) {
      first = false;
      continue;
    }
    const size_t eq = s.find('=');
    if (eq != std::string::npos) {
      const std::string k = trim(s.substr(0, eq)), v = trim(s.substr(eq + 1));
      t.header[k] = v;
      const std::string lk = lower(k);
      double x = 0;
      if (lk == "nrows" && detail::parse_number(v, &x)) declared_rows = x, rows_line = lineno;
      if (lk == "ncolumns" && detail::parse_number(v, &x)) declared_cols = x, cols_line = lineno;
      if (lk == "indegrees") {
        t.in_degrees_declared = true;
        t.in_degrees = lower(v) == "yes" || lower(v) == "true" || v == "1";
      }
    } else {
      std::vector<std::string> w = detail::split_ws(s);
      const std::string k = lower(w[0]);
      double x = 0;
      if (k == "name" && w.size() >= 2) {
        t.name = trim(s.substr(4));
        t.header["name"] = t.name;
      } else if ((k == "datacolumns" || k == "datarows") && w.size() == 2 && detail::parse_number(w[1], &x)) {
        t.header[k] = w[1];
        if (k == "datarows") declared_rows = x, rows_line = lineno;
        else declared_cols = x, cols_line = lineno;
      } else if (k == "range" && w.size() == 3) {
        t.header["range"] = w[1] + " " + w[2];
      } else if (first) {
        t.name = s;
      } else {
        t.header_text.push_back(s);
      }
    }
    first = false;
  }
  if (!ended) throw InputError(name, lineno, "no 'endheader' line: not an OpenSim .mot/.sto table");

  // Column labels.
  size_t labels_line = 0;
  while (detail::get_line(in, &line)) {
    ++lineno;
    if (trim(line).empty()) continue;
    labels_line = lineno;
    std::vector<std::string> cells =
        line.find('\t') != std::string::npos ? detail::split(line, '\t') : detail::split_ws(line);
    for (auto& c : cells) {
      std::string l = trim(c);
      if (!l.empty()) t.columns.push_back(l);
    }
    break;
  }
  if (labels_line == 0) throw InputError(name, lineno, "no column labels after endheader");
  // nColumns/nRows are compared and printed as the doubles they were read as:
  // casting one beyond size_t (nColumns 1.9e58, found by fuzz_opensim) is UB.
  const auto as_text = [](double v) {
    std::ostringstream os;
    os << std::setprecision(17) << v;
    return os.str();
  };
  if (declared_cols >= 0 && declared_cols != static_cast<double>(t.columns.size()))
    t.warnings.push_back({name, cols_line, "header declares " + as_text(declared_cols) +
                                               " columns but the labels row has " +
                                               std::to_string(t.columns.size())});
  t.data.assign(t.columns.size(), {});
  while (detail::get_line(in, &line)) {
    ++lineno;
    std::vector<std::string> cells = detail::split_ws(line);
    if (cells.empty()) continue;
    if (cells.size() != t.columns.size())
      throw InputError(name, lineno, "expected " + std::to_string(t.columns.size()) + " values, found " +
                                         std::to_string(cells.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      double v = 0;
      if (!detail::parse_number(cells[c], &v))
        throw InputError(name, lineno, "column " + t.columns[c] + ": '" + cells[c] + "' is not a number");
      t.data[c].push_back(v);
    }
  }
  if (declared_rows >= 0 && declared_rows != static_cast<double>(t.row_count()))
    t.warnings.push_back({name, rows_line, "header declares " + as_text(declared_rows) +
                                               " rows but the file has " + std::to_string(t.row_count()) +
                                               ": using the rows"});
  return t;
}

// ---------------------------------------------------------------- ExternalLoads

std::string ExternalForceSpec::side() const {
  const std::string b = lower(applied_to_body), n = lower(name);
  if (detail::ends_with(b, "_r") || n == "right" || detail::ends_with(n, "_r")) return "right";
  if (detail::ends_with(b, "_l") || n == "left" || detail::ends_with(n, "_l")) return "left";
  return "";
}

namespace {

// Remove XML comments.
std::string strip_comments(const std::string& x) {
  std::string out;
  size_t i = 0;
  while (i < x.size()) {
    size_t c = x.find("<!--", i);
    if (c == std::string::npos) {
      out.append(x, i, std::string::npos);
      break;
    }
    out.append(x, i, c - i);
    size_t e = x.find("-->", c + 4);
    if (e == std::string::npos) break;
    i = e + 3;
  }
  return out;
}

// Text of the first <tag>…</tag> inside [b, e), trimmed; "" when absent.
std::string element_text(const std::string& x, size_t b, size_t e, const std::string& tag) {
  const std::string open = "<" + tag;
  size_t p = b;
  while ((p = x.find(open, p)) != std::string::npos && p < e) {
    size_t after = p + open.size();
    if (after < x.size() && (x[after] == '>' || std::isspace(static_cast<unsigned char>(x[after])) ||
                             x[after] == '/')) {
      size_t gt = x.find('>', after);
      if (gt == std::string::npos || gt >= e) return "";
      if (x[gt - 1] == '/') return "";  // <tag/>
      size_t close = x.find("</" + tag, gt);
      if (close == std::string::npos || close > e) return "";
      return trim(x.substr(gt + 1, close - gt - 1));
    }
    p = after;
  }
  return "";
}

std::string attribute(const std::string& open_tag, const std::string& attr) {
  size_t p = open_tag.find(attr + "=");
  if (p == std::string::npos) return "";
  p += attr.size() + 1;
  if (p >= open_tag.size()) return "";
  char q = open_tag[p];
  if (q != '"' && q != '\'') return "";
  size_t e = open_tag.find(q, p + 1);
  if (e == std::string::npos) return "";
  return open_tag.substr(p + 1, e - p - 1);
}

}  // namespace

ExternalLoads parse_external_loads(const std::string& xml_in, const std::string& name) {
  const std::string x = strip_comments(xml_in);
  ExternalLoads el;
  el.source = name;
  size_t root = x.find("<ExternalLoads");
  if (root == std::string::npos) throw InputError(name, 0, "no <ExternalLoads> element");
  size_t root_gt = x.find('>', root);
  if (root_gt == std::string::npos) throw InputError(name, 0, "unterminated <ExternalLoads> tag");
  el.name = attribute(x.substr(root, root_gt - root), "name");
  size_t root_end = x.find("</ExternalLoads>", root_gt);
  if (root_end == std::string::npos) root_end = x.size();
  size_t p = root_gt;
  while ((p = x.find("<ExternalForce", p)) != std::string::npos && p < root_end) {
    const size_t gt = x.find('>', p);
    if (gt == std::string::npos) throw InputError(name, 0, "unterminated <ExternalForce> tag");
    size_t end = x.find("</ExternalForce>", gt);
    if (end == std::string::npos) throw InputError(name, 0, "<ExternalForce> without </ExternalForce>");
    ExternalForceSpec f;
    f.name = attribute(x.substr(p, gt - p), "name");
    f.disabled = lower(element_text(x, gt, end, "isDisabled")) == "true";
    f.applied_to_body = element_text(x, gt, end, "applied_to_body");
    f.force_expressed_in_body = element_text(x, gt, end, "force_expressed_in_body");
    f.point_expressed_in_body = element_text(x, gt, end, "point_expressed_in_body");
    f.force_identifier = element_text(x, gt, end, "force_identifier");
    f.point_identifier = element_text(x, gt, end, "point_identifier");
    f.torque_identifier = element_text(x, gt, end, "torque_identifier");
    f.data_source_name = element_text(x, gt, end, "data_source_name");
    el.forces.push_back(f);
    p = end;
  }
  // <datafile> directly under ExternalLoads (after the objects).
  size_t objects_end = x.rfind("</ExternalForce>", root_end);
  el.datafile = element_text(x, objects_end == std::string::npos ? root_gt : objects_end, root_end, "datafile");
  return el;
}

ExternalLoads read_external_loads(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_external_loads(ss.str(), path);
}

// ---------------------------------------------------------------- GRF tables

namespace {

struct Group {
  std::string name, side, body;
  int f[3] = {-1, -1, -1}, p[3] = {-1, -1, -1}, m[3] = {-1, -1, -1};
};

}  // namespace

ForcePlateData grf_plates_from_table(const OpenSimTable& table, const ExternalLoads* loads,
                                     double metres_per_unit, double cop_min_force_N) {
  ForcePlateData out;
  out.source = table.source;
  std::vector<Group> groups;
  const char* xyz[3] = {"x", "y", "z"};
  const char* n123[3] = {"1", "2", "3"};
  if (loads) {
    for (const auto& ef : loads->forces) {
      if (ef.disabled) continue;
      Group g;
      g.name = ef.name;
      g.side = ef.side();
      g.body = ef.applied_to_body;
      for (int k = 0; k < 3; ++k) {
        g.f[k] = table.find(ef.force_identifier + xyz[k]);
        if (g.f[k] < 0)
          throw InputError(table.source, 0, "ExternalForce '" + ef.name + "' (" + loads->source + "): no column '" +
                                                ef.force_identifier + xyz[k] + "'");
        if (!ef.point_identifier.empty()) g.p[k] = table.find(ef.point_identifier + xyz[k]);
        if (!ef.torque_identifier.empty()) g.m[k] = table.find(ef.torque_identifier + xyz[k]);
      }
      groups.push_back(g);
    }
  } else {
    for (size_t c = 0; c < table.columns.size(); ++c) {
      const std::string& col = table.columns[c];
      Group g;
      if (detail::ends_with(col, "force_vx")) {
        const std::string pre = col.substr(0, col.size() - 8);
        g.name = pre.empty() ? col.substr(0, col.size() - 2) : pre + "force";
        for (int k = 0; k < 3; ++k) {
          g.f[k] = table.find(pre + "force_v" + xyz[k]);
          g.p[k] = table.find(pre + "force_p" + xyz[k]);
          g.m[k] = table.find(pre + "torque_" + xyz[k]);
        }
      } else if (col.size() >= 4 && col[0] == 'f' && detail::ends_with(col, "_1") &&
                 std::all_of(col.begin() + 1, col.end() - 2, [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); })) {
        const std::string num = col.substr(1, col.size() - 3);
        g.name = "f" + num;
        for (int k = 0; k < 3; ++k) {
          g.f[k] = table.find("f" + num + "_" + n123[k]);
          g.p[k] = table.find("p" + num + "_" + n123[k]);
          g.m[k] = table.find("m" + num + "_" + n123[k]);
        }
      } else {
        continue;
      }
      if (g.f[1] < 0 || g.f[2] < 0) continue;
      groups.push_back(g);
    }
  }
  const auto& t = table.times();
  out.times_s = t;
  out.rate_hz = table.rate_hz();
  const size_t rows = table.row_count();
  double mean_abs[3] = {0, 0, 0};
  for (const auto& g : groups) {
    ForcePlate fp;
    fp.name = g.name;
    fp.side = g.side;
    fp.applied_to_body = g.body;
    fp.force_N.resize(rows);
    fp.cop_m.resize(rows);
    fp.free_moment_Nm.resize(rows);
    for (size_t r = 0; r < rows; ++r) {
      for (int k = 0; k < 3; ++k) {
        fp.force_N[r][k] = table.data[static_cast<size_t>(g.f[k])][r];
        fp.cop_m[r][k] = g.p[k] >= 0 ? table.data[static_cast<size_t>(g.p[k])][r] * metres_per_unit : NAN;
        fp.free_moment_Nm[r][k] = g.m[k] >= 0 ? table.data[static_cast<size_t>(g.m[k])][r] * metres_per_unit : NAN;
        mean_abs[k] += std::fabs(fp.force_N[r][k]);
      }
    }
    out.plates.push_back(std::move(fp));
  }
  int up = 2;
  if (!groups.empty()) {
    up = 0;
    for (int k = 1; k < 3; ++k)
      if (mean_abs[k] > mean_abs[up]) up = k;
  }
  out.up_axis = static_cast<plumb_axis>(up);
  for (auto& fp : out.plates)
    for (size_t r = 0; r < rows; ++r)
      if (!(fp.force_N[r][up] >= cop_min_force_N)) {
        fp.cop_m[r].setConstant(NAN);
        fp.free_moment_Nm[r].setConstant(NAN);
      }
  if (groups.empty()) out.warnings.push_back({table.source, 0, "no force columns found"});
  return out;
}

}  // namespace plumb_io
