// Modified Denavit-Hartenberg (Khalil-Kleinfinger) mechanical models ->
// Skeleton (include/plumb_io/dh_model.h).
#include "plumb_io/dh_model.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "internal.h"

namespace plumb_io {
namespace {

using json = nlohmann::json;
using Iso = Eigen::Isometry3d;

bool is_end_site_name(const std::string& n) {
  return n == "toe_tip_l" || n == "toe_tip_r" || n == "heel_l" || n == "heel_r" || n == "head_top" ||
         n == "hand_l" || n == "hand_r";
}

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& where, const std::string& msg) const {
    throw InputError(file, 0, where + ": " + msg);
  }
};

}  // namespace

Iso dh_transform(const DhFrame& f, double q) {
  const double theta = f.theta + (f.sigma == 0 ? q : 0.0);
  Iso t = Iso::Identity();
  t.rotate(Eigen::AngleAxisd(f.gamma, Vec3::UnitZ()));
  t.translate(Vec3(0, 0, f.b));
  t.rotate(Eigen::AngleAxisd(f.alpha, Vec3::UnitX()));
  t.translate(Vec3(f.d, 0, 0));
  t.rotate(Eigen::AngleAxisd(theta, Vec3::UnitZ()));
  t.translate(Vec3(0, 0, f.r));
  return t;
}

std::vector<Iso> dh_forward(const DhModel& m, const std::vector<double>& q) {
  std::vector<Iso> w(m.frames.size(), Iso::Identity());
  for (size_t i = 0; i < m.frames.size(); ++i) {
    const DhFrame& f = m.frames[i];
    const Iso parent = f.antecedent == 0 ? Iso::Identity() : w[size_t(f.antecedent - 1)];
    w[i] = parent * dh_transform(f, i < q.size() ? q[i] : 0.0);
  }
  return w;
}

namespace {

// Index (0-based) of the last frame of each joint system.
std::vector<int> system_last_frames(const DhModel& m) {
  std::vector<int> last(m.skeleton.joint_count(), -1);
  for (size_t i = 0; i < m.frames.size(); ++i)
    if (m.frame_joint[i] >= 0) last[size_t(m.frame_joint[i])] = int(i);
  return last;
}

}  // namespace

std::vector<Quat> dh_local_rotations(const DhModel& m, const std::vector<double>& q) {
  const std::vector<Iso> w = dh_forward(m, q);
  const std::vector<int> last = system_last_frames(m);
  std::vector<Quat> out(m.skeleton.joint_count());
  for (size_t k = 0; k < out.size(); ++k) {
    const Eigen::Matrix3d mine = w[size_t(last[k])].linear();
    const int p = m.skeleton.parents[k];
    const Eigen::Matrix3d par = p < 0 ? Eigen::Matrix3d(Eigen::Matrix3d::Identity()) : Eigen::Matrix3d(w[size_t(last[size_t(p)])].linear());
    out[k] = Quat(par.transpose() * mine).normalized();
  }
  return out;
}

