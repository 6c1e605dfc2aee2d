#include "ground_reaction.h"

#include <cmath>

namespace plumb {
namespace {

constexpr uint32_t kMaxPairs = kMaxSupportPoints * kMaxSupportPoints;
constexpr double kCopToleranceM = 1e-9;  // a share is admissible when the CoP misses by less
constexpr int kSearchIterations = 48;    // golden section / bisection: 0.618^48 ≈ 1e-10
constexpr int kDykstraIterations = 48;
// Anchored CoP placement (DoubleSupportHints): a split that reproduces the
// net CoP within 1 mm is accepted even if the iteration has not settled —
// below the CoP accuracy of force plates (a few mm), and the moment it
// leaves as residual is F_n × 1 mm (< 1 N·m for a person).
constexpr double kCopPlacementToleranceM = 1e-3;

struct P2 {
  double x = 0, y = 0;
};
P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.y + b.y}; }
P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
P2 operator*(double s, P2 a) { return {s * a.x, s * a.y}; }
double dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }
double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
double norm(P2 a) { return std::sqrt(dot(a, a)); }

// Orthonormal frame of the plane: O, in-plane axes e1, e2, normal n.
struct PlaneFrame {
  Vec3 origin, e1, e2, n;
  P2 to2(const Vec3& p) const {
    const Vec3 d = p - origin;
    return {d.dot(e1), d.dot(e2)};
  }
  Vec3 to3(P2 p) const { return origin + p.x * e1 + p.y * e2; }
};

bool make_frame(const GroundPlane& plane, const Vec3& near_m, PlaneFrame* f) {
  const double len = plane.normal.norm();
  if (!std::isfinite(len) || len < 1e-12 || !plane.point_m.allFinite() || !near_m.allFinite())
    return false;
  f->n = plane.normal / len;
  f->origin = near_m - (near_m - plane.point_m).dot(f->n) * f->n;  // projection on the plane
  f->e1 = f->n.unitOrthogonal();
  f->e2 = f->n.cross(f->e1);
  return true;
}

// A convex polygon (counter-clockwise; 1 vertex = point, 2 = segment)
// widened by a disk of radius `widen`. source[k] = index of vertex k in the
// point list the hull was built from.
struct Region {
  P2 v[kMaxPairs];
  int source[kMaxPairs];
  int n = 0;
  double widen = 0;
};

// Andrew's monotone chain over pts[0..n) (n <= kMaxPairs; left unchanged).
void hull_of(const P2* pts, int n, double widen, Region* r) {
  int order[kMaxPairs];
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = 1; i < n; ++i) {  // insertion sort by (x, y): n is small
    const int o = order[i];
    int j = i - 1;
    while (j >= 0 && (pts[order[j]].x > pts[o].x ||
                      (pts[order[j]].x == pts[o].x && pts[order[j]].y > pts[o].y))) {
      order[j + 1] = order[j];
      --j;
    }
    order[j + 1] = o;
  }
  double scale = 0;
  for (int i = 0; i < n; ++i) scale = std::fmax(scale, std::fmax(std::fabs(pts[i].x), std::fabs(pts[i].y)));
  const double eps = 1e-14 * (1 + scale * scale);
  int h[2 * kMaxPairs + 1];
  int k = 0;
  auto turn = [&](int a, int b, int c) { return cross(pts[b] - pts[a], pts[c] - pts[a]); };
  for (int i = 0; i < n; ++i) {  // lower
    while (k >= 2 && turn(h[k - 2], h[k - 1], order[i]) <= eps) --k;
    h[k++] = order[i];
  }
  for (int i = n - 2, t = k + 1; i >= 0; --i) {  // upper
    while (k >= t && turn(h[k - 2], h[k - 1], order[i]) <= eps) --k;
    h[k++] = order[i];
  }
  int m = k > 1 ? k - 1 : k;  // the last point repeats the first
  // All points equal: keep one. Two distinct: a segment (the chain gives a, b).
  if (m == 2 && norm(pts[h[1]] - pts[h[0]]) <= 1e-15 * (1 + scale)) m = 1;
  r->n = m;
  for (int i = 0; i < m; ++i) {
    r->v[i] = pts[h[i]];
    r->source[i] = h[i];
  }
  r->widen = widen;
}

