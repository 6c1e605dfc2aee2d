// plumb validate: the whole-clip analysis through the plugin's ABI, written
// as CSV tables and a summary (SI units, the input file's own axes, time on
// the input's own clock).
#include "validate.h"
#include "score_out.h"
#include "opensim_out.h"
#include "report.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <plumb_io/c3d.h>
#include <plumb_io/opensim_table.h>

namespace plumb_cli {
namespace {

using nlohmann::json;
using plumb_io::InputError;
using plumb_io::Vec3;

// ---------------------------------------------------------------- plates
// Measured reactions per foot, SI, file axes.
struct FootForces {
  std::vector<double> times;
  int up = 1;                                    // the plates' vertical axis
  std::vector<double> force[2], cop[2], tz[2];  // [samples*3] / [samples]
  // Raw vertical force per foot over each loaded interval and one sample on
  // either side (so that threshold crossings can be interpolated), else 0.
  std::vector<double> vertical[2];              // [samples]
  // The plate carrying the foot per sample: index into ForcePlateData::plates,
  // -1 none, -2 several at once.
  std::vector<int> plate_of[2];                 // [samples]
};

// A plate's loaded intervals start above this vertical force (N): the
// product issue's event threshold.
constexpr double kPlateThresholdN = 20.0;
constexpr double kGravity = 9.81;  // m/s², SPEC §4

const char* foot_label(int f) { return f == 0 ? "left" : "right"; }

// One loaded interval of a plate, assigned to a foot by which foot's ankle is
// nearest the plate's CoP over the interval (README: left/right explicit).
FootForces plates_to_feet(const plumb_io::ForcePlateData& plates, const std::vector<double>& frame_t,
                          const std::vector<double>& ankle_l, const std::vector<double>& ankle_r,
                          const std::string& path) {
  FootForces out;
  out.times = plates.times_s;
  out.up = plates.up_axis;
  const size_t ns = plates.times_s.size();
  for (int f = 0; f < 2; ++f) {
    out.force[f].assign(3 * ns, 0.0);
    out.cop[f].assign(3 * ns, std::nan(""));
    out.tz[f].assign(ns, 0.0);
    out.vertical[f].assign(ns, 0.0);
    out.plate_of[f].assign(ns, -1);
  }
  std::vector<Vec3> moment[2];  // about the origin, per foot
  moment[0].assign(ns, Vec3::Zero());
  moment[1].assign(ns, Vec3::Zero());
  std::vector<double> surface_height(ns, std::nan(""));
  const int up = plates.up_axis;
  for (size_t pi = 0; pi < plates.plates.size(); ++pi) {
    const plumb_io::ForcePlate& p = plates.plates[pi];
    if (p.force_N.size() != ns) continue;
    size_t k = 0, next_vertical = 0;
    while (k < ns) {
      if (!(p.force_N[k][up] > kPlateThresholdN)) {
        ++k;
        continue;
      }
      size_t e = k;
      while (e + 1 < ns && p.force_N[e + 1][up] > kPlateThresholdN) ++e;
      int foot = p.side == "left" ? 0 : p.side == "right" ? 1 : -1;
      if (foot < 0) {
        double dist[2] = {0, 0};
        size_t used = 0;
        for (size_t s = k; s <= e; ++s) {
          if (!p.cop_m[s].allFinite()) continue;
          const double t = plates.times_s[s];
          const auto it = std::lower_bound(frame_t.begin(), frame_t.end(), t);
          if (it == frame_t.end()) continue;
          const size_t fi = static_cast<size_t>(it - frame_t.begin());
          for (int side = 0; side < 2; ++side) {
            const std::vector<double>& a = side == 0 ? ankle_l : ankle_r;
            Vec3 d(a[3 * fi] - p.cop_m[s].x(), a[3 * fi + 1] - p.cop_m[s].y(), a[3 * fi + 2] - p.cop_m[s].z());
            d[up] = 0;
            dist[side] += d.norm();
          }
          ++used;
        }
        if (used == 0) throw InputError(path, 0, "plate " + p.name + ": cannot tell which foot loads it");
        foot = dist[0] <= dist[1] ? 0 : 1;
      }
      // (a one-sample gap between two intervals is added once)
      for (size_t s = std::max(k > 0 ? k - 1 : k, next_vertical); s <= std::min(e + 1, ns - 1); ++s)
        if (std::isfinite(p.force_N[s][up])) out.vertical[foot][s] += p.force_N[s][up];
      next_vertical = e + 2;
      for (size_t s = k; s <= e; ++s) {
        const Vec3& F = p.force_N[s];
        Vec3 c = p.cop_m[s].allFinite() ? p.cop_m[s] : p.centre_m;
        const Vec3 tau = p.free_moment_Nm[s].allFinite() ? p.free_moment_Nm[s] : Vec3::Zero();
        if (!c.allFinite()) continue;
        for (int d = 0; d < 3; ++d) out.force[foot][3 * s + d] += F[d];
        moment[foot][s] += c.cross(F) + tau;
        int& owner = out.plate_of[foot][s];
        owner = owner == -1 ? static_cast<int>(pi) : -2;
        surface_height[s] = c[up];
      }
      k = e + 1;
    }
  }
  // Back to a CoP on the surface and a free moment about the vertical.
  for (int f = 0; f < 2; ++f)
    for (size_t s = 0; s < ns; ++s) {
      const Vec3 F(out.force[f][3 * s], out.force[f][3 * s + 1], out.force[f][3 * s + 2]);
      if (!(F[up] > kPlateThresholdN) || std::isnan(surface_height[s])) continue;
      const Vec3& M = moment[f][s];
      // Solve for the point c on the plane x_up = h where M - c × F has no
      // horizontal part (the usual CoP), in the file's axes.
      const int a = (up + 1) % 3, b = (up + 2) % 3;
      const double h = surface_height[s];
      Vec3 c;
      c[up] = h;
      // (M - c × F)_a = 0 and _b = 0:
      // (c × F)_a = c_b F_up - c_up F_b ; (c × F)_b = c_up F_a - c_a F_up
      c[b] = (M[a] + h * F[b]) / F[up];
      c[a] = (h * F[a] - M[b]) / F[up];
      const Vec3 rest = M - c.cross(F);
      for (int d = 0; d < 3; ++d) out.cop[f][3 * s + d] = c[d];
      out.tz[f][s] = rest[up];
    }
  return out;
}

plumb_io::ForcePlateData read_plates(const std::string& path, double* metres_per_unit_out) {
  const size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  *metres_per_unit_out = 1.0;
  if (ext == "c3d") return plumb_io::read_c3d(path).force_plates;
  if (ext == "mot" || ext == "sto") {
    const plumb_io::OpenSimTable t = plumb_io::read_opensim_table(path);
    // An ExternalLoads file next to it (same name, .xml) says which foot is which.
    const std::string xml = path.substr(0, dot) + ".xml";
    std::ifstream probe(xml);
    if (probe) {
      const plumb_io::ExternalLoads loads = plumb_io::read_external_loads(xml);
      return plumb_io::grf_plates_from_table(t, &loads);
    }
    return plumb_io::grf_plates_from_table(t);
  }
  throw InputError(path, 0, "force plates must be a .c3d, .mot or .sto file");
}

// ------------------------------------------------------------- statistics
struct Fit {
  double r = std::nan(""), rmse = std::nan(""), range = 0;
  size_t n = 0;
};
Fit compare(const std::vector<double>& est, const std::vector<double>& ref) {
  Fit f;
  double se = 0, me = 0, mr = 0, lo = 1e300, hi = -1e300;
  std::vector<size_t> idx;
  for (size_t i = 0; i < est.size(); ++i)
    if (std::isfinite(est[i]) && std::isfinite(ref[i])) idx.push_back(i);
  f.n = idx.size();
  if (f.n < 3) return f;
  for (size_t i : idx) {
    me += est[i];
    mr += ref[i];
    se += (est[i] - ref[i]) * (est[i] - ref[i]);
    lo = std::min(lo, ref[i]);
    hi = std::max(hi, ref[i]);
  }
  me /= f.n;
  mr /= f.n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i : idx) {
    sxy += (est[i] - me) * (ref[i] - mr);
    sxx += (est[i] - me) * (est[i] - me);
    syy += (ref[i] - mr) * (ref[i] - mr);
  }
  f.r = sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : std::nan("");
  f.rmse = std::sqrt(se / f.n);
  f.range = hi - lo;
  return f;
}

// Zero-phase 2nd-order Butterworth at fc (two passes), on uniformly sampled data.
void lowpass(std::vector<double>* x, double rate, double fc) {
  if (x->size() < 8 || fc >= rate / 2) return;
  const double c = std::pow(std::sqrt(2.0) - 1.0, 0.25);  // Winter's two-pass correction
  const double k = std::tan(3.14159265358979323846 * fc / rate) / c;
  const double q = std::sqrt(2.0);
  const double norm = 1.0 / (1.0 + q * k + k * k);
  const double b0 = k * k * norm, b1 = 2 * b0, b2 = b0;
  const double a1 = 2 * (k * k - 1) * norm, a2 = (1 - q * k + k * k) * norm;
  auto pass = [&](std::vector<double>& v) {
    double x1 = v[0], x2 = v[0], y1 = v[0], y2 = v[0];
    for (double& s : v) {
      const double y = b0 * s + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = s;
      y2 = y1;
      y1 = y;
      s = y;
    }
  };
  pass(*x);
  std::reverse(x->begin(), x->end());
  pass(*x);
  std::reverse(x->begin(), x->end());
}

void make_dir(const std::string& dir) {
  std::string partial;
  std::stringstream ss(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') partial = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    partial += part + "/";
    mkdir(partial.c_str(), 0777);
  }
  struct stat st;
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw InputError(dir, 0, "cannot create the output directory");
}

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// ------------------------------------------------------------ gait events
struct GaitEvent {
  int foot = 0;          // 0 left, 1 right
  bool heel_strike = true;
  double time_s = 0;
};

// Plate events per foot: heel strike where its vertical force rises above
// kPlateThresholdN, toe off where it falls below, the crossing interpolated
// linearly between samples. A foot loaded at the first or last sample has
// no event there (the record cuts the stance).
std::vector<GaitEvent> plate_events(const FootForces& ff) {
  std::vector<GaitEvent> out;
  const std::vector<double>& t = ff.times;
  for (int foot = 0; foot < 2; ++foot) {
    const std::vector<double>& v = ff.vertical[foot];
    for (size_t s = 1; s < v.size(); ++s) {
      const bool was = v[s - 1] > kPlateThresholdN, is = v[s] > kPlateThresholdN;
      if (was == is) continue;
      const double u = (kPlateThresholdN - v[s - 1]) / (v[s] - v[s - 1]);
      out.push_back({foot, is, t[s - 1] + u * (t[s] - t[s - 1])});
    }
  }
  return out;
}

// Our events against the plates', per foot and kind: each plate event is
// matched one-to-one with the nearest of ours of the same foot and kind
// within window_s (closest pairs first); error = ours − plate.
json compare_events(const std::vector<GaitEvent>& plate, const std::vector<GaitEvent>& ours, double rate_hz,
                    double t_first, double t_last, double window_s) {
  json out;
  for (int foot = 0; foot < 2; ++foot) {
    json fj;
    for (const bool hs : {true, false}) {
      std::vector<double> p, o;
      for (const GaitEvent& e : plate)
        if (e.foot == foot && e.heel_strike == hs && e.time_s >= t_first && e.time_s <= t_last) p.push_back(e.time_s);
      for (const GaitEvent& e : ours)
        if (e.foot == foot && e.heel_strike == hs) o.push_back(e.time_s);
      struct Pair { size_t i, j; double d; };
      std::vector<Pair> cand;
      for (size_t i = 0; i < p.size(); ++i)
        for (size_t j = 0; j < o.size(); ++j)
          if (std::fabs(o[j] - p[i]) <= window_s) cand.push_back({i, j, o[j] - p[i]});
      std::sort(cand.begin(), cand.end(), [](const Pair& a, const Pair& b) { return std::fabs(a.d) < std::fabs(b.d); });
      std::vector<char> pu(p.size(), 0), ou(o.size(), 0);
      std::vector<Pair> matched;
      for (const Pair& c : cand)
        if (!pu[c.i] && !ou[c.j]) {
          pu[c.i] = ou[c.j] = 1;
          matched.push_back(c);
        }
      std::sort(matched.begin(), matched.end(), [&](const Pair& a, const Pair& b) { return p[a.i] < p[b.i]; });
      double sum = 0, sum_abs = 0, max_abs = 0;
      json pairs = json::array(), missed = json::array(), extra = json::array();
      for (const Pair& m : matched) {
        sum += m.d;
        sum_abs += std::fabs(m.d);
        max_abs = std::max(max_abs, std::fabs(m.d));
        pairs.push_back({{"plate_s", p[m.i]}, {"ours_s", o[m.j]}, {"error_ms", 1e3 * m.d}});
      }
      for (size_t i = 0; i < p.size(); ++i)
        if (!pu[i]) missed.push_back(p[i]);
      for (size_t j = 0; j < o.size(); ++j)
        if (!ou[j]) extra.push_back(o[j]);
      const double n = static_cast<double>(matched.size());
      const double nan = std::nan("");
      json k;
      k["plate_events"] = p.size();
      k["matched"] = matched.size();
      k["missed"] = p.size() - matched.size();
      k["unmatched_ours"] = o.size() - matched.size();
      k["mean_error_ms"] = n > 0 ? 1e3 * sum / n : nan;
      k["mean_abs_error_ms"] = n > 0 ? 1e3 * sum_abs / n : nan;
      k["max_abs_error_ms"] = n > 0 ? 1e3 * max_abs : nan;
      k["mean_error_frames"] = n > 0 ? rate_hz * sum / n : nan;
      k["mean_abs_error_frames"] = n > 0 ? rate_hz * sum_abs / n : nan;
      k["max_abs_error_frames"] = n > 0 ? rate_hz * max_abs : nan;
      k["pairs"] = pairs;
      k["missed_plate_s"] = missed;
      k["unmatched_ours_s"] = extra;
      fj[hs ? "heel_strike" : "toe_off"] = k;
    }
    out[foot_label(foot)] = fj;
  }
  return out;
}

// ------------------------------------------------------------ residual
// RMS and peak of the root residual's force and moment magnitudes over the
// frames with joint loads in [t0, t1].
json residual_stats(const std::vector<plumb_frame_result>& res, double t0, double t1) {
  double f2 = 0, m2 = 0, fpk = 0, mpk = 0, tf = std::nan(""), tm = std::nan("");
  double first = std::nan(""), last = std::nan("");
  size_t n = 0;
  for (const plumb_frame_result& r : res) {
    // (a microsecond's tolerance: tables print times such as 1.59999928)
    if (!(r.valid & PLUMB_VALID_JOINT_LOADS) || r.time_s < t0 - 1e-6 || r.time_s > t1 + 1e-6) continue;
    const Vec3 F(r.root_residual_force_n[0], r.root_residual_force_n[1], r.root_residual_force_n[2]);
    const Vec3 M(r.root_residual_moment_nm[0], r.root_residual_moment_nm[1], r.root_residual_moment_nm[2]);
    f2 += F.squaredNorm();
    m2 += M.squaredNorm();
    if (F.norm() > fpk) fpk = F.norm(), tf = r.time_s;
    if (M.norm() > mpk) mpk = M.norm(), tm = r.time_s;
    if (!n) first = r.time_s;
    last = r.time_s;
    ++n;
  }
  const double nan = std::nan("");
  return {{"frames", n},
          {"window_s", {first, last}},
          {"force_n", {{"rms", n ? std::sqrt(f2 / n) : nan}, {"peak", n ? fpk : nan}, {"peak_time_s", tf}}},
          {"moment_nm", {{"rms", n ? std::sqrt(m2 / n) : nan}, {"peak", n ? mpk : nan}, {"peak_time_s", tm}}},
          {"about", "the root joint centre (pelvis), world frame of the input file, magnitudes of the 3-D vectors"}};
}

// ------------------------------------------------------------ moments
// How much of a moment difference a joint-centre offset explains. Moving a
// joint centre by d changes the moment of the ground force F about it by
// -d x F, so on the flexion axis e the difference is linear in F:
// diff = c . F + c0 with c = d x e, perpendicular to e (c0 takes the rest:
// the gravity and inertia of the segments below change too, far less).
// Fitted by least squares over the samples where the same foot carries
// > 20 N, with e the mean left-right direction of the hip centres (the
// flexion axes of straight walking; the mediolateral force is too small to
// fit a lever on); |c| is the offset of the centre across the flexion axis
// that explains the stance difference. A diagnosis of where two models
// differ, never applied to our results.
json lever_fit(const std::vector<double>& ours, const std::vector<double>& theirs, const std::vector<Vec3>& force,
               const Vec3& axis) {
  std::vector<size_t> st;
  for (size_t i = 0; i < ours.size(); ++i)
    if (std::isfinite(ours[i]) && std::isfinite(theirs[i]) && force[i].allFinite() &&
        force[i].norm() > kPlateThresholdN)
      st.push_back(i);
  if (st.size() < 8 || !(axis.norm() > 0.5))
    return json{{"samples", st.size()}, {"about", "fewer than 8 stance samples or no hip axis: no fit"}};
  const Vec3 e = axis.normalized();
  const Vec3 u = e.unitOrthogonal(), v = e.cross(u);
  Eigen::MatrixXd A(static_cast<Eigen::Index>(st.size()), 3);
  Eigen::VectorXd y(static_cast<Eigen::Index>(st.size()));
  for (size_t k = 0; k < st.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    A.row(r) << force[st[k]].dot(u), force[st[k]].dot(v), 1.0;
    y(r) = ours[st[k]] - theirs[st[k]];
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(y);
  const Eigen::VectorXd rest = y - A * c;
  std::vector<double> corrected = ours;
  for (size_t k = 0; k < st.size(); ++k) corrected[st[k]] -= (A.row(static_cast<Eigen::Index>(k)) * c)(0);
  const Fit after = compare(corrected, theirs);
  const double n = static_cast<double>(st.size());
  const Vec3 lever = c(0) * u + c(1) * v, offset = e.cross(lever);
  return {{"about", "stance difference (ours - reference) regressed on the same foot's ground force across the "
                    "flexion axis (the hips' left-right direction): diff = lever . F + constant; offset = axis x "
                    "lever, the joint-centre shift (ours relative to the reference's) that explains it; a "
                    "diagnosis, not applied"},
          {"samples", st.size()},
          {"axis", {e.x(), e.y(), e.z()}},
          {"lever_m", {lever.x(), lever.y(), lever.z()}},
          {"offset_m", {offset.x(), offset.y(), offset.z()}},
          {"offset_norm_m", offset.norm()},
          {"constant_nm", c(2)},
          {"stance_rms_difference_nm", std::sqrt(y.squaredNorm() / n)},
          {"stance_rms_unexplained_nm", std::sqrt(rest.squaredNorm() / n)},
          {"r_without_the_offset", after.r},
          {"rmse_without_the_offset_nm", after.rmse}};
}

// The reference's own joint centres (--reference-centres): an OpenSim
// storage with time and <joint>_x, _y, _z per joint (metres, the input
// file's axes), e.g. OpenSim's PointKinematics of its joint centres.
struct ReferenceCentres {
  std::string path;
  plumb_io::OpenSimTable table;
  bool has(const std::string& joint) const { return table.find(joint + "_x") >= 0; }
  // The centre of `joint` at time t (linear in time); false outside the
  // file's times or without that joint's columns.
  bool at(const std::string& joint, double t, Vec3* c) const {
    const int x = table.find(joint + "_x"), y = table.find(joint + "_y"), z = table.find(joint + "_z");
    if (x < 0 || y < 0 || z < 0) return false;
    const std::vector<double>& tt = table.times();
    if (tt.size() < 2 || t < tt.front() - 1e-9 || t > tt.back() + 1e-9) return false;
    const size_t b = std::min<size_t>(std::max<size_t>(1, std::lower_bound(tt.begin(), tt.end(), t) - tt.begin()),
                                      tt.size() - 1);
    const size_t a = b - 1;
    const double u = tt[b] > tt[a] ? std::clamp((t - tt[a]) / (tt[b] - tt[a]), 0.0, 1.0) : 0.0;
    for (int k = 0; k < 3; ++k) {
      const std::vector<double>& col = table.data[static_cast<size_t>(k == 0 ? x : k == 1 ? y : z)];
      (*c)(k) = col[a] + u * (col[b] - col[a]);
    }
    return c->allFinite();
  }
};

ReferenceCentres read_reference_centres(const std::string& path) {
  ReferenceCentres rc{path, plumb_io::read_opensim_table(path)};
  if (rc.table.find("time") < 0) throw InputError(path, 0, "no time column");
  const std::vector<double>& tt = rc.table.times();
  for (size_t i = 1; i < tt.size(); ++i)
    if (!(tt[i] > tt[i - 1]))
      throw InputError(path, 0, "times not increasing at row " + std::to_string(i) + " (" + std::to_string(tt[i]) + " s)");
  bool any = false;
  for (const char* j : {"hip_l", "hip_r", "knee_l", "knee_r", "ankle_l", "ankle_r"}) {
    int found = 0;
    for (const char* a : {"_x", "_y", "_z"}) found += rc.table.find(std::string(j) + a) >= 0;
    if (found != 0 && found != 3)
      throw InputError(path, 0, std::string("joint ") + j + ": needs all of " + j + "_x, " + j + "_y and " + j + "_z");
    any = any || found == 3;
  }
  if (!any) throw InputError(path, 0, "no joint centre columns (hip_l_x, hip_l_y, hip_l_z, knee_r_x, ...)");
  return rc;
}

json compare_moments(const std::string& path, const std::vector<plumb_frame_result>& res,
                     const std::vector<double>& all_anat, size_t n,
                     const std::vector<std::pair<uint32_t, std::string>>& named, double mass_kg,
                     const ReferenceCentres* centres) {
  const plumb_io::OpenSimTable t = plumb_io::read_opensim_table(path);
  const int tc = t.find("time");
  if (tc < 0) throw InputError(path, 0, "no time column");
  const std::vector<double>& tt = t.data[static_cast<size_t>(tc)];
  // Our valid frames (time, index) in order.
  std::vector<size_t> fr;
  for (size_t f = 0; f < res.size(); ++f)
    if (res[f].valid & PLUMB_VALID_JOINT_LOADS) fr.push_back(f);
  if (fr.size() < 2) throw InputError(path, 0, "no analysed frames to compare with");
  const double t0 = res[fr.front()].time_s, t1 = res[fr.back()].time_s;
  struct Spec { const char* joint; const char* column; double sign; };
  const Spec specs[] = {{"hip_l", "hip_flexion_l_moment", 1},  {"hip_r", "hip_flexion_r_moment", 1},
                        {"knee_l", "knee_angle_l_moment", -1}, {"knee_r", "knee_angle_r_moment", -1},
                        {"ankle_l", "ankle_angle_l_moment", 1}, {"ankle_r", "ankle_angle_r_moment", 1}};
  // The hips' mean left-right direction over the compared frames.
  int hip_l = -1, hip_r = -1;
  for (const auto& [j, name] : named) {
    if (name == "hip_l") hip_l = static_cast<int>(j);
    if (name == "hip_r") hip_r = static_cast<int>(j);
  }
  Vec3 axis = Vec3::Zero();
  if (hip_l >= 0 && hip_r >= 0)
    for (size_t f : fr) {
      const double* p = res[f].joint_position_m;
      if (!p) break;
      const Vec3 d = Vec3(p[3 * hip_l], p[3 * hip_l + 1], p[3 * hip_l + 2]) -
                     Vec3(p[3 * hip_r], p[3 * hip_r + 1], p[3 * hip_r + 2]);
      if (d.allFinite() && d.norm() > 0) axis += d.normalized();
    }
  if (!fr.empty()) axis /= static_cast<double>(fr.size());
  json joints;
  double w0 = 1e300, w1 = -1e300;
  for (const Spec& sp : specs) {
    const int c = t.find(sp.column);
    int joint = -1;
    for (const auto& [j, name] : named)
      if (name == sp.joint) joint = static_cast<int>(j);
    if (c < 0 || joint < 0) continue;
    std::vector<double> ours, theirs;
    std::vector<Vec3> force;  // the same foot's ground reaction (file axes)
    const bool left = sp.joint[std::strlen(sp.joint) - 1] == 'l';
    // About the reference's centre c': M' = M + (c - c') x F for our load
    // (F, M) at our centre c, on the flexion axis (anatomical_axes.h: -left
    // for hips and ankles, +left for knees), taken as the hips' left-right
    // direction of the frame.
    const double flex_sign = std::strncmp(sp.joint, "knee", 4) == 0 ? 1.0 : -1.0;
    std::vector<double> about_ref;
    Vec3 offset_sum = Vec3::Zero();
    size_t offset_n = 0;
    size_t k = 0;
    for (size_t row = 0; row < tt.size(); ++row) {
      const double tr = tt[row];
      if (tr < t0 - 1e-6 || tr > t1 + 1e-6) continue;
      while (k + 2 < fr.size() && res[fr[k + 1]].time_s < tr) ++k;
      const size_t a = fr[k], b = fr[std::min(k + 1, fr.size() - 1)];
      const double ta = res[a].time_s, tb = res[b].time_s;
      const double u = tb > ta ? std::clamp((tr - ta) / (tb - ta), 0.0, 1.0) : 0.0;
      const double ya = all_anat[a * 3 * n + 3 * joint], yb = all_anat[b * 3 * n + 3 * joint];
      ours.push_back(ya + u * (yb - ya));
      theirs.push_back(sp.sign * t.data[static_cast<size_t>(c)][row]);
      const double* fa = left ? res[a].left_foot.force_n : res[a].right_foot.force_n;
      const double* fb = left ? res[b].left_foot.force_n : res[b].right_foot.force_n;
      force.emplace_back(fa[0] + u * (fb[0] - fa[0]), fa[1] + u * (fb[1] - fa[1]), fa[2] + u * (fb[2] - fa[2]));
      if (centres) {
        auto lerp3 = [&](const double* va, const double* vb, int jj) {
          return Vec3(va[3 * jj] + u * (vb[3 * jj] - va[3 * jj]), va[3 * jj + 1] + u * (vb[3 * jj + 1] - va[3 * jj + 1]),
                      va[3 * jj + 2] + u * (vb[3 * jj + 2] - va[3 * jj + 2]));
        };
        Vec3 ref;
        double value = std::nan("");
        if (hip_l >= 0 && hip_r >= 0 && res[a].joint_force_n && centres->at(sp.joint, tr, &ref)) {
          const Vec3 c = lerp3(res[a].joint_position_m, res[b].joint_position_m, joint);
          const Vec3 f = lerp3(res[a].joint_force_n, res[b].joint_force_n, joint);
          const Vec3 lr = lerp3(res[a].joint_position_m, res[b].joint_position_m, hip_l) -
                          lerp3(res[a].joint_position_m, res[b].joint_position_m, hip_r);
          if (lr.norm() > 0) {
            value = ours.back() + (c - ref).cross(f).dot(flex_sign * lr.normalized());
            offset_sum += ref - c;
            ++offset_n;
          }
        }
        about_ref.push_back(value);
      }
      w0 = std::min(w0, tr);
      w1 = std::max(w1, tr);
    }
    const Fit fit = compare(ours, theirs);
    if (fit.n < 3) continue;
    auto peaks = [](const std::vector<double>& v) {
      return json{{"max", *std::max_element(v.begin(), v.end())}, {"min", *std::min_element(v.begin(), v.end())}};
    };
    joints[sp.joint] = {{"opensim_column", sp.column},
                        {"opensim_sign", sp.sign},
                        {"r", fit.r},
                        {"rmse_nm", fit.rmse},
                        {"rmse_nm_per_kg", mass_kg > 0 ? fit.rmse / mass_kg : std::nan("")},
                        {"peak_ours_nm", peaks(ours)},
                        {"peak_theirs_nm", peaks(theirs)},
                        {"samples", fit.n},
                        {"stance_lever_fit", lever_fit(ours, theirs, force, axis)}};
    if (centres && centres->has(sp.joint)) {
      const Fit fr = compare(about_ref, theirs);
      const Vec3 mean_offset = offset_n ? Vec3(offset_sum / static_cast<double>(offset_n)) : Vec3::Zero();
      joints[sp.joint]["about_reference_centre"] =
          fr.n < 3 ? json{{"samples", fr.n}, {"about", "fewer than 3 samples with the reference's centre"}}
                   : json{{"about", "our load moved to the reference's joint centre (M + (c - c') x F, on the "
                                    "flexion axis taken as the hips' left-right direction): the dynamics compared "
                                    "with the joint centres made the same"},
                          {"centres", centres->path},
                          {"r", fr.r},
                          {"rmse_nm", fr.rmse},
                          {"rmse_nm_per_kg", mass_kg > 0 ? fr.rmse / mass_kg : std::nan("")},
                          {"samples", fr.n},
                          {"mean_offset_m", {mean_offset.x(), mean_offset.y(), mean_offset.z()}}};
    }
  }
  if (joints.is_null())
    throw InputError(path, 0,
                     "no hip_flexion_*, knee_angle_* or ankle_angle_*_moment column overlaps the analysed frames");
  return {{"reference", path},
          {"component", "flexion on the anatomical axes (docs/dynamics.md); OpenSim knee_angle negated"},
          {"ours_sampling", "linear interpolation of our frames at the reference's times"},
          {"window_s", {w0, w1}},
          {"mass_kg", mass_kg},
          {"joints", joints},
          {"root_residual_in_window", residual_stats(res, w0, w1)}};
}

// ------------------------------------------------------------ mass fit
// Body mass from the plates without a body model (so that it works where no
// model can be built): over single-support frames on a plate,
//   F_up = M (g + a_up),  M = Σ F_up (g + a_up) / Σ (g + a_up)²,
// with a = the acceleration of the pelvis (root joint centre: the mid-hip
// point for marker input) as a proxy for the centre of mass's. Forces and
// positions are low-passed with the same zero-phase filter (the kinematics'
// cut-off) so that both sides of the equation carry the same bandwidth.
// A frame is single support on foot A when A's raw plate force exceeds the
// threshold, A's ankle, heel and toe all lie on the plate that carries it
// (within kOnPlateToleranceM: walking2's first stance has its heel marker
// 16 cm off plate 2's edge), the other foot's force is below the threshold
// and the other foot is in swing:
// its heel faster than 0.73 m/s and its toe faster than 0.39 m/s (the
// paper's §6.1 thresholds) relative to the slowest point of foot A (the
// ground, or a treadmill belt). The single-support runs are then shortened
// by kMassFitMarginS at each end, where the filter mixes in the other foot's
// (possibly unmeasured) force, and frames within that margin of the clip's
// ends are left out (filter edges).
constexpr double kMassFitMarginS = 0.1;

struct MassFitInput {
  std::vector<double> times;                   // clip frames
  double rate_hz = 0;
  std::vector<Vec3> pelvis;                     // SI, file axes
  std::vector<Vec3> foot_points[2][3];          // ankle, heel, toe per foot
  std::string point_names[2][3];
};

std::vector<Vec3> smooth_track(const std::vector<Vec3>& x, double rate, double fc) {
  std::vector<Vec3> y = x;
  std::vector<double> c(x.size());
  for (int d = 0; d < 3; ++d) {
    for (size_t i = 0; i < x.size(); ++i) c[i] = x[i][d];
    lowpass(&c, rate, fc);
    for (size_t i = 0; i < x.size(); ++i) y[i][d] = c[i];
  }
  return y;
}

std::vector<Vec3> differentiate(const std::vector<Vec3>& x, const std::vector<double>& t) {
  std::vector<Vec3> v(x.size(), Vec3::Zero());
  for (size_t i = 0; i < x.size(); ++i) {
    const size_t a = i > 0 ? i - 1 : i, b = i + 1 < x.size() ? i + 1 : i;
    if (b > a) v[i] = (x[b] - x[a]) / (t[b] - t[a]);
  }
  return v;
}

MassFitInput mass_fit_input(const plumb_io::Motion& m) {
  MassFitInput in;
  const plumb_io::Skeleton& k = m.skeleton;
  std::vector<std::string> names = k.names;
  for (const plumb_io::EndSite& e : k.end_sites) names.push_back(e.name);
  auto find = [&](const std::string& s) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == s) return static_cast<int>(i);
    return -1;
  };
  int idx[2][3];
  for (int foot = 0; foot < 2; ++foot) {
    const std::string sx = foot == 0 ? "_l" : "_r";
    // ankle; heel (else the ankle); toe (the toes joint, else the toe tip, else the ankle)
    const std::vector<std::vector<std::string>> choices = {
        {"ankle"}, {"heel", "ankle"}, {"toes", "toe_tip", "ankle"}};
    for (int p = 0; p < 3; ++p) {
      idx[foot][p] = -1;
      for (const std::string& c : choices[static_cast<size_t>(p)]) {
        in.point_names[foot][p] = c + sx;
        idx[foot][p] = find(c + sx);
        if (idx[foot][p] >= 0) break;
      }
    }
    for (int p = 0; p < 3; ++p)
      if (idx[foot][p] < 0)
        throw InputError(m.source, 0,
                         "--fit-mass needs the canonical joint names of marker input (ankle_l/r, heel or toes); "
                         "this file has no '" + in.point_names[foot][p] + "'");
  }
  const double mpu = m.conventions.metres_per_unit;
  const size_t frames = m.clip.frame_count();
  in.times = m.clip.times_s;
  in.rate_hz = frames > 1 ? (frames - 1) / (in.times.back() - in.times.front()) : 0;
  in.pelvis.resize(frames);
  for (auto& foot : in.foot_points)
    for (auto& p : foot) p.resize(frames);
  for (size_t f = 0; f < frames; ++f) {
    const std::vector<Vec3> pos = plumb_io::motion_positions(m, f);
    in.pelvis[f] = mpu * pos[0];
    for (int foot = 0; foot < 2; ++foot)
      for (int p = 0; p < 3; ++p) in.foot_points[foot][p][f] = mpu * pos[static_cast<size_t>(idx[foot][p])];
  }
  return in;
}

