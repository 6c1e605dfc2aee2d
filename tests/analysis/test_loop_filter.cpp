// Looping clips (issue #7), the periodic filters of plugin/src/periodic.h
// against closed forms: the double-pass Butterworth gain (loop_closed_form.h,
// written from the bilinear design, not taken from the plugin), central
// differences of sinusoids, steady spins.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "filter.h"
#include "loop_closed_form.h"
#include "periodic.h"

using loop_test::double_pass_gain;
using loop_test::kPi;

// ------------------------------------------------------------ core functions

// A sine with 3 periods in the clip, plus a drift of delta per cycle: the
// periodic filter gives G sin + drift at EVERY frame (the circular steady
// state), 1e-10; the ordinary filtfilt (trend padding) is measurably off at
// the ends (printed; asserted > 1e-4 of the amplitude, i.e. at least a
// million times worse).
TEST(LoopFilter, SineWithDriftComesOutAsTheClosedFormAtEveryFrame) {
  const double fs = 60, fc = 6, f = 3.0 * fs / 90.0;  // 90 frames, 3 periods: 2 Hz
  const size_t n = 90;
  const double delta = 0.7;  // per cycle
  plumb::Biquad bq;
  ASSERT_TRUE(plumb::butterworth2_filtfilt_design(fc, fs, &bq));
  std::vector<double> x(n), y(n), z(n);
  for (size_t k = 0; k < n; ++k) x[k] = std::sin(2 * kPi * f * k / fs) + delta * k / double(n);
  ASSERT_TRUE(plumb::filtfilt_periodic(bq, x.data(), n, delta, 1.0, y.data()));
  ASSERT_TRUE(plumb::filtfilt(bq, x.data(), n, z.data()));
  const double g = double_pass_gain(f, fc, fs);
  double worst_loop = 0, worst_plain_end = 0;
  for (size_t k = 0; k < n; ++k) {
    const double truth = g * std::sin(2 * kPi * f * k / fs) + delta * k / double(n);
    worst_loop = std::max(worst_loop, std::fabs(y[k] - truth));
    if (k < 3 || k + 3 >= n) worst_plain_end = std::max(worst_plain_end, std::fabs(z[k] - truth));
  }
  std::printf("[figure] periodic filtfilt, 2 Hz sine + drift, worst |error| over all frames %.3g; ordinary filtfilt "
              "at the 3 end frames %.3g (amplitude 1)\n", worst_loop, worst_plain_end);
  EXPECT_LT(worst_loop, 1e-10);
  EXPECT_GT(worst_plain_end, 1e-4);
}

// Velocity and acceleration of one period of A sin(w t) + v t by
// smooth_points_periodic: exactly the central differences of the filtered
// sine, G A sin(w dt)/dt cos(w t) + v and G A (2 cos(w dt) - 2)/dt^2 sin(w t),
// at every frame (1e-9 relative to A w, A w^2); and within 1.5 % / 1 % of
// the analytic A w cos + v, -A w^2 sin (at 2 Hz, 60 Hz: G = 0.9955, times
// the difference factors sin(w dt)/(w dt) -> 0.988 for the velocity and
// (2 - 2 cos(w dt))/(w dt)^2 -> 0.992 for the acceleration).
TEST(LoopFilter, PointDerivativesWrapAroundTheSeam) {
  const double fs = 60, fc = 6, f = 2, amp = 0.05, v = 1.2;
  const size_t n = 60;  // 1 s: two periods
  const double dt = 1 / fs, w = 2 * kPi * f, period = n * dt;
  std::vector<plumb::Vec3> x(n);
  for (size_t k = 0; k < n; ++k) x[k] = plumb::Vec3(v * k * dt, 0, amp * std::sin(w * k * dt));
  std::vector<plumb::Vec3> p, vel, acc;
  ASSERT_TRUE(plumb::smooth_points_periodic(x, plumb::Vec3(v * period, 0, 0), fs, fc, &p, &vel, &acc));
  const double g = double_pass_gain(f, fc, fs);
  for (size_t k = 0; k < n; ++k) {
    const double t = k * dt;
    EXPECT_NEAR(vel[k].x(), v, 1e-9) << k;
    EXPECT_NEAR(vel[k].z(), g * amp * std::sin(w * dt) / dt * std::cos(w * t), 1e-9 * amp * w) << k;
    EXPECT_NEAR(acc[k].z(), g * amp * (2 * std::cos(w * dt) - 2) / (dt * dt) * std::sin(w * t), 1e-9 * amp * w * w)
        << k;
    EXPECT_NEAR(vel[k].z(), amp * w * std::cos(w * t), 1.5e-2 * amp * w) << k;
    EXPECT_NEAR(acc[k].z(), -amp * w * w * std::sin(w * t), 1e-2 * amp * w * w) << k;
  }
}

// A steady spin of one turn per cycle: the quaternion path ends on -q[0]
// (sign flip across the seam). Angular velocity (0, 0, 2 pi / T) at every
// frame, the seam included, 1e-9 rad/s: the anti-periodic extension and the
// sign continuity across the seam are right (an extension that ignored the
// flip would see a jump of the components at the seam).
TEST(LoopFilter, SteadySpinOfOneTurnPerCycleHasItsRateAcrossTheSeam) {
  const double fs = 60, fc = 6;
  const size_t n = 90;
  const double period = n / fs, rate = 2 * kPi / period;
  std::vector<plumb::Quat> q(n);
  for (size_t k = 0; k < n; ++k) {
    const double a = rate * k / fs;
    q[k] = plumb::Quat(std::cos(a / 2), 0, 0, std::sin(a / 2));
    if (k % 7 == 3) q[k].coeffs() = -q[k].coeffs();  // either sign is the same rotation
  }
  std::vector<plumb::Vec3> w, wd;
  ASSERT_TRUE(plumb::smooth_rotations_periodic(q, fs, fc, nullptr, &w, &wd));
  for (size_t k = 0; k < n; ++k) {
    EXPECT_NEAR(w[k].z(), rate, 1e-9) << k;
    EXPECT_NEAR(w[k].x(), 0, 1e-9) << k;
    EXPECT_NEAR(wd[k].norm(), 0, 1e-7) << k;
  }
}

// In place (the root oscillates and returns) -> 0; travelling at 1.3 m/s
// with a vertical bounce -> the horizontal travel per cycle, exactly for a
// constant speed (net travel (n - 1) v dt plus one frame's advance v dt).
TEST(LoopFilter, CycleDisplacementTellsInPlaceFromRootMotion) {
  const size_t n = 48;
  const double dt = 1.0 / 30, w = 2 * kPi / (n * dt);
  std::vector<plumb::Vec3> in_place(n), moving(n);
  for (size_t k = 0; k < n; ++k) {
    const double t = k * dt;
    in_place[k] = plumb::Vec3(0.03 * std::sin(w * t), 0.02 * std::cos(w * t), 0.9 + 0.02 * std::sin(2 * w * t));
    moving[k] = plumb::Vec3(1.3 * t, 0, 0.9 + 0.02 * std::sin(2 * w * t));
  }
  bool root_motion = true;
  EXPECT_EQ(plumb::cycle_displacement(in_place, &root_motion), plumb::Vec3::Zero());
  EXPECT_FALSE(root_motion);
  const plumb::Vec3 d = plumb::cycle_displacement(moving, &root_motion);
  EXPECT_TRUE(root_motion);
  EXPECT_NEAR(d.x(), 1.3 * n * dt, 1e-12);
  EXPECT_EQ(d.y(), 0);
  EXPECT_EQ(d.z(), 0);
}