P2 nearest_on_segment(P2 a, P2 b, P2 c) {
  const P2 ab = b - a;
  const double l2 = dot(ab, ab);
  if (l2 <= 0) return a;
  double t = dot(c - a, ab) / l2;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return a + t * ab;
}

// Nearest point of the polygon itself (not widened).
P2 nearest_on_polygon(const Region& r, P2 c) {
  if (r.n == 1) return r.v[0];
  if (r.n == 2) return nearest_on_segment(r.v[0], r.v[1], c);
  bool inside = true;
  for (int i = 0; i < r.n && inside; ++i) {
    if (cross(r.v[(i + 1) % r.n] - r.v[i], c - r.v[i]) < 0) inside = false;
  }
  if (inside) return c;
  P2 best = r.v[0];
  double best_d2 = INFINITY;
  for (int i = 0; i < r.n; ++i) {
    const P2 q = nearest_on_segment(r.v[i], r.v[(i + 1) % r.n], c);
    const double d2 = dot(c - q, c - q);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = q;
    }
  }
  return best;
}

// Nearest point of the widened region, and the distance to it.
P2 project(const Region& r, P2 c, double* distance = nullptr) {
  const P2 q = nearest_on_polygon(r, c);
  const double d = norm(c - q);
  if (d <= r.widen) {
    if (distance) *distance = 0;
    return c;
  }
  if (distance) *distance = d - r.widen;
  return q + (r.widen / d) * (c - q);
}

struct Foot2 {
  P2 pts[kMaxSupportPoints];
  int n = 0;
  Region region;
};

bool prepare_foot(const FootSupport& f, const PlaneFrame& fr, double widen, Foot2* out) {
  if (!f.points_m || f.point_count == 0 || f.point_count > kMaxSupportPoints) return false;
  out->n = static_cast<int>(f.point_count);
  for (int i = 0; i < out->n; ++i) {
    if (!f.points_m[i].allFinite()) return false;
    out->pts[i] = fr.to2(f.points_m[i]);
  }
  hull_of(out->pts, out->n, widen, &out->region);
  return true;
}

bool valid_limits(const ContactLimits& l) {
  return std::isfinite(l.friction_coefficient) && l.friction_coefficient >= 0 &&
         std::isfinite(l.foot_half_width_m) && l.foot_half_width_m >= 0;
}

// The demanded wrench, expressed on the plane.
struct Demand {
  Vec3 force, moment_o;  // moment about the frame origin O
  double fn = 0;         // normal force
  Vec3 ft;               // tangential force
  P2 cop;                // if fn > kMinNormalForceN
};

Demand judge(const Wrench& w, const PlaneFrame& fr, const ContactLimits& limits,
             GroundReaction* out) {
  Demand d;
  d.force = w.force_n;
  d.moment_o = moment_about(w.moment_nm, w.force_n, w.point_m, fr.origin);
  d.fn = d.force.dot(fr.n);
  d.ft = d.force - d.fn * fr.n;
  out->normal_force_n = d.fn;
  out->tangential_force_n = d.ft.norm();
  out->unilateral = d.fn >= -kMinNormalForceN;
  out->in_friction_cone =
      out->tangential_force_n <= limits.friction_coefficient * std::fmax(d.fn, 0.0) + kMinNormalForceN;
  out->cop_defined = d.fn > kMinNormalForceN;
  if (out->cop_defined) {
    const Vec3 r = fr.n.cross(d.moment_o) / d.fn;  // in the plane
    d.cop = P2{r.dot(fr.e1), r.dot(fr.e2)};
    out->cop_m = fr.to3(d.cop);
  } else {
    out->cop_m = fr.origin;
  }
  return d;
}

// The admissible total force: unilateral, then inside the friction cone.
Vec3 admissible_force(const Demand& d, const PlaneFrame& fr, double mu) {
  const double fn = std::fmax(d.fn, 0.0);
  const double ft = d.ft.norm();
  const double cap = mu * fn;
  const Vec3 ft_adm = ft > cap ? Vec3(d.ft * (cap / ft)) : d.ft;
  return fn * fr.n + ft_adm;
}