DhModel parse_dh_model(const std::string& text, const std::string& name) {
  Reader rd{name};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number beyond double
    throw InputError(name, 0, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) rd.fail("(top)", "a modified-DH model file is a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k != "format" && k != "description" && k != "comment" && k != "length_unit" && k != "angle_unit" &&
        k != "frames")
      rd.fail(k, "unknown key (expected format, length_unit, angle_unit, frames, description)");
  }
  if (j.contains("format") && j["format"] != "plumb-mdh/1")
    rd.fail("format", "expected \"plumb-mdh/1\"");
  auto unit = [&](const char* key, const std::map<std::string, double>& units) {
    if (!j.contains(key) || !j[key].is_string())
      rd.fail(key, "required (a string)");
    const auto u = units.find(j[key].get<std::string>());
    if (u == units.end()) rd.fail(key, "unknown unit \"" + j[key].get<std::string>() + "\"");
    return u->second;
  };
  const double metres = unit("length_unit", {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}});
  const double radians = unit("angle_unit", {{"deg", M_PI / 180}, {"rad", 1.0}});
  if (!j.contains("frames") || !j["frames"].is_array() || j["frames"].empty())
    rd.fail("frames", "required: a non-empty array of frames");

  DhModel m;
  m.source = name;
  const json& fr = j["frames"];
  for (size_t i = 0; i < fr.size(); ++i) {
    const json& e = fr[i];
    std::string where = "frames[" + std::to_string(i) + "]";
    if (!e.is_object()) rd.fail(where, "a frame is an object");
    if (e.contains("joint") && e["joint"].is_string()) where += " (" + e["joint"].get<std::string>() + ")";
    else if (e.contains("end_site") && e["end_site"].is_string()) where += " (" + e["end_site"].get<std::string>() + ")";
    for (auto it = e.begin(); it != e.end(); ++it) {
      static const char* known[] = {"j",     "a", "sigma", "gamma", "b",        "alpha",      "d",
                                    "theta", "r", "joint", "end_site", "comment", "description"};
      bool ok_key = false;
      for (const char* k : known) ok_key = ok_key || it.key() == k;
      if (!ok_key) rd.fail(where + "." + it.key(), "unknown key (j, a, sigma, gamma, b, alpha, d, theta, r, joint, end_site)");
    }
    auto integer = [&](const char* k) -> long long {
      if (!e.contains(k)) rd.fail(where + "." + k, "required");
      if (!e[k].is_number_integer()) rd.fail(where + "." + k, "expected an integer");
      return e[k].get<long long>();
    };
    auto number = [&](const char* k, bool required, double scale) -> double {
      if (!e.contains(k)) {
        if (required) rd.fail(where + "." + k, "required");
        return 0.0;
      }
      if (!e[k].is_number() || !std::isfinite(e[k].get<double>()))
        rd.fail(where + "." + k, "expected a finite number");
      return e[k].get<double>() * scale;
    };
    DhFrame f;
    const long long jj = integer("j"), a = integer("a"), sigma = integer("sigma");
    if (jj != static_cast<long long>(i) + 1)
      rd.fail(where + ".j", "frames are numbered 1, 2, ... in file order (expected " + std::to_string(i + 1) +
                                ", found " + std::to_string(jj) + ")");
    if (a < 0 || a >= jj)
      rd.fail(where + ".a", "the antecedent a(j) must satisfy 0 <= a(j) < j (found " + std::to_string(a) + ")");
    if (sigma == 1) rd.fail(where + ".sigma", "1 (prismatic) has no place in a skeleton: use 0 (revolute) or 2 (fixed)");
    if (sigma != 0 && sigma != 2) rd.fail(where + ".sigma", "expected 0 (revolute) or 2 (fixed)");
    f.j = int(jj);
    f.antecedent = int(a);
    f.sigma = int(sigma);
    f.gamma = number("gamma", false, radians);
    f.b = number("b", false, metres);
    f.alpha = number("alpha", true, radians);
    f.d = number("d", true, metres);
    f.theta = number("theta", true, radians);
    f.r = number("r", true, metres);
    const bool has_joint = e.contains("joint"), has_end = e.contains("end_site");
    if (has_joint == has_end) rd.fail(where, "give exactly one of \"joint\" (a canonical joint) or \"end_site\"");
    if (has_joint) {
      if (!e["joint"].is_string()) rd.fail(where + ".joint", "expected a joint name");
      f.joint = e["joint"].get<std::string>();
      if (!is_canonical_point(f.joint) || is_end_site_name(f.joint))
        rd.fail(where + ".joint", "\"" + f.joint +
                                      "\" is not a canonical joint (pelvis, lumbar, thorax, neck, head, clavicle_l/r, "
                                      "hip_l/r, knee_l/r, ankle_l/r, toes_l/r, shoulder_l/r, elbow_l/r, wrist_l/r)");
    } else {
      if (!e["end_site"].is_string()) rd.fail(where + ".end_site", "expected an End Site name");
      f.end_site = e["end_site"].get<std::string>();
      if (!is_end_site_name(f.end_site))
        rd.fail(where + ".end_site", "\"" + f.end_site +
                                         "\" is not a canonical End Site (toe_tip_l/r, heel_l/r, head_top, hand_l/r)");
      if (f.sigma != 2) rd.fail(where + ".sigma", "an End Site frame is fixed (sigma 2)");
      if (f.antecedent == 0) rd.fail(where + ".a", "an End Site hangs from a joint's frame, not from the base");
    }
    m.frames.push_back(f);
  }

  // Joint systems.
  const size_t n = m.frames.size();
  auto where_of = [&](size_t i) {
    const DhFrame& f = m.frames[i];
    return "frames[" + std::to_string(i) + "] (" + (f.joint.empty() ? f.end_site : f.joint) + ")";
  };
  std::vector<int> children(n + 1, 0);  // per frame index + 1 (0 = base)
  for (const DhFrame& f : m.frames) ++children[size_t(f.antecedent)];
  std::map<std::string, int> system;  // joint name -> skeleton joint
  m.frame_joint.assign(n, -1);
  std::vector<int> last(0);
  Skeleton& sk = m.skeleton;
  std::vector<Iso> rest = dh_forward(m, std::vector<double>(n, 0.0));
  for (size_t i = 0; i < n; ++i) {
    const DhFrame& f = m.frames[i];
    const int ante = f.antecedent - 1;  // -1 = base
    if (!f.end_site.empty()) {
      if (children[i + 1]) rd.fail(where_of(i), "an End Site frame must have no frame hanging from it");
      const int k = m.frame_joint[size_t(ante)];
      if (k < 0) rd.fail(where_of(i) + ".a", "an End Site hangs from a joint's frame");
      if (last[size_t(k)] != ante)
        rd.fail(where_of(i) + ".a", "an End Site hangs from the last frame of its joint (" + sk.names[size_t(k)] + ")");
      const Iso rel = rest[size_t(ante)].inverse() * rest[i];
      sk.end_sites.push_back({int32_t(k), rel.translation(), f.end_site});
      continue;
    }
    const bool continues = ante >= 0 && m.frames[size_t(ante)].joint == f.joint;
    if (continues) {
      const int k = m.frame_joint[size_t(ante)];
      if (last[size_t(k)] != ante)
        rd.fail(where_of(i) + ".a", "the frames of joint " + f.joint + " must form a chain (frame " +
                                        std::to_string(ante + 1) + " already has a successor in it)");
      const Vec3 step = (rest[i].translation() - rest[size_t(ante)].translation());
      if (step.norm() > 1e-9)
        rd.fail(where_of(i), "the frames of one joint share their origin: this one is " +
                                 std::to_string(step.norm()) + " m from frame " + std::to_string(ante + 1) +
                                 " (within a joint, b, d and r must place no offset)");
      m.frame_joint[i] = k;
      last[size_t(k)] = int(i);
      if (f.sigma == 0) m.dofs[size_t(k)].push_back(int(i));
      continue;
    }
    // A new joint system.
    if (system.count(f.joint))
      rd.fail(where_of(i) + ".joint", f.joint + " already has its frames (frames of one joint are consecutive in "
                                                "the chain)");
    const int parent = ante < 0 ? -1 : m.frame_joint[size_t(ante)];
    if (ante >= 0 && parent < 0) rd.fail(where_of(i) + ".a", "hangs from an End Site frame");
    if (ante < 0 && !sk.names.empty()) rd.fail(where_of(i) + ".a", "only the root joint (pelvis) hangs from frame 0");
    if (ante < 0 && f.joint != "pelvis") rd.fail(where_of(i) + ".joint", "the root (hanging from frame 0) must be pelvis");
    if (ante >= 0 && last[size_t(parent)] != ante)
      rd.fail(where_of(i) + ".a", "a joint hangs from the last frame of its parent joint (" + sk.names[size_t(parent)] +
                                      ", frame " + std::to_string(last[size_t(parent)] + 1) + ")");
    const int k = int(sk.names.size());
    system[f.joint] = k;
    sk.names.push_back(f.joint);
    sk.parents.push_back(parent);
    m.dofs.push_back({});
    if (f.sigma == 0) m.dofs.back().push_back(int(i));
    last.push_back(int(i));
    m.frame_joint[i] = k;
  }
  if (sk.names.empty() || sk.names[0] != "pelvis") rd.fail("frames", "no root joint (pelvis, hanging from frame 0)");

  // Offsets and rest rotations, kinds.
  for (size_t k = 0; k < sk.names.size(); ++k) {
    const Iso mine = rest[size_t(last[k])];
    const int p = sk.parents[k];
    const Iso par = p < 0 ? Iso::Identity() : rest[size_t(last[size_t(p)])];
    const Iso rel = par.inverse() * mine;
    sk.offsets.push_back(rel.translation());
    sk.rest_rotations.push_back(Quat(rel.linear()).normalized());
    const size_t ndof = m.dofs[k].size();
    std::string first_where;
    for (size_t i = 0; i < n; ++i)
      if (m.frame_joint[i] == int(k)) {
        first_where = where_of(i);
        break;
      }
    if (k == 0) {
      m.kinds.push_back(JointKind::kFree);
      continue;
    }
    if (ndof == 0) rd.fail(first_where, "joint " + sk.names[k] + " has no revolute frame (sigma 0)");
    if (ndof > 3) rd.fail(first_where, "joint " + sk.names[k] + " has " + std::to_string(ndof) + " revolute frames (at most 3)");
    // The rotation axes (z of each revolute frame, base axes at rest) must be
    // independent, else the joint has fewer degrees of freedom than listed.
    std::vector<Vec3> z;
    for (int i : m.dofs[k]) z.push_back(rest[size_t(i)].linear().col(2));
    const double indep = ndof == 1   ? 1.0
                         : ndof == 2 ? z[0].cross(z[1]).norm()
                                     : std::fabs(z[0].cross(z[1]).dot(z[2]));
    if (indep < 1e-6)
      rd.fail(first_where, "the " + std::to_string(ndof) + " rotation axes of joint " + sk.names[k] +
                               " are not independent at rest (parallel or coplanar z axes)");
    m.kinds.push_back(ndof == 1 ? JointKind::kHinge : JointKind::kBall);
  }
  return m;
}

