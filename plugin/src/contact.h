// Stance-phase recognition and contacts (SPEC §2.5, §3 "Treadmill and
// in-place motion", "Contacts beyond feet"), after Pronost & Dumont §6.1.
//
//   create time   build_contact_model(): contact points per foot (heel, toe,
//                 ankle) and body points (knees, elbows, hands, pelvis) as
//                 fixed points in a joint frame.
//   per frame     foot_points_world() / body_points_world() [real-time].
//   offline       detect_contacts() over a whole clip: ground, treadmill /
//                 in-place analysis, the velocity, amplitude or configuration
//                 method (chosen automatically, with its reason), per-frame
//                 contact state and heel-strike / toe-off events per foot,
//                 contacts beyond the feet.
//   real-time     RealtimeContactDetector: the velocity method frame by frame
//                 (fixed-size state, no allocation, no exception), results for
//                 frame t - lag, identical to the offline velocity method.
//
// Left/right: arrays of two are indexed kLeft = 0, kRight = 1 and every
// output also carries its plumb_side. Frames count from 0 (ClipTrajectories::
// first_frame is the clip frame of element 0); times are the clip's.
//
// Rules and constants (namespace contact_rules below; the reasoning and the
// measurements behind each are in the .cpp named):
//
// * Velocity (paper §6.1 "vit", Table 2; contact_velocity.cpp): heel strike
//   when the strike point's speed FALLS below 0.73 m/s (it was >= 0.73 since
//   the last toe off), toe off when the off point's speed RISES above
//   0.39 m/s (it was below 0.39 since the heel strike: right after a heel
//   strike the toe is still coming down). Additions of ours: a foot at rest
//   (strike < 0.73 and off < 0.39, both near the ground) is in contact without
//   a crossing (a foot put down slowly); a toe falling from >= 0.73 to < 0.39
//   starts a contact (forefoot landing, hops); no toe off while the strike
//   point still rests on the ground (a foot pivoting on its heel); height
//   gates on each point's elevation above its resting level: 0.05 m to start
//   a contact (kFootLandingGate), 0.10 m to keep it (kFootHeightGate); every
//   transition must hold for `confirm` frames (kConfirmSeconds = 25 ms,
//   3 frames at 120 Hz) and is dated at the first. One-point sets (ankle only,
//   heel only) use 0.73 m/s for both events (band 0.39-0.73; the paper gives
//   no per-set thresholds). On a treadmill, in the belt frame.
// * Amplitude (Table 2: 13.0 % / 13.37 %; contact_methods.cpp): elevation
//   above the point's resting level; a cycle = one stride of that foot, cut at
//   its swings (strike point above kSwingMinElevation = 0.04 m, off point too
//   during the run); heel strike = first frame after the swing's apex below
//   13.0 % of the strike point's maximum in that swing; toe off = first frame
//   of the rise above 13.37 % of the off point's maximum, searching back from
//   the apex.
// * Configuration (§6.1 "config"; contact_methods.cpp): heel strike =
//   "extension" = first local maximum of the knee extension after the swing's
//   flexion peak (prominence >= 10 deg); toe off = "flexion" = the 2-D crossing
//   of the two legs' knee-angle curves (the ipsilateral knee becomes the more
//   flexed, held `confirm` frames) while its ankle trails, followed by >= 15
//   deg more flexion within 0.25 s.
// * Ground (contact_clip.cpp): given plane, or a horizontal plane at the 10th
//   percentile of the feet's sole heights over the frames where the point
//   moves < 0.39 m/s. Resting level per foot point: 10th percentile of its
//   elevation while slow, clamped to +-0.05 m.
// * Treadmill (contact_clip.cpp): root mean horizontal speed < 0.10 m/s and
//   both feet's median horizontal velocity over their on-ground frames
//   >= 0.20 m/s, agreeing within 0.15 m/s: belt velocity = mean of those
//   samples near the median. In place: root locked (horizontal excursion
//   < 0.01 m), feet stepping, no common slide: fore-aft not assessable.
// * Beyond feet (contact_clip.cpp): (height above ground - soft-tissue
//   radius) < 0.05 m and speed < 0.50 m/s, held `confirm` frames; radii knee
//   0.05, elbow 0.04, wrist 0.03, hand end 0.01, pelvis 0.08 m.
// * Automatic choice (contact_clip.cpp): points heel+toe > ankle+toe > heel >
//   ankle; method velocity unless the frame rate is < 20 Hz or a resting off
//   point's speed noise floor exceeds half the toe-off threshold, then
//   configuration (needs hips and knees), else amplitude. The reason says
//   which and why.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <plumb/plumb.h>