// residual = demanded − Σ feet, about the demanded wrench's point.
void finish_residual(const Wrench& demanded, const PlaneFrame& fr, const Demand& d,
                     GroundReaction* out) {
  Vec3 f = d.force;
  Vec3 m = d.moment_o;
  for (uint32_t i = 0; i < out->foot_count; ++i) {
    const FootReaction& r = out->feet[i];
    f -= r.force_n;
    m -= (r.cop_m - fr.origin).cross(r.force_n) + r.free_moment_nm;
  }
  out->residual = wrench_about(Wrench{f, m, fr.origin}, demanded.point_m);
}

void reset(GroundReaction* out) { *out = GroundReaction{}; }

// Distance from c to share·A + (1 − share)·B (both feet widened by the same
// disk, so the sum is widened by it once); *nearest receives the point.
double split_distance(const Foot2& a, const Foot2& b, double share, P2 c, double widen,
                      P2* nearest = nullptr) {
  P2 pts[kMaxPairs];
  int k = 0;
  for (int i = 0; i < a.n; ++i)
    for (int j = 0; j < b.n; ++j) pts[k++] = share * a.pts[i] + (1 - share) * b.pts[j];
  Region r;
  hull_of(pts, k, widen, &r);
  double dist = 0;
  const P2 q = project(r, c, &dist);
  if (nearest) *nearest = q;
  return dist;
}

// The admissible share nearest to `preferred` (d(share) is convex in share:
// the slices of a convex set), else the share that misses least.
// When the preferred share is admissible (the usual case), *preferred_dist
// and *preferred_nearest receive split_distance's answer for it (the caller
// needs it: not computed twice); else *preferred_dist is NaN.
double choose_share(const Foot2& a, const Foot2& b, double preferred, P2 c, double widen, double* preferred_dist,
                    P2* preferred_nearest) {
  auto d = [&](double s) { return split_distance(a, b, s, c, widen); };
  *preferred_dist = std::nan("");
  {
    const double at = split_distance(a, b, preferred, c, widen, preferred_nearest);
    if (at <= kCopToleranceM) {
      *preferred_dist = at;
      return preferred;
    }
  }
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0, hi = 1;
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double f1 = d(x1), f2 = d(x2);
  for (int it = 0; it < kSearchIterations && std::fmin(f1, f2) > kCopToleranceM; ++it) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - phi * (hi - lo);
      f1 = d(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + phi * (hi - lo);
      f2 = d(x2);
    }
  }
  // Stopped early on an admissible share, or converged on the least miss.
  double best = f1 <= f2 ? x1 : x2, f_best = std::fmin(f1, f2);
  if (f_best > kCopToleranceM) {
    const double mid = 0.5 * (lo + hi), f_mid = d(mid), f0 = d(0), f1e = d(1);
    if (f_mid < f_best) best = mid, f_best = f_mid;
    if (f0 < f_best) best = 0, f_best = f0;
    if (f1e < f_best) best = 1, f_best = f1e;
    if (f_best > kCopToleranceM) return best;
  }
  double out = preferred, in = best;  // boundary of the admissible interval nearest `preferred`
  for (int it = 0; it < kSearchIterations && std::fabs(in - out) > 1e-11; ++it) {
    const double mid = 0.5 * (out + in);
    (d(mid) <= kCopToleranceM ? in : out) = mid;
  }
  return in;
}

