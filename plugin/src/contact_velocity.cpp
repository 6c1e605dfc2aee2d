// The velocity method (paper §6.1 "vit", Table 2 thresholds), offline and
// frame by frame. Both run the same FootVelocityMachine, so the real-time
// detector gives exactly the offline result, `lag` frames later.
//
// Rules (per foot; S = strike point, O = off point of the set; "landed" =
// within the landing gate, "low" = within the height gate, see below):
//   start of contact (heel strike), at frame k, when
//     - S falls below 0.73 m/s, having been >= 0.73 since the last toe off,
//       and S has landed (the paper's rule), or
//     - O falls below 0.39 m/s, having been >= 0.73 since the last toe off,
//       and O has landed (forefoot landing: toes first, e.g. hops; ours), or
//     - S < 0.73 and O < 0.39 and both have landed (the foot is at rest on
//       the ground without a crossing: a foot lowered slowly, a shuffle; ours);
//     and the foot stays low with S < 0.73 or O < 0.39 for `confirm` frames.
//   The first frame: in contact when a landed point is below its threshold.
//   end of contact (toe off), at frame k, when
//     - O rises above 0.39 m/s, having been below 0.39 since the heel strike
//       (right after a heel strike the toe is still coming down fast) or with
//       S >= 0.73 (the whole foot moves), and S does not still rest on the
//       ground (S < 0.73 within the landing gate: a foot pivoting on its
//       heel, cmu_131_01_walk frames 175-183; in normal gait the heel is
//       already up and fast at toe off, so the paper's event is unchanged), or
//     - the sole leaves the height gate;
//     and that holds for `confirm` frames.
//   One-point sets: S = O; the end uses 0.73 m/s (armed below 0.39).
//
// Height gates, on each point's elevation above its resting level (estimated
// per foot point, contact_clip.cpp: it absorbs the rig's offsets — on
// cmu_131_01_walk the derived heel rests ~5 cm above the toe end site — and
// the left/right floor-level difference; it is clamped to +-0.05 m, so a clip
// floating above a GIVEN ground gets no contact). The
// paper's rule has none, but a slow foot in the air (apex of a vertical jump,
// a foot held up or hovering at the top of a step in place) must not be a
// contact.
//   landing gate 0.05 m (kFootLandingGate): the point whose rule starts the
//     contact must be this close. At the paper's thresholds the heel (strike)
//     and the toe (off) are within about 2-3 cm of the ground in normal gait,
//     plus ~2 cm of mocap jitter.
//   height gate 0.10 m (kFootHeightGate): a contact lasts while the lower
//     point stays this close (hysteresis on height). Standing feet drift and
//     rock: on cmu_131_01_walk the left foot stands still up to 7-8 cm above
//     its usual level at the end of the clip. Swing heels reach 0.2-0.6 m and
//     hop apexes 0.2-0.4 m on the bundled clips, far above.
//
// Confirmation (kConfirmSeconds = 25 ms, 3 frames at 120 Hz): mocap speeds
// jitter across a threshold for a frame or two at each crossing; a transition
// must hold this long and is dated at its first frame. The real-time detector
// therefore answers for frame t - confirm (its lag; 25 ms).
#include <algorithm>
#include <cmath>

#include "contact.h"

