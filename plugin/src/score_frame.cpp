#include "score_frame.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace plumb {
namespace {
constexpr double kG = 9.81;
constexpr double kRadToDeg = 57.29577951308232;
}  // namespace

void build_score_model(const Model& model, ScoreModel* out) {
  *out = ScoreModel{};
  if (!model.has_body() || !model.contact) return;
  double mass = 0;
  for (double m : model.segment_mass_kg) mass += m;
  out->mass_kg = mass;
  out->weight_n = mass * kG;
  const auto& jr = model.semantics.joint_of_role;
  auto at = [&jr](plumb_joint_role r) -> int32_t {
    return r >= 0 && static_cast<size_t>(r) < jr.size() ? jr[r] : -1;
  };
  const plumb_joint_role chain[4][3] = {
      {PLUMB_ROLE_HIP_L, PLUMB_ROLE_KNEE_L, PLUMB_ROLE_ANKLE_L},
      {PLUMB_ROLE_HIP_R, PLUMB_ROLE_KNEE_R, PLUMB_ROLE_ANKLE_R},
      {PLUMB_ROLE_SHOULDER_L, PLUMB_ROLE_ELBOW_L, PLUMB_ROLE_WRIST_L},
      {PLUMB_ROLE_SHOULDER_R, PLUMB_ROLE_ELBOW_R, PLUMB_ROLE_WRIST_R}};
  for (int h = 0; h < 4; ++h) {
    for (int k = 0; k < 3; ++k) out->hinge[h][k] = at(chain[h][k]);
    const int32_t j = out->hinge[h][1];
    if (j < 0 || out->hinge[h][0] < 0 || out->hinge[h][2] < 0 || model.anatomical_axes_parent.empty()) {
      out->hinge[h][1] = -1;
      continue;
    }
    // Row 0 of the anatomical axes is the flexion axis (anatomical_axes.h:
    // +left for the knee, -left for the elbow, carried to the bind's upper
    // arm: vertical in a T-pose). In flexion the distal limb v
    // turns from the proximal one u about that axis, so u × v points along it.
    out->hinge_axis_parent[h] = model.anatomical_axes_parent[j].row(0).transpose();
  }
  // The turn ranges: the carrying joints of the two segments.
  const auto segment_of = [&model](plumb_segment_kind kind, plumb_side side) -> const Segment* {
    for (const Segment& s : model.body.segments)
      if (s.kind == kind && !s.lumped && (s.side == side || s.side == PLUMB_SIDE_CENTER)) return &s;
    return nullptr;
  };
  const Skeleton& skel = model.skeleton;
  const int32_t hip_l = at(PLUMB_ROLE_HIP_L), hip_r = at(PLUMB_ROLE_HIP_R);
  if (hip_l >= 0 && hip_r >= 0) {
    Vec3 left = skel.rest_position_m[hip_l] - skel.rest_position_m[hip_r];
    left.z() = 0;
    if (left.norm() > 1e-6) {
      out->body_left = left.normalized();
      out->body_forward = out->body_left.cross(Vec3::UnitZ());
    }
  }
  for (int k = 0; k < kTurnRangeCount; ++k) {
    const TurnRange& lim = kTurnRanges[k];
    const Segment* pa = segment_of(lim.proximal, lim.side);
    const Segment* pb = segment_of(lim.distal, lim.side);
    if (!pa || !pb) continue;
    const int32_t a = pa->joint, b = pb->joint;
    if (a < 0 || b < 0 || a == b || static_cast<size_t>(std::max(a, b)) >= skel.rest_orientation.size()) continue;
    Vec3 axis = Vec3::UnitZ();
    if (lim.limb) {
      axis = pb->distal_rest_m - pb->proximal_rest_m;
      if (!(axis.norm() > 1e-6)) continue;
      axis.normalize();
    }
    out->turn_joint[k][0] = a;
    out->turn_joint[k][1] = b;
    set_turn_frame(out, k, skel.rest_orientation[a], skel.rest_orientation[b], axis);
  }
  for (int k = 0; k < kJointLoadLimitCount; ++k) {
    out->load_joint[k][0] = at(kJointLoadLimits[k].left);
    out->load_joint[k][1] = at(kJointLoadLimits[k].right);
  }
  ContactPointSet set = ContactPointSet::kHeelToe;
  model.contact->best_set(&set);
  out->points = set;
  const Skeleton& sk = model.skeleton;
  for (int f = 0; f < 2; ++f) {
    const FootContactModel& fm = model.contact->foot[f];
    if (fm.toes_joint < 0 || !fm.heel.valid() || !fm.toe.valid()) continue;
    auto rest_of = [&sk](const LocalPoint& p) {
      return Vec3(sk.rest_position_m[p.joint] + sk.rest_orientation[p.joint] * p.local_m);
    };
    const double sole = std::min(rest_of(fm.heel).z() - fm.nominal_height_m[0], rest_of(fm.toe).z() - fm.nominal_height_m[1]);
    out->ball_joint[f] = fm.toes_joint;
    out->ball_nominal_m[f] = std::max(0.0, sk.rest_position_m[fm.toes_joint].z() - sole);
  }
  out->valid = true;
}