#include "math.h"
#include "model.h"

namespace plumb {

namespace contact_rules {
// Paper Table 2 (mean thresholds over 12 walks).
inline constexpr double kHeelStrikeSpeed = 0.73;       // m/s
inline constexpr double kToeOffSpeed = 0.39;           // m/s
inline constexpr double kHeelStrikeAmplitude = 0.130;  // fraction of the swing's max elevation
inline constexpr double kToeOffAmplitude = 0.1337;
// Ours (justified in contact_velocity.cpp / contact_clip.cpp).
inline constexpr double kFootHeightGate = 0.10;        // m, sole elevation above its resting level: stays in contact
inline constexpr double kFootLandingGate = 0.05;       // m, a contact starts only this close
inline constexpr double kConfirmSeconds = 0.025;       // s, transitions must hold this long
inline constexpr double kSwingMinElevation = 0.04;     // m, amplitude: a swing lifts the foot this much
inline constexpr double kMaxRestOffset = 0.05;         // m, |resting level - nominal| clamp
inline constexpr double kGroundPercentile = 0.10;
// The real-time detector's resting levels (OnlineRestLevel): a quarter, not
// the offline tenth. Online the samples are the clip so far, where a posture
// held a while can be more than a tenth of them (cmu_131_01_walk's kneel at
// 3.1-3.4 s holds the left toe 5 cm below its resting level: by 3.6 s the
// tenth percentile had settled there, clamped at -5 cm, and the toes on the
// ground in the kneel read 6 cm up); 0.25 and 0.5 give the same verdicts on
// the score_eval battery (docs/score.md, Real time).
inline constexpr double kOnlineRestPercentile = 0.25;
inline constexpr double kConfigMinProminenceDeg = 10.0;
inline constexpr double kConfigMinSwingFlexionDeg = 15.0;
inline constexpr double kConfigSwingWindowS = 0.25;
inline constexpr double kConfigLocalMaxWindowS = 0.04;
inline constexpr double kRootStillSpeed = 0.10;        // m/s, mean horizontal root speed
inline constexpr double kRootLockedExcursion = 0.01;   // m
inline constexpr double kMinBeltSpeed = 0.20;          // m/s
inline constexpr double kBeltFeetAgreement = 0.15;     // m/s
inline constexpr double kStanceBand = 0.03;            // m, "on the ground" band for the belt estimate
inline constexpr double kBodyContactGap = 0.05;        // m
inline constexpr double kBodyContactSpeed = 0.50;      // m/s
inline constexpr double kKneeRadius = 0.05;            // m
inline constexpr double kElbowRadius = 0.04;
inline constexpr double kWristRadius = 0.03;
inline constexpr double kHandEndRadius = 0.01;
inline constexpr double kPelvisRadius = 0.08;
inline constexpr double kMinRateHz = 20.0;             // below: finite-difference speeds unusable
inline constexpr double kNoiseFloorFraction = 0.5;     // of the toe-off speed
inline constexpr double kAnkleHeightRatio = 0.039;     // ankle height / stature (Winter 2009, Fig. 4.1)
inline constexpr int kMaxConfirmFrames = 16;
}  // namespace contact_rules

inline constexpr int kLeft = 0;
inline constexpr int kRight = 1;
inline plumb_side foot_side(int foot) { return foot == kLeft ? PLUMB_SIDE_LEFT : PLUMB_SIDE_RIGHT; }
const char* foot_name(int foot);  // "left" / "right"

enum class ContactPointSet : uint8_t { kHeelToe, kAnkleToe, kAnkleOnly, kHeelOnly };
enum class ContactMethod : uint8_t { kNone, kVelocity, kAmplitude, kConfiguration };
enum class GaitEventKind : uint8_t { kHeelStrike, kToeOff };
enum class FootPoint : uint8_t { kHeel, kToe, kAnkle };
enum class MotionFrameKind : uint8_t { kOverground, kTreadmill, kInPlace };
enum class BodyPart : uint8_t { kKnee, kElbow, kHand, kPelvis };

const char* point_set_name(ContactPointSet s);  // "heel+toe", "ankle+toe", "ankle", "heel"
const char* method_name(ContactMethod m);       // "none", "velocity", "amplitude", "configuration"
const char* event_name(GaitEventKind k);        // "heel_strike", "toe_off"
const char* foot_point_name(FootPoint p);       // "heel", "toe", "ankle"
const char* frame_kind_name(MotionFrameKind k); // "overground", "treadmill", "in_place"
const char* body_part_name(BodyPart p);         // "knee", "elbow", "hand", "pelvis"

// The point that marks the strike (heel, or ankle without a heel) and the one
// that marks the toe off (toe; the same point for one-point sets).
FootPoint strike_point(ContactPointSet s);
FootPoint off_point(ContactPointSet s);
inline bool single_point(ContactPointSet s) { return strike_point(s) == off_point(s); }

// A point fixed in a joint's frame.
struct LocalPoint {
  int32_t joint = -1;
  Vec3 local_m{0, 0, 0};
  bool valid() const { return joint >= 0; }
};

struct FootContactModel {
  plumb_side side = PLUMB_SIDE_LEFT;
  int32_t hip_joint = -1, knee_joint = -1, ankle_joint = -1, toes_joint = -1;  // -1 absent
  LocalPoint heel;   // body model's heel (foot segment proximal end), ankle frame
  LocalPoint toe;    // toe tip (foot segment distal end), toes joint frame (ankle without one)
  LocalPoint ankle;  // ankle joint centre
  // Height of each point above the sole in the bind pose (heel/toe 0 for the
  // body model's foot; ankle: bind-pose ankle above the sole, else 0.039 H).
  double nominal_height_m[3] = {0, 0, 0};  // [FootPoint]
  std::string heel_source, toe_source;
  // Inline: the score and the detector ask it for every point of every frame.
  bool has(FootPoint p) const {
    switch (p) {
      case FootPoint::kHeel: return heel.valid();
      case FootPoint::kToe: return toe.valid();
      case FootPoint::kAnkle: return ankle.valid();
    }
    return false;
  }
};

struct BodyContactPoint {
  BodyPart part = BodyPart::kKnee;
  plumb_side side = PLUMB_SIDE_CENTER;
  LocalPoint point[2];
  double radius_m[2] = {0, 0};
  int count = 0;           // 1 or 2 sub-points (hand: wrist centre and hand end)
  std::string name;        // "knee_l", "hand_r", "pelvis", ...
  std::string what;        // which body point, e.g. "knee joint centre - 0.05 m"
};

struct ContactModel {
  FootContactModel foot[2];           // [kLeft, kRight]
  std::vector<BodyContactPoint> body; // knees, elbows, hands, pelvis (those present)
  std::vector<std::string> notes;
  bool has_set(ContactPointSet s) const;  // on both feet
  bool best_set(ContactPointSet* out) const;  // heel+toe > ankle+toe > heel > ankle
  bool has_legs() const;                  // hips, knees, ankles on both sides
  size_t body_count() const { return body.size(); }
};

// Create time. False + *error when no foot point can be found (no ankle).
bool build_contact_model(const Model& model, ContactModel* out, std::string* error);

// World positions of the foot points of one frame. [real-time]
struct FootWorld {
  Vec3 p[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // [FootPoint]; zero when absent
  const Vec3& at(FootPoint k) const { return p[static_cast<int>(k)]; }
  Vec3& at(FootPoint k) { return p[static_cast<int>(k)]; }
};
void foot_points_world(const ContactModel& cm, const Vec3* joint_pos, const Quat* joint_rot,
                       FootWorld out[2]) noexcept;
// out[k * 2 + s] for body point k, sub-point s (unused sub-points = zero).
void body_points_world(const ContactModel& cm, const Vec3* joint_pos, const Quat* joint_rot,
                       Vec3* out) noexcept;

struct ContactPlane {
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 0, 1};  // unit, up
  double height(const Vec3& p) const { return (p - point).dot(normal); }
};

// A whole clip, world positions per frame (internal axes, metres).
struct ClipTrajectories {
  int64_t first_frame = 0;           // clip frame number of element 0
  std::vector<double> time_s;        // [frames], increasing
  std::vector<FootWorld> feet[2];    // [frames]
  std::vector<Vec3> hip[2], knee[2]; // [frames] joint centres (empty if absent)
  std::vector<Vec3> pelvis;          // [frames] root
  std::vector<Vec3> body;            // [frames * body_count * 2]
  size_t body_count = 0;
  size_t frames() const { return time_s.size(); }
};
// Appends one frame from joint poses (create/offline time: allocates).
void append_frame(const ContactModel& cm, double time_s, const Vec3* joint_pos,
                  const Quat* joint_rot, ClipTrajectories* clip);

// Thresholds of the velocity method (defaults: the paper's).
struct VelocityParams {
  double heel_strike_speed = contact_rules::kHeelStrikeSpeed;
  double toe_off_speed = contact_rules::kToeOffSpeed;
  double height_gate_m = contact_rules::kFootHeightGate;
  double landing_gate_m = contact_rules::kFootLandingGate;
  int confirm_frames = 0;  // 0 = from kConfirmSeconds and the frame rate (>= 1)
};

struct ContactOptions {
  bool auto_points = true;
  ContactPointSet points = ContactPointSet::kHeelToe;
  bool auto_method = true;
  ContactMethod method = ContactMethod::kVelocity;
  bool has_ground = false;
  ContactPlane ground;
  bool has_belt = false;               // given belt velocity (horizontal part used)
  Vec3 belt_velocity{0, 0, 0};
  bool detect_treadmill = true;
  VelocityParams velocity;
  double strike_amplitude = contact_rules::kHeelStrikeAmplitude;
  double off_amplitude = contact_rules::kToeOffAmplitude;
  bool body_contacts = true;
};

struct GaitEvent {
  int foot = kLeft;                    // kLeft / kRight
  plumb_side side = PLUMB_SIDE_LEFT;
  GaitEventKind kind = GaitEventKind::kHeelStrike;
  int64_t frame = 0;                   // clip frame
  double time_s = 0;
  FootPoint point = FootPoint::kHeel;  // the point whose signal triggered it
};

struct GroundEstimate {
  ContactPlane plane;
  bool given = false;
  size_t samples = 0;
  std::string how;
};

struct MotionFrameAnalysis {
  MotionFrameKind kind = MotionFrameKind::kOverground;
  Vec3 belt_velocity{0, 0, 0};         // velocity of the belt (stance feet), world; 0 if none
  bool belt_given = false;
  bool root_locked = false;
  bool fore_aft_assessable = true;     // false for in-place cycles
  double root_mean_speed = 0;          // m/s, horizontal, net displacement / duration
  double root_excursion_m = 0;         // max horizontal distance from the mean position
  double feet_speed[2] = {0, 0};       // median horizontal speed over the on-ground frames
  std::string reason;
};

struct BodyContactInterval {
  size_t body_index = 0;               // into ContactModel::body
  BodyPart part = BodyPart::kKnee;
  plumb_side side = PLUMB_SIDE_CENTER;
  int64_t first_frame = 0, last_frame = 0;  // clip frames, inclusive
  double min_gap_m = 0;                // smallest (height - radius) in the interval
};

struct ContactResult {
  bool ok = false;
  std::string error;
  ContactPointSet points = ContactPointSet::kHeelToe;
  ContactMethod method = ContactMethod::kNone;
  std::string reason;                  // why this point set and method
  GroundEstimate ground;
  MotionFrameAnalysis frame;
  // Resting level of each foot point above the ground (minus its nominal
  // height above the sole), [foot][FootPoint]; only the set's points.
  double rest_level_m[2][3] = {{0, 0, 0}, {0, 0, 0}};
  int confirm_frames = 1;
  std::vector<uint8_t> contact[2];     // [frames] 0/1 per foot
  std::vector<GaitEvent> events;       // by frame, left before right
  std::vector<uint8_t> body_state;     // [frames * body_count] 0/1
  std::vector<BodyContactInterval> body_contacts;
  std::vector<std::string> notes;
};

ContactResult detect_contacts(const ContactModel& cm, const ClipTrajectories& clip,
                              const ContactOptions& options);

// ---- building blocks (exposed for tests and for the CLI) -------------------

// Velocities by finite differences (central inside, one-sided at the ends),
// minus `belt` (horizontal part).
Vec3 point_velocity(const std::vector<FootWorld>& f, const std::vector<double>& t, size_t i,
                    FootPoint p, const Vec3& belt);
MotionFrameAnalysis analyse_motion_frame(const ContactModel& cm, const ClipTrajectories& clip,
                                         ContactPointSet set);
GroundEstimate estimate_ground(const ContactModel& cm, const ClipTrajectories& clip,
                               ContactPointSet set, const Vec3& belt);
int confirm_frames_for(const std::vector<double>& time_s, int requested);

// Per-foot inputs of the methods, precomputed (offline).
struct FootSignals {
  std::vector<double> v_strike, v_off;  // speeds in the belt frame
  std::vector<double> sole_strike, sole_off;  // elevations above each point's resting level
};
// Outputs of one method for one foot.
struct FootPhases {
  std::vector<uint8_t> contact;
  std::vector<GaitEvent> events;  // frame = index into the arrays (caller offsets)
};
void velocity_method(const FootSignals& s, ContactPointSet set, const VelocityParams& p,
                     int confirm, int foot, FootPhases* out);
void amplitude_method(const FootSignals& s, double strike_fraction, double off_fraction,
                      int confirm, int foot, FootPhases* out);
// ext[2]: knee extension angles (deg, 180 = straight) per leg; lead[t] > 0
// when the left ankle is ahead of the right along the forward direction.
// `initial` only decides the state of the first frame (velocity rule).
void configuration_method(const std::vector<double> ext[2], const std::vector<double>& lead,
                          const std::vector<double>& time_s, const FootSignals sig[2],
                          const VelocityParams& initial, int confirm, FootPhases out[2]);

// Shared by the offline and real-time paths (identical arithmetic). [real-time]
// Speed of point p from frame a to frame b (b > a; 0 when the times do not
// increase), in the frame moving with `belt` (horizontal, z ignored).
double point_speed(const FootWorld& pa, const FootWorld& pb, double ta, double tb, FootPoint p,
                   const Vec3& belt) noexcept;
// Elevation of one foot point: its height above the ground minus its nominal
// height above the sole, minus its resting level.
double sole_elevation(const FootWorld& w, FootPoint p, const ContactPlane& g,
                      const double nominal_height_m[3], double rest_level_m) noexcept;

// ---- real-time --------------------------------------------------------------

// One foot's velocity state machine with `confirm` frames of look-ahead.
// Fixed size; shared by velocity_method() and RealtimeContactDetector.
class FootVelocityMachine {
 public:
  struct Sample {
    double v_strike = 0, v_off = 0;
    bool low_strike = false, low_off = false;    // each point within the height gate
    bool land_strike = false, land_off = false;  // each point within the landing gate
  };
  struct Decision {
    int64_t index = 0;   // sample index since reset
    uint8_t contact = 0;
    int8_t event = -1;   // -1 none, else GaitEventKind
    uint8_t point = 0;   // FootPoint that triggered
  };
  void configure(const VelocityParams& p, bool single, FootPoint strike, FootPoint off,
                 int confirm) noexcept;
  void reset() noexcept;
  void push(const Sample& s) noexcept;
  // Decides the oldest pending sample once `confirm` samples are pending
  // (or, with `final`, whenever one is pending: end of the clip).
  bool pop(Decision* d, bool final = false) noexcept;

