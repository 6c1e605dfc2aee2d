#include "conventions.h"

#include <cmath>

namespace plumb {

bool AxisConversion::make(const plumb_conventions& c, AxisConversion* out, const char** reason) {
  if (!(c.metres_per_unit > 0) || !std::isfinite(c.metres_per_unit)) {
    *reason = "metres_per_unit must be a positive finite number";
    return false;
  }
  if (c.up_axis < PLUMB_AXIS_X || c.up_axis > PLUMB_AXIS_Z) {
    *reason = "up_axis must be PLUMB_AXIS_X, _Y or _Z";
    return false;
  }
  if (c.handedness != PLUMB_RIGHT_HANDED && c.handedness != PLUMB_LEFT_HANDED) {
    *reason = "handedness must be PLUMB_RIGHT_HANDED or PLUMB_LEFT_HANDED";
    return false;
  }
  if (c.quaternion_order != PLUMB_QUAT_WXYZ && c.quaternion_order != PLUMB_QUAT_XYZW) {
    *reason = "quaternion_order must be PLUMB_QUAT_WXYZ or PLUMB_QUAT_XYZW";
    return false;
  }
  AxisConversion a;
  a.metres_per_unit = c.metres_per_unit;
  a.up_axis = c.up_axis;
  a.handedness = c.handedness;
  a.quaternion_order = c.quaternion_order;
  Mat3 r;
  switch (c.up_axis) {
    case PLUMB_AXIS_Y:  // (x, y, z) -> (x, -z, y)
      r << 1, 0, 0,  0, 0, -1,  0, 1, 0;
      break;
    case PLUMB_AXIS_X:  // (x, y, z) -> (y, z, x)
      r << 0, 1, 0,  0, 0, 1,  1, 0, 0;
      break;
    default:
      r.setIdentity();
  }
  a.up_rotation = Quat(r);
  a.mirrored = c.handedness == PLUMB_LEFT_HANDED;
  Mat3 m = Mat3::Identity();
  if (a.mirrored) m(1, 1) = -1;
  a.host_to_internal = m * r;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      if (a.host_to_internal(i, k) != 0) {
        a.source[i] = k;
        a.sign[i] = a.host_to_internal(i, k);
        a.target[k] = i;
      }
  a.det = a.mirrored ? -1 : 1;
  *out = a;
  return true;
}

Quat AxisConversion::rotation_to_internal(const double* q) const {
  Quat h = quaternion_order == PLUMB_QUAT_WXYZ ? Quat(q[0], q[1], q[2], q[3])
                                               : Quat(q[3], q[0], q[1], q[2]);
  // The vector part is an axial vector: up_rotation * h * up_rotation^-1
  // turns it by the up rotation, and mirroring across the XZ plane maps
  // (w, x, y, z) to (w, -x, y, -z) = (w, -diag(1, -1, 1) v). Together:
  // (w, det H v) with H = host_to_internal, a signed permutation (exact).
  const double hv[3] = {h.x(), h.y(), h.z()};
  const Vec3 v = det * direction_to_internal(hv);
  return Quat(h.w(), v.x(), v.y(), v.z());
}

Quat AxisConversion::rotation_to_host(const Quat& q) const {
  // The inverse of rotation_to_internal: (w, det Hᵀ v).
  const Vec3 v = axial_to_host(q.vec());
  return Quat(q.w(), v.x(), v.y(), v.z());
}

void AxisConversion::write_quat(const Quat& q, double* out) const {
  if (quaternion_order == PLUMB_QUAT_WXYZ) {
    out[0] = q.w(); out[1] = q.x(); out[2] = q.y(); out[3] = q.z();
  } else {
    out[0] = q.x(); out[1] = q.y(); out[2] = q.z(); out[3] = q.w();
  }
}

}  // namespace plumb
