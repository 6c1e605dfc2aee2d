// Per-character state and the per-frame pipeline (MuJoCo's mjData): one
// block sized at creation, nothing allocated afterwards.
//
//   pose -> convert (host -> SI, Z up) -> forward kinematics -> CoM
//        -> derivatives for frame t - lag -> result (output frame)
//        -> real-time low-pass of segment CoMs and joint orientations
//           (filter.h) -> stance phases (contact.h, velocity method)
//        -> ground reaction (single / double support with the CoM-projection
//           split / flight) -> joint loads (inverse_dynamics.h)
//
// The ring holds the last lag + 5 frames of times, CoMs and positions (the
// kinematic-noise criterion reads five up to t - lag + 2) and the last
// max(3, lag + 2) of orientations: enough for a centred 3-point derivative
// at t - lag (lag >= 1) or a backward one (lag = 0). A probe writes only
// into its own slot and scratch, so the state is untouched.
#pragma once
#include <cstddef>
#include <cstdint>

#include <plumb/plumb.h>

#include "contact.h"
#include "filter.h"
#include "ground_reaction.h"
#include "inverse_dynamics.h"
#include "model.h"
#include "score.h"
#include "score_frame.h"

namespace plumb {

inline constexpr uint32_t kMaxLagFrames = 16;
static_assert(kMaxLagFrames < 64, "MotionState::translated_bits_ holds one bit per frame of the lag");

// What one step (or probe) writes and then reads before it returns; nothing
// in it is kept from one call to the next. Every validator has one in its
// block; step_many lends the first validator's to the whole batch, so a
// crowd stepped on one thread keeps one copy warm instead of one per
// character (the others stay untouched). Sized by the model only.
struct StepScratch {
  Quat* local_rot = nullptr;           // [n] the pose's rotations, internal axes
  Vec3* local_off = nullptr;           // [n] its translations
  Vec3* seg_com = nullptr;             // [s] segment CoMs of the new frame
  Quat* seg_rot = nullptr;             // [s] segment orientations of the new frame
  Vec3* seg_acc = nullptr;             // [s] filtered CoM accelerations
  Vec3* omega = nullptr;               // [s] filtered segment angular velocities
  Vec3* omega_dot = nullptr;           // [s] and accelerations
  Vec3* jforce = nullptr;              // [n] joint loads (the score reads the moments)
  Vec3* jmoment = nullptr;             // [n]
  SegmentTerms* seg_terms = nullptr;   // [s] shared by both dynamics passes
};

// Poses beyond this distance from the origin (root or joint translations,
// metres, any axis) are refused: far beyond any capture volume or game
// world, and far enough that one frame's jump would stay in the low-pass
// filter's output for seconds.
inline constexpr double kMaxCoordinateM = 1e7;

// A host's ground plane (host units and axes) checked and in plumb's frame:
// finite, its point within kMaxCoordinateM, its normal non-zero and pointing
// up; false with the reason in error otherwise.
bool ground_plane_to_internal(const AxisConversion& conventions, const plumb_ground& ground, Vec3* point_m,
                              Vec3* normal, char* error, size_t capacity);

struct GroundState {
  plumb_ground_kind kind = PLUMB_GROUND_PLANE;
  Vec3 point_m{0, 0, 0};   // internal
  Vec3 normal{0, 0, 1};    // internal, unit
  plumb_height_fn height = nullptr;
  void* height_user = nullptr;
};

class MotionState {
 public:
  // Bytes needed for the arrays that follow the object in its block.
  static size_t array_bytes(const Model& model, uint32_t lag_frames);

  static size_t array_bytes(const Model& model, uint32_t lag_frames, const RealtimeDesign& design);

  // `arrays` points at array_bytes() bytes, 64-byte aligned, owned by the caller.
  // `design` is the real-time low-pass (realtime_design, at create time).
  MotionState(const Model* model, uint32_t lag_frames, plumb_output_frame output,
              const RealtimeDesign& design, void* arrays);

