// Definition files (--markers FILE.json) and point expressions.
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "internal.h"

namespace plumb_io {

using json = nlohmann::json;

PointExprPtr make_marker(const std::string& label) {
  auto e = std::make_shared<PointExpr>();
  e->kind = PointExpr::kMarker;
  e->name = label;
  return e;
}

PointExprPtr make_point(const std::string& name) {
  auto e = std::make_shared<PointExpr>();
  e->kind = PointExpr::kPoint;
  e->name = name;
  return e;
}

PointExprPtr make_op(PointExpr::Kind kind, std::vector<PointExprPtr> args, double value, int side) {
  auto e = std::make_shared<PointExpr>();
  e->kind = kind;
  e->args = std::move(args);
  e->value = value;
  e->side = side;
  return e;
}

const std::vector<std::string>& canonical_point_names() {
  static const std::vector<std::string> n = {
      "pelvis",     "lumbar",     "thorax",     "neck",       "head",       "hip_l",      "hip_r",
      "knee_l",     "knee_r",     "ankle_l",    "ankle_r",    "toes_l",     "toes_r",     "clavicle_l",
      "clavicle_r", "shoulder_l", "shoulder_r", "elbow_l",    "elbow_r",    "wrist_l",    "wrist_r",
      "toe_tip_l",  "toe_tip_r",  "heel_l",     "heel_r",     "head_top",   "hand_l",     "hand_r"};
  return n;
}

bool is_canonical_point(const std::string& name) {
  for (const auto& n : canonical_point_names())
    if (n == name) return true;
  return false;
}

std::string describe(const PointExpr& e) {
  // Safe on a malformed expression too (error messages describe them).
  auto arg = [&](size_t i) { return i < e.args.size() && e.args[i] ? describe(*e.args[i]) : std::string("?"); };
  auto list = [&](const char* op) {
    std::string s = std::string(op) + "(";
    for (size_t i = 0; i < e.args.size(); ++i) s += (i ? ", " : "") + arg(i);
    return s + ")";
  };
  char b[64];
  switch (e.kind) {
    case PointExpr::kMarker: return e.name;
    case PointExpr::kPoint: return e.name;
    case PointExpr::kMidpoint: return list("midpoint");
    case PointExpr::kWeighted: {
      std::string s = "weighted(";
      for (size_t i = 0; i < e.args.size(); ++i) {
        std::snprintf(b, sizeof b, "%g*", i < e.weights.size() ? e.weights[i] : std::nan(""));
        s += (i ? ", " : "") + std::string(b) + arg(i);
      }
      return s + ")";
    }
    case PointExpr::kFromStatic: {
      std::string s = "rigid(" + arg(0) + " in cluster ";
      for (size_t i = 0; i < e.cluster.size(); ++i) s += (i ? "/" : "") + e.cluster[i];
      return s + ")";
    }
    case PointExpr::kTowards:
      std::snprintf(b, sizeof b, "%g m", e.value);
      return "towards(" + arg(0) + " -> " + arg(1) + ", " + b + ")";
    case PointExpr::kFallback: return arg(0) + " else " + arg(1);
    case PointExpr::kHarrington: return list("harrington2007");
    case PointExpr::kBell: return list("bell1990");
    case PointExpr::kC7T1: return list("c7t1_dumas2018");
    case PointExpr::kRab: return list("shoulder_rab2002");
    case PointExpr::kLine:
      std::snprintf(b, sizeof b, "%.4f", e.value);
      return "line(" + arg(0) + " -> " + arg(1) + " at " + b + ")";
    case PointExpr::kPelvisFixed: return "pelvis_fixed(" + arg(0) + ")";
  }
  return "?";
}

namespace {

struct Parser {
  std::string file;
  mutable std::vector<std::string> regressions;  // keys of the "regression" operators parsed

  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw InputError(file, 0, key + ": " + msg);
  }

  PointExprPtr leaf(const std::string& s) const {
    return is_canonical_point(s) ? make_point(s) : make_marker(s);
  }

