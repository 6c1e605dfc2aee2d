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

}  // namespace plumb