  // [real-time] probe = evaluate without changing the state. On error writes
  // a message into `error` (capacity bytes) and leaves the state unchanged.
  // `scratch`: another validator's of the same model (step_many), or null
  // for this one's own; it must not be in use by another call meanwhile.
  plumb_status step(const plumb_pose* pose, plumb_frame_result* result, bool probe, char* error,
                    size_t capacity, const StepScratch* scratch = nullptr);
  const StepScratch& scratch() const { return scratch_; }
  // Asks the caches for what the next step reads and writes: the frame ring,
  // the filter, contact and clip-score state, and the host's result (may be
  // null). step_many calls it for the batch's next validator while it steps
  // this one. Changes nothing.
  void prefetch(const plumb_frame_result* result) const noexcept;
  void reset();
  // [real-time] validates and converts; false + message on a bad ground.
  bool set_ground(const plumb_ground* ground, char* error, size_t capacity);
  // Create time: the treadmill belt's velocity (internal axes, m/s; 0 = none).
  void set_belt_velocity(const Vec3& v);

  // Create time: the nominal frame rate for the score's windows.
  void configure_score(double frame_rate_hz);
  const ClipScoreState& clip_score() const { return clip_.state(); }
  const ClipScoreAccumulator& clip_accumulator() const { return clip_; }
  // Offline use (a looping clip analysed in real time): start the clip score
  // afresh, keeping the motion's history (filters, rings, score windows).
  void restart_clip_score() noexcept { clip_.reset(); }

  const Model& model() const { return *model_; }
  int64_t frames_seen() const { return count_; }
  // The mutable state a probe must not touch (for tests): the ring and counters.
  const void* state_begin() const { return state_begin_; }
  size_t state_size() const { return state_bytes_; }
  uint32_t lag() const { return lag_; }

 private:
  struct Slot {
    double* time;   // one value
    Vec3* pos;
    Quat* rot;
    Vec3* com;      // one value
  };
  // A frame's place in the two rings: s in the ring of times, CoMs and
  // positions (ring_ frames), q in the shorter one of orientations (qring_).
  struct SlotIndex {
    uint32_t s, q;
  };
  Slot slot(SlotIndex i) const;
  SlotIndex slot_of(int64_t frame, int64_t newest, bool probe) const;
  void write_result(int64_t newest, bool probe, plumb_frame_result* result) const;
  void configure_contacts();
  // Dynamics of frame e = newest - lag into result (when the filter and the
  // contact detector have it). `contacts` is the detector as it stands after
  // this frame (a copy for a probe).
  void write_dynamics(int64_t newest, bool probe, const RealtimeContactDetector& contacts,
                      const RealtimeContactFrame* decided, const StepScratch& sc, plumb_frame_result* result);
  // The score of frame newest - lag (after write_dynamics), into `result`
  // and, for a step, into the running clip score.
  // The score's per-frame history (slide, noise and flight state): none.
  void clear_score_history();
  // rest: the stance detector's resting levels after this frame (skating's
  // planted band and the supports' test, as offline; not floating).
  void write_score(int64_t newest, bool probe, const StepScratch& sc, const double rest[2][3],
                   plumb_frame_result* result);
  // Foot points of a frame still in the ring (kFootRing > lag + the skate
  // half-base); the probe's newest frame lives in probe_feet_.
  const FootWorld* feet_at(int64_t frame, int64_t newest, bool probe) const;

  const Model* model_;
  uint32_t lag_;
  uint32_t ring_;       // lag + 5 frames of times, CoMs, positions (+ the probe's)
  uint32_t qring_;      // max(3, lag + 2) frames of orientations (+ the probe's)
  plumb_output_frame output_;
  int64_t count_ = 0;   // frames accepted since create/reset
  // Frame count_'s slots (count_ % ring_, count_ % qring_), kept as count_
  // advances: slot_of counts back from them without a division.
  uint32_t next_s_ = 0, next_q_ = 0;
  // x % ring_ for x < 2 ring_ and x % qring_ for x < 3 qring_ (slot_of's
  // wrap as one load; set at create: lag <= kMaxLagFrames, which both
  // creators, validator_create and analysis_create, check first).
  uint8_t wrap_s_[2 * (kMaxLagFrames + 5)] = {};
  uint8_t wrap_q_[3 * (kMaxLagFrames + 2)] = {};
  GroundState ground_;
  Vec3 belt_{0, 0, 0};  // horizontal part used