double com_moment_fraction(const ScoreModel& sm, const Wrench& r, const Vec3& com, double h) noexcept {
  return moment_about(r.moment_nm, r.force_n, r.point_m, com).norm() / (sm.weight_n * std::max(h, 0.1));
}

double score_unexplained(const ScoreModel& sm, const Wrench& r, const Vec3& com, double h,
                         CriterionValue* out, FrameScore* repair) noexcept {
  const double f = r.force_n.norm() / sm.weight_n;
  const double m = com_moment_fraction(sm, r, com, h);
  out->assessable = std::isfinite(f) && std::isfinite(m);
  out->value = f;  // the moment part: the caller's (stance: combine_stance_moment)
  out->joint = PLUMB_ROLE_PELVIS;
  if (repair) {
    repair->correction_force_n = -r.force_n;
    repair->correction_moment_nm = -r.moment_nm;
  }
  return m;
}

bool supports_all_seen(const ContactModel& cm, const FootWorld feet[2], const ContactPlane& g,
                       const double rest[2][3], const uint8_t in_contact[2]) noexcept {
  for (int f = 0; f < 2; ++f) {
    if (in_contact[f]) continue;
    for (int p = 0; p < 3; ++p)
      if (cm.foot[f].has(static_cast<FootPoint>(p)) &&
          !(g.height(feet[f].p[p]) - cm.foot[f].nominal_height_m[p] - rest[f][p] >= contact_rules::kFootHeightGate))
        return false;
  }
  return true;
}

namespace {
// A second part of criterion `id` (value, judged against `threshold`) in
// place of c's first part (judged against the criterion's own threshold)
// when it is further beyond; the frame's threshold then says which.
void take_part_if_further(int id, double value, double threshold, CriterionValue* c) noexcept {
  if (!c->assessable || !(value > 0)) return;
  if (value / threshold > c->value / criterion_spec(id)->threshold) {
    c->value = value;
    c->threshold = threshold;
  }
}
}  // namespace

void combine_sustained_slide(double sustained_mm, CriterionValue* c) noexcept {
  take_part_if_further(PLUMB_CRITERION_FOOT_SKATING, sustained_mm, kSkateSustainedMm, c);
}

void combine_stance_moment(double sustained, CriterionValue* uw) noexcept {
  take_part_if_further(PLUMB_CRITERION_UNEXPLAINED_WRENCH, sustained, kStanceMomentThreshold, uw);
}


namespace {
bool set_has(ContactPointSet s, FootPoint p) {
  switch (s) {
    case ContactPointSet::kHeelToe: return p == FootPoint::kHeel || p == FootPoint::kToe;
    case ContactPointSet::kAnkleToe: return p == FootPoint::kAnkle || p == FootPoint::kToe;
    case ContactPointSet::kAnkleOnly: return p == FootPoint::kAnkle;
    case ContactPointSet::kHeelOnly: return p == FootPoint::kHeel;
  }
  return false;
}
constexpr FootPoint kPoints[3] = {FootPoint::kHeel, FootPoint::kToe, FootPoint::kAnkle};
}  // namespace

