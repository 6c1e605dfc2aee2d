#include "periodic.h"

#include <cmath>

#include "rotation_filter.h"

namespace plumb {
namespace {

// Sample k (k >= -pad) of the extension of x[0..n): x[k mod n] sign^q + q delta.
double extended(const double* x, ptrdiff_t n, ptrdiff_t k, double delta, double sign) {
  ptrdiff_t q = k / n, r = k % n;
  if (r < 0) {
    r += n;
    --q;
  }
  const double s = (q % 2 == 0) ? 1.0 : sign;
  return s * x[r] + static_cast<double>(q) * delta;
}

// Filtered extension: e[0..n + 2 pad), e[pad + i] is frame i.
bool filtered_extension(const Biquad& f, const double* x, size_t n, double delta, double sign, size_t pad,
                        std::vector<double>* e) {
  e->resize(n + 2 * pad);
  const ptrdiff_t nn = static_cast<ptrdiff_t>(n), p = static_cast<ptrdiff_t>(pad);
  for (ptrdiff_t k = 0; k < nn + 2 * p; ++k) (*e)[static_cast<size_t>(k)] = extended(x, nn, k - p, delta, sign);
  return filtfilt(f, e->data(), e->size(), e->data());
}

bool finite_quat(const Quat& q) {
  return std::isfinite(q.w()) && std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z());
}

}  // namespace

size_t periodic_pad_length(const Biquad& f) {
  size_t pad = 9;  // scipy.signal.filtfilt's default, as filtfilt_pad_length
  const double r = std::sqrt(std::fmax(f.a[2], 0.0));  // pole radius (complex pair)
  if (r > 0 && r < 1) {
    const double k = std::ceil(std::log(1e-12) / std::log(r));
    if (k > double(pad)) pad = k > 1e7 ? size_t(1e7) : size_t(k);
  }
  return pad;
}

bool filtfilt_periodic(const Biquad& f, const double* x, size_t n, double delta, double sign, double* y) {
  if (!x || !y || n < 2 || !std::isfinite(delta) || !std::isfinite(sign)) return false;
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  const size_t pad = periodic_pad_length(f);
  std::vector<double> e;
  if (!filtered_extension(f, x, n, delta, sign, pad, &e)) return false;
  for (size_t i = 0; i < n; ++i) y[i] = e[pad + i];
  return true;
}

bool smooth_points_periodic(const std::vector<Vec3>& x, const Vec3& delta, double rate_hz, double cutoff_hz,
                            std::vector<Vec3>* position, std::vector<Vec3>* velocity,
                            std::vector<Vec3>* acceleration) {
  Biquad f;
  if (!butterworth2_filtfilt_design(cutoff_hz, rate_hz, &f)) return false;
  const size_t n = x.size();
  if (n < 3 || !delta.allFinite()) return false;
  const size_t pad = periodic_pad_length(f);
  const double dt = 1.0 / rate_hz, i2 = 0.5 / dt, is = 1.0 / (dt * dt);
  std::vector<double> c(n), e;
  std::vector<Vec3> p(n), v(n), a(n);
  for (int d = 0; d < 3; ++d) {
    for (size_t k = 0; k < n; ++k) c[k] = x[k][d];
    for (double u : c)
      if (!std::isfinite(u)) return false;
    if (!filtered_extension(f, c.data(), n, delta[d], 1.0, pad, &e)) return false;
    for (size_t k = 0; k < n; ++k) {
      const double ym = e[pad + k - 1], y0 = e[pad + k], yp = e[pad + k + 1];
      p[k][d] = y0;
      v[k][d] = (yp - ym) * i2;
      a[k][d] = (yp - 2.0 * y0 + ym) * is;
    }
  }
  if (position) *position = std::move(p);
  if (velocity) *velocity = std::move(v);
  if (acceleration) *acceleration = std::move(a);
  return true;
}

bool smooth_rotations_periodic(const std::vector<Quat>& q, double rate_hz, double cutoff_hz,
                               std::vector<Quat>* orientation, std::vector<Vec3>* omega,
                               std::vector<Vec3>* omega_dot) {
  Biquad f;
  if (!butterworth2_filtfilt_design(cutoff_hz, rate_hz, &f)) return false;
  const size_t n = q.size();
  if (n < 3) return false;
  for (const Quat& x : q)
    if (!finite_quat(x) || x.squaredNorm() < 1e-12) return false;
  // Sign continuity along the cycle; across the seam the lift continues
  // with sign * q[0] (sign = -1: the quaternion path ends on -q[0]).
  std::vector<double> c[4];
  for (auto& v : c) v.resize(n);
  Quat prev(1, 0, 0, 0), first(1, 0, 0, 0);
  for (size_t k = 0; k < n; ++k) {
    Quat x = q[k].normalized();
    if (k > 0 && x.coeffs().dot(prev.coeffs()) < 0) x.coeffs() = -x.coeffs();
    if (k == 0) first = x;
    prev = x;
    for (int i = 0; i < 4; ++i) c[i][k] = x.coeffs()[i];
  }
  const double sign = prev.coeffs().dot(first.coeffs()) < 0 ? -1.0 : 1.0;
  const size_t pad = periodic_pad_length(f);
  std::vector<double> e[4];
  for (int i = 0; i < 4; ++i)
    if (!filtered_extension(f, c[i].data(), n, 0.0, sign, pad, &e[i])) return false;
  // Frames -1 .. n of the filtered extension, normalised.
  std::vector<Quat> s(n + 2);
  for (size_t k = 0; k < n + 2; ++k) {
    Quat x;
    for (int i = 0; i < 4; ++i) x.coeffs()[i] = e[i][pad - 1 + k];
    if (x.squaredNorm() < 1e-12) return false;  // cannot happen for continuous input
    s[k] = x.normalized();
  }
  const double dt = 1.0 / rate_hz;
  if (omega) omega->assign(n, Vec3::Zero());
  if (omega_dot) omega_dot->assign(n, Vec3::Zero());
  for (size_t e0 = 0; e0 < n && (omega || omega_dot); ++e0) {
    // Rotation vectors of the neighbours relative to frame e0 (r = 0 there):
    // w = (r+ - r-) / 2dt, dw/dt = (r+ + r-) / dt^2 (rotation_filter.h).
    const Quat& qe = s[e0 + 1];
    const Vec3 rm = rotation_log(qe, s[e0]), rp = rotation_log(qe, s[e0 + 2]);
    if (omega) (*omega)[e0] = (rp - rm) / (2.0 * dt);
    if (omega_dot) (*omega_dot)[e0] = (rp + rm) / (dt * dt);
  }
  if (orientation) orientation->assign(s.begin() + 1, s.end() - 1);
  return true;
}

Vec3 cycle_displacement(const std::vector<Vec3>& root, bool* root_motion) {
  const size_t n = root.size();
  if (root_motion) *root_motion = false;
  if (n < 3) return Vec3::Zero();
  Vec3 estimate = (root[n - 1] - root[0]) * (static_cast<double>(n) / static_cast<double>(n - 1));
  estimate.z() = 0;  // a cycle comes back to its height (internal Z up)
  const Vec3 before = root[n - 1] - root[n - 2], after = root[1] - root[0];
  auto roughness = [&](const Vec3& delta) {
    const Vec3 seam = root[0] + delta - root[n - 1];
    return (seam - before).norm() + (after - seam).norm();
  };
  if (roughness(estimate) < roughness(Vec3::Zero())) {
    if (root_motion) *root_motion = true;
    return estimate;
  }
  return Vec3::Zero();
}

}  // namespace plumb