  PointExprPtr expr(const json& j, const std::string& key) const {
    if (j.is_string()) {
      if (j.get<std::string>().empty()) fail(key, "empty name");
      return leaf(j.get<std::string>());
    }
    if (!j.is_object()) fail(key, "an expression is a name or an object");
    if (j.size() != 1)
      fail(key, "an expression object needs exactly one of marker, midpoint, weighted, from_static, towards, "
                "regression");
    const std::string op = j.begin().key();
    const json& v = j.begin().value();
    const std::string k = key + "." + op;
    if (op == "marker") {
      if (!v.is_string() || v.get<std::string>().empty()) fail(k, "expected a marker label");
      return make_marker(v.get<std::string>());
    }
    if (op == "midpoint") {
      if (!v.is_array() || v.empty()) fail(k, "expected a non-empty array");
      std::vector<PointExprPtr> args;
      for (size_t i = 0; i < v.size(); ++i) args.push_back(expr(v[i], k + "[" + std::to_string(i) + "]"));
      return make_op(PointExpr::kMidpoint, std::move(args));
    }
    if (op == "weighted") {
      if (!v.is_object() || v.empty()) fail(k, "expected an object {name: weight, ...}");
      auto e = std::make_shared<PointExpr>();
      e->kind = PointExpr::kWeighted;
      double sum = 0;
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (!it.value().is_number()) fail(k + "." + it.key(), "weight must be a number");
        const double w = it.value().get<double>();
        if (!std::isfinite(w)) fail(k + "." + it.key(), "weight must be finite");
        e->args.push_back(leaf(it.key()));
        e->weights.push_back(w);
        sum += w;
      }
      if (std::fabs(sum - 1) > 1e-6) fail(k, "weights must sum to 1 (they sum to " + std::to_string(sum) + ")");
      return e;
    }
    if (op == "from_static") {
      if (!v.is_object() || !v.contains("cluster") || !v.contains("point"))
        fail(k, "expected {\"cluster\": [labels], \"point\": expression}");
      for (auto it = v.begin(); it != v.end(); ++it)
        if (it.key() != "cluster" && it.key() != "point") fail(k + "." + it.key(), "unknown key");
      const json& c = v["cluster"];
      if (!c.is_array() || c.size() < 3) fail(k + ".cluster", "needs at least 3 labels");
      auto e = std::make_shared<PointExpr>();
      e->kind = PointExpr::kFromStatic;
      for (const auto& m : c) {
        if (!m.is_string() || m.get<std::string>().empty()) fail(k + ".cluster", "labels must be strings");
        e->cluster.push_back(m.get<std::string>());
      }
      e->args.push_back(expr(v["point"], k + ".point"));
      return e;
    }
    if (op == "towards") {
      if (!v.is_object() || !v.contains("from") || !v.contains("to") || !v.contains("distance_m"))
        fail(k, "expected {\"from\": expression, \"to\": expression, \"distance_m\": number}");
      for (auto it = v.begin(); it != v.end(); ++it)
        if (it.key() != "from" && it.key() != "to" && it.key() != "distance_m")
          fail(k + "." + it.key(), "unknown key");
      if (!v["distance_m"].is_number()) fail(k + ".distance_m", "expected a number (metres)");
      return make_op(PointExpr::kTowards, {expr(v["from"], k + ".from"), expr(v["to"], k + ".to")},
                     v["distance_m"].get<double>());
    }
    if (op == "regression") {
      if (!v.is_string()) fail(k, "expected \"harrington\" or \"bell\"");
      const std::string r = v.get<std::string>();
      if (r != "harrington" && r != "bell") fail(k, "expected \"harrington\" or \"bell\", not \"" + r + "\"");
      auto e = std::make_shared<PointExpr>();
      e->kind = r == "bell" ? PointExpr::kBell : PointExpr::kHarrington;
      regressions.push_back(k);
      return e;  // landmarks and side are filled in by the model builder
    }
    fail(k, "unknown operator (expected marker, midpoint, weighted, from_static, towards, regression)");
  }
};

}  // namespace

Definitions parse_definitions(const std::string& text, const std::string& name) {
  Definitions d;
  d.source = name;
  Parser p{name, {}};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number beyond double
    throw InputError(name, 0, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(name, 0, "a definition file is a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    const json& v = it.value();
    if (key == "description" || key == "comment" || key == "$schema" || key == "format") continue;
    if (key == "landmarks") {
      if (!v.is_object()) p.fail(key, "expected an object {label: landmark id}");
      for (auto l = v.begin(); l != v.end(); ++l) {
        if (!l.value().is_string()) p.fail(key + "." + l.key(), "expected a landmark id string");
        Landmark lm;
        MarkerSide s;
        if (!parse_landmark_id(l.value().get<std::string>(), &lm, &s))
          p.fail(key + "." + l.key(), "unknown landmark id \"" + l.value().get<std::string>() +
                                          "\" (e.g. asis_r, psis_l, sacrum, knee_lat_r, knee_med_r, "
                                          "ankle_lat_l, heel_r, toe_tip_r, mt1_r, mt5_r, c7, clav, "
                                          "acromion_r, elbow_lat_r, wrist_rad_r, wrist_uln_r, temple_l, "
                                          "head_top, thigh_r, shank_r)");
        d.landmarks[l.key()] = l.value().get<std::string>();
      }
    } else if (key == "joints") {
      if (!v.is_object()) p.fail(key, "expected an object {point name: expression}");
      for (auto e = v.begin(); e != v.end(); ++e) {
        if (!is_canonical_point(e.key())) {
          std::string names;
          for (const auto& n : canonical_point_names()) names += (names.empty() ? "" : ", ") + n;
          p.fail(key + "." + e.key(), "unknown point name (known: " + names + ")");
        }
        p.regressions.clear();
        d.points[e.key()] = e.value().is_null() ? nullptr : p.expr(e.value(), key + "." + e.key());
        // The regression's side is the hip being defined: nowhere else (at
        // any depth) has it a meaning.
        if (!p.regressions.empty() && e.key() != "hip_l" && e.key() != "hip_r")
          p.fail(p.regressions.front(), "\"regression\" defines hip_l / hip_r only");
      }
    } else if (key == "options") {
      if (!v.is_object()) p.fail(key, "expected an object");
      for (auto o = v.begin(); o != v.end(); ++o) {
        if (o.key() == "max_gap_frames") {
          if (!o.value().is_number_integer() || o.value().get<long long>() < 0)
            p.fail(key + "." + o.key(), "expected an integer >= 0");
          d.max_gap_frames = int(o.value().get<long long>());
        } else if (o.key() == "use_file_joint_centres") {
          if (!o.value().is_boolean()) p.fail(key + "." + o.key(), "expected true or false");
          d.use_file_joint_centres = o.value().get<bool>() ? 1 : 0;
        } else {
          p.fail(key + "." + o.key(), "unknown option (max_gap_frames, use_file_joint_centres)");
        }
      }
    } else {
      p.fail(key, "unknown key (expected landmarks, joints, options, description)");
    }
  }
  return d;
}

Definitions read_definitions(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the definition file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_definitions(ss.str(), path);
}

MissingLandmarksError::MissingLandmarksError(const std::string& file, std::vector<std::string> missing,
                                             std::string example_json, const std::string& message)
    : InputError(file, 0, message), missing_(std::move(missing)), example_(std::move(example_json)) {}

}  // namespace plumb_io