  // state region (ring + times)
  void* state_begin_ = nullptr;
  size_t state_bytes_ = 0;
  double* times_ = nullptr;  // [ring + 1]
  Vec3* coms_ = nullptr;     // [ring + 1]
  Vec3* pos_ = nullptr;      // [(ring + 1) * n]; slot `ring` is the probe's
  Quat* rot_ = nullptr;      // [(qring + 1) * n]; slot `qring` is the probe's
  StepScratch scratch_;       // this validator's own (in the block)

  // dynamics
  bool dynamics_ = false;     // a body and a contact model
  RealtimeFilter filter_;     // its state lives in the block (state region)
  RealtimeContactDetector contact_;
  // contact decisions by frame (ring of kDecided)
  static constexpr int kDecided = 64;
  RealtimeContactFrame decided_[kDecided];
  int64_t newest_decided_ = -1;  // the largest frame in decided_ (-1: none)

  // score (score.h): model constants, running clip score, and rings of the
  // feet and of the planted-point slide speeds (state: a probe reads them
  // and writes only the scratch copies)
  ScoreModel score_model_;
  ClipScoreAccumulator clip_;
  static constexpr int kFootRing = 32;
  static constexpr int kSlideRing = 128;
  FootWorld foot_ring_[kFootRing][2];
  static_assert((kSlideRing & (kSlideRing - 1)) == 0, "a power of two: indices by mask");
  double slide_ring_[kSlideRing] = {};  // slide speed * nominal dt of each frame, 0 = none
  // Each frame's slide speed where it is planted with a foot in stance, -1
  // otherwise (foot_skating's sustained part: the window's smallest).
  double sustain_ring_[kSlideRing] = {};
  // kinematic_noise of the last frames, for the hold over a window (a short
  // kinematic fault must empty a window; offline it is held over +-W/2, in
  // real time over the W frames up to the output frame). Not assessable = none.
  static constexpr int kNoiseRing = 64;  // >= kMaxWindowFrames
  static_assert((kNoiseRing & (kNoiseRing - 1)) == 0 && kNoiseRing >= kMaxWindowFrames, "mask, one window");
  CriterionValue noise_ring_[kNoiseRing] = {};
  double noise_beyond_[kNoiseRing] = {};  // value / threshold of each, -1 when not assessable
  // The stance moment fraction of each frame (score_frame.h), -1 when the
  // frame was not judged in stance: its sustained value is the trailing
  // window's smallest.
  double moment_ring_[kNoiseRing] = {};
  int skate_half_ = 6;                // frames each side for speeds
  int skate_frames_ = 60;             // frames summed (kSkateWindowS)
  double nominal_dt_ = 1.0 / 60;
  // Flights are judged only this long after the last support (the
  // low-pass's settling: a take-off's push stays in its output that long;
  // configure_score) and while the feet are clear of the ground.
  double flight_settle_s_ = 0;
  double last_support_s_ = -1e300;     // time of the newest frame judged in contact
  // The judged flight so far (consecutive frames): the sum of its demanded forces.
  Vec3 flight_force_sum_{0, 0, 0};
  uint32_t flight_frames_ = 0;
  int64_t flight_last_frame_ = -1;
  double flight_first_s_ = 0;  // the time of that flight's first judged frame
  FootWorld probe_feet_[2];           // scratch: the probe's newest frame
  // Whether each frame's pose carried joint translations (bit frame & 63;
  // kMaxLagFrames < 64): without them bone_length is 0 by construction.
  uint64_t translated_bits_ = 0;
  bool probe_translated_ = false;     // scratch: the probe's newest frame
  // filled by write_dynamics for write_score (scratch)
  struct DynScratch {
    bool valid = false;
    Wrench residual;
    Vec3 com{0, 0, 0};
    double com_height = 0;
    uint8_t in_contact[2] = {0, 0};
    double cop_outside = 0;
    ContactPlane plane;
  } dyn_;
  plumb_frame_result scratch_result_{};
};

}  // namespace plumb
