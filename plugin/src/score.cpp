#include "score.h"

#include <cstring>

namespace plumb {
namespace {

// The thresholds. Each is either published (the source says where) or
// calibrated on the bundled real captures (the source says on what); the
// reasoning and the measurements are in docs/score.md.
const CriterionSpec kSpecs[kCriterionCount] = {
    {"unexplained_wrench", "body weights", 0.05,
     "Hicks et al. 2015 (J Biomech Eng 137:020905): residual force below 5 % of the peak external "
     "force. In stance also the moment about the CoM, |M_CoM| / (weight x CoM height), sustained over "
     "0.25 s with every possible support seen, threshold 0.14, calibrated on the bundled captures "
     "(docs/score.md). In flight the whole demanded wrench: "
     "|a_CoM - g| / g and |dL_CoM/dt| / (weight x CoM height), threshold 0.15 (0.30 in real time, where "
     "a flight is seen in part through the causal filter), calibrated on the hops' flights (docs/score.md)"},
    {"foot_skating", "mm", 195.0,
     "slide of the most planted foot point over 0.5 s at the paper's toe-off speed, 0.39 m/s (Pronost & "
     "Dumont, Table 2): a stance foot moving faster has left the ground by the paper's own rule. "
     "Perceptible sliding is far smaller (21 mm, Prazak, Hoyet & O'Sullivan 2011), but real captures "
     "slide up to 152 mm over 0.5 s (docs/score.md). Also the sustained slide: the window's slowest planted "
     "speed x 0.5 s, a foot in stance throughout, against 50 mm (0.1 m/s; the captures and their mild "
     "edits sustain at most 0.067 m/s, calibrated, docs/score.md)"},
    {"ground_penetration", "mm", 50.0,
     "calibrated: the bundled real captures put a sole up to 44 mm below the file's ground plane "
     "(boxing_toes; the foot model's sole height is uncertain by a few cm, docs/score.md); 97 mm below the "
     "clip's own estimated ground when the file's plane is not a floor (the estimate lies up to 47 mm above "
     "the floor, cmu_01_01_hops)"},
    {"floating", "mm", 80.0,
     "calibrated: the bundled real captures keep a stance foot up to 79.5 mm above the file's ground "
     "plane (cmu_131_01_walk, standing on the balls of the feet at 7.2-7.8 s; docs/score.md)"},
    {"joint_load", "fraction of maximum", 1.0,
     "joint moment / the largest voluntary moment of a strong adult, per joint and direction (N m/kg): "
     "knee flexion 2.05, extension 4.08, the largest isometric torques of 35 trained men (Barrue-Belou "
     "et al. 2024, Arthrosc Sports Med Rehabil 6:100861, doi:10.1016/j.asmr.2023.100861); hip flexion "
     "2.26, extension 2.53, shoulder flexion 1.31, extension 1.83, the isometric maxima of an elite male "
     "gymnast of 69.6 kg (Jackson 2010, PhD thesis, Loughborough University, as tabulated in RBDL's "
     "Millard2016TorqueMuscle). Ankles, elbows and ab/adduction not judged (no sourced maximum; "
     "docs/score.md)"},
    {"joint_range", "deg", 10.0,
     "degrees beyond the end of the human range of motion. Knee or elbow hyperextension against 10 deg: "
     "beyond it a sign of joint hypermobility (Beighton, Solomon & Soskolne 1973, Ann Rheum Dis 32:413). "
     "The spine from the upright bind, each beyond its own allowance (the frame's threshold): the head on "
     "the trunk turned beyond 102 deg to a side (Zhu et al. 2017, mean + 2 SD; allowance 14 deg, "
     "Christensen & Nilsson 1998), bent sideways beyond 56.7 deg or forward or back beyond 157.6 deg "
     "(Niewiadomski et al. 2019, mean + 2 SD; allowances 12 and 20 deg); the upper trunk on the pelvis "
     "turned beyond 71 deg (Furness et al. 2016 thoracic + Troke et al. 2005 lumbar; allowance 14 deg); a "
     "shank twisted on its thigh beyond 74 deg (the knee Rotatometer's normative mean + 2 SD, an "
     "overestimate of tibial rotation; allowance 10 deg). docs/score.md"},
    {"bone_length", "mm", 20.0,
     "OpenSim best practice (Hicks et al. 2015; OpenSim documentation, Scaling): bony-landmark "
     "marker errors below 2 cm"},
    {"kinematic_noise", "mm", 5.0,
     "calibrated at 100-120 Hz: the median over joints of the fourth-difference residual of raw positions "
     "reaches 4.59 mm on the bundled captures outside capture faults (boxing_toes; cmu_01_01_hops 4.16, "
     "landings), threshold 5 mm; one joint's residual is judged against 3 m/s x the frame interval (30 mm "
     "at 100 Hz): the captures' worst joint reaches 1.33 m/s x the interval (the hops' landings). Both "
     "scale with the interval beyond 10 ms (real motion's residual is a velocity kink x the interval), "
     "neither is lowered below it; docs/score.md"},
};

// Upstream first: what the other criteria's quantities depend on.
int blame_rank(int k) {
  switch (k) {
    case PLUMB_CRITERION_KINEMATIC_NOISE: return 0;
    case PLUMB_CRITERION_BONE_LENGTH: return 1;
    case PLUMB_CRITERION_GROUND_PENETRATION: return 2;
    case PLUMB_CRITERION_FLOATING: return 3;
    case PLUMB_CRITERION_FOOT_SKATING: return 4;
    case PLUMB_CRITERION_JOINT_RANGE: return 5;
    case PLUMB_CRITERION_UNEXPLAINED_WRENCH: return 6;
    default: return 7;  // joint_load: follows from the wrench and the motion
  }
}

}  // namespace

const CriterionSpec* criterion_spec(int id) {
  if (id < 0 || id >= kCriterionCount) return nullptr;
  return &kSpecs[id];
}

void finish_frame_score(FrameScore* f) {
  f->frame_score = std::nan("");
  f->worst = -1;
  for (int k = 0; k < kCriterionCount; ++k) {
    const CriterionValue& c = f->c[k];
    if (!c.assessable || !std::isfinite(c.value)) {
      f->score[k] = std::nan("");
      continue;
    }
    f->score[k] = ramp_score(c.value, c.threshold > 0 ? c.threshold : kSpecs[k].threshold);
    if (f->worst < 0 || f->score[k] < f->frame_score) {
      f->frame_score = f->score[k];
      f->worst = k;
    }
  }
  // Blame the most upstream implausible criterion (as for the clip).
  int blamed = -1;
  for (int k = 0; k < kCriterionCount; ++k)
    if (std::isfinite(f->score[k]) && f->score[k] < kPlausibleScore && (blamed < 0 || blame_rank(k) < blame_rank(blamed)))
      blamed = k;
  if (blamed >= 0) f->worst = blamed;
}

void ClipScoreAccumulator::configure(double rate) noexcept {
  int w = 15;
  if (std::isfinite(rate) && rate > 0) w = static_cast<int>(std::lround(kWindowSeconds * rate));
  if (w < 1) w = 1;
  if (w > kMaxWindowFrames) w = kMaxWindowFrames;
  w_ = w;
  reset();
}

void ClipScoreAccumulator::reset() noexcept {
  count_ = 0;
  std::memset(times_, 0, sizeof times_);
  std::memset(scores_, 0, sizeof scores_);
  for (int k = 0; k < kCriterionCount; ++k) {
    sum_[k] = 0;
    n_[k] = 0;
    window_start_[k] = window_end_[k] = std::nan("");
  }
  st_ = ClipScoreState{};
  for (int k = 0; k < kCriterionCount; ++k) {
    st_.criterion_score[k] = std::nan("");
    st_.criterion_value[k] = 0;
    st_.criterion_joint[k] = PLUMB_ROLE_NONE;
    st_.criterion_threshold[k] = kSpecs[k].threshold;
    st_.assessable[k] = false;
  }
}

void ClipScoreAccumulator::push(double time_s, const FrameScore& f) noexcept {
  const int slot = static_cast<int>(count_ % w_);
  if (count_ >= w_) {  // the oldest leaves the window
    for (int k = 0; k < kCriterionCount; ++k)
      if (std::isfinite(scores_[slot][k])) {
        sum_[k] -= scores_[slot][k];
        --n_[k];
      }
  }
  times_[slot] = time_s;
  for (int k = 0; k < kCriterionCount; ++k) {
    scores_[slot][k] = f.score[k];
    if (std::isfinite(f.score[k])) {
      sum_[k] += f.score[k];
      ++n_[k];
      st_.assessable[k] = true;
      const double t = f.c[k].threshold > 0 ? f.c[k].threshold : kSpecs[k].threshold;
      if (f.c[k].value * st_.criterion_threshold[k] > st_.criterion_value[k] * t) {
        st_.criterion_value[k] = f.c[k].value;
        st_.criterion_joint[k] = f.c[k].joint;
        st_.criterion_threshold[k] = t;
      }
    }
  }
  ++count_;
  st_.frames = static_cast<uint32_t>(count_);
  update_clip();
}

void ClipScoreAccumulator::update_clip() noexcept {
  const bool full = count_ >= w_;
  const bool first_full = count_ == w_;
  const int oldest = full ? static_cast<int>(count_ % w_) : 0;
  const double start = times_[oldest];
  const double end = times_[static_cast<int>((count_ - 1) % w_)];
  for (int k = 0; k < kCriterionCount; ++k) {
    if (n_[k] == 0) continue;  // nothing to judge in this window
    // The running sum of scores in [0, 1] can leave that range by a few
    // ulps (adding and removing frames in different orders): clamped.
    const double mean = std::fmin(1.0, std::fmax(0.0, sum_[k] / n_[k]));
    double& cs = st_.criterion_score[k];
    // Before the first full window the partial one stands in; from the
    // first full window on, the worst full window.
    if (!full || first_full || !std::isfinite(cs) || mean < cs) {
      cs = mean;
      window_start_[k] = start;
      window_end_[k] = end;
    }
  }
  double best = std::nan("");
  int lowest = -1, blamed = -1;
  for (int k = 0; k < kCriterionCount; ++k) {
    const double cs = st_.criterion_score[k];
    if (!std::isfinite(cs)) continue;
    if (lowest < 0 || cs < best) {
      best = cs;
      lowest = k;
    }
    // The blame goes to the most upstream criterion that is itself
    // implausible (blame_rank): a kinematic fault makes every dynamic
    // quantity wrong; a foot in the air or sliding makes the contacts, hence
    // the wrench, wrong.
    if (cs < kPlausibleScore && (blamed < 0 || blame_rank(k) < blame_rank(blamed))) blamed = k;
  }
  const int worst = blamed >= 0 ? blamed : lowest;
  st_.score = best;
  st_.worst = worst;
  st_.worst_score = worst >= 0 ? st_.criterion_score[worst] : best;
  st_.worst_start_s = worst >= 0 ? window_start_[worst] : std::nan("");
  st_.worst_end_s = worst >= 0 ? window_end_[worst] : std::nan("");
  st_.verdict = worst < 0 ? PLUMB_VERDICT_NOT_ASSESSABLE
                          : (best >= kPlausibleScore ? PLUMB_VERDICT_PLAUSIBLE : PLUMB_VERDICT_IMPLAUSIBLE);
}

void fill_criterion_info(int id, plumb_criterion_info* out) {
  const CriterionSpec& s = kSpecs[id];
  out->id = id;
  out->name = s.name;
  out->unit = s.unit;
  out->threshold = s.threshold;
  out->source = s.source;
}

void write_frame_score(const FrameScore& f, double running, const AxisConversion* host, plumb_frame_result* r) {
  if (r->struct_size < sizeof(plumb_frame_result)) return;
  r->score = f.frame_score;
  r->clip_score = running;
  r->worst_criterion = f.worst;
  bool any = false;
  for (int k = 0; k < kCriterionCount; ++k) {
    plumb_criterion_score& c = r->criteria[k];
    c.assessable = f.c[k].assessable ? 1u : 0u;
    c.score = f.score[k];
    c.value = f.c[k].assessable ? f.c[k].value : std::nan("");
    c.threshold = f.c[k].threshold > 0 ? f.c[k].threshold : kSpecs[k].threshold;
    c.joint = f.c[k].joint;
    any = any || f.c[k].assessable;
  }
  r->cop_outside_support_m = f.cop_outside_m;
  const Vec3 F = host ? host->vector_to_host(f.correction_force_n) : f.correction_force_n;
  const Vec3 M = host ? host->axial_to_host(f.correction_moment_nm) : f.correction_moment_nm;
  for (int d = 0; d < 3; ++d) {
    r->root_correction_force_n[d] = F[d];
    r->root_correction_moment_nm[d] = M[d];
  }
  r->root_height_offset_m = f.height_offset_m;
  if (any) r->valid |= PLUMB_VALID_SCORE;
}

void fill_clip_score(const ClipScoreState& s, plumb_clip_score* out) {
  out->verdict = s.verdict;
  out->score = s.score;
  out->frame_count = s.frames;
  out->worst_criterion = s.worst;
  out->worst_start_s = s.worst_start_s;
  out->worst_end_s = s.worst_end_s;
  out->worst_score = s.worst_score;
  for (int k = 0; k < kCriterionCount; ++k) {
    plumb_criterion_score& c = out->criteria[k];
    c.assessable = s.assessable[k] ? 1u : 0u;
    c.score = s.assessable[k] ? s.criterion_score[k] : std::nan("");
    c.value = s.criterion_value[k];
    c.threshold = s.criterion_threshold[k];
    c.joint = s.criterion_joint[k];
  }
}

}  // namespace plumb
