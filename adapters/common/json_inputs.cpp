#include "plumb_io/json_inputs.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "plumb_io/motion.h"

namespace plumb_io {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json parse_text(const std::string& text, const std::string& path) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the offset of the error: turn it into a line number.
    size_t line = 1;
    for (size_t i = 0; i < e.byte && i < text.size(); ++i) line += text[i] == '\n';
    throw InputError(path, line, std::string("not valid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    // The parser's other errors, e.g. out_of_range.406 for a number beyond
    // double ("1E11111"; found by fuzz/fuzz_json).
    throw InputError(path, 0, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace

std::map<std::string, std::string> read_joint_map(const std::string& path) {
  return parse_joint_map(read_text(path), path);
}

plumb_anthropometry read_anthropometry(const std::string& path) {
  return parse_anthropometry(read_text(path), path);
}

std::map<std::string, std::string> parse_joint_map(const std::string& text, const std::string& path) {
  const nlohmann::json j = parse_text(text, path);
  if (!j.is_object() || !j.contains("joints") || !j["joints"].is_object())
    throw InputError(path, 0, "expected an object with a \"joints\" object: {\"joints\": {\"JointName\": \"hip_l\", ...}}");
  std::map<std::string, std::string> out;
  for (const auto& [name, role] : j["joints"].items()) {
    if (!role.is_string())
      throw InputError(path, 0, "joints.\"" + name + "\": expected a role name string such as \"hip_l\" or \"none\"");
    out[name] = role.get<std::string>();
  }
  return out;
}

plumb_anthropometry parse_anthropometry(const std::string& text, const std::string& path) {
  const nlohmann::json j = parse_text(text, path);
  if (!j.is_object()) throw InputError(path, 0, "expected an object with \"left\" and/or \"right\"");
  plumb_anthropometry a{};
  a.struct_size = sizeof a;
  for (const auto& [side, legj] : j.items()) {
    plumb_leg_measures* leg = side == "left" ? &a.left : side == "right" ? &a.right : nullptr;
    if (!leg) throw InputError(path, 0, "unknown key \"" + side + "\" (expected \"left\" or \"right\")");
    if (!legj.is_object()) throw InputError(path, 0, "\"" + side + "\": expected an object of measures in metres");
    const std::pair<const char*, double*> fields[] = {
        {"thigh_length_m", &leg->thigh_length_m},
        {"mid_thigh_circumference_m", &leg->mid_thigh_circumference_m},
        {"calf_length_m", &leg->calf_length_m},
        {"calf_circumference_m", &leg->calf_circumference_m},
        {"foot_length_m", &leg->foot_length_m},
        {"malleolus_height_m", &leg->malleolus_height_m},
        {"malleolus_width_m", &leg->malleolus_width_m},
        {"foot_breadth_m", &leg->foot_breadth_m}};
    for (const auto& [key, value] : legj.items()) {
      double* target = nullptr;
      for (const auto& f : fields)
        if (key == f.first) target = f.second;
      if (!target) throw InputError(path, 0, side + "." + key + ": unknown measure");
      if (!value.is_number()) throw InputError(path, 0, side + "." + key + ": expected a number (metres)");
      const double v = value.get<double>();
      if (!std::isfinite(v) || v <= 0 || v > 3)
        throw InputError(path, 0, side + "." + key + ": " + std::to_string(v) + " m is not a plausible measure");
      *target = v;
    }
  }
  return a;
}

}  // namespace plumb_io