// Barycentric weights of a point z of the polygon r over at most three of
// its vertices (an edge when z is on the boundary, else a fan triangle).
int barycentric(const Region& r, P2 z, int idx[3], double lam[3]) {
  if (r.n == 1) {
    idx[0] = 0, lam[0] = 1;
    return 1;
  }
  auto on_edge = [&](int i, int j) {
    const P2 e = r.v[j] - r.v[i];
    const double l2 = dot(e, e);
    double t = l2 > 0 ? dot(z - r.v[i], e) / l2 : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    idx[0] = i, idx[1] = j, lam[0] = 1 - t, lam[1] = t;
    return norm(z - (r.v[i] + t * e));
  };
  if (r.n == 2) {
    on_edge(0, 1);
    return 2;
  }
  double scale = 0;
  for (int i = 0; i < r.n; ++i) scale = std::fmax(scale, norm(r.v[i] - r.v[0]));
  int best_edge = 0;
  double best_d = INFINITY;
  for (int i = 0; i < r.n; ++i) {
    const double d = on_edge(i, (i + 1) % r.n);
    if (d < best_d) best_d = d, best_edge = i;
  }
  if (best_d <= 1e-12 * (1 + scale)) {
    on_edge(best_edge, (best_edge + 1) % r.n);
    return 2;
  }
  double best_min = -INFINITY;
  idx[0] = idx[1] = idx[2] = 0, lam[0] = 1, lam[1] = lam[2] = 0;  // degenerate fallback
  for (int k = 1; k + 1 < r.n; ++k) {  // fan from vertex 0: keep the best-fitting triangle
    const P2 a = r.v[0], b = r.v[k], c = r.v[k + 1];
    const double area = cross(b - a, c - a);
    if (!(area > 0)) continue;
    const double lb = cross(z - a, c - a) / area, lc = cross(b - a, z - a) / area, la = 1 - lb - lc;
    const double mn = std::fmin(la, std::fmin(lb, lc));
    if (mn > best_min) {
      best_min = mn;
      idx[0] = 0, idx[1] = k, idx[2] = k + 1;
      lam[0] = std::fmax(la, 0.0), lam[1] = std::fmax(lb, 0.0), lam[2] = std::fmax(lc, 0.0);
    }
  }
  const double sum = lam[0] + lam[1] + lam[2];
  for (int t = 0; t < 3; ++t) lam[t] /= sum;
  return 3;
}

// Exact split of y (a point of share·A + (1 − share)·B): the polygon point z
// nearest y, written with barycentric weights over the pair points
// share·a_i + (1 − share)·b_j; the same weights over the a_i and over the b_j
// give points of the two hulls, and both take the widening offset y − z.
void split_exactly(const Foot2& a, const Foot2& b, double share, P2 y, double widen, P2* ca,
                   P2* cb) {
  P2 pts[kMaxPairs];
  int k = 0;
  for (int i = 0; i < a.n; ++i)
    for (int j = 0; j < b.n; ++j) pts[k++] = share * a.pts[i] + (1 - share) * b.pts[j];
  Region r;
  hull_of(pts, k, 0, &r);
  const P2 z = nearest_on_polygon(r, y);
  P2 delta = y - z;
  const double dn = norm(delta);
  if (dn > widen) delta = (widen / dn) * delta;  // y misses by more: residual
  int idx[3];
  double lam[3];
  const int cnt = barycentric(r, z, idx, lam);
  P2 pa{}, pb{};
  for (int t = 0; t < cnt; ++t) {
    const int src = r.source[idx[t]];
    pa = pa + lam[t] * a.pts[src / b.n];
    pb = pb + lam[t] * b.pts[src % b.n];
  }
  *ca = pa + delta;
  *cb = pb + delta;
}