// Which frames are single support on which foot (-1 = not used), after the margins.
// Whether the horizontal projection of x lies on the plate's surface (its
// corner quadrilateral) or less than tol_m outside it; true when the plate's
// geometry is unknown (tables: one "plate" per foot, e.g. a treadmill).
bool on_plate(const plumb_io::ForcePlate& p, const Vec3& x, int up, double tol_m) {
  if (!p.geometry_valid) return true;
  const int a = (up + 1) % 3, b = (up + 2) % 3;
  auto cross = [&](const Vec3& o, const Vec3& u, const Vec3& v) {
    return (u[a] - o[a]) * (v[b] - o[b]) - (u[b] - o[b]) * (v[a] - o[a]);
  };
  const auto& c = p.corners_m;
  const double orient = cross(c[0], c[1], c[2]) >= 0 ? 1.0 : -1.0;
  for (size_t i = 0; i < 4; ++i) {
    const Vec3& c0 = c[i];
    const Vec3& c1 = c[(i + 1) % 4];
    const double len = std::hypot(c1[a] - c0[a], c1[b] - c0[b]);
    if (len <= 0) return false;
    if (orient * cross(c0, c1, x) / len < -tol_m) return false;  // signed distance inside the edge
  }
  return true;
}
// Foot markers sit on the skin or shoe, the heel's on the back of the heel,
// a few centimetres behind and above the sole's contact area: a point up to
// this far outside the plate still counts as on it.
constexpr double kOnPlateToleranceM = 0.03;