namespace plumb {

using namespace contact_rules;

double point_speed(const FootWorld& pa, const FootWorld& pb, double ta, double tb, FootPoint p,
                   const Vec3& belt) noexcept {
  const double dt = tb - ta;
  if (!(dt > 0)) return 0;
  const Vec3 d = pb.at(p) - pa.at(p);
  const double vx = d.x() / dt - belt.x();
  const double vy = d.y() / dt - belt.y();
  const double vz = d.z() / dt;
  return std::sqrt(vx * vx + vy * vy + vz * vz);
}

double sole_elevation(const FootWorld& w, FootPoint p, const ContactPlane& g,
                      const double nominal[3], double rest) noexcept {
  return g.height(w.at(p)) - nominal[static_cast<int>(p)] - rest;
}

// ---------------------------------------------------------------- machine

void FootVelocityMachine::configure(const VelocityParams& p, bool single, FootPoint strike,
                                    FootPoint off, int confirm) noexcept {
  vs_ = p.heel_strike_speed;
  vo_ = p.toe_off_speed;
  single_ = single;
  vx_ = single ? vs_ : vo_;
  strike_ = strike;
  off_ = off;
  confirm_ = std::clamp(confirm, 1, kMaxConfirmFrames);
  reset();
}

void FootVelocityMachine::reset() noexcept {
  head_ = 0;
  count_ = 0;
  next_index_ = 0;
  started_ = on_ = armed_off_ = armed_s_ = armed_o_ = prev_off_fast_ = false;
}

void FootVelocityMachine::push(const Sample& s) noexcept {
  if (count_ >= kMaxConfirmFrames) {  // never with pop() after each push
    Decision lost;
    pop(&lost, true);
  }
  ring_[(head_ + count_) % kMaxConfirmFrames] = s;
  ++count_;
}

bool FootVelocityMachine::pop(Decision* d, bool final) noexcept {
  if (count_ == 0 || (!final && count_ < confirm_)) return false;
  const int window = std::min(count_, confirm_);
  const Sample& s = at(0);
  d->index = next_index_;
  d->event = -1;
  d->point = static_cast<uint8_t>(strike_);
  if (!started_) {
    started_ = true;
    on_ = (s.land_strike && s.v_strike < vs_) || (s.land_off && s.v_off < vo_);
    armed_off_ = s.v_off < vo_;
    armed_s_ = s.v_strike >= vs_;
    armed_o_ = s.v_off >= vs_;
  } else if (!on_) {
    bool enter = (armed_s_ && s.v_strike < vs_ && s.land_strike) ||
                 (armed_o_ && s.v_off < vo_ && s.land_off) ||
                 (s.v_strike < vs_ && s.v_off < vo_ && s.land_strike && s.land_off);
    for (int k = 1; enter && k < window; ++k) {
      const Sample& q = at(k);
      enter = (q.low_strike || q.low_off) && (q.v_strike < vs_ || q.v_off < vo_);
    }
    if (enter) {
      on_ = true;
      armed_off_ = s.v_off < vo_;
      d->event = static_cast<int8_t>(GaitEventKind::kHeelStrike);
      d->point = static_cast<uint8_t>(s.v_strike < vs_ && s.land_strike ? strike_ : off_);
    } else {
      armed_s_ = armed_s_ || s.v_strike >= vs_;
      armed_o_ = armed_o_ || s.v_off >= vs_;
    }
  } else {
    armed_off_ = armed_off_ || s.v_off < vo_;
    // Toe off: the off point rises above its threshold after having rested
    // (or while the strike point moves too), unless the strike point still
    // rests on the ground (a foot pivoting on its heel); or the foot leaves
    // the height gate.
    auto leaving = [this](const Sample& q, bool armed) {
      const bool heel_rests = !single_ && q.land_strike && q.v_strike < vs_;
      return (q.v_off > vx_ && (armed || q.v_strike >= vs_) && !heel_rests) ||
             !(q.low_strike || q.low_off);
    };
    bool leave = leaving(s, armed_off_);
    for (int k = 1; leave && k < window; ++k) leave = leaving(at(k), true);
    if (leave) {
      on_ = false;
      armed_s_ = s.v_strike >= vs_;
      armed_o_ = s.v_off >= vs_;
      d->event = static_cast<int8_t>(GaitEventKind::kToeOff);
      // The heel's release ends the contact when the toe was already moving.
      d->point = static_cast<uint8_t>(prev_off_fast_ && !single_ ? strike_ : off_);
    }
  }
  prev_off_fast_ = s.v_off > vx_;
  d->contact = on_ ? 1 : 0;
  head_ = (head_ + 1) % kMaxConfirmFrames;
  --count_;
  ++next_index_;
  return true;
}

// ---------------------------------------------------------------- offline

void velocity_method(const FootSignals& s, ContactPointSet set, const VelocityParams& p,
                     int confirm, int foot, FootPhases* out) {
  const size_t n = s.v_strike.size();
  out->contact.assign(n, 0);
  out->events.clear();
  FootVelocityMachine m;
  m.configure(p, single_point(set), strike_point(set), off_point(set), confirm);
  auto take = [&](const FootVelocityMachine::Decision& d) {
    const size_t i = static_cast<size_t>(d.index);
    out->contact[i] = d.contact;
    if (d.event >= 0) {
      GaitEvent e;
      e.foot = foot;
      e.side = foot_side(foot);
      e.kind = static_cast<GaitEventKind>(d.event);
      e.frame = d.index;
      e.point = static_cast<FootPoint>(d.point);
      out->events.push_back(e);
    }
  };
  FootVelocityMachine::Decision d;
  for (size_t i = 0; i < n; ++i) {
    FootVelocityMachine::Sample q;
    q.v_strike = s.v_strike[i];
    q.v_off = s.v_off[i];
    q.low_strike = s.sole_strike[i] < p.height_gate_m;
    q.low_off = s.sole_off[i] < p.height_gate_m;
    q.land_strike = s.sole_strike[i] < p.landing_gate_m;
    q.land_off = s.sole_off[i] < p.landing_gate_m;
    m.push(q);
    while (m.pop(&d)) take(d);
  }
  while (m.pop(&d, true)) take(d);
}

// ---------------------------------------------------------------- real-time

void OnlineRestLevel::reset() noexcept { *this = OnlineRestLevel{}; }

void OnlineRestLevel::add(double e) noexcept {
  if (!std::isfinite(e) || n_ == UINT32_MAX) return;  // (~2 years of frames at 60 Hz: long settled)
  const double c = std::clamp(e, -kMaxRestOffset, kMaxRestOffset);
  const int b = std::clamp(static_cast<int>(std::lround((c + kMaxRestOffset) * 1000.0)), 0, kBins - 1);
  ++hist_[b];
  ++n_;
  if (b < q_) ++below_;
  const uint32_t k = static_cast<uint32_t>(std::floor(kOnlineRestPercentile * static_cast<double>(n_ - 1)));
  while (k < below_) below_ -= hist_[--q_];
  while (k >= below_ + hist_[q_]) below_ += hist_[q_++];
}

double OnlineRestLevel::value() const noexcept {
  return n_ == 0 ? 0.0 : -kMaxRestOffset + 0.001 * q_;
}

void RealtimeContactDetector::configure(const RealtimeContactConfig& c) noexcept {
  cfg_ = c;
  cfg_.belt_velocity.z() = 0;
  int n = c.velocity.confirm_frames <= 0 ? 3 : c.velocity.confirm_frames;
  confirm_ = std::clamp(n, 1, kMaxConfirmFrames);
  cfg_.velocity.confirm_frames = confirm_;
  const bool one = single_point(c.points);
  for (int f = 0; f < 2; ++f)
    machine_[f].configure(cfg_.velocity, one, strike_point(c.points), off_point(c.points), confirm_);
  reset();
}

void RealtimeContactDetector::reset() noexcept {
  count_ = 0;
  flushed_last_ = false;
  for (FootVelocityMachine& m : machine_) m.reset();
  for (auto& foot : rest_)
    for (OnlineRestLevel& r : foot) r.reset();
}

FootVelocityMachine::Sample RealtimeContactDetector::sample(int foot, int64_t g, int64_t a,
                                                            int64_t b) noexcept {
  const FootWorld& pa = feet_[a % kRing][foot];
  const FootWorld& pb = feet_[b % kRing][foot];
  const double ta = times_[a % kRing], tb = times_[b % kRing];
  FootVelocityMachine::Sample s;
  s.v_strike = point_speed(pa, pb, ta, tb, strike_point(cfg_.points), cfg_.belt_velocity);
  s.v_off = point_speed(pa, pb, ta, tb, off_point(cfg_.points), cfg_.belt_velocity);
  const FootWorld& w = feet_[g % kRing][foot];
  const double* nom = cfg_.nominal_height_m[foot];
  const FootPoint sp = strike_point(cfg_.points), op = off_point(cfg_.points);
  const int off_slot = sp != op ? 1 : 0;
  const double raw_s = sole_elevation(w, sp, cfg_.ground, nom, 0);
  const double raw_o = sole_elevation(w, op, cfg_.ground, nom, 0);
  const double es = raw_s - level(foot, 0);
  const double eo = raw_o - level(foot, off_slot);
  if (cfg_.learn_rest_levels && s.v_strike < kToeOffSpeed) rest_[foot][0].add(raw_s);
  if (cfg_.learn_rest_levels && off_slot == 1 && s.v_off < kToeOffSpeed) rest_[foot][1].add(raw_o);
  s.low_strike = es < cfg_.velocity.height_gate_m;
  s.low_off = eo < cfg_.velocity.height_gate_m;
  s.land_strike = es < cfg_.velocity.landing_gate_m;
  s.land_off = eo < cfg_.velocity.landing_gate_m;
  return s;
}

void RealtimeContactDetector::emit(const FootVelocityMachine::Decision d[2],
                                   RealtimeContactFrame* out) const noexcept {
  out->frame = d[0].index;
  out->time_s = times_[d[0].index % kRing];
  for (int f = 0; f < 2; ++f) {
    out->contact[f] = d[f].contact;
    out->event[f] = d[f].event;
    out->point[f] = d[f].point;
  }
}

bool RealtimeContactDetector::step(double time_s, const FootWorld feet[2],
                                   RealtimeContactFrame* out) noexcept {
  const int64_t slot = count_ % kRing;
  times_[slot] = time_s;
  feet_[slot][0] = feet[0];
  feet_[slot][1] = feet[1];
  ++count_;
  if (out) out->frame = -1;
  if (count_ < 2) return false;
  const int64_t g = count_ - 2;
  const int64_t a = g > 0 ? g - 1 : 0;
  const int64_t b = g + 1;
  FootVelocityMachine::Decision d[2];
  bool ready = true;
  for (int f = 0; f < 2; ++f) {
    machine_[f].push(sample(f, g, a, b));
    ready = machine_[f].pop(&d[f]) && ready;
  }
  if (!ready || !out) return ready;
  emit(d, out);
  return true;
}

double RealtimeContactDetector::level(int foot, int slot) const noexcept {
  if (cfg_.learn_rest_levels) return rest_[foot][slot].value();
  const FootPoint p = slot == 0 ? strike_point(cfg_.points) : off_point(cfg_.points);
  return cfg_.rest_level_m[foot][static_cast<int>(p)];
}

void RealtimeContactDetector::rest_levels(double out[2][3]) const noexcept {
  const FootPoint sp = strike_point(cfg_.points), op = off_point(cfg_.points);
  for (int f = 0; f < 2; ++f) {
    for (int p = 0; p < 3; ++p) out[f][p] = cfg_.learn_rest_levels ? 0.0 : cfg_.rest_level_m[f][p];
    out[f][static_cast<int>(sp)] = level(f, 0);
    if (op != sp) out[f][static_cast<int>(op)] = level(f, 1);
  }
}

bool RealtimeContactDetector::flush(RealtimeContactFrame* out) noexcept {
  if (out) out->frame = -1;
  if (!flushed_last_) {
    flushed_last_ = true;
    if (count_ >= 1) {
      const int64_t g = count_ - 1;
      const int64_t a = g > 0 ? g - 1 : 0;
      for (int f = 0; f < 2; ++f) machine_[f].push(sample(f, g, a, g));
    }
  }
  FootVelocityMachine::Decision d[2];
  bool ready = true;
  for (int f = 0; f < 2; ++f) ready = machine_[f].pop(&d[f], true) && ready;
  if (!ready || !out) return ready;
  emit(d, out);
  return true;
}

}  // namespace plumb