// CoPs ca ∈ A, cb ∈ B with share·ca + (1 − share)·cb = y (y admissible).
// Wanted: ca = the point of A ∩ T nearest y, T = (y − (1 − share)·B) / share
// (it minimises Σ share_i·|c_i − y|²), by Dykstra's alternating projections:
// fast when A ∩ T has an interior. When it does not settle (a share on the
// boundary of the admissible interval: A ∩ T is a point, and Dykstra crawls)
// the exact vertex split is used. Both CoPs are projected into their regions
// at the end (any mismatch left becomes residual).
// With accept_m > 0, an iterate that has not settled is still used when
// the CoPs it gives (projected into their regions) reproduce y within
// accept_m: Dykstra crawls when both CoPs sit on curved edges of their
// regions, and the vertex split would then throw them to the ends of the
// feet.
void place_cops(const Foot2& a, const Foot2& b, double share, P2 y, double widen, bool interior,
                P2* ca, P2* cb, double accept_m = 0) {
  if (share <= 1e-12 || share >= 1 - 1e-12) {
    *ca = project(a.region, y);
    *cb = project(b.region, y);
    return;
  }
  const double s = share, t = 1 - share;
  bool settled = false;
  if (interior) {
    auto proj_t = [&](P2 z) {
      const P2 pre = (1 / t) * (y - s * z);
      return (1 / s) * (y - t * project(b.region, pre));
    };
    P2 x = y, p{}, q{};
    for (int it = 0; it < kDykstraIterations && !settled; ++it) {
      const P2 u = project(a.region, x + p);
      p = x + p - u;
      const P2 xn = proj_t(u + q);
      q = u + q - xn;
      settled = norm(xn - x) <= 1e-13 && norm(xn - u) <= 1e-13;  // in A ∩ T, not moving
      x = xn;
    }
    *ca = x;
  }
  if (!settled && interior && accept_m > 0) {
    const P2 pa = project(a.region, *ca);
    const P2 pb = project(b.region, (1 / t) * (y - s * pa));
    if (norm(s * pa + t * pb - y) <= accept_m) {
      *ca = pa;
      *cb = pb;
      return;
    }
  }
  if (!settled) split_exactly(a, b, share, y, widen, ca, cb);
  *ca = project(a.region, *ca);
  *cb = project(b.region, (1 / t) * (y - s * *ca));
}

// The same foot moved by −d (its points and its region).
Foot2 translated(const Foot2& f, P2 d, double widen) {
  Foot2 out;
  out.n = f.n;
  for (int i = 0; i < f.n; ++i) out.pts[i] = f.pts[i] - d;
  hull_of(out.pts, out.n, widen, &out.region);
  return out;
}

// Tangential forces of the two feet: the ratio split plus the internal pair
// ± share (1 − share) F_n (pb − pa) / h — each foot's force then points from
// p_i to ȳ + (h / F_n) F, ȳ = share pa + (1 − share) pb — restricted to
// `axis` when it is nonzero. Both feet stay inside their cones: the pair is
// scaled by the largest factor in [0, 1] that allows it (bisection; factor
// 0 is the ratio split, admissible because the total is).
void internal_force_split(const PlaneFrame& fr, const Vec3& total, double share, P2 pa, P2 pb, double h,
                          const Vec3& axis, double mu, Vec3* fa, Vec3* fb) {
  const double fn = total.dot(fr.n);
  const Vec3 tt = total - fn * fr.n;
  const double na = share * fn, nb = (1 - share) * fn;
  const P2 t2{tt.dot(fr.e1), tt.dot(fr.e2)};
  const P2 ra = share * t2, rb = t2 - ra;
  P2 pair = (share * (1 - share) * fn / h) * (pb - pa);
  const P2 u{axis.dot(fr.e1), axis.dot(fr.e2)};
  const double nu = norm(u);
  if (nu > 1e-12) pair = (dot(pair, u) / (nu * nu)) * u;
  auto fits = [&](double k) {
    return norm(ra + k * pair) <= mu * na + kMinNormalForceN && norm(rb - k * pair) <= mu * nb + kMinNormalForceN;
  };
  double k = 1;
  if (!fits(1)) {
    double lo = 0, hi = 1;  // fits(lo)
    for (int it = 0; it < kSearchIterations; ++it) {
      const double mid = 0.5 * (lo + hi);
      (fits(mid) ? lo : hi) = mid;
    }
    k = lo;
  }
  const P2 a = ra + k * pair, b = rb - k * pair;
  *fa = na * fr.n + a.x * fr.e1 + a.y * fr.e2;
  *fb = nb * fr.n + b.x * fr.e1 + b.y * fr.e2;
}

}  // namespace