std::vector<int> single_support_frames(const MassFitInput& in, const FootForces& ff,
                                       const plumb_io::ForcePlateData& plates) {
  const size_t frames = in.times.size();
  std::vector<Vec3> vel[2][3];
  for (int foot = 0; foot < 2; ++foot)
    for (int p = 0; p < 3; ++p)
      vel[foot][p] = differentiate(in.foot_points[foot][p], in.times);  // raw, as the contact detector
  std::vector<int> ss(frames, -1);
  size_t k = 0;
  for (size_t f = 0; f < frames; ++f) {
    const double t = in.times[f];
    if (ff.times.empty() || t < ff.times.front() || t > ff.times.back()) continue;
    while (k + 1 < ff.times.size() && ff.times[k + 1] <= t) ++k;
    const size_t s = k + 1 < ff.times.size() && ff.times[k + 1] - t < t - ff.times[k] ? k + 1 : k;
    for (int a = 0; a < 2; ++a) {
      const int b = 1 - a;
      if (!(ff.vertical[a][s] > kPlateThresholdN) || ff.vertical[b][s] > kPlateThresholdN) continue;
      // The whole stance foot on one plate (else part of its load is not measured).
      const int pa = ff.plate_of[a][s];
      if (pa < 0) continue;
      bool whole = true;
      for (int p = 0; p < 3; ++p)
        whole = whole && on_plate(plates.plates[static_cast<size_t>(pa)], in.foot_points[a][p][f], ff.up,
                                  kOnPlateToleranceM);
      if (!whole) continue;
      Vec3 ground = vel[a][0][f];
      for (int p = 1; p < 3; ++p)
        if (vel[a][p][f].norm() < ground.norm()) ground = vel[a][p][f];
      const double heel = (vel[b][1][f] - ground).norm(), toe = (vel[b][2][f] - ground).norm();
      if (heel > 0.73 && toe > 0.39) ss[f] = a;
    }
  }
  // Erode every run by the margin; drop the clip's edges.
  const long margin = std::lround(kMassFitMarginS * in.rate_hz);
  std::vector<int> out(frames, -1);
  for (size_t f = 0; f < frames; ++f) {
    if (ss[f] < 0) continue;
    const long lo = static_cast<long>(f) - margin, hi = static_cast<long>(f) + margin;
    if (lo < 0 || hi >= static_cast<long>(frames)) continue;
    bool keep = true;
    for (long g = lo; g <= hi && keep; ++g) keep = ss[static_cast<size_t>(g)] == ss[f];
    if (keep) out[f] = ss[f];
  }
  return out;
}

