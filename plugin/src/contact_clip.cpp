// Whole-clip contact analysis: ground, treadmill / in-place analysis, the
// automatic choice of point set and method, contacts beyond the feet.
//
// Ground (when not given): a horizontal plane (internal Z up) at the 10th
// percentile (kGroundPercentile) of the feet's sole heights, one sample per
// foot and frame: the lower of the set's points (each minus its nominal height
// above the sole) among those moving slower than 0.39 m/s (the toe-off speed:
// a point slower than that is taken to rest), in the belt frame on a
// treadmill. A low percentile rather than the minimum: single-frame
// penetrations (derived heels dip 2-4 cm below the floor on boxing_toes) do
// not set the floor; rather than the median: the slow samples include heels
// raised on the toes. Without any slow sample, the 1st percentile of all sole
// heights (noted).
//
// Resting level of each foot point: the 10th percentile of its height above
// the ground (minus its nominal height above the sole) over the frames where
// it moves slower than 0.39 m/s, clamped to +-kMaxRestOffset (0.05 m). It
// absorbs the rig's offsets (on cmu_131_01_walk the derived heel rests ~5 cm
// above the toe end site) and the left/right floor-level difference of a
// capture (2-3 cm there); the clamp keeps a clip that floats above a GIVEN
// ground from being declared in contact. The gates and the amplitude method
// use the elevation above it.
//
// Treadmill / in place (analyse_motion_frame):
//   root mean horizontal speed = |root(last) - root(first)|_horizontal /
//   duration; "does not advance" when < kRootStillSpeed (0.10 m/s, a tenth of
//   a slow walk).
//   Stance-foot velocity per foot = component-wise median of the horizontal
//   velocity (mean of the set's points) over the foot's on-ground frames (sole
//   within kStanceBand = 0.03 m of that foot's 10th-percentile sole height:
//   the foot's slowest phases on a belt, excluding the swing).
//   Treadmill when the root does not advance, both feet's stance velocities
//   are >= kMinBeltSpeed (0.20 m/s) and agree within kBeltFeetAgreement
//   (0.15 m/s); belt velocity = the mean of the on-ground samples of both feet
//   within 0.30 m/s of the two feet's average median (the slowest phases).
//   In place when the root is locked (horizontal excursion < 0.01 m: no human
//   stands that still while stepping; a game loop does) and the feet step
//   (a sole rises > 0.04 m above its ground level, or moves faster than
//   0.73 m/s) without sliding back together: the fore-aft force is not
//   assessable. A locked root whose feet DO slide back together is a
//   treadmill (noted: a game loop played as on a belt).
//
// Automatic choice (detect_contacts):
//   points: heel+toe > ankle+toe > heel > ankle, the first available on both
//     feet (paper §6.1: the heel matters for the extension, the toe for the
//     flexion; heel+toe is its reference set).
//   method: velocity (Table 1: no failure, mean error 2.3 frames, the
//     paper's choice for heel+toe) unless its signal is poor:
//       - frame rate < kMinRateHz (20 Hz): finite-difference speeds smear
//         over > 100 ms;
//       - speed noise floor: the 10th percentile of the off point's speed
//         over the frames where the sole is within the height gate is above
//         half the toe-off threshold (0.195 m/s) for a foot: the resting foot
//         does not come clearly below 0.39 m/s;
//     then configuration (Table 1: never failed; parameter-free) when hips,
//     knees and ankles exist on both sides, else amplitude (fails most
//     often: 16 of 48).
//
// Contacts beyond the feet (knees, elbows, hands, pelvis): a body point is in
// contact when its surface is near the ground and it is slow:
//   gap = height above the ground - radius < kBodyContactGap (0.05 m), and
//   speed (belt frame) < kBodyContactSpeed (0.50 m/s),
// held for `confirm` frames (both ways). The radius stands for the soft tissue
// between the point and the floor: knee joint centre 0.05 m (patella/tibial
// tuberosity in front of the joint centre; the CMU kneel puts the knee centre
// 0.04-0.05 m above the floor), elbow 0.04 m, wrist centre 0.03 m (palm flat),
// hand end (finger tip or knuckle) 0.01 m, pelvis joint 0.08 m (hip centres to
// the ischial tuberosities when sitting). 0.50 m/s: a joint centre r above a
// contact rolling at up to ~8 rad/s moves at r x w <= 0.4 m/s; a limb sweeping
// past the floor moves faster (> 1 m/s on the bundled clips).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "contact.h"
#include "periodic.h"