bool single_support_reaction(const Wrench& demanded, const GroundPlane& plane,
                             const FootSupport& foot, const ContactLimits& limits,
                             GroundReaction* out) {
  PlaneFrame fr;
  Foot2 f;
  if (!out || !valid_limits(limits) || !demanded.force_n.allFinite() ||
      !demanded.moment_nm.allFinite() || !make_frame(plane, demanded.point_m, &fr) ||
      !prepare_foot(foot, fr, limits.foot_half_width_m, &f))
    return false;
  reset(out);
  const Demand d = judge(demanded, fr, limits, out);
  out->foot_count = 1;
  FootReaction& r = out->feet[0];
  r.joint = foot.joint;
  r.load_share = 1;
  if (out->cop_defined) {
    double outside = 0;
    const P2 cop = project(f.region, d.cop, &outside);
    out->cop_outside_m = outside;
    r.cop_m = fr.to3(cop);
    r.force_n = admissible_force(d, fr, limits.friction_coefficient);
    const double tau = fr.n.dot(d.moment_o - (r.cop_m - fr.origin).cross(r.force_n));
    r.free_moment_nm = tau * fr.n;
  } else {
    r.cop_m = fr.to3(project(f.region, P2{}));
  }
  finish_residual(demanded, fr, d, out);
  return true;
}

bool double_support_reaction(const Wrench& demanded, const GroundPlane& plane,
                             const FootSupport& a, const FootSupport& b, double preferred_share_a,
                             const ContactLimits& limits, GroundReaction* out) {
  return double_support_reaction(demanded, plane, a, b, preferred_share_a, limits, DoubleSupportHints{}, out);
}

bool double_support_reaction(const Wrench& demanded, const GroundPlane& plane,
                             const FootSupport& a, const FootSupport& b, double preferred_share_a,
                             const ContactLimits& limits, const DoubleSupportHints& hints,
                             GroundReaction* out) {
  PlaneFrame fr;
  Foot2 fa, fb;
  if (!out || !valid_limits(limits) || !std::isfinite(preferred_share_a) ||
      !demanded.force_n.allFinite() || !demanded.moment_nm.allFinite() ||
      !make_frame(plane, demanded.point_m, &fr) ||
      !prepare_foot(a, fr, limits.foot_half_width_m, &fa) ||
      !prepare_foot(b, fr, limits.foot_half_width_m, &fb))
    return false;
  reset(out);
  const Demand d = judge(demanded, fr, limits, out);
  const double preferred = std::fmin(1.0, std::fmax(0.0, preferred_share_a));
  out->preferred_share = preferred;
  out->foot_count = 2;
  out->feet[0].joint = a.joint;
  out->feet[1].joint = b.joint;
  if (!out->cop_defined) {
    out->feet[0].cop_m = fr.to3(project(fa.region, P2{}));
    out->feet[1].cop_m = fr.to3(project(fb.region, P2{}));
    out->feet[0].load_share = preferred;
    out->feet[1].load_share = 1 - preferred;
    finish_residual(demanded, fr, d, out);
    return true;
  }
  const double w = limits.foot_half_width_m;
  double at_preferred = 0;
  P2 y;
  const double share = choose_share(fa, fb, preferred, d.cop, w, &at_preferred, &y);
  out->cop_outside_m = std::isnan(at_preferred) ? split_distance(fa, fb, share, d.cop, w, &y) : at_preferred;
  P2 ca, cb;
  const bool interior = share == preferred && out->cop_outside_m == 0;
  const bool anchored =
      hints.has_cop_anchor && hints.cop_anchor_m[0].allFinite() && hints.cop_anchor_m[1].allFinite();
  if (anchored) {
    // Σ share_i |c_i − anchor_i|² is the same problem for the offsets
    // e_i = c_i − anchor_i: feet moved by −anchor_i, target y shifted alike.
    const P2 na = fr.to2(hints.cop_anchor_m[0]), nb = fr.to2(hints.cop_anchor_m[1]);
    const Foot2 ta = translated(fa, na, w), tb = translated(fb, nb, w);
    P2 ea, eb;
    place_cops(ta, tb, share, y - (share * na + (1 - share) * nb), w, true, &ea, &eb, kCopPlacementToleranceM);
    ca = ea + na;
    cb = eb + nb;
  } else {
    place_cops(fa, fb, share, y, w, interior, &ca, &cb);
  }
  const Vec3 total = admissible_force(d, fr, limits.friction_coefficient);
  FootReaction& ra = out->feet[0];
  FootReaction& rb = out->feet[1];
  ra.load_share = share;
  rb.load_share = 1 - share;
  const double h = hints.force_point_height_m;
  if (std::isfinite(h) && h > 0 && hints.force_axis.allFinite() && total.dot(fr.n) > kMinNormalForceN) {
    // The legs push from where the feet bear (the anchors), not from the
    // CoPs the moment balance placed: those can sit at a foot's end when the
    // demanded CoP is at the edge of what the feet allow.
    const P2 pa = anchored ? fr.to2(hints.cop_anchor_m[0]) : ca, pb = anchored ? fr.to2(hints.cop_anchor_m[1]) : cb;
    internal_force_split(fr, total, share, pa, pb, h, hints.force_axis, limits.friction_coefficient, &ra.force_n,
                         &rb.force_n);
  } else {
    ra.force_n = share * total;
    rb.force_n = (1 - share) * total;
  }
  ra.cop_m = fr.to3(ca);
  rb.cop_m = fr.to3(cb);
  const double tau = fr.n.dot(d.moment_o - (ra.cop_m - fr.origin).cross(ra.force_n) -
                              (rb.cop_m - fr.origin).cross(rb.force_n));
  ra.free_moment_nm = share * tau * fr.n;
  rb.free_moment_nm = (1 - share) * tau * fr.n;
  finish_residual(demanded, fr, d, out);
  return true;
}