// The fit itself, given the acceleration at every frame (file axes).
json fit_mass(const std::vector<int>& ss, const std::vector<double>& times, const std::vector<Vec3>& acc,
              const std::vector<Vec3> force_at_frames[2], int up) {
  double num = 0, den = 0;
  size_t n = 0;
  for (size_t f = 0; f < ss.size(); ++f) {
    if (ss[f] < 0) continue;
    const double ga = kGravity + acc[f][up], F = force_at_frames[ss[f]][f][up];
    num += F * ga;
    den += ga * ga;
    ++n;
  }
  const double nan = std::nan("");
  const double M = den > 0 ? num / den : nan;
  double r2 = 0;
  json windows = json::array();
  for (size_t f = 0; f < ss.size();) {
    if (ss[f] < 0) {
      ++f;
      continue;
    }
    size_t e = f;
    double wn = 0, wd = 0;
    while (e < ss.size() && ss[e] == ss[f]) {
      const double ga = kGravity + acc[e][up], F = force_at_frames[ss[f]][e][up];
      wn += F * ga;
      wd += ga * ga;
      r2 += (F - M * ga) * (F - M * ga);
      ++e;
    }
    windows.push_back({{"foot", foot_label(ss[f])}, {"start_s", times[f]}, {"end_s", times[e - 1]},
                       {"frames", e - f}, {"mass_kg", wn / wd}});
    f = e;
  }
  return {{"mass_kg", M},
          {"frames", n},
          {"residual_rms_n", n ? std::sqrt(r2 / n) : nan},
          {"windows", windows}};
}