double lowest_foot_height(const ContactModel& cm, const ScoreModel& sm, const Vec3* joint_pos, const FootWorld& foot,
                          const ContactPlane& g, const double rest[3], int f) noexcept {
  double low = INFINITY;
  for (FootPoint p : kPoints) {
    if (!set_has(sm.points, p) || !cm.foot[f].has(p)) continue;
    const int k = static_cast<int>(p);
    low = std::min(low, g.height(foot.at(p)) - cm.foot[f].nominal_height_m[k] - rest[k]);
  }
  if (sm.ball_joint[f] >= 0) low = std::min(low, g.height(joint_pos[sm.ball_joint[f]]) - sm.ball_nominal_m[f]);
  return low;
}

void score_ground(const double foot_low_m[2], const uint8_t in_contact[2], bool held, double stance_gate,
                  CriterionValue* pen, CriterionValue* flo, double* offset) noexcept {
  double lowest = INFINITY;
  double stance_lowest = INFINITY;
  for (int f = 0; f < 2; ++f) {
    const double foot_low = foot_low_m[f];
    lowest = std::min(lowest, foot_low);
    if ((in_contact[f] && foot_low < stance_gate) || held) stance_lowest = std::min(stance_lowest, foot_low);
  }
  pen->assessable = std::isfinite(lowest);
  pen->value = pen->assessable ? std::max(0.0, -lowest) * 1000.0 : 0.0;
  flo->assessable = std::isfinite(stance_lowest);
  flo->value = flo->assessable ? std::max(0.0, stance_lowest) * 1000.0 : 0.0;
  *offset = 0;
  if (pen->assessable && pen->value > 0) *offset = pen->value / 1000.0;
  else if (flo->assessable && flo->value > 0) *offset = -flo->value / 1000.0;
}

double planted_slide_speed(const ContactModel& cm, const ScoreModel& sm, const FootWorld now[2],
                           const FootWorld a[2], const FootWorld b[2], double dt, const ContactPlane& g,
                           const double rest[2][3], const Vec3& belt, const uint8_t in_contact[2]) noexcept {
  double best = NAN;
  if (!(dt > 0)) return best;
  for (int f = 0; f < 2; ++f)
    for (FootPoint p : kPoints) {
      if (!set_has(sm.points, p) || !cm.foot[f].has(p)) continue;
      const int k = static_cast<int>(p);
      // Within the band now and at the window's start: on the ground
      // throughout, not a foot coming down onto it (a landing).
      const double c = g.height(now[f].at(p)) - cm.foot[f].nominal_height_m[k] - rest[f][k];
      const double c_a = g.height(a[f].at(p)) - cm.foot[f].nominal_height_m[k] - rest[f][k];
      if (!(c < contact_rules::kStanceBand && c_a < contact_rules::kStanceBand) && !in_contact[f]) continue;
      Vec3 v = (b[f].at(p) - a[f].at(p)) / dt - belt;
      v -= v.dot(g.normal) * g.normal;
      const double s = v.norm();
      if (!(s >= best)) best = s;
    }
  return best;
}