 private:
  Sample ring_[contact_rules::kMaxConfirmFrames];
  int head_ = 0, count_ = 0;
  int64_t next_index_ = 0;
  int confirm_ = 1;
  bool single_ = false;
  FootPoint strike_ = FootPoint::kHeel, off_ = FootPoint::kToe;
  double vs_ = contact_rules::kHeelStrikeSpeed, vo_ = contact_rules::kToeOffSpeed;
  double vx_ = contact_rules::kToeOffSpeed;
  bool started_ = false, on_ = false, armed_off_ = false, armed_s_ = false, armed_o_ = false;
  bool prev_off_fast_ = false;
  const Sample& at(int k) const { return ring_[(head_ + k) % contact_rules::kMaxConfirmFrames]; }
};

struct RealtimeContactConfig {
  ContactPointSet points = ContactPointSet::kHeelToe;
  VelocityParams velocity;             // confirm_frames must be >= 1 here (0 -> 3)
  ContactPlane ground;
  double nominal_height_m[2][3] = {{0, 0, 0}, {0, 0, 0}};  // per foot, per FootPoint
  // Resting levels learnt online (OnlineRestLevel) when true, else these
  // fixed ones, [foot][FootPoint] (the offline analysis' own: the detector
  // then decides exactly as the offline velocity method, lag frames later).
  bool learn_rest_levels = true;
  double rest_level_m[2][3] = {{0, 0, 0}, {0, 0, 0}};
  Vec3 belt_velocity{0, 0, 0};
};

struct RealtimeContactFrame {
  int64_t frame = -1;                  // frames since reset; valid when >= 0
  double time_s = 0;
  uint8_t contact[2] = {0, 0};
  int8_t event[2] = {-1, -1};          // -1 or GaitEventKind, per foot
  uint8_t point[2] = {0, 0};           // FootPoint that triggered the event
};

// [real-time] No allocation, no exception; trivially copyable state.
// The offline resting level's causal counterpart (contact_clip.cpp): per
// foot point, the kOnlineRestPercentile percentile (rank floor(q (n - 1)),
// as the offline percentile's) of its elevation above the ground (minus its
// nominal height) over the samples so far where it moves slower than 0.39 m/s,
// clamped to +-kMaxRestOffset, in 1 mm bins (a histogram over the clamp's
// range and the rank's bin followed as samples come: O(1) a sample, no
// allocation). 0 until the point's first slow sample.
class OnlineRestLevel {
 public:
  static constexpr int kBins = 101;  // 1 mm over [-kMaxRestOffset, +kMaxRestOffset]
  void reset() noexcept;
  void add(double elevation_m) noexcept;
  double value() const noexcept;
  uint32_t count() const noexcept { return n_; }