void flight_reaction(const Wrench& demanded, const GroundPlane& plane, GroundReaction* out) {
  if (!out) return;
  reset(out);
  PlaneFrame fr;
  if (!make_frame(plane, demanded.point_m, &fr)) {
    out->residual = demanded;
    return;
  }
  const Demand d = judge(demanded, fr, ContactLimits{}, out);
  (void)d;
  out->residual = demanded;
}

double sta_trailing_share(double t, double duration) {
  if (!(duration > 0) || !std::isfinite(duration)) return 0;
  if (!(t > 0)) return 1;  // also NaN
  const double x = 2 * std::fmin(t / duration, 1.0);
  return std::exp(-x * x * x);
}

double cop_lever_share(const Wrench& demanded, const GroundPlane& plane, const Vec3& cop_a,
                       const Vec3& cop_b) {
  PlaneFrame fr;
  if (!demanded.force_n.allFinite() || !demanded.moment_nm.allFinite() || !cop_a.allFinite() ||
      !cop_b.allFinite() || !make_frame(plane, demanded.point_m, &fr))
    return std::nan("");
  const double fn = demanded.force_n.dot(fr.n);
  if (!(fn > kMinNormalForceN)) return std::nan("");
  const Vec3 mo = moment_about(demanded.moment_nm, demanded.force_n, demanded.point_m, fr.origin);
  const Vec3 r = fr.n.cross(mo) / fn;  // the net CoP, from the frame origin
  const P2 c{r.dot(fr.e1), r.dot(fr.e2)};
  const P2 pa = fr.to2(cop_a), pb = fr.to2(cop_b);
  const P2 u = pa - pb;
  const double l2 = dot(u, u);
  if (!(l2 > 1e-18)) return std::nan("");
  const double s = dot(c - pb, u) / l2;
  return s < 0 ? 0 : (s > 1 ? 1 : s);
}

double com_projection_share(const Vec3& com_m, const GroundPlane& plane, const FootSupport& a,
                            const FootSupport& b) {
  PlaneFrame fr;
  Foot2 fa, fb;
  if (!make_frame(plane, com_m, &fr) || !prepare_foot(a, fr, 0, &fa) || !prepare_foot(b, fr, 0, &fb))
    return 0.5;
  P2 ca{}, cb{};
  for (int i = 0; i < fa.n; ++i) ca = ca + (1.0 / fa.n) * fa.pts[i];
  for (int i = 0; i < fb.n; ++i) cb = cb + (1.0 / fb.n) * fb.pts[i];
  const P2 u = ca - cb;
  const double l2 = dot(u, u);
  if (!(l2 > 1e-18)) return 0.5;
  const double s = dot(P2{} - cb, u) / l2;  // the CoM projects to the frame origin
  return s < 0 ? 0 : (s > 1 ? 1 : s);
}

}  // namespace plumb