void score_joint_range(const ScoreModel& sm, const Model& model, const Vec3* pos, const Quat* rot,
                       CriterionValue* out) noexcept {
  out->assessable = false;
  out->value = 0;
  out->joint = PLUMB_ROLE_NONE;
  // Hyperextension is the flexion angle below zero, measured in the hinge's
  // plane (about its flexion axis): a limb's valgus (the elbow's carrying
  // angle) is not extension.
  out->threshold = 0;  // the spec's (Beighton's 10 deg) unless a turn range is worse
  // Worst = furthest beyond its own allowance: value / allowance.
  const double hinge_allowance = criterion_spec(PLUMB_CRITERION_JOINT_RANGE)->threshold;
  double worst = 0;
  for (int h = 0; h < 4; ++h) {
    const int32_t a = sm.hinge[h][0], j = sm.hinge[h][1], b = sm.hinge[h][2];
    if (j < 0) continue;
    const Vec3 u = pos[j] - pos[a], v = pos[b] - pos[j];
    if (u.norm() < 1e-6 || v.norm() < 1e-6) continue;
    const int32_t parent = model.skeleton.parents[j];
    const Vec3 axis = parent >= 0 ? Vec3(rot[parent] * sm.hinge_axis_parent[h]) : sm.hinge_axis_parent[h];
    out->assessable = true;
    const double sine = u.cross(v).dot(axis);  // |u_p| |v_p| sin(flexion)
    if (!(sine < 0)) continue;
    const double cosine = u.dot(v) - u.dot(axis) * v.dot(axis);  // u_p . v_p
    const double hyper = std::atan2(-sine, cosine) * kRadToDeg;
    if (hyper / hinge_allowance > worst) {
      worst = hyper / hinge_allowance;
      out->value = hyper;
      out->joint = sm.hinge_role[h];
    }
  }
  for (int k = 0; k < kTurnRangeCount; ++k) {
    const int may = turn_may_exceed(sm, k, rot);
    if (may < 0) continue;
    out->assessable = true;
    if (may == 0) continue;
    const TurnRange& lim = kTurnRanges[k];
    const TurnParts t = turn_parts(sm, k, turn_relative(sm, k, rot));
    for (int i = 0; i < 3; ++i) {
      const double beyond = t.deg[i] - lim.end_deg[i];
      if (!(beyond > 0) || !(beyond / lim.allowance_deg[i] > worst)) continue;
      worst = beyond / lim.allowance_deg[i];
      out->value = beyond;
      out->threshold = lim.allowance_deg[i];
      out->joint = lim.role;
    }
  }
}

void set_turn_frame(ScoreModel* sm, int k, const Quat& rest_proximal, const Quat& rest_distal,
                    const Vec3& axis) noexcept {
  const TurnRange& lim = kTurnRanges[k];
  sm->turn_rest_proximal[k] = rest_proximal.normalized();
  sm->turn_rest_distal_inverse[k] = rest_distal.normalized().conjugate();
  sm->turn_axis[k] = axis;
  // e = A X B with A = rest[proximal], B = rest[distal]^-1: e.w = Re((B A) X),
  // e.vec . u = Re((B conj(U) A) X), U = (0, u); Re(C X) = C's w X's w - C's
  // vector . X's: the dot with C's conjugate.
  const Quat& A = sm->turn_rest_proximal[k];
  const Quat& B = sm->turn_rest_distal_inverse[k];
  sm->turn_w[k] = (B * A).conjugate();
  sm->turn_along[k] = (B * Quat(0, -axis.x(), -axis.y(), -axis.z()) * A).conjugate();
  sm->turn_twist_tan_half[k] = lim.end_deg[0] >= 180.0 ? INFINITY : std::tan(0.5 * lim.end_deg[0] / kRadToDeg);
  const double swing_end = std::min(lim.end_deg[1], lim.end_deg[2]);
  const double cos_half = std::cos(0.5 * swing_end / kRadToDeg);
  sm->turn_swing_cos2_half[k] = swing_end >= 180.0 ? -1.0 : cos_half * cos_half;
}

