#include "motion_state.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "inverse_dynamics.h"
#include "kinematics.h"
#include "message.h"
#include "rotation_filter.h"

namespace plumb {
namespace {

constexpr size_t align64(size_t x) { return (x + 63) & ~size_t(63); }

// Weights of the 3-point Lagrange derivative of samples at times t0 < t1 < t2,
// evaluated at t = t[k]. d1 for the first derivative, d2 for the second.
void lagrange3(const double* t, int k, double* d1, double* d2) {
  const double x = t[k];
  const double a = (t[0] - t[1]) * (t[0] - t[2]);
  const double b = (t[1] - t[0]) * (t[1] - t[2]);
  const double c = (t[2] - t[0]) * (t[2] - t[1]);
  d1[0] = (2 * x - t[1] - t[2]) / a;
  d1[1] = (2 * x - t[0] - t[2]) / b;
  d1[2] = (2 * x - t[0] - t[1]) / c;
  d2[0] = 2 / a;
  d2[1] = 2 / b;
  d2[2] = 2 / c;
}

// AxisConversion::ToHost with its permutation as template constants: the
// output loops run with one of the six (chosen once per call), so each
// component is read at a fixed offset instead of through the index array
// (which sent every converted vector through memory). The same products
// with the same +-1 signs: the same bits.
template <int T0, int T1, int T2>
struct FixedToHost {
  double s[3], a[3];
  Vec3 vector(const Vec3& v) const { return Vec3(s[0] * v[T0], s[1] * v[T1], s[2] * v[T2]); }
  Vec3 axial(const Vec3& v) const { return Vec3(a[0] * v[T0], a[1] * v[T1], a[2] * v[T2]); }
};

// Calls f(conversion) with h's permutation fixed (h itself if it is not one
// of the six, which AxisConversion never makes).
template <class F>
void with_fixed_axes(const AxisConversion::ToHost& h, F&& f) {
  const auto fixed = [&h, &f](auto conversion) {
    for (int k = 0; k < 3; ++k) {
      conversion.s[k] = h.s[k];
      conversion.a[k] = h.a[k];
    }
    f(conversion);
  };
  switch (h.t[0] * 9 + h.t[1] * 3 + h.t[2]) {
    case 0 * 9 + 1 * 3 + 2: return fixed(FixedToHost<0, 1, 2>{});
    case 0 * 9 + 2 * 3 + 1: return fixed(FixedToHost<0, 2, 1>{});
    case 1 * 9 + 0 * 3 + 2: return fixed(FixedToHost<1, 0, 2>{});
    case 1 * 9 + 2 * 3 + 0: return fixed(FixedToHost<1, 2, 0>{});
    case 2 * 9 + 0 * 3 + 1: return fixed(FixedToHost<2, 0, 1>{});
    case 2 * 9 + 1 * 3 + 0: return fixed(FixedToHost<2, 1, 0>{});
    default: return f(h);
  }
}

// The host's four joint-load arrays (any may be null: not asked for).
struct JointLoadArrays {
  double* force;
  double* moment;
  double* moment_parent;
  double* moment_anatomical;
};

// write_dynamics's per-joint output: each array only when the host asked
// for it (the parent-frame moment only when one of its two arrays is
// wanted). h: the host-axis map (FixedToHost or ToHost); axes: the
// anatomical axes in the parent's frame, or null (zeros).
template <bool kAll, class Map>
void joint_loads_out(const Map h, const JointLoadArrays out, const size_t n, const int32_t* const parents,
                     const Quat* const rot, const Mat3* const axes, const Vec3* const jforce,
                     const Vec3* const jmoment) {
  const auto put = [](double* o, const Vec3& v) {
    o[0] = v[0];
    o[1] = v[1];
    o[2] = v[2];
  };
  double* const out_f = out.force;
  double* const out_m = out.moment;
  double* const out_mp = out.moment_parent;
  double* const out_anat = out.moment_anatomical;
  for (size_t j = 0; j < n; ++j) {
    if (kAll || out_f) put(out_f + 3 * j, h.vector(jforce[j]));
    if (kAll || out_m) put(out_m + 3 * j, h.axial(jmoment[j]));
    if (!kAll && !out_mp && !out_anat) continue;
    const int32_t p = parents[j];
    const Vec3 mp = p >= 0 ? Vec3(rot[p].conjugate() * jmoment[j]) : jmoment[j];
    if (kAll || out_mp) put(out_mp + 3 * j, h.axial(mp));
    if (kAll) put(out_anat + 3 * j, Vec3(axes[j] * mp));
    else if (out_anat) put(out_anat + 3 * j, axes ? Vec3(axes[j] * mp) : Vec3::Zero());
  }
}

// AxisConversion::ToInternal's rotation with the permutation and the
// host's quaternion order (where w and the vector start) as template
// constants: constant offsets, the same ±1 products.
template <int S0, int S1, int S2, int W, int V>
struct FixedToInternal {
  double a[3];
  Quat rotation(const double* q) const {
    const double* v = q + V;
    return Quat(q[W], a[0] * v[S0], a[1] * v[S1], a[2] * v[S2]);
  }
};

// Calls f(conversion) with c's permutation and order fixed (c itself for
// anything else, which AxisConversion never makes); returns f's result.
template <class F>
size_t with_fixed_input_axes(const AxisConversion::ToInternal& c, F&& f) {
  const auto fixed = [&c, &f](auto conversion) {
    for (int k = 0; k < 3; ++k) conversion.a[k] = c.a[k];
    return f(conversion);
  };
  const bool wxyz = c.w_at == 0 && c.v_at == 1, xyzw = c.w_at == 3 && c.v_at == 0;
  if (!wxyz && !xyzw) return f(c);
  switch (c.src[0] * 9 + c.src[1] * 3 + c.src[2]) {
#define PLUMB_FIXED_IN(a, b, d)                                                              \
  case a * 9 + b * 3 + d:                                                                   \
    return wxyz ? fixed(FixedToInternal<a, b, d, 0, 1>{}) : fixed(FixedToInternal<a, b, d, 3, 0>{});
    PLUMB_FIXED_IN(0, 1, 2)
    PLUMB_FIXED_IN(0, 2, 1)
    PLUMB_FIXED_IN(1, 0, 2)
    PLUMB_FIXED_IN(1, 2, 0)
    PLUMB_FIXED_IN(2, 0, 1)
    PLUMB_FIXED_IN(2, 1, 0)
#undef PLUMB_FIXED_IN
    default: return f(c);
  }
}

// The pose's rotations into internal axes, each normalised by its norm
// (the conversion is a signed permutation: the norm is the host's). The
// index of the first that is not a unit quaternion within float rounding
// (the test is false for a NaN or infinite norm too: one comparison), n
// when all are; local is written up to it.
template <class Conv>
size_t rotations_to_internal(const Conv conv, const double* const rotations, const size_t n, Quat* const local) {
  for (size_t j = 0; j < n; ++j) {
    const double* q = rotations + 4 * j;
    const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    const double norm = std::sqrt(n2);
    if (!(std::fabs(norm - 1.0) <= 1e-2)) return j;
    Quat l = conv.rotation(q);
    l.coeffs() *= 1.0 / norm;
    local[j] = l;
  }
  return n;
}

void prefetch_bytes(const void* begin, size_t bytes) noexcept {
  const char* p = static_cast<const char*>(begin);
  for (size_t k = 0; k < bytes; k += 64) __builtin_prefetch(p + k, 1);
}

}  // namespace

void MotionState::prefetch(const plumb_frame_result* r) const noexcept {
  if (r) {
    prefetch_bytes(r, sizeof *r);
    const size_t n = model_->joint_count();
    if (r->struct_size >= sizeof(plumb_frame_result) && r->joint_capacity >= n) {
      for (double* a : {r->joint_position_m, r->joint_velocity_mps, r->joint_angular_velocity_radps,
                        r->joint_force_n, r->joint_moment_nm, r->joint_moment_parent_nm,
                        r->joint_moment_anatomical_nm})
        if (a) prefetch_bytes(a, 3 * n * sizeof(double));
      if (r->joint_orientation) prefetch_bytes(r->joint_orientation, 4 * n * sizeof(double));
    }
  }
  prefetch_bytes(this, 128);
  prefetch_bytes(state_begin_, state_bytes_);
  if (dynamics_) prefetch_bytes(filter_.state_begin(), filter_.state_size());
  prefetch_bytes(&contact_, sizeof contact_);
  prefetch_bytes(&clip_, sizeof clip_);
}

size_t MotionState::array_bytes(const Model& model, uint32_t lag, const RealtimeDesign& design) {
  size_t b = array_bytes(model, lag);
  const size_t n = model.joint_count(), s = model.segment_joint.size();
  b += align64(RealtimeFilter::bytes_needed(design, static_cast<uint32_t>(s), static_cast<uint32_t>(s)));
  b += 4 * align64(s * sizeof(Vec3)) + align64(s * sizeof(Quat)) + 2 * align64(n * sizeof(Vec3));
  b += align64(s * sizeof(SegmentTerms));
  return b;
}

// The orientations' ring: what reads them are write_result's three frames
// around the output frame (max(3, lag + 2) newest frames), the dynamics and
// the score of the output frame itself. The positions' ring (lag + 5) also
// serves the kinematic-noise criterion's five frames up to e + 2.
static uint32_t orientation_ring(uint32_t lag) { return lag + 2 > 3 ? lag + 2 : 3; }

size_t MotionState::array_bytes(const Model& model, uint32_t lag) {
  const size_t n = model.joint_count();
  const size_t slots = lag + 6;  // ring (lag + 5) + probe
  const size_t qslots = orientation_ring(lag) + 1;  // + probe
  size_t b = 0;
  b += align64(slots * sizeof(double));
  b += align64(slots * sizeof(Vec3));
  b += align64(slots * n * sizeof(Vec3));
  b += align64(qslots * n * sizeof(Quat));
  b += align64(n * sizeof(Quat));
  b += align64(n * sizeof(Vec3));
  return b;
}

MotionState::MotionState(const Model* model, uint32_t lag, plumb_output_frame output,
                         const RealtimeDesign& design, void* arrays)
    : model_(model), lag_(lag), ring_(lag + 5), qring_(orientation_ring(lag)), output_(output) {
  const size_t n = model->joint_count();
  const size_t slots = ring_ + 1, qslots = qring_ + 1;
  for (uint32_t x = 0; x < 2 * ring_; ++x) wrap_s_[x] = static_cast<uint8_t>(x % ring_);
  for (uint32_t x = 0; x < 3 * qring_; ++x) wrap_q_[x] = static_cast<uint8_t>(x % qring_);
  auto* p = static_cast<unsigned char*>(arrays);
  auto take = [&p](size_t bytes) {
    void* r = p;
    p += align64(bytes);
    return r;
  };
  state_begin_ = p;
  times_ = static_cast<double*>(take(slots * sizeof(double)));
  coms_ = static_cast<Vec3*>(take(slots * sizeof(Vec3)));
  pos_ = static_cast<Vec3*>(take(slots * n * sizeof(Vec3)));
  rot_ = static_cast<Quat*>(take(qslots * n * sizeof(Quat)));
  state_bytes_ = static_cast<size_t>(p - static_cast<unsigned char*>(state_begin_));
  StepScratch& sc = scratch_;
  sc.local_rot = static_cast<Quat*>(take(n * sizeof(Quat)));
  sc.local_off = static_cast<Vec3*>(take(n * sizeof(Vec3)));
  std::memset(state_begin_, 0, state_bytes_);
  for (size_t i = 0; i < slots * n; ++i) new (&pos_[i]) Vec3(0, 0, 0);
  for (size_t i = 0; i < qslots * n; ++i) new (&rot_[i]) Quat(1, 0, 0, 0);
  for (size_t i = 0; i < n; ++i) {
    new (&sc.local_rot[i]) Quat(1, 0, 0, 0);
    new (&sc.local_off[i]) Vec3(0, 0, 0);
  }
  const size_t segs = model->segment_joint.size();
  // The filter smooths what the dynamics read: each segment's CoM and
  // orientation (not the joints without a segment).
  const uint32_t channels = static_cast<uint32_t>(segs);
  const size_t fbytes = RealtimeFilter::bytes_needed(design, channels, channels);
  void* fmem = take(fbytes);
  sc.seg_com = static_cast<Vec3*>(take(segs * sizeof(Vec3)));
  sc.seg_rot = static_cast<Quat*>(take(segs * sizeof(Quat)));
  sc.seg_acc = static_cast<Vec3*>(take(segs * sizeof(Vec3)));
  sc.omega = static_cast<Vec3*>(take(segs * sizeof(Vec3)));
  sc.omega_dot = static_cast<Vec3*>(take(segs * sizeof(Vec3)));
  sc.jforce = static_cast<Vec3*>(take(n * sizeof(Vec3)));
  sc.jmoment = static_cast<Vec3*>(take(n * sizeof(Vec3)));
  sc.seg_terms = static_cast<SegmentTerms*>(take(segs * sizeof(SegmentTerms)));
  for (size_t i = 0; i < segs; ++i) {
    new (&sc.seg_com[i]) Vec3(0, 0, 0);
    new (&sc.seg_rot[i]) Quat(1, 0, 0, 0);
    new (&sc.seg_acc[i]) Vec3(0, 0, 0);
    new (&sc.omega[i]) Vec3(0, 0, 0);
    new (&sc.omega_dot[i]) Vec3(0, 0, 0);
    new (&sc.seg_terms[i]) SegmentTerms();
  }
  for (size_t i = 0; i < n; ++i) {
    new (&sc.jforce[i]) Vec3(0, 0, 0);
    new (&sc.jmoment[i]) Vec3(0, 0, 0);
  }
  // The model's part of the inverse-dynamics checks once (the model does not
  // change): write_dynamics's jobs skip it (model_validated).
  dynamics_ = model->has_body() && model->contact && InverseDynamicsJob::ValidModel(*model) &&
              filter_.init(design, channels, channels, fmem, fbytes);
  configure_contacts();
  build_score_model(*model, &score_model_);
  configure_score(60.0);
}

void MotionState::set_belt_velocity(const Vec3& v) {
  belt_ = v.allFinite() ? v : Vec3::Zero();
  configure_contacts();
}

void MotionState::configure_score(double rate) {
  if (!(std::isfinite(rate) && rate > 0)) rate = 60.0;
  nominal_dt_ = 1.0 / rate;
  // The filter's settling after a step of acceleration (a take-off): the
  // causal Butterworth's error decays as exp(-zeta wc t), zeta = 1/sqrt(2),
  // below 5 % after 3 / (zeta wc); a polynomial window reaches `back`
  // frames into the past.
  const RealtimeDesign& d = filter_.design();
  flight_settle_s_ = d.kind == RealtimeKind::kButterworth && d.cutoff_hz > 0
                         ? 3.0 / (std::sqrt(0.5) * 2.0 * kPi * d.cutoff_hz)
                         : static_cast<double>(d.back) / rate;
  clip_.configure(rate);
  int half = static_cast<int>(std::lround(kSkateHalfBaseS * rate));
  skate_half_ = half < 1 ? 1 : (half > 8 ? 8 : half);
  int frames = static_cast<int>(std::lround(kSkateWindowS * rate));
  skate_frames_ = frames < 1 ? 1 : (frames > kSlideRing ? kSlideRing : frames);
  for (auto& f : foot_ring_) f[0] = f[1] = FootWorld{};
  clear_score_history();
}

void MotionState::clear_score_history() {
  for (double& v : slide_ring_) v = 0.0;
  for (double& v : sustain_ring_) v = -1.0;
  for (CriterionValue& v : noise_ring_) v = CriterionValue{};
  for (double& v : noise_beyond_) v = -1.0;
  for (double& v : moment_ring_) v = -1.0;
  last_support_s_ = -1e300;
  flight_frames_ = 0;
  flight_last_frame_ = -1;
  flight_first_s_ = 0;
}

void MotionState::configure_contacts() {
  if (!dynamics_) return;
  RealtimeContactConfig cfg;
  const ContactModel& cm = *model_->contact;
  ContactPointSet set = ContactPointSet::kHeelToe;
  cm.best_set(&set);
  cfg.points = set;
  cfg.ground.point = ground_.point_m;
  cfg.ground.normal = ground_.normal;
  cfg.belt_velocity = belt_ - belt_.dot(ground_.normal) * ground_.normal;
  for (int f = 0; f < 2; ++f)
    for (int p = 0; p < 3; ++p) cfg.nominal_height_m[f][p] = cm.foot[f].nominal_height_m[p];
  contact_.configure(cfg);
  for (auto& d : decided_) d = RealtimeContactFrame{};
  newest_decided_ = -1;
}

MotionState::Slot MotionState::slot(SlotIndex i) const {
  const size_t n = model_->joint_count();
  return Slot{times_ + i.s, pos_ + i.s * n, rot_ + i.q * n, coms_ + i.s};
}

MotionState::SlotIndex MotionState::slot_of(int64_t frame, int64_t newest, bool probe) const {
  if (probe && frame == newest) return SlotIndex{ring_, qring_};
  // frame % ring_ and frame % qring_ counted back from frame count_'s slots
  // (no division): every frame asked for is count_ - d with 0 <= d < ring_
  // (the newest frames, the new one included), and d < ring_ <= 2 qring_,
  // so the tables' arguments stay below 2 ring_ and 3 qring_. A frame
  // older than the orientations' ring (the noise criterion's positions)
  // gets an orientation slot that holds a newer frame: in range, and never
  // read for that frame.
  const uint32_t d = static_cast<uint32_t>(count_ - frame);
  return SlotIndex{wrap_s_[next_s_ + ring_ - d], wrap_q_[next_q_ + 2 * qring_ - d]};
}

void MotionState::reset() {
  count_ = 0;
  next_s_ = next_q_ = 0;
  clip_.reset();
  clear_score_history();
  if (dynamics_) {
    filter_.reset();
    configure_contacts();
  }
}

bool ground_plane_to_internal(const AxisConversion& c, const plumb_ground& g, Vec3* point_m, Vec3* normal,
                              char* error, size_t capacity) {
  MessageWriter w(error, capacity);
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(g.point[i]) || !std::isfinite(g.normal[i])) {
      w.str("ground: plane point and normal must be finite");
      return false;
    }
  const Vec3 nrm = c.direction_to_internal(g.normal);
  if (!(nrm.norm() >= 1e-9)) {
    w.str("ground: plane normal is zero");
    return false;
  }
  const Vec3 p = c.position_to_internal(g.point);
  if (!(p.cwiseAbs().maxCoeff() <= kMaxCoordinateM)) {
    w.str("ground: plane point beyond plumb's range (").num(kMaxCoordinateM).str(" m)");
    return false;
  }
  const Vec3 n = nrm.normalized();
  if (n.z() <= 0) {
    w.str("ground: plane normal points down (its up component is ").num(n.z()).str(")");
    return false;
  }
  *point_m = p;
  *normal = n;
  return true;
}

