// Plausibility score (SPEC §3; docs/score.md has every threshold and its
// source or calibration).
//
//   per frame   each criterion measures one physical quantity (its unit in
//               the table below) and turns it into a score with the ramp
//                   s = 1 below the threshold t, 1 - (x - t) / t above, 0 at 2 t:
//               the threshold is where a human motion stops being ordinary,
//               twice it is taken as impossible.
//               frame score = min over the criteria assessable on the frame.
//   per clip    per criterion, the mean frame score over every window of
//               kWindowSeconds, and the clip's criterion score is the worst
//               window: one bad frame in a window costs 1/W of it (robust),
//               a short impossible event empties a window (not blind).
//               clip score = min over criteria; verdict plausible when the
//               clip score >= kPlausibleScore, not_assessable when no
//               criterion could be judged.
//
// The same aggregation runs offline (score_clip.cpp, over an Analysis) and
// in real time (MotionState, trailing windows): ClipScoreAccumulator holds a
// fixed-size ring and never allocates.
#pragma once
#include <cmath>
#include <cstdint>

#include <plumb/plumb.h>

#include "conventions.h"
#include "math.h"

namespace plumb {

inline constexpr int kCriterionCount = PLUMB_CRITERION_COUNT;
inline constexpr double kWindowSeconds = 0.25;  // aggregation window (docs/score.md)
inline constexpr int kMaxWindowFrames = 64;
inline constexpr double kPlausibleScore = 0.5;
// unexplained_wrench in flight: |a_CoM - g| / g beyond which the score falls
// (docs/score.md: calibrated; the stance threshold is Hicks's 5 %).
inline constexpr double kFlightGravityTolerance = 0.15;
// The same in real time, where a flight is seen in part and through the
// causal filter (its ringing after take-off; the segment model's CoM departs
// from a parabola over part of a flight): calibrated (docs/score.md, Real
// time: the bundled captures at 60-120 Hz reach 0.27).
inline constexpr double kRealtimeFlightTolerance = 0.30;
// ground_penetration judged against the clip's own estimated ground (no
// floor declared and the file's plane not one, file_plane_can_be_floor):
// the criterion's 50 mm below the floor plus the most the estimate lies
// above the floor on the bundled captures (cmu_01_01_hops: +47 mm, its
// slow soles' 10th percentile): calibrated, docs/score.md.
inline constexpr double kEstimatedGroundPenetrationMm = 97.0;

struct CriterionSpec {
  const char* name;
  const char* unit;
  double threshold;
  const char* source;
};
// Static table, indexed by plumb_criterion. nullptr for an unknown id.
const CriterionSpec* criterion_spec(int id);

inline double ramp_score(double value, double threshold) {
  if (!(value > threshold)) return 1.0;
  const double s = 2.0 - value / threshold;
  return s < 0 ? 0.0 : s;
}

// One criterion on one frame.
struct CriterionValue {
  double value = 0;                       // in the spec's unit
  double threshold = 0;                   // 0: the spec's; else this frame's (flight, one joint's noise)
  int32_t joint = PLUMB_ROLE_NONE;        // whom to blame, if anyone
  bool assessable = false;
};

struct FrameScore {
  CriterionValue c[kCriterionCount];
  double score[kCriterionCount];          // NaN when not assessable
  double frame_score = std::nan("");
  int32_t worst = -1;
  // repair signals (internal frame)
  double cop_outside_m = 0;
  Vec3 correction_force_n = Vec3::Zero();
  Vec3 correction_moment_nm = Vec3::Zero();
  double height_offset_m = 0;
};

// Fills score[] and frame_score / worst from c[].
void finish_frame_score(FrameScore* f);

struct ClipScoreState {
  double score = std::nan("");
  int32_t worst = -1;
  double worst_start_s = std::nan(""), worst_end_s = std::nan(""), worst_score = std::nan("");
  uint32_t frames = 0;
  double criterion_score[kCriterionCount];
  // The frame furthest beyond its threshold (value / threshold; the
  // threshold of a frame may differ from the criterion's: flight, one
  // joint's kinematic noise): its value, joint and threshold.
  double criterion_value[kCriterionCount];
  int32_t criterion_joint[kCriterionCount];
  double criterion_threshold[kCriterionCount];
  bool assessable[kCriterionCount];
  plumb_verdict verdict = PLUMB_VERDICT_NOT_ASSESSABLE;
};

// [real-time] Running worst-window aggregation. Trivially copyable.
class ClipScoreAccumulator {
 public:
  void configure(double frame_rate_hz) noexcept;  // also resets
  void reset() noexcept;
  void push(double time_s, const FrameScore& f) noexcept;
  const ClipScoreState& state() const noexcept { return st_; }
  int window_frames() const noexcept { return w_; }

 private:
  void update_clip() noexcept;
  int w_ = 15;
  int64_t count_ = 0;
  double times_[kMaxWindowFrames] = {};
  double scores_[kMaxWindowFrames][kCriterionCount] = {};
  double sum_[kCriterionCount] = {};
  int n_[kCriterionCount] = {};
  double window_start_[kCriterionCount] = {};
  double window_end_[kCriterionCount] = {};
  ClipScoreState st_;
};

void fill_criterion_info(int id, plumb_criterion_info* out);
// Score fields of a frame result (PLUMB_VALID_SCORE); `host` converts the
// repair vectors to the host's axes (nullptr: internal).
void write_frame_score(const FrameScore& f, double running, const AxisConversion* host, plumb_frame_result* r);
void fill_clip_score(const ClipScoreState& s, plumb_clip_score* out);

}  // namespace plumb
