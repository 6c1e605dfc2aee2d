// Host <-> internal axes (conventions.h): the per-frame conversions are a
// signed permutation; checked here against the matrix form they replace,
// H v and, for a rotation, H R(q) Hᵀ (a change of basis of the rotation
// matrix, with det H = -1 for a left-handed host).
#include <gtest/gtest.h>

#include <random>

#include "conventions.h"

namespace {

using plumb::AxisConversion;
using plumb::Mat3;
using plumb::Quat;
using plumb::Vec3;

TEST(Conventions, PermutationMatchesTheMatrixForEveryUpAxisAndHandedness) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (plumb_axis up : {PLUMB_AXIS_X, PLUMB_AXIS_Y, PLUMB_AXIS_Z})
    for (plumb_handedness hand : {PLUMB_RIGHT_HANDED, PLUMB_LEFT_HANDED})
      for (plumb_quat_order order : {PLUMB_QUAT_WXYZ, PLUMB_QUAT_XYZW}) {
        plumb_conventions c{};
        c.metres_per_unit = 0.01;
        c.up_axis = up;
        c.handedness = hand;
        c.quaternion_order = order;
        AxisConversion a;
        const char* why = nullptr;
        ASSERT_TRUE(AxisConversion::make(c, &a, &why)) << why;
        const Mat3& H = a.host_to_internal;
        EXPECT_NEAR(std::fabs(H.determinant()), 1.0, 1e-15);
        EXPECT_EQ(a.det, H.determinant() < 0 ? -1.0 : 1.0);
        for (int trial = 0; trial < 50; ++trial) {
          const double p[3] = {g(rng), g(rng), g(rng)};
          const Vec3 hp(p[0], p[1], p[2]);
          EXPECT_EQ(a.direction_to_internal(p), Vec3(H * hp));
          EXPECT_EQ(a.position_to_internal(p), Vec3(0.01 * (H * hp)));
          EXPECT_EQ(a.vector_to_host(hp), Vec3(H.transpose() * hp));
          EXPECT_EQ(a.axial_to_host(hp), Vec3(a.det * (H.transpose() * hp)));
          Quat hq(g(rng), g(rng), g(rng), g(rng));
          hq.normalize();
          double raw[4];
          if (order == PLUMB_QUAT_WXYZ) {
            raw[0] = hq.w(); raw[1] = hq.x(); raw[2] = hq.y(); raw[3] = hq.z();
          } else {
            raw[0] = hq.x(); raw[1] = hq.y(); raw[2] = hq.z(); raw[3] = hq.w();
          }
          const Quat iq = a.rotation_to_internal(raw);
          const Mat3 expect = H * hq.toRotationMatrix() * H.transpose();
          EXPECT_LT((iq.toRotationMatrix() - expect).cwiseAbs().maxCoeff(), 1e-15);
          const Quat back = a.rotation_to_host(iq);
          EXPECT_EQ(back.coeffs(), hq.coeffs());
          double out[4];
          a.write_quat(back, out);
          for (int i = 0; i < 4; ++i) EXPECT_EQ(out[i], raw[i]);
        }
      }
}

}  // namespace
