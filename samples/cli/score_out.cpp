#include "score_out.h"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace plumb_cli {
namespace {

std::string fmt(double v, const char* f = "%.6g") {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

const char* verdict_name(plumb_verdict v) {
  switch (v) {
    case PLUMB_VERDICT_PLAUSIBLE: return "plausible";
    case PLUMB_VERDICT_IMPLAUSIBLE: return "implausible";
    default: return "not_assessable";
  }
}

nlohmann::json write_score(const plumb_core_v1& core, const plumb_analysis_summary& summary,
                           const std::vector<plumb_frame_result>& frames, const std::string& dir) {
  std::vector<plumb_criterion_info> info(PLUMB_CRITERION_COUNT);
  for (int k = 0; k < PLUMB_CRITERION_COUNT; ++k) {
    info[k].struct_size = sizeof info[k];
    core.criterion_info(k, &info[k]);
  }
  {
    std::ofstream o(dir + "score.csv");
    o << "time,score";
    for (const auto& i : info) o << "," << i.name;
    o << "\n";
    for (const plumb_frame_result& r : frames) {
      o << fmt(r.time_s, "%.9g") << "," << ((r.valid & PLUMB_VALID_SCORE) ? fmt(r.score, "%.4f") : "");
      for (int k = 0; k < PLUMB_CRITERION_COUNT; ++k)
        o << "," << ((r.valid & PLUMB_VALID_SCORE) && r.criteria[k].assessable ? fmt(r.criteria[k].score, "%.4f") : "");
      o << "\n";
    }
  }
  {
    // The physical quantities behind the scores (units in summary.json).
    std::ofstream o(dir + "criteria.csv");
    o << "time";
    for (const auto& i : info) o << "," << i.name;
    o << ",cop_outside_m,root_height_offset_m\n";
    for (const plumb_frame_result& r : frames) {
      o << fmt(r.time_s, "%.9g");
      for (int k = 0; k < PLUMB_CRITERION_COUNT; ++k)
        o << "," << ((r.valid & PLUMB_VALID_SCORE) && r.criteria[k].assessable ? fmt(r.criteria[k].value) : "");
      o << "," << ((r.valid & PLUMB_VALID_SCORE) ? fmt(r.cop_outside_support_m) : "") << ","
        << ((r.valid & PLUMB_VALID_SCORE) ? fmt(r.root_height_offset_m) : "") << "\n";
    }
  }
  const plumb_clip_score& s = summary.score;
  nlohmann::json j;
  j["clip"] = number_or_null(s.score);
  j["verdict"] = verdict_name(s.verdict);
  if (s.worst_criterion >= 0 && s.worst_criterion < PLUMB_CRITERION_COUNT)
    j["worst_window"] = {{"start", number_or_null(s.worst_start_s)},
                         {"end", number_or_null(s.worst_end_s)},
                         {"score", number_or_null(s.worst_score)},
                         {"criterion", info[s.worst_criterion].name}};
  else
    j["worst_window"] = nullptr;
  nlohmann::json crit = nlohmann::json::object(), detail = nlohmann::json::object();
  for (int k = 0; k < PLUMB_CRITERION_COUNT; ++k) {
    const plumb_criterion_score& c = s.criteria[k];
    crit[info[k].name] = c.assessable ? number_or_null(c.score) : nlohmann::json("not_assessable");
    const char* joint = c.joint > PLUMB_ROLE_NONE ? core.role_name(c.joint) : nullptr;
    detail[info[k].name] = {{"assessable", c.assessable != 0},
                            {"worst_value", c.assessable ? number_or_null(c.value) : nlohmann::json()},
                            {"unit", info[k].unit},
                            // the threshold that worst value was judged against (a
                            // flight's or one joint's may differ from the criterion's)
                            {"threshold", c.assessable && c.threshold > 0 ? c.threshold : info[k].threshold},
                            {"source", info[k].source},
                            {"joint", joint ? nlohmann::json(joint) : nlohmann::json()}};
  }
  j["criteria"] = crit;
  j["details"] = detail;
  j["frames_scored"] = s.frame_count;
  // What penetration and floating were judged against (plumb_score_ground).
  const char* against = summary.score_ground == PLUMB_SCORE_GROUND_DECLARED ? "declared"
                        : summary.score_ground == PLUMB_SCORE_GROUND_FILE   ? "file"
                                                                            : "estimated";
  j["ground"] = {{"judged_against", against}, {"height_m", number_or_null(summary.score_ground_height_m)}};
  return j;
}

}  // namespace plumb_cli