MechanicalModel dh_mechanical_model(const DhModel& m) {
  const Skeleton& sk = m.skeleton;
  const std::vector<Iso> rest = dh_forward(m, std::vector<double>(m.frames.size(), 0.0));
  MechanicalModel out;
  out.source = m.source;
  for (size_t k = 0; k < sk.joint_count(); ++k) {
    MechanicalJoint j;
    j.name = sk.names[k];
    j.parent = sk.parents[k] < 0 ? std::string() : sk.names[size_t(sk.parents[k])];
    const size_t ndof = m.dofs[k].size();
    auto fail = [&](const std::string& why) { throw InputError(m.source, 0, "joint " + j.name + ": " + why); };
    if (k == 0) {
      j.kind = JointKind::kFree;
    } else if (ndof == 1) {
      j.kind = JointKind::kHinge;
      j.hinge_axis = rest[size_t(m.dofs[k][0])].linear().col(2);
    } else if (ndof == 3) {
      j.kind = JointKind::kBall;
    } else {
      fail(std::to_string(ndof) + " revolute frames (a universal joint): the projection handles hinges (1 "
                                  "revolute frame) and ball joints (3); add a third independent axis or keep one");
    }
    out.joints.push_back(j);
  }
  for (const EndSite& e : sk.end_sites) {
    MechanicalJoint j;
    j.name = e.name;
    j.parent = sk.names[size_t(e.parent)];
    j.end_site = true;
    out.joints.push_back(j);
  }
  return out;
}

DhModel read_dh_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the modified-DH model file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_dh_model(ss.str(), path);
}

}  // namespace plumb_io