namespace plumb {

using namespace contact_rules;

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = static_cast<size_t>(std::floor(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double median_of(std::vector<double> v) { return percentile(std::move(v), 0.5); }

std::string fmt(double v, int digits = 2) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

double hnorm(const Vec3& v) { return std::hypot(v.x(), v.y()); }

double median_dt(const std::vector<double>& t) {
  if (t.size() < 2) return 0;
  std::vector<double> d;
  d.reserve(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  return median_of(std::move(d));
}

// Neighbours for the finite difference at i (central inside, one-sided at the ends).
void neighbours(size_t i, size_t n, size_t* a, size_t* b) {
  *a = i > 0 ? i - 1 : 0;
  *b = i + 1 < n ? i + 1 : n - 1;
}

double nominal(const ContactModel& cm, int f, FootPoint p) {
  return cm.foot[f].nominal_height_m[static_cast<int>(p)];
}

// Sole height without a ground (absolute z): the lower of the set's points.
double sole_z(const ContactModel& cm, int f, const FootWorld& w, ContactPointSet set) {
  const FootPoint a = strike_point(set), b = off_point(set);
  return std::min(w.at(a).z() - nominal(cm, f, a), w.at(b).z() - nominal(cm, f, b));
}

Vec3 foot_velocity(const ClipTrajectories& c, int f, size_t i, ContactPointSet set) {
  const Vec3 zero = Vec3::Zero();
  const Vec3 va = point_velocity(c.feet[f], c.time_s, i, strike_point(set), zero);
  const Vec3 vb = point_velocity(c.feet[f], c.time_s, i, off_point(set), zero);
  return 0.5 * (va + vb);
}

}  // namespace

Vec3 point_velocity(const std::vector<FootWorld>& fw, const std::vector<double>& t, size_t i,
                    FootPoint p, const Vec3& belt) {
  size_t a, b;
  neighbours(i, t.size(), &a, &b);
  const double dt = t[b] - t[a];
  if (!(dt > 0)) return Vec3::Zero();
  Vec3 v = (fw[b].at(p) - fw[a].at(p)) / dt;
  v.x() -= belt.x();
  v.y() -= belt.y();
  return v;
}

int confirm_frames_for(const std::vector<double>& t, int requested) {
  if (requested > 0) return std::clamp(requested, 1, kMaxConfirmFrames);
  const double dt = median_dt(t);
  if (!(dt > 0)) return 1;
  return std::clamp(static_cast<int>(std::lround(kConfirmSeconds / dt)), 1, kMaxConfirmFrames);
}

MotionFrameAnalysis analyse_motion_frame(const ContactModel& cm, const ClipTrajectories& c,
                                         ContactPointSet set) {
  MotionFrameAnalysis r;
  const size_t n = c.frames();
  if (n < 2 || c.pelvis.size() != n) {
    r.reason = "overground: no root trajectory to analyse";
    return r;
  }
  const double duration = c.time_s[n - 1] - c.time_s[0];
  const Vec3 net = c.pelvis[n - 1] - c.pelvis[0];
  r.root_mean_speed = duration > 0 ? hnorm(net) / duration : 0;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : c.pelvis) mean += p;
  mean /= static_cast<double>(n);
  for (const Vec3& p : c.pelvis) r.root_excursion_m = std::max(r.root_excursion_m, hnorm(p - mean));
  r.root_locked = r.root_excursion_m < kRootLockedExcursion;

  // Stance velocity per foot: median over the on-ground frames.
  std::vector<Vec3> samples[2];
  Vec3 med[2] = {Vec3::Zero(), Vec3::Zero()};
  bool stepping = false;
  for (int f = 0; f < 2; ++f) {
    std::vector<double> h(n);
    for (size_t i = 0; i < n; ++i) h[i] = sole_z(cm, f, c.feet[f][i], set);
    const double h10 = percentile(h, kGroundPercentile);
    std::vector<double> vx, vy;
    for (size_t i = 0; i < n; ++i) {
      const Vec3 v = foot_velocity(c, f, i, set);
      if (h[i] > h10 + kSwingMinElevation || v.norm() > kHeelStrikeSpeed) stepping = true;
      if (h[i] <= h10 + kStanceBand) {
        samples[f].push_back(Vec3(v.x(), v.y(), 0));
        vx.push_back(v.x());
        vy.push_back(v.y());
      }
    }
    med[f] = Vec3(median_of(vx), median_of(vy), 0);
    r.feet_speed[f] = hnorm(med[f]);
  }
  const bool still = r.root_mean_speed < kRootStillSpeed;
  const bool sliding = r.feet_speed[0] >= kMinBeltSpeed && r.feet_speed[1] >= kMinBeltSpeed &&
                       (med[0] - med[1]).norm() < kBeltFeetAgreement;
  const std::string root = "root mean horizontal speed " + fmt(r.root_mean_speed) +
                           " m/s, excursion " + fmt(r.root_excursion_m, 3) + " m";
  const std::string feet = "stance feet move at " + fmt(r.feet_speed[0]) + " (left) / " +
                           fmt(r.feet_speed[1]) + " (right) m/s";
  if (still && sliding) {
    const Vec3 centre = 0.5 * (med[0] + med[1]);
    Vec3 sum = Vec3::Zero();
    size_t k = 0;
    for (int f = 0; f < 2; ++f)
      for (const Vec3& v : samples[f])
        if ((v - centre).norm() < 0.30) {
          sum += v;
          ++k;
        }
    r.belt_velocity = k ? Vec3(sum / static_cast<double>(k)) : centre;
    r.kind = MotionFrameKind::kTreadmill;
    // Backwards relative to the facing (from the hips), as a belt moves.
    std::string direction;
    if (c.hip[0].size() == n && c.hip[1].size() == n) {
      Vec3 facing = Vec3::Zero();
      for (size_t i = 0; i < n; ++i) facing += (c.hip[kLeft][i] - c.hip[kRight][i]).cross(Vec3::UnitZ());
      facing.z() = 0;
      direction = facing.dot(r.belt_velocity) < 0 ? " backwards" : " FORWARDS (walking backwards on the belt?)";
    }
    r.reason = "treadmill: " + root + " (< " + fmt(kRootStillSpeed) + "), " + feet +
               direction + " together: belt velocity (" + fmt(r.belt_velocity.x()) + ", " +
               fmt(r.belt_velocity.y()) + ") m/s, speed " + fmt(hnorm(r.belt_velocity)) + " m/s" +
               (r.root_locked ? "; root locked: a game loop played as on a belt" : "");
  } else if (r.root_locked && stepping) {
    r.kind = MotionFrameKind::kInPlace;
    r.fore_aft_assessable = false;
    r.reason = "in place: " + root + " (locked, < " + fmt(kRootLockedExcursion, 3) +
               " m) while the feet step, and " + feet +
               " (not together backwards): not a constant-speed frame, fore-aft not assessable";
  } else {
    r.kind = MotionFrameKind::kOverground;
    r.reason = "overground: " + root + "; " + feet;
  }
  return r;
}

GroundEstimate estimate_ground(const ContactModel& cm, const ClipTrajectories& c,
                               ContactPointSet set, const Vec3& belt) {
  GroundEstimate g;
  const size_t n = c.frames();
  std::vector<double> slow, all;
  for (int f = 0; f < 2; ++f)
    for (size_t i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (FootPoint p : {strike_point(set), off_point(set)}) {
        const double h = c.feet[f][i].at(p).z() - nominal(cm, f, p);
        if (point_velocity(c.feet[f], c.time_s, i, p, belt).norm() < kToeOffSpeed) best = std::min(best, h);
      }
      if (std::isfinite(best)) slow.push_back(best);
      all.push_back(sole_z(cm, f, c.feet[f][i], set));
    }
  double h = 0;
  if (!slow.empty()) {
    h = percentile(slow, kGroundPercentile);
    g.samples = slow.size();
    g.how = "estimated: 10th percentile of " + std::to_string(slow.size()) +
            " sole heights of slow (< 0.39 m/s) foot points: z = " + fmt(h, 3) + " m";
  } else {
    h = percentile(all, 0.01);
    g.samples = all.size();
    g.how = "estimated: no foot point ever slower than 0.39 m/s; 1st percentile of all sole heights: z = " +
            fmt(h, 3) + " m";
  }
  g.plane.point = Vec3(0, 0, h);
  g.plane.normal = Vec3(0, 0, 1);
  return g;
}

namespace {

bool check_input(const ContactModel& cm, const ClipTrajectories& c, std::string* why) {
  const size_t n = c.frames();
  if (n < 2) {
    *why = "contacts: the clip needs at least 2 frames";
    return false;
  }
  for (size_t i = 1; i < n; ++i)
    if (!(c.time_s[i] > c.time_s[i - 1])) {
      *why = "contacts: frame times must increase (element " + std::to_string(i) + ")";
      return false;
    }
  for (int f = 0; f < 2; ++f)
    if (c.feet[f].size() != n) {
      *why = std::string("contacts: ") + foot_name(f) + " foot trajectory has " +
             std::to_string(c.feet[f].size()) + " frames, the clip " + std::to_string(n);
      return false;
    }
  if (c.body_count && (c.body_count != cm.body.size() || c.body.size() != n * c.body_count * 2)) {
    *why = "contacts: body point trajectories do not match the contact model";
    return false;
  }
  return true;
}

double knee_extension_deg(const Vec3& hip, const Vec3& knee, const Vec3& ankle) {
  const Vec3 u = hip - knee, v = ankle - knee;
  const double nu = u.norm(), nv = v.norm();
  if (nu < 1e-9 || nv < 1e-9) return 180;
  const double c = std::clamp(u.dot(v) / (nu * nv), -1.0, 1.0);
  return std::acos(c) * 180.0 / 3.14159265358979323846;
}

// Debounced on/off of a boolean signal: a change must hold `confirm` frames.
std::vector<uint8_t> debounce(const std::vector<uint8_t>& cond, int confirm) {
  const size_t n = cond.size();
  std::vector<uint8_t> s(n, 0);
  if (!n) return s;
  uint8_t state = cond[0];
  for (size_t i = 0; i < n; ++i) {
    if (cond[i] != state) {
      bool holds = true;
      for (size_t k = i; k < n && k < i + static_cast<size_t>(confirm); ++k)
        if (cond[k] == state) holds = false;
      if (holds) state = cond[i];
    }
    s[i] = state;
  }
  return s;
}

void body_contacts(const ContactModel& cm, const ClipTrajectories& c, const ContactPlane& g,
                   const Vec3& belt, int confirm, ContactResult* r) {
  const size_t n = c.frames(), m = c.body_count;
  r->body_state.assign(n * m, 0);
  for (size_t k = 0; k < m; ++k) {
    const BodyContactPoint& b = cm.body[k];
    std::vector<uint8_t> cond(n, 0);
    std::vector<double> gap(n, std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < n; ++i) {
      size_t a, bb;
      neighbours(i, n, &a, &bb);
      const double dt = c.time_s[bb] - c.time_s[a];
      for (int s = 0; s < b.count; ++s) {
        const Vec3& p = c.body[(i * m + k) * 2 + s];
        const double gp = g.height(p) - b.radius_m[s];
        Vec3 v = dt > 0 ? Vec3((c.body[(bb * m + k) * 2 + s] - c.body[(a * m + k) * 2 + s]) / dt)
                        : Vec3(Vec3::Zero());
        v.x() -= belt.x();
        v.y() -= belt.y();
        gap[i] = std::min(gap[i], gp);
        if (gp < kBodyContactGap && v.norm() < kBodyContactSpeed) cond[i] = 1;
      }
    }
    const std::vector<uint8_t> st = debounce(cond, confirm);
    for (size_t i = 0; i < n; ++i) r->body_state[i * m + k] = st[i];
    for (size_t i = 0; i < n;) {
      if (!st[i]) {
        ++i;
        continue;
      }
      size_t j = i;
      BodyContactInterval iv;
      iv.body_index = k;
      iv.part = b.part;
      iv.side = b.side;
      iv.min_gap_m = std::numeric_limits<double>::infinity();
      while (j < n && st[j]) iv.min_gap_m = std::min(iv.min_gap_m, gap[j++]);
      iv.first_frame = c.first_frame + static_cast<int64_t>(i);
      iv.last_frame = c.first_frame + static_cast<int64_t>(j - 1);
      r->body_contacts.push_back(iv);
      i = j;
    }
  }
}

}  // namespace

ContactResult detect_contacts(const ContactModel& cm, const ClipTrajectories& c,
                              const ContactOptions& opt) {
  ContactResult r;
  if (!check_input(cm, c, &r.error)) return r;
  const size_t n = c.frames();

  // 1. Point set.
  ContactPointSet set;
  if (!cm.best_set(&set)) {
    r.error = "contacts: no contact point set is available on both feet";
    return r;
  }
  std::string why_points = std::string(point_set_name(set)) + " points (best available on both feet)";
  if (!opt.auto_points) {
    if (cm.has_set(opt.points)) {
      set = opt.points;
      why_points = std::string(point_set_name(set)) + " points (requested)";
    } else {
      r.notes.push_back(std::string("requested point set ") + point_set_name(opt.points) +
                        " is not available; using " + point_set_name(set));
    }
  }
  r.points = set;
  r.confirm_frames = confirm_frames_for(c.time_s, opt.velocity.confirm_frames);

  // 2. Treadmill / in place.
  if (opt.has_belt) {
    r.frame.kind = MotionFrameKind::kTreadmill;
    r.frame.belt_given = true;
    r.frame.belt_velocity = Vec3(opt.belt_velocity.x(), opt.belt_velocity.y(), 0);
    r.frame.reason = "treadmill: belt velocity given (" + fmt(r.frame.belt_velocity.x()) + ", " +
                     fmt(r.frame.belt_velocity.y()) + ") m/s";
  } else if (opt.detect_treadmill) {
    r.frame = analyse_motion_frame(cm, c, set);
  } else {
    r.frame.reason = "overground (treadmill detection off)";
  }
  const Vec3 belt = r.frame.belt_velocity;

  // 3. Ground.
  if (opt.has_ground) {
    r.ground.given = true;
    r.ground.plane = opt.ground;
    r.ground.plane.normal.normalize();
    r.ground.how = "given";
  } else {
    r.ground = estimate_ground(cm, c, set, belt);
  }
  const ContactPlane& g = r.ground.plane;

  // 4. Signals.
  const FootPoint sp = strike_point(set), op = off_point(set);
  const VelocityParams& vp = opt.velocity;
  FootSignals sig[2];
  double noise[2] = {0, 0};
  for (int f = 0; f < 2; ++f) {
    FootSignals& s = sig[f];
    s.v_strike.resize(n);
    s.v_off.resize(n);
    s.sole_strike.resize(n);
    s.sole_off.resize(n);
    const double* nom = cm.foot[f].nominal_height_m;
    std::vector<double> rest_s, rest_o;
    for (size_t i = 0; i < n; ++i) {
      size_t a, b;
      neighbours(i, n, &a, &b);
      const FootWorld& A = c.feet[f][a];
      const FootWorld& B = c.feet[f][b];
      s.v_strike[i] = point_speed(A, B, c.time_s[a], c.time_s[b], sp, belt);
      s.v_off[i] = point_speed(A, B, c.time_s[a], c.time_s[b], op, belt);
      if (s.v_strike[i] < kToeOffSpeed) rest_s.push_back(sole_elevation(c.feet[f][i], sp, g, nom, 0));
      if (s.v_off[i] < kToeOffSpeed) rest_o.push_back(sole_elevation(c.feet[f][i], op, g, nom, 0));
    }
    const auto clampr = [](double v) { return std::clamp(v, -kMaxRestOffset, kMaxRestOffset); };
    double* rest = r.rest_level_m[f];
    rest[static_cast<int>(sp)] = rest_s.empty() ? 0 : clampr(percentile(rest_s, kGroundPercentile));
    rest[static_cast<int>(op)] = rest_o.empty() ? 0 : clampr(percentile(rest_o, kGroundPercentile));
    std::vector<double> low_speeds;
    for (size_t i = 0; i < n; ++i) {
      s.sole_strike[i] = sole_elevation(c.feet[f][i], sp, g, nom, rest[static_cast<int>(sp)]);
      s.sole_off[i] = sole_elevation(c.feet[f][i], op, g, nom, rest[static_cast<int>(op)]);
      if (std::min(s.sole_strike[i], s.sole_off[i]) < vp.height_gate_m) low_speeds.push_back(s.v_off[i]);
    }
    if (low_speeds.empty())
      r.notes.push_back(std::string(foot_name(f)) + " foot never comes within " +
                        fmt(vp.height_gate_m) + " m of the ground: no contact (floating)");
    noise[f] = low_speeds.empty() ? 0 : percentile(low_speeds, 0.10);
  }

  // 5. Method.
  const double dt = median_dt(c.time_s);
  const double rate = dt > 0 ? 1.0 / dt : 0;
  const double noise_limit = kNoiseFloorFraction * vp.toe_off_speed;
  const bool legs = cm.has_legs() && c.hip[0].size() == n && c.hip[1].size() == n &&
                    c.knee[0].size() == n && c.knee[1].size() == n;
  std::string quality = "speed noise floor " + fmt(noise[0]) + " (left) / " + fmt(noise[1]) +
                        " (right) m/s, limit " + fmt(noise_limit, 3) + "; " + fmt(rate, 0) + " Hz";
  ContactMethod method = ContactMethod::kVelocity;
  std::string why_method;
  if (!opt.auto_method && !(opt.method == ContactMethod::kConfiguration && !legs) &&
      opt.method != ContactMethod::kNone) {
    method = opt.method;
    why_method = std::string(method_name(method)) + " (requested); " + quality;
  } else {
    if (!opt.auto_method)
      r.notes.push_back(std::string("requested method ") + method_name(opt.method) +
                        " is not possible (no hips/knees on both sides); choosing automatically");
    std::string bad;
    if (rate < kMinRateHz) bad = "frame rate " + fmt(rate, 1) + " Hz < " + fmt(kMinRateHz, 0) + " Hz";
    for (int f = 0; f < 2; ++f)
      if (noise[f] > noise_limit)
        bad += std::string(bad.empty() ? "" : "; ") + foot_name(f) + " off point never clearly at rest (noise floor " +
               fmt(noise[f]) + " m/s > " + fmt(noise_limit, 3) + ")";
    if (bad.empty()) {
      method = ContactMethod::kVelocity;
      why_method = "velocity: the paper's best (Table 1: no failure, mean error 2.3 frames) and "
                   "its choice for heel and toe; signal fine: " + quality;
    } else if (legs) {
      method = ContactMethod::kConfiguration;
      why_method = "configuration: velocity unusable (" + bad +
                   "); configuration needs no threshold and never failed in the paper (Table 1)";
    } else {
      method = ContactMethod::kAmplitude;
      why_method = "amplitude: velocity unusable (" + bad + ") and no hips/knees for configuration";
    }
  }
  if (method == ContactMethod::kVelocity && r.frame.kind == MotionFrameKind::kTreadmill)
    why_method += "; speeds in the belt frame";
  r.method = method;
  r.reason = why_points + "; " + why_method + "; " + r.frame.reason;

  // 6. Run it.
  FootPhases ph[2];
  if (method == ContactMethod::kVelocity) {
    for (int f = 0; f < 2; ++f) velocity_method(sig[f], set, vp, r.confirm_frames, f, &ph[f]);
  } else if (method == ContactMethod::kAmplitude) {
    for (int f = 0; f < 2; ++f)
      amplitude_method(sig[f], opt.strike_amplitude, opt.off_amplitude, r.confirm_frames, f, &ph[f]);
    for (int f = 0; f < 2; ++f)
      for (GaitEvent& e : ph[f].events) e.point = e.kind == GaitEventKind::kHeelStrike ? sp : op;
  } else {
    std::vector<double> ext[2], lead(n);
    for (int f = 0; f < 2; ++f) {
      ext[f].resize(n);
      for (size_t i = 0; i < n; ++i)
        ext[f][i] = knee_extension_deg(c.hip[f][i], c.knee[f][i], c.feet[f][i].at(FootPoint::kAnkle));
    }
    for (size_t i = 0; i < n; ++i) {
      Vec3 fwd = (c.hip[kLeft][i] - c.hip[kRight][i]).cross(Vec3::UnitZ());
      fwd.z() = 0;
      const double nf = fwd.norm();
      if (nf > 1e-9) fwd /= nf;
      lead[i] = (c.feet[kLeft][i].at(FootPoint::kAnkle) - c.feet[kRight][i].at(FootPoint::kAnkle)).dot(fwd);
    }
    configuration_method(ext, lead, c.time_s, sig, vp, r.confirm_frames, ph);
    for (int f = 0; f < 2; ++f)
      for (GaitEvent& e : ph[f].events) e.point = e.kind == GaitEventKind::kHeelStrike ? sp : op;
  }
  for (int f = 0; f < 2; ++f) {
    r.contact[f] = std::move(ph[f].contact);
    for (GaitEvent e : ph[f].events) {
      const size_t i = static_cast<size_t>(e.frame);
      e.time_s = c.time_s[i];
      e.frame += c.first_frame;
      r.events.push_back(e);
    }
  }
  std::stable_sort(r.events.begin(), r.events.end(), [](const GaitEvent& a, const GaitEvent& b) {
    return a.frame != b.frame ? a.frame < b.frame : a.foot < b.foot;
  });

  // 7. Beyond the feet.
  if (opt.body_contacts && c.body_count) body_contacts(cm, c, g, belt, r.confirm_frames, &r);
  r.ok = true;
  return r;
}

// Looping clips (periodic.h): the stance detection run over three copies of
// the cycle (the one before, shifted by -delta and -period, the cycle, the
// one after), the middle copy kept. Every threshold (ground, resting levels,
// the method's noise floor) is then a percentile of the periodic signal
// (three copies have the distribution of one), the speeds at the seam are
// central differences across it, and the state machines enter the cycle
// with the state the end of the cycle left: a stance starting in the last
// frames continues at frame 0 and is one stance (its heel strike near the
// end, its toe off near the start; no event at the seam itself).
ContactResult detect_contacts_periodic(const ContactModel& cm, const ClipTrajectories& c,
                                       const ContactOptions& opt, double period_s, const Vec3& delta) {
  ContactResult r;
  if (!check_input(cm, c, &r.error)) return r;
  const size_t n = c.frames();
  if (!(period_s > c.time_s[n - 1] - c.time_s[0]) || !std::isfinite(period_s) || !delta.allFinite()) {
    r.error = "contacts: the period of a looping clip must be longer than its frames' time span";
    return r;
  }
  ClipTrajectories x;
  x.first_frame = 0;
  x.body_count = c.body_count;
  const bool legs[2] = {c.hip[0].size() == n && c.knee[0].size() == n, c.hip[1].size() == n && c.knee[1].size() == n};
  const bool pelvis = c.pelvis.size() == n;
  for (int q = -1; q <= 1; ++q) {
    const Vec3 shift = static_cast<double>(q) * delta;
    for (size_t i = 0; i < n; ++i) {
      x.time_s.push_back(c.time_s[i] + q * period_s);
      for (int f = 0; f < 2; ++f) {
        FootWorld w = c.feet[f][i];
        for (FootPoint p : {FootPoint::kHeel, FootPoint::kToe, FootPoint::kAnkle})
          if (cm.foot[f].has(p)) w.at(p) += shift;  // absent points stay zero
        x.feet[f].push_back(w);
        if (legs[f]) {
          x.hip[f].push_back(c.hip[f][i] + shift);
          x.knee[f].push_back(c.knee[f][i] + shift);
        }
      }
      if (pelvis) x.pelvis.push_back(c.pelvis[i] + shift);
      for (size_t k = 0; k < 2 * c.body_count; ++k) x.body.push_back(c.body[i * 2 * c.body_count + k] + shift);
    }
  }
  ContactResult e = detect_contacts(cm, x, opt);
  if (!e.ok) return e;
  r = e;
  for (int f = 0; f < 2; ++f) r.contact[f].assign(e.contact[f].begin() + static_cast<std::ptrdiff_t>(n),
                                                 e.contact[f].begin() + static_cast<std::ptrdiff_t>(2 * n));
  r.events.clear();
  for (GaitEvent ev : e.events) {
    if (ev.frame < static_cast<int64_t>(n) || ev.frame >= static_cast<int64_t>(2 * n)) continue;
    const size_t i = static_cast<size_t>(ev.frame) - n;
    ev.frame = c.first_frame + static_cast<int64_t>(i);
    ev.time_s = c.time_s[i];
    r.events.push_back(ev);
  }
  const size_t m = c.body_count;
  r.body_state.assign(e.body_state.begin() + static_cast<std::ptrdiff_t>(n * m),
                      e.body_state.begin() + static_cast<std::ptrdiff_t>(2 * n * m));
  // One interval per contact of the cycle, from the frame it starts; one
  // that runs over the seam ends past the cycle's last frame (its frames
  // continue at frame 0: last_frame - first_frame + 1 frames, modulo n).
  r.body_contacts.clear();
  for (BodyContactInterval iv : e.body_contacts) {
    const int64_t a = iv.first_frame, b = iv.last_frame, lo = static_cast<int64_t>(n), hi = static_cast<int64_t>(2 * n);
    if (a < lo && b >= hi - 1) {  // the whole cycle
      iv.first_frame = c.first_frame;
      iv.last_frame = c.first_frame + lo - 1;
    } else if (a >= lo && a < hi) {
      iv.first_frame = c.first_frame + (a - lo);
      iv.last_frame = c.first_frame + std::min(b - lo, (a - lo) + lo - 1);  // at most one cycle long
    } else {
      continue;
    }
    r.body_contacts.push_back(iv);
  }
  r.notes.push_back("looping clip: stance phases over the periodic signal (three copies of the cycle, the middle "
                    "one kept; contacts may run over the seam)");
  return r;
}

}  // namespace plumb