int turn_may_exceed(const ScoreModel& sm, int k, const Quat* rot) noexcept {
  if (sm.turn_joint[k][0] < 0) return -1;
  // Within every end (the usual case) without the turn itself nor an
  // angle: from X = rot[a]^-1 rot[b], the turn's w and its vector's part
  // along the axis (times |X|), the twist's half-angle tangent
  // |along| / w, the swing's half-angle cosine^2 (w^2 + along^2) / |X|^2
  // against the smallest of the swing's ends.
  const Quat x = rot[sm.turn_joint[k][0]].conjugate() * rot[sm.turn_joint[k][1]];
  const double n2 = x.coeffs().squaredNorm();
  if (!(n2 > 0) || !std::isfinite(n2)) return -1;
  const double w = std::fabs(sm.turn_w[k].coeffs().dot(x.coeffs()));
  const double along = sm.turn_along[k].coeffs().dot(x.coeffs());
  const bool twist_beyond = std::fabs(along) > w * sm.turn_twist_tan_half[k];
  const bool swing_may = w * w + along * along < sm.turn_swing_cos2_half[k] * n2;
  return twist_beyond || swing_may ? 1 : 0;
}

Quat turn_relative(const ScoreModel& sm, int k, const Quat* rot) noexcept {
  const int32_t a = sm.turn_joint[k][0], b = sm.turn_joint[k][1];
  if (a < 0) return Quat::Identity();
  Quat e = sm.turn_rest_proximal[k] * (rot[a].conjugate() * rot[b]) * sm.turn_rest_distal_inverse[k];
  const double n = e.norm();
  if (!(n > 0) || !std::isfinite(n)) return Quat(std::nan(""), 0, 0, 0);
  e.coeffs() /= (e.w() < 0 ? -n : n);  // unit, w >= 0
  return e;
}

TurnParts turn_parts(const ScoreModel& sm, int k, const Quat& e) noexcept {
  TurnParts t;
  if (!std::isfinite(e.w())) {
    for (double& d : t.deg) d = std::nan("");
    return t;
  }
  // Swing-twist about the range's axis u: e = swing * twist, the twist from
  // e's w and its vector's part along u, the swing what is left (its axis
  // normal to u).
  const Vec3& u = sm.turn_axis[k];
  const double along = e.vec().dot(u);
  const double c = std::sqrt(e.w() * e.w() + along * along);
  t.deg[0] = 2.0 * std::atan2(std::fabs(along), e.w()) * kRadToDeg;
  if (!(c > 0)) {  // a half-turn about an axis normal to u: all swing
    t.deg[1] = t.deg[2] = 180.0;
    return t;
  }
  const Quat twist(e.w() / c, along / c * u.x(), along / c * u.y(), along / c * u.z());
  const Quat swing = e * twist.conjugate();
  const Vec3 v = swing.vec();
  const double s = v.norm();
  if (!(s > 0)) return t;
  const double angle = 2.0 * std::atan2(s, std::fabs(swing.w())) * kRadToDeg;
  const Vec3 axis = v / s;
  t.deg[1] = angle * std::fabs(axis.dot(sm.body_left));
  t.deg[2] = angle * std::fabs(axis.dot(sm.body_forward));
  return t;
}

void score_joint_load(const ScoreModel& sm, const Model& model, const Quat* rot, const Vec3* moment,
                      CriterionValue* out) noexcept {
  out->assessable = false;
  out->value = 0;
  out->joint = PLUMB_ROLE_NONE;
  const size_t n = model.skeleton.joint_count();
  if (model.anatomical_axes_parent.size() < n || !(sm.mass_kg > 0)) return;
  // Each joint's moment (the parent's on the child, world frame) into its
  // parent's frame, along the limit's anatomical axis: + = the `positive`
  // direction (flexor), - = the `negative` one (extensor).
  for (int k = 0; k < kJointLoadLimitCount; ++k) {
    const JointLoadLimit& lim = kJointLoadLimits[k];
    for (int side = 0; side < 2; ++side) {
      const int32_t j = sm.load_joint[k][side];
      if (j < 0 || static_cast<size_t>(j) >= n) continue;
      const plumb_joint_role role = side == 0 ? lim.left : lim.right;
      const int32_t p = model.skeleton.parents[j];
      const Vec3 mp = p >= 0 ? Vec3(rot[p].conjugate() * moment[j]) : moment[j];
      const double along = model.anatomical_axes_parent[j].row(lim.axis).dot(mp);
      const double ratio = along >= 0 ? along / (lim.positive_nm_per_kg * sm.mass_kg)
                                      : -along / (lim.negative_nm_per_kg * sm.mass_kg);
      if (!std::isfinite(ratio)) continue;
      out->assessable = true;
      if (ratio > out->value) {
        out->value = ratio;
        out->joint = role;
      }
    }
  }
}