 private:
  uint32_t hist_[kBins] = {};
  uint32_t n_ = 0;
  int q_ = 0;          // the bin holding the sample of rank floor(q (n - 1))
  uint32_t below_ = 0; // samples in the bins below q_
};

class RealtimeContactDetector {
 public:
  void configure(const RealtimeContactConfig& c) noexcept;  // also resets
  void reset() noexcept;
  int lag() const noexcept { return confirm_; }  // output frame = newest - lag
  // Feeds frame t (times increasing). True when *out holds frame t - lag.
  bool step(double time_s, const FootWorld feet[2], RealtimeContactFrame* out) noexcept;
  // End of the clip: call until false to get the last `lag` frames.
  bool flush(RealtimeContactFrame* out) noexcept;
  // The resting levels learnt so far (OnlineRestLevel), [foot][FootPoint]:
  // the elevation above the ground, minus the nominal height, at which each
  // point of the set rests (0 for the others and before a point's first
  // slow sample).
  void rest_levels(double out[2][3]) const noexcept;

 private:
  void emit(const FootVelocityMachine::Decision d[2], RealtimeContactFrame* out) const noexcept;
  // The sample of frame g (speeds from frames a and b); learns the resting
  // levels from it (after judging it against those learnt before).
  FootVelocityMachine::Sample sample(int foot, int64_t g, int64_t a, int64_t b) noexcept;
  RealtimeContactConfig cfg_;
  OnlineRestLevel rest_[2][2];  // [foot][0: the set's strike point, 1: its off point]
  // The resting level in use for a foot's strike (slot 0) or off point (1):
  // the learnt one, or the configured one when not learning.
  double level(int foot, int slot) const noexcept;
  FootVelocityMachine machine_[2];
  static constexpr int kRing = contact_rules::kMaxConfirmFrames + 4;
  double times_[kRing] = {};
  FootWorld feet_[kRing][2];
  int64_t count_ = 0;   // frames received
  bool flushed_last_ = false;
  int confirm_ = 3;
};

}  // namespace plumb