bool MotionState::set_ground(const plumb_ground* g, char* error, size_t capacity) {
  MessageWriter w(error, capacity);
  if (!g) {
    ground_ = GroundState{};
    return true;
  }
  if (g->struct_size < sizeof(plumb_ground)) {
    w.str("ground: struct_size ").num(int64_t(g->struct_size)).str(" is smaller than plumb_ground (")
        .num(int64_t(sizeof(plumb_ground))).str(")");
    return false;
  }
  GroundState s;
  s.kind = g->kind;
  if (g->kind == PLUMB_GROUND_PLANE) {
    if (!ground_plane_to_internal(model_->conventions, *g, &s.point_m, &s.normal, error, capacity)) return false;
  } else if (g->kind == PLUMB_GROUND_HEIGHT_QUERY) {
    if (!g->height) {
      w.str("ground: kind is PLUMB_GROUND_HEIGHT_QUERY but height is NULL");
      return false;
    }
    s.height = g->height;
    s.height_user = g->height_user;
  } else {
    w.str("ground: unknown kind ").num(int64_t(g->kind));
    return false;
  }
  ground_ = s;
  configure_contacts();
  return true;
}

plumb_status MotionState::step(const plumb_pose* pose, plumb_frame_result* result, bool probe,
                               char* error, size_t capacity, const StepScratch* scratch) {
  MessageWriter w(error, capacity);
  const StepScratch& sc = scratch ? *scratch : scratch_;
  const Model& m = *model_;
  const size_t n = m.joint_count();
  const char* what = probe ? "probe: " : "step: ";
  if (!pose) {
    w.str(what).str("pose is NULL");
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  if (pose->struct_size < sizeof(plumb_pose)) {
    w.str(what).str("pose.struct_size ").num(int64_t(pose->struct_size))
        .str(" is smaller than plumb_pose (").num(int64_t(sizeof(plumb_pose))).str(")");
    return PLUMB_ERROR_STRUCT_SIZE;
  }
  if (result && result->struct_size < offsetof(plumb_frame_result, joint_position_m)) {
    w.str(what).str("result.struct_size ").num(int64_t(result->struct_size)).str(" is too small");
    return PLUMB_ERROR_STRUCT_SIZE;
  }
  const int64_t frame = count_;  // index the new frame would get
  if (pose->joint_count != n) {
    w.str(what).str("frame ").num(frame).str(": pose has ").num(int64_t(pose->joint_count))
        .str(" joints, the model has ").num(int64_t(n));
    return PLUMB_ERROR_INVALID_POSE;
  }
  if (!pose->rotations) {
    w.str(what).str("frame ").num(frame).str(": pose.rotations is NULL");
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  if (!std::isfinite(pose->time_s)) {
    w.str(what).str("frame ").num(frame).str(": time is not finite");
    return PLUMB_ERROR_INVALID_POSE;
  }
  if (count_ > 0) {
    const double prev = times_[slot_of(count_ - 1, count_, false).s];
    if (!(pose->time_s > prev)) {
      w.str(what).str("frame ").num(frame).str(": time ").num(pose->time_s)
          .str(" s is not after the previous frame's ").num(prev).str(" s");
      return PLUMB_ERROR_INVALID_POSE;
    }
  }
  const AxisConversion& c = m.conventions;
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(pose->root_translation[i])) {
      w.str(what).str("frame ").num(frame).str(": root translation is not finite");
      return PLUMB_ERROR_INVALID_POSE;
    }
  const Vec3 root_m = c.position_to_internal(pose->root_translation);
  if (!(root_m.cwiseAbs().maxCoeff() <= kMaxCoordinateM)) {
    // Finite but so far out that differences of positions lose every digit
    // and the low-pass would carry the jump for seconds: refused.
    w.str(what).str("frame ").num(frame).str(": root translation (").num(root_m.cwiseAbs().maxCoeff())
        .str(" m from the origin along an axis) is beyond plumb's range (").num(kMaxCoordinateM).str(" m)");
    return PLUMB_ERROR_INVALID_POSE;
  }
  Quat* local = sc.local_rot;
  // The conversion as local values (nothing reloaded after each store), its
  // permutation and quaternion order fixed (rotations_to_internal).
  const AxisConversion::ToInternal to_internal = c.to_internal();
  const size_t bad = with_fixed_input_axes(to_internal, [&](const auto conv) {
    return rotations_to_internal(conv, pose->rotations, n, local);
  });
  if (bad < n) {
    const double* q = pose->rotations + 4 * bad;
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    w.str(what).str("frame ").num(frame).str(": joint ").num(int64_t(bad)).ch(' ')
        .quoted(m.skeleton.names[bad].c_str()).str(": rotation is not a unit quaternion (norm ")
        .num(norm).str(")");
    return PLUMB_ERROR_INVALID_POSE;
  }
  Vec3* offsets = nullptr;
  if (pose->translations) {
    offsets = sc.local_off;
    offsets[0].setZero();
    for (size_t j = 1; j < n; ++j) {
      const double* t = pose->translations + 3 * j;
      if (!std::isfinite(t[0]) || !std::isfinite(t[1]) || !std::isfinite(t[2])) {
        w.str(what).str("frame ").num(frame).str(": joint ").num(int64_t(j)).ch(' ')
            .quoted(m.skeleton.names[j].c_str()).str(": translation is not finite");
        return PLUMB_ERROR_INVALID_POSE;
      }
      offsets[j] = to_internal.position(t);
      if (!(offsets[j].cwiseAbs().maxCoeff() <= kMaxCoordinateM)) {
        w.str(what).str("frame ").num(frame).str(": joint ").num(int64_t(j)).ch(' ')
            .quoted(m.skeleton.names[j].c_str()).str(": translation beyond plumb's range (")
            .num(kMaxCoordinateM).str(" m)");
        return PLUMB_ERROR_INVALID_POSE;
      }
    }
  }
  if (probe)
    probe_translated_ = offsets != nullptr;
  else if (offsets)
    translated_bits_ |= uint64_t{1} << (frame & 63);
  else
    translated_bits_ &= ~(uint64_t{1} << (frame & 63));
  // The new frame's slot (it held frame - ring_, which no step reads any
  // more: a refusal below loses nothing).
  const Slot s = slot(slot_of(frame, frame, probe));
  *s.time = pose->time_s;
  forward_kinematics(m, root_m, local, offsets, s.pos, s.rot);
  // Segment CoMs once (for the whole-body CoM and the filter), and the
  // segments' orientations (the filter's rotation channels).
  // And the whole-body CoM's sums in the same pass (body_com's, in its
  // order: Σ m c and Σ m).
  const size_t segs = m.segment_joint.size();
  Vec3 mass_com = Vec3::Zero();
  double mass = 0;
  // The filter's test of its points (RealtimeFilter::accept) in the same
  // pass: x - x is +0 for a finite x and NaN otherwise, so the sum is 0
  // exactly when every CoM coordinate is finite.
  Vec3 nan_if_not_finite = Vec3::Zero();
  {
    // Local pointers: nothing reloaded after each store.
    const int32_t* const joint_of = m.segment_joint.data();
    const Vec3* const com_local = m.segment_com_local_m.data();
    const double* const mass_of = m.segment_mass_kg.data();
    const Vec3* const pos = s.pos;
    const Quat* const rot = s.rot;
    Vec3* const seg_com = sc.seg_com;
    Quat* const seg_rot = sc.seg_rot;
    for (size_t k = 0; k < segs; ++k) {
      const int32_t j = joint_of[k];
      const Vec3 c = pos[j] + rot[j] * com_local[k];
      seg_com[k] = c;
      seg_rot[k] = rot[j];
      mass_com += mass_of[k] * c;
      mass += mass_of[k];
      nan_if_not_finite += c - c;
    }
  }
  // The filter takes every frame that gets here unless the skeleton's own
  // offsets are so large that the positions overflow: refused before any
  // state changes (the filter's frames must stay the validator's).
  // The filter's tests: the CoMs' finiteness above; the segments'
  // orientations are forward kinematics' products of the normalised local
  // rotations (unit to rounding: their norm test always passes); the time.
  const bool finite = nan_if_not_finite.x() == 0 && nan_if_not_finite.y() == 0 && nan_if_not_finite.z() == 0;
  if (dynamics_ && !(finite && filter_.accepts_time(pose->time_s))) {
    w.str(what).str("frame ").num(frame).str(": the pose puts the segments out of range (positions overflow)");
    return PLUMB_ERROR_INVALID_POSE;
  }
  // Accepted: from here on nothing can fail.
  // body_com(m, sc.seg_com, s.pos[0]) from the sums above.
  *s.com = m.has_body() && mass > 0 ? Vec3(mass_com / mass) : s.pos[0];
  // The score needs the dynamics of every frame: without a result from the
  // host, an internal one (no per-joint arrays) receives them.
  if (!result) {
    scratch_result_ = plumb_frame_result{};
    scratch_result_.struct_size = sizeof(plumb_frame_result);
    result = &scratch_result_;
  }
  write_result(frame, probe, result);
  // The foot points of the new frame, once: for the contact detector now
  // and, from the ring, for the dynamics and the score of frame t - lag.
  FootWorld* feet = probe ? probe_feet_ : foot_ring_[frame % kFootRing];
  if (score_model_.valid) foot_points_world(*m.contact, s.pos, s.rot, feet);
  dyn_.valid = false;
  dyn_.in_contact[0] = dyn_.in_contact[1] = 0;
  double rest[2][3] = {{0, 0, 0}, {0, 0, 0}};
  if (dynamics_) {
    RealtimeContactFrame out;
    if (probe) {
      filter_.probe_accepted(pose->time_s, sc.seg_com, sc.seg_rot);  // accepts() held above
      RealtimeContactDetector copy = contact_;
      const bool got = copy.step(pose->time_s, feet, &out);
      write_dynamics(frame, true, copy, got ? &out : nullptr, sc, result);
      copy.rest_levels(rest);
    } else {
      filter_.push_accepted(pose->time_s, sc.seg_com, sc.seg_rot);  // accepts() held above: not tested again
      if (contact_.step(pose->time_s, feet, &out)) {
        decided_[out.frame % kDecided] = out;
        if (out.frame > newest_decided_) newest_decided_ = out.frame;
      }
      write_dynamics(frame, false, contact_, nullptr, sc, result);
      contact_.rest_levels(rest);
    }
  }
  if (score_model_.valid) write_score(frame, probe, sc, rest, result);
  if (!probe) {
    ++count_;
    if (++next_s_ == ring_) next_s_ = 0;
    if (++next_q_ == qring_) next_q_ = 0;
  }
  return PLUMB_OK;
}

void MotionState::write_dynamics(int64_t newest, bool probe, const RealtimeContactDetector&,
                                 const RealtimeContactFrame* decided, const StepScratch& sc,
                                 plumb_frame_result* r) {
  if (r->struct_size < sizeof(plumb_frame_result)) return;
  const Model& m = *model_;
  const int64_t e = newest - static_cast<int64_t>(lag_);
  r->contact_count = 0;
  if (e < 0 || filter_.output_frame(probe) != e ||
      (filter_.valid(probe) & kHasAcceleration) == 0)
    return;
  // Contact state of frame e: decided when the detector's latency allows,
  // else the newest decision (documented: contacts lag by the detector's
  // confirmation frames when lag_frames is smaller).
  const RealtimeContactFrame* c = nullptr;
  if (decided && decided->frame == e) c = decided;
  const RealtimeContactFrame& slot_e = decided_[e % kDecided];
  if (!c && slot_e.frame == e) c = &slot_e;
  if (!c) {
    int64_t best = -1;
    if (decided && decided->frame >= 0) {
      c = decided;
      best = decided->frame;
    }
    // The newest decision stored, when it is not after e, is the one the
    // scan below would find (every other stored frame is older).
    const RealtimeContactFrame& last = decided_[newest_decided_ >= 0 ? newest_decided_ % kDecided : 0];
    if (newest_decided_ >= 0 && newest_decided_ <= e && last.frame == newest_decided_) {
      if (newest_decided_ > best) c = &last;
    } else {
      for (const RealtimeContactFrame& d : decided_)
        if (d.frame > best && d.frame <= e) {
          best = d.frame;
          c = &d;
        }
    }
  }
  if (!c) return;
  const size_t n = m.joint_count();
  const Slot cur = slot(slot_of(e, newest, probe));
  // The filter's own arrays where it holds them (lag 0), else formed into
  // the scratch.
  const Vec3* seg_acc = sc.seg_acc;
  const Vec3* omega = sc.omega;
  const Vec3* omega_dot = sc.omega_dot;
  if (!filter_.dynamics_view(&seg_acc, &omega, &omega_dot, probe))
    filter_.get_dynamics(sc.seg_acc, sc.omega, sc.omega_dot, probe);
  // The segment terms once, for the demanded wrench (summed in the same
  // pass) and the joint pass.
  Wrench demanded;
  if (!segment_terms_and_demanded(m, cur.pos, cur.rot, omega, omega_dot, seg_acc, gravity_vector(),
                                  sc.seg_terms, &demanded))
    return;
  const ContactModel& cm = *m.contact;
  const FootWorld* feet = feet_at(e, newest, probe);
  GroundPlane plane;
  plane.point_m = ground_.point_m;
  plane.normal = ground_.normal;
  if (ground_.kind == PLUMB_GROUND_HEIGHT_QUERY && ground_.height) {
    // The host's terrain under the CoM, as a local plane (host units/axes in
    // the query). Stance detection keeps the plane it was configured with.
    const AxisConversion& cv = m.conventions;
    const Vec3 host_m = cv.vector_to_host(*cur.com) / cv.metres_per_unit;
    double point[3] = {host_m.x(), host_m.y(), host_m.z()};
    double normal[3] = {std::nan(""), std::nan(""), std::nan("")};
    const double h = ground_.height(ground_.height_user, point, normal);
    if (std::isfinite(h)) {
      point[cv.up_axis] = h;
      plane.point_m = cv.position_to_internal(point);
      const Vec3 nn = cv.direction_to_internal(normal);
      plane.normal = nn.allFinite() && nn.norm() > 1e-9 && nn.z() > 0 ? Vec3(nn.normalized()) : Vec3::UnitZ();
    }
  }
  Vec3 pts[2][3];
  FootSupport sup[2];
  for (int f = 0; f < 2; ++f) {
    sup[f].joint = cm.foot[f].ankle_joint;
    sup[f].points_m = pts[f];
    if (!c->contact[f]) continue;
    for (FootPoint p : {FootPoint::kHeel, FootPoint::kToe, FootPoint::kAnkle})
      if (cm.foot[f].has(p) && (p != FootPoint::kAnkle || !cm.foot[f].has(FootPoint::kHeel)))
        pts[f][sup[f].point_count++] = feet[f].at(p);
  }
  GroundReaction gr;
  const bool on_l = sup[kLeft].point_count > 0, on_r = sup[kRight].point_count > 0;
  if (on_l && on_r) {
    const double share = com_projection_share(*cur.com, plane, sup[kLeft], sup[kRight]);
    double_support_reaction(demanded, plane, sup[kLeft], sup[kRight], share, ContactLimits{}, &gr);
  } else if (on_l || on_r) {
    const int f = on_l ? kLeft : kRight;
    GroundReaction one;
    single_support_reaction(demanded, plane, sup[f], ContactLimits{}, &one);
    gr.feet[f] = one.feet[0];
    gr.cop_outside_m = one.cop_outside_m;
  } else {
    flight_reaction(demanded, plane, &gr);
  }
  ContactWrench cw[2];
  size_t nc = 0;
  const AxisConversion& conv = m.conventions;
  const bool host = output_ == PLUMB_OUTPUT_HOST_AXES;
  plumb_foot_reaction* out_feet[2] = {&r->left_foot, &r->right_foot};
  const bool on[2] = {on_l, on_r};
  for (int f = 0; f < 2; ++f) {
    plumb_foot_reaction& o = *out_feet[f];
    o.in_contact = on[f];
    const FootReaction& fr = gr.feet[f];
    const Vec3 F = on[f] ? fr.force_n : Vec3::Zero();
    const Vec3 P = on[f] ? fr.cop_m : Vec3::Constant(std::nan(""));
    if (on[f] && fr.joint >= 0) cw[nc++] = fr.contact();
    const Vec3 Fo = host ? conv.vector_to_host(F) : F;
    const Vec3 Po = host ? conv.vector_to_host(P) : P;
    for (int d = 0; d < 3; ++d) {
      o.force_n[d] = Fo[d];
      o.cop_m[d] = Po[d];
    }
    const double tz = on[f] ? fr.free_moment_nm.dot(plane.normal) : 0.0;
    o.free_moment_nm = host && conv.mirrored ? -tz : tz;
    o.cop_outside_m = on[f] ? gr.cop_outside_m : 0.0;
  }
  InverseDynamicsJob job;
  job.model = &m;
  job.joint_position_m = cur.pos;
  job.joint_orientation = cur.rot;
  job.shared_terms = sc.seg_terms;  // the motion's terms, computed above
  job.contacts = cw;
  job.contact_count = nc;
  job.joint_force_n = sc.jforce;
  job.joint_moment_nm = sc.jmoment;
  job.model_validated = true;  // dynamics_ implies InverseDynamicsJob::ValidModel (constructor)
  if (!job.Run()) return;
  dyn_.valid = true;
  const Vec3* jforce = sc.jforce;
  const Vec3* jmoment = sc.jmoment;
  dyn_.residual = Wrench{jforce[0], jmoment[0], cur.pos[0]};
  dyn_.com = *cur.com;
  dyn_.plane.point = plane.point_m;
  dyn_.plane.normal = plane.normal.normalized();
  dyn_.com_height = dyn_.plane.height(*cur.com);
  dyn_.in_contact[0] = on_l;
  dyn_.in_contact[1] = on_r;
  dyn_.cop_outside = gr.cop_outside_m;
  r->valid |= PLUMB_VALID_CONTACT | PLUMB_VALID_GROUND_REACTION | PLUMB_VALID_JOINT_LOADS;
  const Vec3 rf = host ? conv.vector_to_host(jforce[0]) : jforce[0];
  const Vec3 rm = host ? conv.axial_to_host(jmoment[0]) : jmoment[0];
  for (int d = 0; d < 3; ++d) {
    r->root_residual_force_n[d] = rf[d];
    r->root_residual_moment_nm[d] = rm[d];
  }
  if (r->joint_capacity < n) return;
  const bool anatomical = !m.anatomical_axes_parent.empty();
  // Local values and pointers: nothing reloaded after each store (as in
  // write_result); the loop as a function of its values (joint_loads_out),
  // not a lambda whose captures a store to the host's arrays might alias.
  const AxisConversion::ToHost host_map = host ? conv.to_host() : AxisConversion::ToHost::identity();
  const JointLoadArrays out{r->joint_force_n, r->joint_moment_nm, r->joint_moment_parent_nm,
                            r->joint_moment_anatomical_nm};
  const Mat3* const axes = anatomical ? m.anatomical_axes_parent.data() : nullptr;
  const int32_t* const parents = m.skeleton.parents.data();
  // Every array asked for and anatomical axes (the usual case): no test per joint.
  const bool all = out.force && out.moment && out.moment_parent && out.moment_anatomical && axes;
  with_fixed_axes(host_map, [&](const auto h) {
    if (all)
      joint_loads_out<true>(h, out, n, parents, cur.rot, axes, jforce, jmoment);
    else
      joint_loads_out<false>(h, out, n, parents, cur.rot, axes, jforce, jmoment);
  });
}

const FootWorld* MotionState::feet_at(int64_t frame, int64_t newest, bool probe) const {
  return probe && frame == newest ? probe_feet_ : foot_ring_[frame % kFootRing];
}

void MotionState::write_score(int64_t newest, bool probe, const StepScratch& sc, const double rest[2][3],
                              plumb_frame_result* r) {
  const Model& m = *model_;
  const ContactModel& cm = *m.contact;
  const int64_t e = newest - static_cast<int64_t>(lag_);
  FrameScore fs;
  if (e < 0) return;
  const size_t n = m.joint_count();
  const Slot cur = slot(slot_of(e, newest, probe));
  auto feet_of = [&](int64_t f) { return feet_at(f, newest, probe); };
  ContactPlane declared;
  declared.point = ground_.point_m;
  declared.normal = ground_.normal;
  double moment = -1.0;  // this frame's stance moment fraction, into moment_ring_
  const bool stance = dyn_.in_contact[0] || dyn_.in_contact[1];
  if (dyn_.valid) {
    CriterionValue& uw = fs.c[PLUMB_CRITERION_UNEXPLAINED_WRENCH];
    const double com_moment = score_unexplained(score_model_, dyn_.residual, dyn_.com, dyn_.com_height, &uw, &fs);
    // Floating and penetration against the ground itself (the resting levels
    // learnt would hide a clip raised by up to their 5 cm clamp).
    const double no_rest[2][3] = {{0, 0, 0}, {0, 0, 0}};
    if (ground_.kind == PLUMB_GROUND_HEIGHT_QUERY) declared = dyn_.plane;
    // Each foot's lowest point above the ground: floating, penetration, and
    // whether a stance is the detector's latency (below).
    const FootWorld* fe = feet_of(e);
    const double foot_low[2] = {lowest_foot_height(cm, score_model_, cur.pos, fe[0], declared, no_rest[0], 0),
                                lowest_foot_height(cm, score_model_, cur.pos, fe[1], declared, no_rest[1], 1)};
    bool held = false;  // a frame of a judged flight whose body is held up (score_ground)
    if (!stance) {
      // Flight. Judged only with every foot point clear of the ground by
      // the detector's height gate (0.10 m): below it the detector may have
      // missed a stance, and the causal filter smears take-off and landing
      // into the flight (docs/score.md). Then the flight tolerance applies.
      bool clear = true;
      for (int f = 0; f < 2; ++f)
        for (int p = 0; p < 3; ++p)
          if (cm.foot[f].has(static_cast<FootPoint>(p)) &&
              dyn_.plane.height(fe[f].p[p]) - cm.foot[f].nominal_height_m[p] < contact_rules::kFootHeightGate)
            clear = false;
      // And only once the filter has settled after the last support.
      clear = clear && *cur.time - last_support_s_ >= flight_settle_s_;
      uw.assessable = uw.assessable && clear;
      uw.threshold = kRealtimeFlightTolerance;
      if (uw.assessable) {
        // The CoM's departure from free fall averaged over the judged part
        // of the flight so far (offline: the parabola through the whole
        // flight): the segment model's CoM is ballistic on average, not at
        // every instant (the hops' tucked legs: +-0.45 g in mid-flight).
        Vec3 sum = dyn_.residual.force_n;
        uint32_t count = 1;
        if (flight_frames_ > 0 && flight_last_frame_ == e - 1) {
          sum += flight_force_sum_;
          count += flight_frames_;
        }
        const Vec3 mean = sum / static_cast<double>(count);
        uw.value = mean.norm() / score_model_.weight_n;
        // Held up, the flight so far and this frame, once the flight has been
        // judged for kFlightEdgeS (its first judged frames still carry the
        // filter's ringing after take-off): floating on either foot.
        held = count > 1 && *cur.time - flight_first_s_ >= kFlightEdgeS &&
               held_up(mean.dot(dyn_.plane.normal) / score_model_.weight_n, kRealtimeFlightTolerance) &&
               held_up(dyn_.residual.force_n.dot(dyn_.plane.normal) / score_model_.weight_n, kRealtimeFlightTolerance);
        if (!probe) {
          flight_force_sum_ = sum;
          flight_frames_ = count;
          flight_last_frame_ = e;
          if (count == 1) flight_first_s_ = *cur.time;
        }
        // The angular momentum about the CoM, conserved in flight: at every
        // frame (a whole-body turn in the air needs a torque at each instant).
        uw.value = std::max(uw.value, com_moment);
      }
    } else {
      // Every foot in stance above the detector's height gate: its latency
      // at a take-off (this frame's decision not made yet; the foot is in
      // the air): the contact state is unknown, so nothing is judged.
      const bool stale = !(dyn_.in_contact[0] && foot_low[0] < contact_rules::kFootHeightGate) &&
                         !(dyn_.in_contact[1] && foot_low[1] < contact_rules::kFootHeightGate);
      if (stale) uw.assessable = false;
      // Stance: the moment part, sustained over the trailing window (every
      // frame of it in stance with every possible support seen; score_frame.h).
      if (uw.assessable && com_moment >= 0 && supports_all_seen(cm, fe, dyn_.plane, rest, dyn_.in_contact))
        moment = com_moment;
      const int64_t w = clip_.window_frames();
      double low = e + 1 < w ? -1.0 : moment;
      for (int64_t k = 1; k < w && low >= 0; ++k) low = std::min(low, moment_ring_[(e - k) & (kNoiseRing - 1)]);
      combine_stance_moment(low, &uw);
      if (!probe) last_support_s_ = *cur.time;
    }
    fs.cop_outside_m = dyn_.cop_outside;
    // A foot in stance above the detector's height gate is its latency at a
    // take-off (the decision for this frame not made yet), not floating.
    score_ground(foot_low, dyn_.in_contact, held, contact_rules::kFootHeightGate,
                 &fs.c[PLUMB_CRITERION_GROUND_PENETRATION], &fs.c[PLUMB_CRITERION_FLOATING], &fs.height_offset_m);
    score_joint_load(score_model_, m, cur.rot, sc.jmoment, &fs.c[PLUMB_CRITERION_JOINT_LOAD]);
  }
  if (!probe) moment_ring_[e & (kNoiseRing - 1)] = moment;
  score_joint_range(score_model_, m, cur.pos, cur.rot, &fs.c[PLUMB_CRITERION_JOINT_RANGE]);
  const bool translated = probe && e == newest ? probe_translated_ : ((translated_bits_ >> (e & 63)) & 1) != 0;
  if (translated)
    score_bone_length(m, cur.pos, &fs.c[PLUMB_CRITERION_BONE_LENGTH]);
  else
    score_bone_length_rest(m, &fs.c[PLUMB_CRITERION_BONE_LENGTH]);
  // Kinematic noise: the five newest frames up to e + 2.
  const int64_t oldest = newest - static_cast<int64_t>(ring_) + 1 > 0 ? newest - ring_ + 1 : 0;
  int64_t last = e + 2 < newest ? e + 2 : newest;
  if (last - 4 >= oldest) {
    const Vec3* p[5];
    for (int k = 0; k < 5; ++k) p[k] = slot(slot_of(last - 4 + k, newest, probe)).pos;
    score_kinematic_noise(noise_residuals(p, n), nominal_dt_, m, &fs.c[PLUMB_CRITERION_KINEMATIC_NOISE]);
  }
  {
    // Held at its peak (the frame furthest beyond its threshold) over the
    // window up to e; this frame enters the ring unless probing.
    CriterionValue& c = fs.c[PLUMB_CRITERION_KINEMATIC_NOISE];
    if (!std::isfinite(c.value)) c.assessable = false;
    const CriterionValue now = c;
    const double t = c.threshold > 0 ? c.threshold : criterion_spec(PLUMB_CRITERION_KINEMATIC_NOISE)->threshold;
    const double beyond = c.assessable ? c.value / t : -1.0;
    double best = beyond;
    int64_t best_frame = e;
    const int64_t back = std::min<int64_t>(e, clip_.window_frames() - 1);
    for (int64_t k = 1; k <= back; ++k) {
      const double b = noise_beyond_[(e - k) & (kNoiseRing - 1)];
      if (b > best) {
        best = b;
        best_frame = e - k;
      }
    }
    if (best_frame != e) c = noise_ring_[best_frame & (kNoiseRing - 1)];
    if (!probe) {
      noise_ring_[e & (kNoiseRing - 1)] = now;
      noise_beyond_[e & (kNoiseRing - 1)] = beyond;
    }
  }
  // Skating: planted-point speed at e over e -+ skate_half_ (as the rings allow).
  double slide = std::nan("");
  {
    const int64_t lo_limit = newest - kFootRing + 1 > 0 ? newest - kFootRing + 1 : 0;
    int64_t a = e - skate_half_, b = e + skate_half_;
    if (a < lo_limit) a = lo_limit;
    if (b > newest) b = newest;
    if (b > a) {
      const double dt = static_cast<double>(b - a) * nominal_dt_;
      const ContactPlane& g = dyn_.valid ? dyn_.plane : declared;
      slide = planted_slide_speed(cm, score_model_, feet_of(e), feet_of(a), feet_of(b), dt, g, rest, belt_,
                                  dyn_.in_contact);
    }
  }
  const double slide_dt = std::isfinite(slide) ? slide * nominal_dt_ : 0.0;
  const double sustain = std::isfinite(slide) && stance ? slide : -1.0;
  if (std::isfinite(slide)) {
    // The ring holds slide * dt, 0 where unplanted: adding that 0 is
    // skipping the frame, so the sum is the same to the bit. The sustained
    // part: the window's smallest planted speed with a foot in stance
    // (-1 in the ring: not so), over a full window.
    double sum = slide_dt;
    double low = sustain;
    const int64_t back = e < skate_frames_ - 1 ? e : skate_frames_ - 1;
    for (int64_t k = 1; k <= back; ++k) {
      sum += slide_ring_[(e - k) & (kSlideRing - 1)];
      low = std::min(low, sustain_ring_[(e - k) & (kSlideRing - 1)]);
    }
    CriterionValue& c = fs.c[PLUMB_CRITERION_FOOT_SKATING];
    c.assessable = true;
    c.value = sum * 1000.0;
    if (back == skate_frames_ - 1 && low >= 0) combine_sustained_slide(low * kSkateWindowS * 1000.0, &c);
  }
  if (!probe) {
    slide_ring_[e & (kSlideRing - 1)] = slide_dt;
    sustain_ring_[e & (kSlideRing - 1)] = sustain;
  }
  finish_frame_score(&fs);
  double running;
  if (probe) {
    ClipScoreAccumulator copy = clip_;
    copy.push(*cur.time, fs);
    running = copy.state().score;
  } else {
    clip_.push(*cur.time, fs);
    running = clip_.state().score;
  }
  if (r && r->struct_size >= sizeof(plumb_frame_result))
    write_frame_score(fs, running, output_ == PLUMB_OUTPUT_HOST_AXES ? &m.conventions : nullptr, r);
}

void MotionState::write_result(int64_t newest, bool probe, plumb_frame_result* r) const {
  const Model& m = *model_;
  const size_t n = m.joint_count();
  const AxisConversion& c = m.conventions;
  const bool host_axes = output_ == PLUMB_OUTPUT_HOST_AXES;
  const int64_t f = newest - static_cast<int64_t>(lag_);
  r->valid = 0;
  r->frame = -1;
  r->time_s = 0;
  if (f < 0) return;
  const int64_t oldest = newest - static_cast<int64_t>(ring_) + 1 > 0 ? newest - ring_ + 1 : 0;
  const Slot cur = slot(slot_of(f, newest, probe));
  r->frame = f;
  r->time_s = *cur.time;
  r->valid = PLUMB_VALID_POSE;
  // Three consecutive frames around f, as centred as the ring allows.
  int64_t first = f - 1;
  if (first + 2 > newest) first = newest - 2;
  if (first < oldest) first = oldest;
  const int64_t have = newest - first + 1 < 3 ? newest - first + 1 : 3;
  Slot w3[3] = {};
  double t3[3] = {0, 0, 0};
  for (int64_t k = 0; k < have; ++k) {
    w3[k] = slot(slot_of(first + k, newest, probe));
    t3[k] = *w3[k].time;
  }
  const int at = static_cast<int>(f - first);
  double d1[3] = {0, 0, 0}, d2[3] = {0, 0, 0};
  if (have == 3) {
    lagrange3(t3, at, d1, d2);
  } else if (have == 2) {
    d1[0] = -1 / (t3[1] - t3[0]);
    d1[1] = -d1[0];
  }
  const bool has_vel = have >= 2;
  const bool has_acc = have == 3;
  // Which neighbours give the angular velocity: the outermost pair.
  const int qa = 0, qb = static_cast<int>(have) - 1;

  const size_t cap = r->joint_capacity;
  const bool fits = cap >= n;
  const auto field_fits = [r](size_t end_offset) { return r->struct_size >= end_offset; };
  // The axes as local values (identity for internal axes: the same bits as
  // a copy), the ring's slots as local pointers: nothing reloaded after
  // each store to the host's arrays.
  const AxisConversion::ToHost host_map = host_axes ? c.to_host() : AxisConversion::ToHost::identity();
  // The four per-joint arrays with the permutation fixed (with_fixed_axes).
  with_fixed_axes(host_map, [&](const auto h) {
    // Locals, not the captures (which a store to the host's arrays might alias).
    const size_t joints = n;
    const Vec3* const pos = cur.pos;
    const Quat* const rot = cur.rot;
    if (fits && field_fits(offsetof(plumb_frame_result, joint_position_m) + sizeof(double*)) &&
        r->joint_position_m) {
      double* const out = r->joint_position_m;
      for (size_t j = 0; j < joints; ++j) {
        const Vec3 p = h.vector(pos[j]);
        double* o = out + 3 * j;
        o[0] = p.x(); o[1] = p.y(); o[2] = p.z();
      }
    }
    if (fits && field_fits(offsetof(plumb_frame_result, joint_orientation) + sizeof(double*)) &&
        r->joint_orientation) {
      double* const out = r->joint_orientation;
      // write_quat's two orders, chosen once (the offsets constants in each loop).
      const auto orientations = [&](auto w_at, auto v_at) {
        for (size_t j = 0; j < joints; ++j) {
          const Quat& q = rot[j];
          const Vec3 v = h.axial(q.vec());
          double* o = out + 4 * j;
          o[w_at] = q.w();
          o[v_at] = v.x(); o[v_at + 1] = v.y(); o[v_at + 2] = v.z();
        }
      };
      if (c.quaternion_order == PLUMB_QUAT_WXYZ)
        orientations(std::integral_constant<int, 0>{}, std::integral_constant<int, 1>{});
      else
        orientations(std::integral_constant<int, 3>{}, std::integral_constant<int, 0>{});
    }
    if (has_vel) r->valid |= PLUMB_VALID_VELOCITY;
    if (fits && has_vel &&
        field_fits(offsetof(plumb_frame_result, joint_velocity_mps) + sizeof(double*)) &&
        r->joint_velocity_mps) {
      double* const out = r->joint_velocity_mps;
      const Vec3* p3[3] = {w3[0].pos, w3[1].pos, w3[2].pos};
      // The weights and slots as locals, the sum unrolled for the usual three
      // frames (from +0, in the same order as the loop: the same bits).
      const double c[3] = {d1[0], d1[1], d1[2]};
      const auto velocities = [&](auto frames) {
        for (size_t j = 0; j < joints; ++j) {
          Vec3 v = Vec3::Zero();
          for (int k = 0; k < static_cast<int>(frames); ++k) v += c[k] * p3[k][j];
          v = h.vector(v);
          double* o = out + 3 * j;
          o[0] = v.x(); o[1] = v.y(); o[2] = v.z();
        }
      };
      if (have == 3)
        velocities(std::integral_constant<int, 3>{});
      else
        velocities(static_cast<int>(have));
    }
    if (fits && has_vel &&
        field_fits(offsetof(plumb_frame_result, joint_angular_velocity_radps) + sizeof(double*)) &&
        r->joint_angular_velocity_radps) {
      double* const out = r->joint_angular_velocity_radps;
      const double inv_dt = 1.0 / (t3[qb] - t3[qa]);
      const Quat* const ra = w3[qa].rot;
      const Quat* const rb = w3[qb].rot;
      for (size_t j = 0; j < joints; ++j) {
        // World-frame angular displacement q_b q_a^-1 (shortest way), by
        // rotation_log's series for the small frame-to-frame turns.
        const Vec3 wv = h.axial(rotation_log(ra[j], rb[j]) * inv_dt);
        double* o = out + 3 * j;
        o[0] = wv.x(); o[1] = wv.y(); o[2] = wv.z();
      }
    }
  });
  if (field_fits(offsetof(plumb_frame_result, com_acceleration_mps2) + 3 * sizeof(double))) {
    const bool body = m.has_body();
    Vec3 com = *cur.com, vel = Vec3::Zero(), acc = Vec3::Zero();
    for (int64_t k = 0; k < have; ++k) {
      vel += d1[k] * *w3[k].com;
      acc += d2[k] * *w3[k].com;
    }
    if (host_axes) {
      com = c.vector_to_host(com);
      vel = c.vector_to_host(vel);
      acc = c.vector_to_host(acc);
    }
    for (int i = 0; i < 3; ++i) {
      r->com_position_m[i] = body ? com[i] : 0;
      r->com_velocity_mps[i] = body && has_vel ? vel[i] : 0;
      r->com_acceleration_mps2[i] = body && has_acc ? acc[i] : 0;
    }
    if (body) {
      r->valid |= PLUMB_VALID_COM;
      if (has_vel) r->valid |= PLUMB_VALID_COM_VELOCITY;
      if (has_acc) r->valid |= PLUMB_VALID_COM_ACCELERATION;
    }
  }
}

}  // namespace plumb