void score_bone_length(const Model& model, const Vec3* pos, CriterionValue* out) noexcept {
  const Skeleton& sk = model.skeleton;
  out->assessable = sk.joint_count() > 1;
  out->value = 0;
  out->joint = PLUMB_ROLE_NONE;
  const auto& roles = model.semantics.role;
  for (size_t j = 1; j < sk.joint_count(); ++j) {
    const int32_t p = sk.parents[j];
    if (p < 0) continue;
    const double rest = sk.offsets_m[j].norm();
    const double now = (pos[j] - pos[p]).norm();
    const double d = std::fabs(now - rest) * 1000.0;
    if (d > out->value) {
      out->value = d;
      out->joint = j < roles.size() ? roles[j] : PLUMB_ROLE_NONE;
    }
  }
}

void score_bone_length_rest(const Model& model, CriterionValue* out) noexcept {
  out->assessable = model.skeleton.joint_count() > 1;
  out->value = 0;
  out->joint = PLUMB_ROLE_NONE;
}

NoiseResiduals noise_residuals(const Vec3* const p[5], size_t n) noexcept {
  // The median over joints: one fast limb (a punch) is not jitter; noise,
  // a teleport or a jerky root moves them all. The worst joint separately:
  // a limb that pops out of place for a frame moves only its own subtree.
  constexpr size_t kMax = 512;
  double r[kMax];
  NoiseResiduals out;
  const size_t m = n < kMax ? n : kMax;
  if (m == 0) return out;
  // The median of the squared norms, then one root and one division: both
  // are monotone, so this is the median of |d| / sqrt(70) to the bit (and
  // the same for the largest).
  double top = -1, sum = 0;
  for (size_t j = 0; j < m; ++j) {
    const Vec3 d = p[0][j] - 4.0 * p[1][j] + 6.0 * p[2][j] - 4.0 * p[3][j] + p[4][j];
    r[j] = d.squaredNorm();
    sum += r[j];  // NaN or infinite if any is
    if (r[j] > top) {
      top = r[j];
      out.max_joint = static_cast<int32_t>(j);
    }
  }
  if (!(sum <= std::numeric_limits<double>::max())) {  // a position too far out to difference: not judged
    out.max_m = out.median_m = std::nan("");
    out.max_joint = -1;
    return out;
  }
  const double k = std::sqrt(70.0);
  out.max_m = std::sqrt(top) / k;
  std::nth_element(r, r + m / 2, r + m);
  out.median_m = std::sqrt(r[m / 2]) / k;
  return out;
}

void score_kinematic_noise(const NoiseResiduals& r, double frame_interval_s, const Model& model,
                           CriterionValue* out) noexcept {
  const double body_mm = r.median_m * 1000.0;
  const double joint_mm = r.max_m * 1000.0;
  const double dt = std::fmax(frame_interval_s, kNoiseReferenceInterval);
  const double body_t = criterion_spec(PLUMB_CRITERION_KINEMATIC_NOISE)->threshold * (dt / kNoiseReferenceInterval);
  const double joint_t = kLimbKinkSpeed * dt * 1000.0;
  out->assessable = true;
  out->value = body_mm;
  out->threshold = body_t;
  out->joint = PLUMB_ROLE_NONE;
  if (joint_t > 0 && r.max_joint >= 0 && joint_mm * body_t > body_mm * joint_t) {
    out->value = joint_mm;
    out->threshold = joint_t;
    const auto& roles = model.semantics.role;
    const size_t j = static_cast<size_t>(r.max_joint);
    out->joint = j < roles.size() ? roles[j] : PLUMB_ROLE_NONE;
  }
}

}  // namespace plumb