// Per-foot plate force low-passed at fc (plate rate) and sampled at the frames.
void forces_at_frames(const FootForces& ff, const std::vector<double>& times, double rate, double fc,
                      std::vector<Vec3> out[2]) {
  for (int foot = 0; foot < 2; ++foot) {
    out[foot].assign(times.size(), Vec3::Zero());
    std::vector<double> ch[3];
    for (int d = 0; d < 3; ++d) {
      ch[d].resize(ff.times.size());
      for (size_t s = 0; s < ff.times.size(); ++s) ch[d][s] = ff.force[foot][3 * s + d];
      lowpass(&ch[d], rate, fc);
    }
    size_t k = 0;
    for (size_t f = 0; f < times.size(); ++f) {
      const double t = times[f];
      if (ff.times.size() < 2 || t < ff.times.front() || t > ff.times.back()) continue;
      while (k + 2 < ff.times.size() && ff.times[k + 1] < t) ++k;
      const double u = (t - ff.times[k]) / (ff.times[k + 1] - ff.times[k]);
      for (int d = 0; d < 3; ++d) out[foot][f][d] = ch[d][k] + u * (ch[d][k + 1] - ch[d][k]);
    }
  }
}

}  // namespace

int run_validate(const ValidateArgs& a, const plumb::Library& lib, ClipOutcome* outcome) {
  if (a.out_dir.empty()) throw InputError("--out", 0, "an output directory is required");
  if (a.lag < 0 || a.lag > 16)
    throw InputError("--lag", 0, std::to_string(a.lag) + " frames: the real-time latency is 0 (causal) to 16 frames");
  if (a.lag != 0 && !a.realtime) throw InputError("--lag", 0, "only with --realtime");
  if (a.realtime && !a.force_plates.empty())
    throw InputError("--realtime", 0,
                     "the real-time pipeline estimates the reactions; use --compare-plates, not --force-plates");
  if (!a.force_plates.empty() && !a.compare_plates.empty())
    throw InputError("--force-plates", 0, "give --force-plates or --compare-plates, not both");
  if (!a.report.empty()) check_report_path(a.report, a.out_dir);
  const plumb_io::Motion motion = load_motion(a.input, a.input_options);
  const std::string plate_path = a.force_plates.empty() ? a.compare_plates : a.force_plates;
  plumb_io::ForcePlateData plates;
  if (!plate_path.empty()) {
    double mpu = 1;
    plates = read_plates(plate_path, &mpu);
  }
  const double cutoff = a.cutoff_hz > 0 ? a.cutoff_hz : 6.0;  // the plugin's default

  // The reference's joint centres, read before the analysis (a bad file
  // fails at once).
  if (!a.reference_centres.empty() && a.compare_moments.empty())
    throw InputError("--reference-centres", 0, "needs --compare-moments (the moments to compare about those centres)");
  const ReferenceCentres centres =
      a.reference_centres.empty() ? ReferenceCentres{} : read_reference_centres(a.reference_centres);

  // Body mass from the plates, before any body model is built (so that it is
  // reported even when the model cannot be: walking2 has no arms).
  json mass_fit;
  SubjectArgs subject_args = a.subject;
  std::vector<int> single_support;
  std::vector<Vec3> fit_forces[2];
  if (a.fit_mass) {
    if (plate_path.empty()) throw InputError("--fit-mass", 0, "needs force plates (--force-plates or --compare-plates)");
    const MassFitInput in = mass_fit_input(motion);
    std::vector<double> al(3 * in.times.size()), ar(3 * in.times.size());
    for (size_t f = 0; f < in.times.size(); ++f)
      for (int d = 0; d < 3; ++d) {
        al[3 * f + d] = in.foot_points[0][0][f][d];
        ar[3 * f + d] = in.foot_points[1][0][f][d];
      }
    const FootForces ff = plates_to_feet(plates, in.times, al, ar, plate_path);
    single_support = single_support_frames(in, ff, plates);
    forces_at_frames(ff, in.times, plates.rate_hz, cutoff, fit_forces);
    const std::vector<Vec3> acc =
        differentiate(differentiate(smooth_track(in.pelvis, in.rate_hz, cutoff), in.times), in.times);
    mass_fit = fit_mass(single_support, in.times, acc, fit_forces, ff.up);
    if (mass_fit["frames"].get<size_t>() == 0)
      throw InputError(plate_path, 0,
                       "--fit-mass: no frame of single support on a plate (one foot wholly on a plate and loaded "
                       "above 20 N, the other in swing, " + num(kMassFitMarginS) + " s from either end of the support)");
    mass_fit["equation"] = "F_up = M (g + a_up), least squares over single-support frames on a plate";
    mass_fit["acceleration"] = "pelvis (root joint centre) as the centre of mass's proxy, butterworth-2 zero-phase " +
                               num(cutoff) + " Hz, central differences";
    mass_fit["single_support"] =
        "one foot's plate force > 20 N with its ankle, heel and toe on that plate (" + num(kOnPlateToleranceM) +
        " m tolerance), the other's < 20 N and in swing (heel > 0.73 m/s, toe > 0.39 m/s "
        "relative to the stance foot's slowest point: " + in.point_names[0][1] + "/" + in.point_names[0][2] + ", " +
        in.point_names[1][1] + "/" + in.point_names[1][2] + "), runs shortened by " + num(kMassFitMarginS) +
        " s at each end";
    mass_fit["forces"] = "plates low-passed with the same filter, sampled at the frames";
    mass_fit["used_as_subject_mass"] = !(subject_args.mass_kg > 0);
    if (!(subject_args.mass_kg > 0)) subject_args.mass_kg = mass_fit["mass_kg"].get<double>();
    make_dir(a.out_dir);
    std::ofstream(a.out_dir + "/mass_fit.json") << mass_fit.dump(2) << "\n";
    if (!a.quiet) std::printf("%s: body mass fitted to the plates: %.1f kg over %zu single-support frames\n",
                motion.source.c_str(), mass_fit["mass_kg"].get<double>(), mass_fit["frames"].get<size_t>());
  }

  const plumb_io::SubjectOptions subject = subject_options(subject_args, lib);
  const plumb_io::ModelDescription desc(motion, subject);
  const plumb::Model model(lib, desc.info());
  const plumb_core_v1& core = lib.core();
  const plumb_model_info minfo = model.info();
  const size_t n = minfo.joint_count;
  const plumb_io::Clip& clip = motion.clip;
  const size_t frames = clip.frame_count();

  // The clip for the ABI.
  std::vector<double> roots(3 * frames), rots(4 * frames * n), trans;
  std::vector<uint8_t> excluded(frames, 0);
  for (size_t f = 0; f < frames; ++f) {
    for (int d = 0; d < 3; ++d) roots[3 * f + d] = clip.root_translation[f][d];
    const plumb_io::Quat* q = clip.frame_rotations(f);
    for (size_t j = 0; j < n; ++j) {
      double* o = &rots[4 * (f * n + j)];
      o[0] = q[j].w(); o[1] = q[j].x(); o[2] = q[j].y(); o[3] = q[j].z();
    }
  }
  if (!clip.translations.empty()) {
    trans.resize(3 * frames * n);
    for (size_t i = 0; i < frames * n; ++i)
      for (int d = 0; d < 3; ++d) trans[3 * i + d] = clip.translations[i][d];
  }
  for (size_t f : clip.excluded_frames) excluded[f] = 1;
  plumb_clip_desc cd{};
  cd.struct_size = sizeof cd;
  cd.frame_count = static_cast<uint32_t>(frames);
  cd.times_s = clip.times_s.data();
  cd.root_translations = roots.data();
  cd.rotations = rots.data();
  cd.translations = trans.empty() ? nullptr : trans.data();
  cd.excluded = excluded.data();
  // A looping clip (--loop, or detected by the glTF/Assimp readers): the
  // included frames are one period (a duplicate last pose is excluded by
  // the reader); the plugin wraps filters, derivatives and stance phases.
  if (clip.loop) cd.flags |= PLUMB_CLIP_LOOP;

  plumb_analysis_info ai{};
  ai.struct_size = sizeof ai;
  ai.cutoff_hz = a.cutoff_hz;
  if (a.realtime) {
    // As a host would step a validator with this lag (the ground: the
    // offline estimate from the clip, see docs/validation.md).
    ai.flags |= PLUMB_ANALYSIS_REALTIME;
    ai.lag_frames = static_cast<uint32_t>(a.lag);
  }
  ai.contact_method = a.contact_method == "velocity" ? PLUMB_CONTACT_VELOCITY
                      : a.contact_method == "amplitude" ? PLUMB_CONTACT_AMPLITUDE
                      : a.contact_method == "config" ? PLUMB_CONTACT_CONFIGURATION
                                                     : PLUMB_CONTACT_AUTO;
  if (a.treadmill == "off") {
    ai.treadmill = PLUMB_TREADMILL_OFF;
  } else if (a.treadmill != "auto") {
    double v[3];
    char tail = 0;
    if (std::sscanf(a.treadmill.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &tail) != 3)
      throw InputError("--treadmill", 0, "'" + a.treadmill + "' is not auto, off or VX,VY,VZ (m/s, file axes)");
    ai.treadmill = PLUMB_TREADMILL_GIVEN;
    for (int d = 0; d < 3; ++d) ai.belt_velocity_mps[d] = v[d];
  }

  plumb_ground declared{};
  if (std::isfinite(a.ground)) {
    declared.struct_size = sizeof declared;
    declared.kind = PLUMB_GROUND_PLANE;
    const int up = static_cast<int>(motion.conventions.up_axis);
    declared.point[up] = a.ground;
    declared.normal[up] = 1;
    ai.ground = &declared;
  }
  auto run = [&](const plumb_analysis_info& info) {
    plumb_analysis* an = nullptr;
    plumb_message msg{};
    const plumb_status s = core.analysis_create(model.get(), &info, &cd, &an, &msg);
    if (s != PLUMB_OK) throw InputError(a.input, 0, msg.text);
    return an;
  };
  plumb_analysis* an = run(ai);
  // Destroyed on every path out, errors included (plumb batch goes on with the next clip).
  struct AnalysisGuard {
    const plumb_core_v1& core;
    plumb_analysis*& an;
    ~AnalysisGuard() {
      if (an) core.analysis_destroy(an);
    }
  } guard{core, an};

  // Per-frame results.
  std::vector<double> pos(3 * n), fj(3 * n), mj(3 * n), anat(3 * n);
  std::vector<plumb_contact_reaction> contacts(16);
  std::vector<plumb_frame_result> res(frames);
  std::vector<double> all_force(frames * 3 * n), all_moment(frames * 3 * n), all_anat(frames * 3 * n),
      all_pos(frames * 3 * n);
  std::vector<std::vector<plumb_contact_reaction>> all_contacts(frames);
  for (size_t f = 0; f < frames; ++f) {
    plumb_frame_result& r = res[f];
    r = plumb_frame_result{};
    r.struct_size = sizeof r;
    r.joint_capacity = static_cast<uint32_t>(n);
    r.joint_position_m = &all_pos[f * 3 * n];
    r.joint_force_n = &all_force[f * 3 * n];
    r.joint_moment_nm = &all_moment[f * 3 * n];
    r.joint_moment_anatomical_nm = &all_anat[f * 3 * n];
    r.contacts = contacts.data();
    r.contact_capacity = static_cast<uint32_t>(contacts.size());
    if (core.analysis_get_frame(an, static_cast<uint32_t>(f), &r) != PLUMB_OK)
      throw InputError(a.input, 0, "internal error reading frame " + std::to_string(f));
    all_contacts[f].assign(contacts.begin(), contacts.begin() + r.contact_count);
    r.contacts = nullptr;
  }

  // Measured-force mode: plates assigned to feet, then the analysis again.
  json comparison;
  std::vector<double> plate_at_frames[2];  // --report: the plates per foot at the frames, [frames*3]
  if (!plate_path.empty()) {
    const std::string& path = plate_path;
    const int ankle_l = model.find_role(PLUMB_ROLE_ANKLE_L), ankle_r = model.find_role(PLUMB_ROLE_ANKLE_R);
    std::vector<double> al(3 * frames), ar(3 * frames);
    for (size_t f = 0; f < frames; ++f)
      for (int d = 0; d < 3; ++d) {
        al[3 * f + d] = all_pos[f * 3 * n + 3 * ankle_l + d];
        ar[3 * f + d] = all_pos[f * 3 * n + 3 * ankle_r + d];
      }
    const FootForces ff = plates_to_feet(plates, clip.times_s, al, ar, path);
    if (!a.force_plates.empty()) {
      plumb_measured_forces mf{};
      mf.struct_size = sizeof mf;
      mf.sample_count = static_cast<uint32_t>(ff.times.size());
      mf.times_s = ff.times.data();
      mf.left_force_n = ff.force[0].data();
      mf.left_cop_m = ff.cop[0].data();
      mf.left_free_moment_nm = ff.tz[0].data();
      mf.right_force_n = ff.force[1].data();
      mf.right_cop_m = ff.cop[1].data();
      mf.right_free_moment_nm = ff.tz[1].data();
      plumb_analysis_info mi = ai;
      mi.flags |= PLUMB_ANALYSIS_USE_MEASURED;
      mi.measured = &mf;
      core.analysis_destroy(an);
      an = nullptr;
      an = run(mi);
      for (size_t f = 0; f < frames; ++f) {
        res[f].contacts = contacts.data();
        core.analysis_get_frame(an, static_cast<uint32_t>(f), &res[f]);
        all_contacts[f].assign(contacts.begin(), contacts.begin() + res[f].contact_count);
        res[f].contacts = nullptr;
      }
    } else {
      // Plates low-passed at 15 Hz (zero phase), sampled at the frame times.
      const double rate = plates.rate_hz > 0 ? plates.rate_hz : 1.0;
      const char* comp[3] = {"x", "y", "z"};
      // Whole trial, and the plate stances only (frames where the foot's raw
      // plate force exceeds kPlateThresholdN: with C3D plates a foot is often
      // off the plates, where the plate reads 0 while the foot is loaded).
      json feet, stances;
      for (int foot = 0; foot < 2; ++foot) {
        json fj2, sj;
        plate_at_frames[foot].assign(3 * frames, std::nan(""));
        for (int d = 0; d < 3; ++d) {
          std::vector<double> ch(ff.times.size());
          for (size_t s = 0; s < ch.size(); ++s) ch[s] = ff.force[foot][3 * s + d];
          lowpass(&ch, rate, 15.0);
          std::vector<double> est, ref, est_on, ref_on;
          for (size_t f = 0; f < frames; ++f) {
            const double t = clip.times_s[f];
            if (t < ff.times.front() || t > ff.times.back()) continue;
            const size_t k = std::min<size_t>(
                static_cast<size_t>(std::lower_bound(ff.times.begin(), ff.times.end(), t) - ff.times.begin()),
                ch.size() - 1);
            plate_at_frames[foot][3 * f + d] = ch[k];
            if (!(res[f].valid & PLUMB_VALID_GROUND_REACTION)) continue;
            const plumb_foot_reaction& fr = foot == 0 ? res[f].left_foot : res[f].right_foot;
            est.push_back(fr.force_n[d]);
            ref.push_back(ch[k]);
            if (ff.vertical[foot][k] > kPlateThresholdN) {
              est_on.push_back(fr.force_n[d]);
              ref_on.push_back(ch[k]);
            }
          }
          auto fit_json = [](const Fit& fit) {
            return json{{"r", fit.r}, {"rmse_n", fit.rmse},
                        {"rmse_percent_of_range", fit.range > 0 ? 100.0 * fit.rmse / fit.range : std::nan("")},
                        {"samples", fit.n}};
          };
          fj2[comp[d]] = fit_json(compare(est, ref));
          if (est_on.size() >= 3) sj[comp[d]] = fit_json(compare(est_on, ref_on));
        }
        feet[foot_label(foot)] = fj2;
        if (!sj.is_null()) stances[foot_label(foot)] = sj;
      }
      comparison["forces"] = feet;
      if (!stances.is_null()) {
        stances["frames"] = "the foot's raw plate force above " + num(kPlateThresholdN) + " N";
        comparison["forces_in_plate_stances"] = stances;
      }
      comparison["plates"] = path;
      comparison["plate_filter"] = "butterworth-2 zero-phase 15 Hz";
      comparison["frame"] = "the input file's axes, SI";

      // Gait events: the plates' (threshold crossings of each foot's raw
      // vertical force) against ours, inside the analysed range.
      plumb_analysis_summary es{};
      es.struct_size = sizeof es;
      core.analysis_get_summary(an, &es);
      std::vector<GaitEvent> ours;
      for (uint32_t i = 0; i < es.event_count; ++i) {
        plumb_gait_event e{};
        e.struct_size = sizeof e;
        core.analysis_get_event(an, i, &e);
        ours.push_back({e.foot == PLUMB_SIDE_LEFT ? 0 : 1, e.kind == PLUMB_EVENT_HEEL_STRIKE, e.time_s});
      }
      double t0 = 1e300, t1 = -1e300;
      for (const plumb_frame_result& r : res)
        if (r.valid & PLUMB_VALID_CONTACT) t0 = std::min(t0, r.time_s), t1 = std::max(t1, r.time_s);
      constexpr double kEventWindowS = 0.25;  // well under the 0.4 s between a foot's toe off and heel strike
      json ev = compare_events(plate_events(ff), ours, clip.rate_hz, t0, t1, kEventWindowS);
      ev["threshold_n"] = kPlateThresholdN;
      ev["match_window_s"] = kEventWindowS;
      ev["error"] = "ours minus plate; frames at " + num(clip.rate_hz) + " Hz";
      ev["plate_events"] = "raw per-foot vertical force crossing the threshold, interpolated between samples";
      comparison["events"] = ev;
    }
  }

  // Named joints (the anatomical ones), for the tables and the comparisons.
  std::vector<std::pair<uint32_t, std::string>> named;
  for (uint32_t j = 0; j < n; ++j) {
    const plumb_joint_info ji = model.joint(j);
    if (ji.role > PLUMB_ROLE_PELVIS && ji.role != PLUMB_ROLE_CLAVICLE_L && ji.role != PLUMB_ROLE_CLAVICLE_R)
      named.emplace_back(j, core.role_name(ji.role));
  }
  if (!a.compare_moments.empty())
    comparison["moments"] = compare_moments(a.compare_moments, res, all_anat, n, named, minfo.mass_kg,
                                            a.reference_centres.empty() ? nullptr : &centres);
  if (a.fit_mass) {
    // The same fit with the body model's centre of mass, where it has one.
    std::vector<Vec3> acc(frames, Vec3::Zero());
    std::vector<int> ss = single_support;
    for (size_t f = 0; f < frames && f < ss.size(); ++f) {
      if (res[f].valid & PLUMB_VALID_COM_ACCELERATION)
        acc[f] = Vec3(res[f].com_acceleration_mps2[0], res[f].com_acceleration_mps2[1], res[f].com_acceleration_mps2[2]);
      else
        ss[f] = -1;
    }
    json mc = fit_mass(ss, clip.times_s, acc, fit_forces, plates.up_axis);
    mc.erase("windows");
    mass_fit["model_com"] = mc;
    std::ofstream(a.out_dir + "/mass_fit.json") << mass_fit.dump(2) << "\n";
  }

  make_dir(a.out_dir);
  const std::string dir = a.out_dir + "/";
  // grf.csv
  {
    std::ofstream o(dir + "grf.csv");
    o << "time,left_contact,left_fx,left_fy,left_fz,left_cop_x,left_cop_y,left_cop_z,left_free_moment,"
         "right_contact,right_fx,right_fy,right_fz,right_cop_x,right_cop_y,right_cop_z,right_free_moment\n";
    for (size_t f = 0; f < frames; ++f) {
      const plumb_frame_result& r = res[f];
      o << num(r.time_s);
      for (const plumb_foot_reaction* fr : {&r.left_foot, &r.right_foot}) {
        const bool on = (r.valid & PLUMB_VALID_CONTACT) && fr->in_contact;
        o << "," << (on ? 1 : 0);
        for (int d = 0; d < 3; ++d) o << "," << num(on ? fr->force_n[d] : 0.0);
        for (int d = 0; d < 3; ++d) o << "," << num(on ? fr->cop_m[d] : std::nan(""));
        o << "," << num(on ? fr->free_moment_nm : 0.0);
      }
      o << "\n";
    }
  }
  // events.csv
  plumb_analysis_summary sum{};
  sum.struct_size = sizeof sum;
  core.analysis_get_summary(an, &sum);
  // What the analysis noted (a criterion not assessable, the ground judged against).
  std::vector<std::string> notes;
  if (core.struct_size >= offsetof(plumb_core_v1, analysis_get_note) + sizeof core.analysis_get_note)
    for (uint32_t i = 0; i < sum.note_count; ++i) {
      const char* text = nullptr;
      if (core.analysis_get_note(an, i, &text) == PLUMB_OK && text) notes.emplace_back(text);
    }
  {
    std::ofstream o(dir + "events.csv");
    o << "foot,event,time,frame\n";
    for (uint32_t i = 0; i < sum.event_count; ++i) {
      plumb_gait_event e{};
      e.struct_size = sizeof e;
      core.analysis_get_event(an, i, &e);
      o << (e.foot == PLUMB_SIDE_LEFT ? "left" : "right") << ","
        << (e.kind == PLUMB_EVENT_HEEL_STRIKE ? "heel_strike" : "toe_off") << "," << num(e.time_s) << ","
        << e.frame << "\n";
    }
  }
  // loads.csv, joint_moments.csv, root_residual.csv, contacts.csv
  {
    std::ofstream lo(dir + "loads.csv"), jm(dir + "joint_moments.csv"), rr(dir + "root_residual.csv"),
        co(dir + "contacts.csv");
    lo << "time,joint,fx,fy,fz,mx,my,mz\n";
    jm << "time,joint,flexion,adduction,rotation\n";
    rr << "time,fx,fy,fz,mx,my,mz\n";
    co << "time,contact,fx,fy,fz,px,py,pz\n";
    for (size_t f = 0; f < frames; ++f) {
      const plumb_frame_result& r = res[f];
      if (!(r.valid & PLUMB_VALID_JOINT_LOADS)) continue;
      const std::string t = num(r.time_s);
      for (const auto& [j, name] : named) {
        const double* F = &all_force[f * 3 * n + 3 * j];
        const double* M = &all_moment[f * 3 * n + 3 * j];
        const double* A = &all_anat[f * 3 * n + 3 * j];
        lo << t << "," << name << "," << num(F[0]) << "," << num(F[1]) << "," << num(F[2]) << "," << num(M[0])
           << "," << num(M[1]) << "," << num(M[2]) << "\n";
        jm << t << "," << name << "," << num(A[0]) << "," << num(A[1]) << "," << num(A[2]) << "\n";
      }
      rr << t;
      for (int d = 0; d < 3; ++d) rr << "," << num(r.root_residual_force_n[d]);
      for (int d = 0; d < 3; ++d) rr << "," << num(r.root_residual_moment_nm[d]);
      rr << "\n";
      for (const plumb_contact_reaction& c : all_contacts[f]) {
        const char* nm = core.role_name(c.body_point);
        co << t << "," << (nm ? nm : "none") << "," << num(c.force_n[0]) << "," << num(c.force_n[1]) << ","
           << num(c.force_n[2]) << "," << num(c.point_m[0]) << "," << num(c.point_m[1]) << ","
           << num(c.point_m[2]) << "\n";
      }
    }
  }
  if (a.sto) write_opensim_outputs(dir, res, all_anat, n, named, motion.conventions.up_axis);
  // summary.json (and score.csv)
  double clip_score = std::nan("");
  json summary_json;
  {
    auto axis = [](plumb_axis x) { return x == PLUMB_AXIS_X ? "x" : x == PLUMB_AXIS_Y ? "y" : "z"; };
    json s;
    s["input"] = motion.source;
    s["rate_hz"] = clip.rate_hz;
    s["frames"] = frames;
    s["units"] = motion.conventions.units;
    s["up"] = axis(motion.conventions.up_axis);
    s["frame"] = "SI units, the input file's own axes";
    s["subject"] = {{"mass_kg", minfo.mass_kg},
                    {"height_m", minfo.height_m},
                    {"sex", minfo.sex == PLUMB_SEX_MALE ? "male" : minfo.sex == PLUMB_SEX_FEMALE ? "female" : "unspecified"},
                    {"mass_source", minfo.mass_source == PLUMB_SOURCE_GIVEN ? "given" : "estimated"},
                    {"height_source", minfo.height_source == PLUMB_SOURCE_GIVEN ? "given" : "estimated"}};
    const char* methods[] = {"auto", "velocity", "amplitude", "configuration"};
    s["contact"] = {{"method", methods[sum.contact_method]}, {"reason", sum.contact_reason},
                    {"points", sum.contact_points}, {"motion", sum.motion_kind}};
    s["treadmill"] = {{"velocity_mps", {sum.belt_velocity_mps[0], sum.belt_velocity_mps[1], sum.belt_velocity_mps[2]}}};
    s["filter"] = {{"kind", sum.filter_kind}, {"cutoff_hz", sum.cutoff_hz}, {"delay_ms", sum.delay_ms}};
    s["lag_frames"] = a.realtime ? a.lag : 0;
    s["mode"] = a.force_plates.empty() ? "estimated" : "measured";
    s["pipeline"] = a.realtime ? "real-time (validator_step frame by frame)" : "offline (zero-phase)";
    json ex = json::array();
    for (size_t i = 0; i < clip.excluded_frames.size(); ++i)
      ex.push_back({{"frame", clip.excluded_frames[i]}, {"reason", clip.exclusion_reasons[i]}});
    s["excluded_frames"] = ex;
    // Whether the clip was analysed as a cycle, and why (the reader's
    // loop_source); the filter kind says in place or root motion.
    if (clip.loop)  // real time: the validator steps a lap of warm-up first (docs/inputs.md)
      s["loop"] = {{"treated_as_loop", true}, {"source", clip.loop_source}, {"filter", sum.filter_kind},
                   {"period_frames", frames - clip.excluded_frames.size()}};
    else
      s["loop"] = {{"treated_as_loop", false}};
    s["peaks"] = {{"left", {{"vertical_n", sum.peak_vertical_n[0]}}},
                  {"right", {{"vertical_n", sum.peak_vertical_n[1]}}}};
    s["ground_height_m"] = sum.ground_height_m;
    // What no admissible contact wrench explains (measured mode: the plates
    // do not balance the kinematics — OpenSim's RRA check).
    s["root_residual"] = residual_stats(res, -1e300, 1e300);
    if (!a.force_plates.empty() && !single_support.empty()) {
      // Where the plates see the whole load: the mass fit's frames (one foot
      // wholly on a plate, the other in swing). Elsewhere a foot off the
      // plates (walking2) leaves its whole load in the residual.
      std::vector<plumb_frame_result> on(res);
      for (size_t f = 0; f < on.size(); ++f)
        if (f >= single_support.size() || single_support[f] < 0) on[f].valid &= ~PLUMB_VALID_JOINT_LOADS;
      s["root_residual_single_support_on_plate"] = residual_stats(on, -1e300, 1e300);
    }
    if (!mass_fit.is_null()) {
      s["mass_fit"] = mass_fit;
      if (mass_fit["used_as_subject_mass"].get<bool>()) s["subject"]["mass_source"] = "fitted to the force plates";
    }
    s["score"] = write_score(core, sum, res, dir);
    s["notes"] = notes;
    clip_score = sum.score.score;
    if (outcome) {
      outcome->frames = frames;
      outcome->score = clip_score;
      outcome->verdict = s["score"]["verdict"].get<std::string>();
      const json& w = s["score"]["worst_window"];
      outcome->main_criterion = w.is_object() ? w["criterion"].get<std::string>() : "";
    }
    std::ofstream(dir + "summary.json") << s.dump(2) << "\n";
    summary_json = s;
  }
  if (!comparison.is_null()) std::ofstream(dir + "comparison.json") << comparison.dump(2) << "\n";
  if (!a.report.empty()) {
    ReportInput ri;
    ri.core = &core;
    ri.analysis = an;
    ri.summary = &summary_json;
    ri.comparison = &comparison;
    ri.frames = &res;
    ri.joint_count = n;
    ri.segment_count = minfo.segment_count;
    for (uint32_t j = 0; j < n; ++j) {
      const plumb_joint_info ji = model.joint(j);
      const char* role = ji.role > PLUMB_ROLE_NONE ? core.role_name(ji.role) : nullptr;
      ri.parents.push_back(ji.parent);
      ri.joint_names.push_back(role ? role : ji.name ? ji.name : "joint_" + std::to_string(j));
    }
    ri.joint_position_m = &all_pos;
    ri.joint_moment_nm = &all_moment;
    ri.joint_moment_anatomical_nm = &all_anat;
    ri.named_joints = named;
    ri.plate_force_n[0] = plate_at_frames[0];
    ri.plate_force_n[1] = plate_at_frames[1];
    write_report(a.report, ri);
  }
  core.analysis_destroy(an);
  an = nullptr;
  if (!a.quiet) {
    std::printf("%s: %zu frames, contact %s (%s), peaks L %.0f N / R %.0f N -> %s\n", motion.source.c_str(), frames,
                sum.contact_points, sum.motion_kind, sum.peak_vertical_n[0], sum.peak_vertical_n[1], a.out_dir.c_str());
    std::printf("score %.3f (%s)\n", clip_score, verdict_name(sum.score.verdict));
    for (const std::string& note : notes) std::printf("note: %s\n", note.c_str());
  }
  if (a.fail_below > 0 && !(clip_score >= a.fail_below)) {
    std::fprintf(stderr, "plumb: %s: clip score %.3f is below --fail-below %.3f\n", motion.source.c_str(), clip_score,
                 a.fail_below);
    return 1;
  }
  return 0;
}

}  // namespace plumb_cli
