// Looping clips (PLUMB_CLIP_LOOP, issue #7) through the ABI: derivatives
// and stance phases wrap around the seam. Synthetic cycles against closed
// forms (loop_closed_form.h, central differences of sinusoids, steady
// spins); CesiumMan.glb (a detected loop) against the same cycle with its
// seam moved to the middle of an ordinary clip.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <plumb/plumb.hpp>
#include <plumb_io/gltf.h>

#include "../abi/plugin_fixture.h"
#include "host_clip.h"
#include "loop_closed_form.h"
#include "test_skeletons.h"

using namespace plumb_test;
using loop_test::double_pass_gain;
using loop_test::kPi;

// -------------------------------------------------------------- through the ABI

namespace {

constexpr double kRate = 60;

// The test humanoid (cm, Y up) on a clip of `frames` frames at 60 Hz.
struct LoopClip {
  Humanoid h;
  size_t frames;
  std::vector<double> t, root, rot;
  explicit LoopClip(size_t f) : frames(f), t(f), root(3 * f, 0.0), rot(4 * f * Humanoid::kJoints, 0.0) {
    for (size_t k = 0; k < f; ++k) {
      t[k] = k / kRate;
      root[3 * k + 1] = 95;
      for (int j = 0; j < Humanoid::kJoints; ++j) rot[4 * (k * Humanoid::kJoints + j)] = 1;
    }
  }
  double* q(size_t frame, int joint) { return &rot[4 * (frame * Humanoid::kJoints + joint)]; }
  plumb_clip_desc desc(bool loop) const {
    plumb_clip_desc d{};
    d.struct_size = sizeof d;
    d.frame_count = static_cast<uint32_t>(frames);
    d.times_s = t.data();
    d.root_translations = root.data();
    d.rotations = rot.data();
    d.flags = loop ? PLUMB_CLIP_LOOP : 0;
    return d;
  }
};

struct Frame {
  std::vector<double> v, w;
  double com_acc[3] = {0, 0, 0};
  bool left = false, right = false;
};

struct Outcome {
  plumb_status status = PLUMB_OK;
  std::string message;
  plumb_analysis_summary summary{};
  std::vector<Frame> frames;
  std::vector<plumb_gait_event> events;
};

Outcome analyse(const plumb_core_v1& c, const plumb_model* m, const plumb_clip_desc& cd, size_t joints) {
  Outcome r;
  plumb_analysis* a = nullptr;
  plumb_message msg{};
  r.status = c.analysis_create(m, nullptr, &cd, &a, &msg);
  r.message = msg.text;
  if (r.status != PLUMB_OK) return r;
  r.summary.struct_size = sizeof r.summary;
  c.analysis_get_summary(a, &r.summary);
  for (uint32_t f = 0; f < r.summary.frame_count; ++f) {
    Frame fr;
    fr.v.resize(3 * joints);
    fr.w.resize(3 * joints);
    plumb_frame_result res{};
    res.struct_size = sizeof res;
    res.joint_capacity = static_cast<uint32_t>(joints);
    res.joint_velocity_mps = fr.v.data();
    res.joint_angular_velocity_radps = fr.w.data();
    EXPECT_EQ(c.analysis_get_frame(a, f, &res), PLUMB_OK);
    for (int d = 0; d < 3; ++d) fr.com_acc[d] = res.com_acceleration_mps2[d];
    fr.left = res.left_foot.in_contact != 0;
    fr.right = res.right_foot.in_contact != 0;
    r.frames.push_back(fr);
  }
  for (uint32_t i = 0; i < r.summary.event_count; ++i) {
    plumb_gait_event e{};
    e.struct_size = sizeof e;
    EXPECT_EQ(c.analysis_get_event(a, i, &e), PLUMB_OK);
    r.events.push_back(e);
  }
  c.analysis_destroy(a);
  return r;
}

}  // namespace

// A root-motion cycle: the root travels at 1 m/s along x and bounces 2 cm
// at 1 Hz (two bounces in the 2 s clip); every joint moves with it. With
// PLUMB_CLIP_LOOP every joint's velocity and the CoM acceleration are the
// closed form (central differences of G x the bounce, plus the travel) at
// every frame, the first and last included, 1e-6 m/s and 1e-5 m/s^2;
// within 0.3 % / 0.5 % of the analytic derivative. Without the flag the
// end frames are off (printed, asserted worse by at least 100 times).
TEST(LoopAnalysis, RootMotionCycleHasAnalyticDerivativesAtTheEnds) {
  Session s;
  const plumb_core_v1& c = s.core();
  LoopClip clip(120);
  const double v = 1.0, amp = 0.02, f = 1.0, w = 2 * kPi * f, dt = 1 / kRate;
  for (size_t k = 0; k < clip.frames; ++k) {
    clip.root[3 * k + 0] = 100 * v * k * dt;                       // cm
    clip.root[3 * k + 1] = 95 + 100 * amp * std::sin(w * k * dt);  // cm, up
  }
  plumb_model_create_info info = clip.h.info(70);
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
  const Outcome loop = analyse(c, m, clip.desc(true), Humanoid::kJoints);
  const Outcome plain = analyse(c, m, clip.desc(false), Humanoid::kJoints);
  ASSERT_EQ(loop.status, PLUMB_OK) << loop.message;
  ASSERT_EQ(plain.status, PLUMB_OK) << plain.message;
  EXPECT_STREQ(loop.summary.filter_kind, "butterworth-2 zero-phase, periodic (loop, root motion)");
  const double g = double_pass_gain(f, 6, kRate);
  double err_loop_v = 0, err_loop_a = 0, err_plain_v = 0, err_plain_a = 0;
  for (size_t k : {size_t(0), size_t(1), size_t(2), clip.frames - 3, clip.frames - 2, clip.frames - 1}) {
    const double t = k * dt;
    const double vy = g * amp * std::sin(w * dt) / dt * std::cos(w * t);
    const double ay = g * amp * (2 * std::cos(w * dt) - 2) / (dt * dt) * std::sin(w * t);
    for (int j = 0; j < Humanoid::kJoints; ++j) {
      EXPECT_NEAR(loop.frames[k].v[3 * j + 0], v, 1e-6) << "frame " << k << " joint " << j;
      EXPECT_NEAR(loop.frames[k].v[3 * j + 1], vy, 1e-6) << "frame " << k << " joint " << j;
      EXPECT_NEAR(loop.frames[k].v[3 * j + 1], amp * w * std::cos(w * t), 3e-3 * amp * w) << k;
      err_loop_v = std::max(err_loop_v, std::hypot(loop.frames[k].v[3 * j] - v, loop.frames[k].v[3 * j + 1] - vy));
      err_plain_v =
          std::max(err_plain_v, std::hypot(plain.frames[k].v[3 * j] - v, plain.frames[k].v[3 * j + 1] - vy));
    }
    EXPECT_NEAR(loop.frames[k].com_acc[0], 0, 1e-5) << k;
    EXPECT_NEAR(loop.frames[k].com_acc[1], ay, 1e-5) << k;
    EXPECT_NEAR(loop.frames[k].com_acc[1], -amp * w * w * std::sin(w * t), 5e-3 * amp * w * w) << k;
    err_loop_a = std::max(err_loop_a, std::hypot(loop.frames[k].com_acc[0], loop.frames[k].com_acc[1] - ay));
    err_plain_a = std::max(err_plain_a, std::hypot(plain.frames[k].com_acc[0], plain.frames[k].com_acc[1] - ay));
  }
  std::printf("[figure] root-motion cycle, 3 end frames each side: worst velocity error %.3g m/s (loop) vs %.3g "
              "(no loop); CoM acceleration %.3g vs %.3g m/s^2 (bounce amplitude %.3g m/s, %.3g m/s^2)\n",
              err_loop_v, err_plain_v, err_loop_a, err_plain_a, amp * w, amp * w * w);
  EXPECT_GT(err_plain_v, 100 * err_loop_v);
  EXPECT_GT(err_plain_a, 100 * err_loop_a);
  c.model_destroy(m);
}

// The root spins about the vertical one turn per cycle (its quaternion ends
// on -q[0]): every joint's angular velocity is (0, 2 pi / T, 0) rad/s (host
// Y up) at every frame with the flag, 1e-6; without it the end frames are
// off (printed, asserted worse by at least 100 times).
TEST(LoopAnalysis, AngularVelocityIsRightAcrossTheSeam) {
  Session s;
  const plumb_core_v1& c = s.core();
  LoopClip clip(90);
  const double period = clip.frames / kRate, rate = 2 * kPi / period;
  for (size_t k = 0; k < clip.frames; ++k) {
    const double a = rate * k / kRate;
    double* q = clip.q(k, 0);
    q[0] = std::cos(a / 2);
    q[2] = std::sin(a / 2);
  }
  plumb_model_create_info info = clip.h.info(70);
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
  const Outcome loop = analyse(c, m, clip.desc(true), Humanoid::kJoints);
  const Outcome plain = analyse(c, m, clip.desc(false), Humanoid::kJoints);
  ASSERT_EQ(loop.status, PLUMB_OK) << loop.message;
  ASSERT_EQ(plain.status, PLUMB_OK) << plain.message;
  EXPECT_STREQ(loop.summary.filter_kind, "butterworth-2 zero-phase, periodic (loop, in place)");
  double err_loop = 0, err_plain = 0;
  for (size_t k = 0; k < clip.frames; ++k)
    for (int j = 0; j < Humanoid::kJoints; ++j) {
      const double* wl = &loop.frames[k].w[3 * j];
      const double* wp = &plain.frames[k].w[3 * j];
      const double el = std::sqrt(wl[0] * wl[0] + (wl[1] - rate) * (wl[1] - rate) + wl[2] * wl[2]);
      const double ep = std::sqrt(wp[0] * wp[0] + (wp[1] - rate) * (wp[1] - rate) + wp[2] * wp[2]);
      EXPECT_LT(el, 1e-6) << "frame " << k << " joint " << j;
      err_loop = std::max(err_loop, el);
      if (k < 3 || k + 3 >= clip.frames) err_plain = std::max(err_plain, ep);
    }
  std::printf("[figure] one turn per cycle (%.4f rad/s): worst angular velocity error %.3g rad/s (loop, all "
              "frames) vs %.3g (no loop, 3 end frames each side)\n", rate, err_loop, err_plain);
  EXPECT_GT(err_plain, 100 * err_loop);
  c.model_destroy(m);
}

// The left leg swings (hip flexion, a sin^2 bump of 30 degrees over 48
// frames = 0.8 s) in a 120-frame cycle, the right foot stands. The swing
// ends (the foot lands) at frame s1 = 118, 120, 121, 122 or 124 (mod 120):
// the heel strike falls in the last frames or right at the seam, and the
// stance runs over the seam to the lift at s0 = s1 - 48. With the flag it
// is one stance in every case: exactly one heel strike in [s1 - 8, s1]
// (mod 120; the detector dates it when the heel slows below 0.73 m/s within
// the landing gate, a few frames before the foot is down) and one toe off
// in [s0, s0 + 10]; contact at every frame from the heel strike over the
// seam to the toe off, none from the toe off to the heel strike; the right
// foot in contact throughout, no event. (Printed: the events without the
// flag, for comparison.)
TEST(LoopAnalysis, StanceOverTheSeamIsOneStance) {
  Session s;
  const plumb_core_v1& c = s.core();
  const int n = 120;
  for (int s1 : {118, 120, 121, 122, 124}) {
    SCOPED_TRACE("landing at frame " + std::to_string(s1 % n));
    LoopClip clip(n);
    const int s0 = s1 - 48;
    uint32_t hip = 0;
    plumb_model_create_info info = clip.h.info(70);
    plumb_model* m = nullptr;
    plumb_message msg{};
    ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
    ASSERT_EQ(c.model_find_joint(m, "LeftUpLeg", &hip), PLUMB_OK);
    for (int k = s0; k <= s1; ++k) {
      const double u = std::sin(kPi * double(k - s0) / double(s1 - s0));
      const double a = -(30 * kPi / 180) * u * u;  // about X, negative: thigh forward
      double* q = clip.q(static_cast<size_t>(k % n), static_cast<int>(hip));
      q[0] = std::cos(a / 2);
      q[1] = std::sin(a / 2);
    }
    const Outcome loop = analyse(c, m, clip.desc(true), Humanoid::kJoints);
    const Outcome plain = analyse(c, m, clip.desc(false), Humanoid::kJoints);
    c.model_destroy(m);
    ASSERT_EQ(loop.status, PLUMB_OK) << loop.message;
    ASSERT_EQ(plain.status, PLUMB_OK) << plain.message;
    auto print = [&](const char* what, const Outcome& r) {
      std::printf("[figure] landing at %d, %s: events", s1 % n, what);
      for (const plumb_gait_event& e : r.events)
        std::printf(" %s %s @%lld", e.foot == PLUMB_SIDE_LEFT ? "L" : "R",
                    e.kind == PLUMB_EVENT_HEEL_STRIKE ? "HS" : "TO", static_cast<long long>(e.frame));
      std::printf("; left contact at frames 0 and %d: %d %d\n", n - 1, r.frames[0].left, r.frames[n - 1].left);
    };
    print("loop", loop);
    print("no loop", plain);
    int hs = -1, to = -1, left_events = 0;
    for (const plumb_gait_event& e : loop.events) {
      EXPECT_EQ(e.foot, PLUMB_SIDE_LEFT) << "the right foot never moves";
      if (e.foot != PLUMB_SIDE_LEFT) continue;
      ++left_events;
      if (e.kind == PLUMB_EVENT_HEEL_STRIKE) hs = static_cast<int>(e.frame);
      if (e.kind == PLUMB_EVENT_TOE_OFF) to = static_cast<int>(e.frame);
    }
    EXPECT_EQ(left_events, 2);
    ASSERT_GE(hs, 0);
    ASSERT_GE(to, 0);
    const int hs_late = (s1 - hs + 2 * n) % n;  // frames before the landing, across the seam
    EXPECT_LE(hs_late, 8) << "heel strike at " << hs;
    EXPECT_GE(to, s0);
    EXPECT_LE(to, s0 + 10);
    for (int k = hs; k != to; k = (k + 1) % n) EXPECT_TRUE(loop.frames[k].left) << "stance, frame " << k;
    for (int k = to; k != hs; k = (k + 1) % n) EXPECT_FALSE(loop.frames[k].left) << "swing, frame " << k;
    for (int k = 0; k < n; ++k) EXPECT_TRUE(loop.frames[k].right) << k;
  }
}

// A host built against the older header passes plumb_clip_desc up to
// `excluded` (struct_size = offsetof(flags)): accepted, and whatever lies
// past its struct_size (here a loop flag) is not read: the results are
// those of the full struct without the flag. Shorter still is refused.
// Bad flags and a period that is not the frames' are refused with a reason.
TEST(LoopAnalysis, OldSizeClipDescIsAcceptedAndNewFieldsAreChecked) {
  Session s;
  const plumb_core_v1& c = s.core();
  LoopClip clip(90);
  const double rate = 2 * kPi / (clip.frames / kRate);
  for (size_t k = 0; k < clip.frames; ++k) {
    const double a = rate * k / kRate;
    clip.q(k, 0)[0] = std::cos(a / 2);
    clip.q(k, 0)[2] = std::sin(a / 2);
  }
  plumb_model_create_info info = clip.h.info(70);
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
  plumb_clip_desc old = clip.desc(true);  // the flag is set but lies past struct_size
  old.struct_size = static_cast<uint32_t>(offsetof(plumb_clip_desc, flags));
  const Outcome short_run = analyse(c, m, old, Humanoid::kJoints);
  const Outcome full_plain = analyse(c, m, clip.desc(false), Humanoid::kJoints);
  ASSERT_EQ(short_run.status, PLUMB_OK) << short_run.message;
  ASSERT_EQ(full_plain.status, PLUMB_OK);
  EXPECT_STREQ(short_run.summary.filter_kind, full_plain.summary.filter_kind);
  for (size_t k : {size_t(0), clip.frames - 1})
    for (int d = 0; d < 3; ++d) EXPECT_EQ(short_run.frames[k].w[d], full_plain.frames[k].w[d]) << k;

  plumb_clip_desc shorter = clip.desc(false);
  shorter.struct_size = static_cast<uint32_t>(offsetof(plumb_clip_desc, excluded));
  EXPECT_EQ(analyse(c, m, shorter, Humanoid::kJoints).status, PLUMB_ERROR_STRUCT_SIZE);

  plumb_clip_desc bad = clip.desc(true);
  bad.flags = 6;
  const Outcome bad_flags = analyse(c, m, bad, Humanoid::kJoints);
  EXPECT_EQ(bad_flags.status, PLUMB_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(bad_flags.message.find("PLUMB_CLIP_LOOP"), std::string::npos) << bad_flags.message;

  plumb_clip_desc period = clip.desc(true);
  period.loop_period_s = (clip.frames - 1) / kRate;  // a host that counts the duplicate's time
  const Outcome bad_period = analyse(c, m, period, Humanoid::kJoints);
  EXPECT_EQ(bad_period.status, PLUMB_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(bad_period.message.find("exactly one period"), std::string::npos) << bad_period.message;
  period.loop_period_s = clip.frames / kRate;
  EXPECT_EQ(analyse(c, m, period, Humanoid::kJoints).status, PLUMB_OK);
  period.flags = 0;
  EXPECT_EQ(analyse(c, m, period, Humanoid::kJoints).status, PLUMB_ERROR_INVALID_ARGUMENT)
      << "a period without the loop flag";
  c.model_destroy(m);
}

// CesiumMan.glb (tests/data/gltf/ATTRIBUTION.md): a detected loop, its last
// frame (a duplicate of the first pose) excluded. Reference for the seam:
// the same included frames rotated by half a cycle (the seam in the middle
// of an ordinary clip, far from its boundaries), analysed without the flag.
// With the flag, the CoM accelerations of the first and last 3 included
// frames agree with that reference within 1 % of the clip's peak CoM
// acceleration; without it they are off by more (printed, asserted worse by
// at least 5 times).
TEST(LoopAnalysis, CesiumManEndFrameAccelerationsWrapAround) {
  plumb::Library lib(PLUMB_PLUGIN_PATH);
  plumb_io::SubjectOptions subject;
  subject.mass_kg = 70;
  plumb_io::Motion motion = plumb_io::read_gltf(PLUMB_TEST_DATA_DIR "/gltf/CesiumMan.glb");
  ASSERT_TRUE(motion.clip.loop) << "CesiumMan is detected as a loop";
  std::printf("[figure] CesiumMan loop_source: %s; %zu frames, %zu excluded\n", motion.clip.loop_source.c_str(),
              motion.clip.frame_count(), motion.clip.excluded_frames.size());
  HostClip h(lib, std::move(motion), subject);
  const plumb_core_v1& c = lib.core();
  size_t first = 0, last = h.frames - 1;
  while (first < h.frames && h.excluded[first]) ++first;
  while (last > first && h.excluded[last]) --last;
  const size_t m = last + 1 - first, half = m / 2;

  plumb_clip_desc cd = h.cd;
  cd.flags = PLUMB_CLIP_LOOP;
  const Outcome loop = analyse(c, h.model->get(), cd, h.n);
  cd.flags = 0;
  const Outcome plain = analyse(c, h.model->get(), cd, h.n);
  ASSERT_EQ(loop.status, PLUMB_OK) << loop.message;
  ASSERT_EQ(plain.status, PLUMB_OK) << plain.message;

  // Rotated: frame k = included frame (k + half) mod m, re-timed on the grid.
  std::vector<double> t(m), roots(3 * m), rots(4 * m * h.n), trans(h.trans.empty() ? 0 : 3 * m * h.n);
  const double dt = (h.motion.clip.times_s[last] - h.motion.clip.times_s[first]) / double(m - 1);
  for (size_t k = 0; k < m; ++k) {
    const size_t f = first + (k + half) % m;
    t[k] = k * dt;
    for (int d = 0; d < 3; ++d) roots[3 * k + d] = h.roots[3 * f + d];
    for (size_t i = 0; i < 4 * h.n; ++i) rots[4 * h.n * k + i] = h.rots[4 * h.n * f + i];
    for (size_t i = 0; i < trans.size() / m; ++i) trans[3 * h.n * k + i] = h.trans[3 * h.n * f + i];
  }
  plumb_clip_desc rd{};
  rd.struct_size = sizeof rd;
  rd.frame_count = static_cast<uint32_t>(m);
  rd.times_s = t.data();
  rd.root_translations = roots.data();
  rd.rotations = rots.data();
  rd.translations = trans.empty() ? nullptr : trans.data();
  const Outcome ref = analyse(c, h.model->get(), rd, h.n);
  ASSERT_EQ(ref.status, PLUMB_OK) << ref.message;

  double peak = 0;
  for (const Frame& fr : ref.frames) peak = std::max(peak, std::hypot(fr.com_acc[0], fr.com_acc[1], fr.com_acc[2]));
  double err_loop = 0, err_plain = 0;
  for (size_t i : {first, first + 1, first + 2, last - 2, last - 1, last}) {
    const size_t k = (i - first + m - half) % m;  // the same frame in the rotated clip
    double el = 0, ep = 0;
    for (int d = 0; d < 3; ++d) {
      el += std::pow(loop.frames[i].com_acc[d] - ref.frames[k].com_acc[d], 2);
      ep += std::pow(plain.frames[i].com_acc[d] - ref.frames[k].com_acc[d], 2);
    }
    err_loop = std::max(err_loop, std::sqrt(el));
    err_plain = std::max(err_plain, std::sqrt(ep));
  }
  std::printf("[figure] CesiumMan, 3 end frames each side, CoM acceleration vs the seam-in-the-middle reference: "
              "worst %.4g m/s^2 (loop) vs %.4g (no loop); peak CoM acceleration %.4g m/s^2; filter '%s'\n",
              err_loop, err_plain, peak, loop.summary.filter_kind);
  EXPECT_LT(err_loop, 0.01 * peak);
  EXPECT_GT(err_plain, 5 * err_loop);
}

// The real-time pipeline (PLUMB_ANALYSIS_REALTIME) on a loop: the validator
// steps a lap of warm-up before the recorded one (and, at lag > 0, the next
// lap's first frames after it), so every frame of the cycle is what a
// validator stepped through the endless motion gives. Reference: the same
// cycle repeated three times (times + k T, root + k x the travel per cycle)
// as an ordinary clip through the same real-time pipeline, its middle lap.
// Velocities, CoM accelerations and frame scores agree to 1e-9 (ground
// forces too, trivially: the feet travel with the root, no stance); validity
// bits equal at every frame. Without the flag the first frames start the
// causal filter from rest (printed, asserted worse by at least 100 times);
// at lag 6 the last 6 frames are described too.
TEST(LoopAnalysis, RealTimeModeStepsTheCycleAsTheEndlessMotion) {
  Session s;
  const plumb_core_v1& c = s.core();
  LoopClip clip(120);
  const double v = 1.0, amp = 0.02, w = 2 * kPi * 1.0, dt = 1 / kRate;
  for (size_t k = 0; k < clip.frames; ++k) {
    clip.root[3 * k + 0] = 100 * v * k * dt;                       // cm
    clip.root[3 * k + 1] = 95 + 100 * amp * std::sin(w * k * dt);  // cm, up
  }
  LoopClip three(3 * clip.frames);
  for (size_t k = 0; k < three.frames; ++k) {
    three.root[3 * k + 0] = 100 * v * k * dt;
    three.root[3 * k + 1] = 95 + 100 * amp * std::sin(w * k * dt);
  }
  plumb_model_create_info info = clip.h.info(70);
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
  plumb_ground ground{};
  ground.struct_size = sizeof ground;
  ground.kind = PLUMB_GROUND_PLANE;
  ground.normal[1] = 1;  // host Y up, through the origin
  struct Row {
    std::vector<double> v;
    double acc[3], fl[3], fr[3], score;
    uint32_t valid;
  };
  auto run = [&](const plumb_clip_desc& cd, uint32_t lag, std::vector<Row>* rows) {
    plumb_analysis_info ai{};
    ai.struct_size = sizeof ai;
    ai.flags = PLUMB_ANALYSIS_REALTIME;
    ai.lag_frames = lag;
    ai.treadmill = PLUMB_TREADMILL_OFF;
    ai.ground = &ground;
    plumb_analysis* a = nullptr;
    plumb_message e{};
    const plumb_status st = c.analysis_create(m, &ai, &cd, &a, &e);
    EXPECT_EQ(st, PLUMB_OK) << e.text;
    if (st != PLUMB_OK) return std::string();
    plumb_analysis_summary sum{};
    sum.struct_size = sizeof sum;
    c.analysis_get_summary(a, &sum);
    const std::string kind = sum.filter_kind;
    for (uint32_t f = 0; f < sum.frame_count; ++f) {
      Row r;
      r.v.resize(3 * Humanoid::kJoints);
      plumb_frame_result res{};
      res.struct_size = sizeof res;
      res.joint_capacity = Humanoid::kJoints;
      res.joint_velocity_mps = r.v.data();
      EXPECT_EQ(c.analysis_get_frame(a, f, &res), PLUMB_OK);
      for (int d = 0; d < 3; ++d) {
        r.acc[d] = res.com_acceleration_mps2[d];
        r.fl[d] = res.left_foot.force_n[d];
        r.fr[d] = res.right_foot.force_n[d];
      }
      r.score = res.score;
      r.valid = res.valid;
      rows->push_back(r);
    }
    c.analysis_destroy(a);
    return kind;
  };
  for (uint32_t lag : {0u, 6u}) {
    std::vector<Row> loop, plain, ref;
    const std::string kind = run(clip.desc(true), lag, &loop);
    run(clip.desc(false), lag, &plain);
    run(three.desc(false), lag, &ref);
    ASSERT_EQ(loop.size(), clip.frames);
    ASSERT_EQ(ref.size(), three.frames);
    EXPECT_NE(kind.find(", loop, root motion"), std::string::npos) << kind;
    double err_loop = 0, err_plain = 0, err_force = 0, err_score = 0;
    for (size_t k = 0; k < clip.frames; ++k) {
      const Row& r = ref[clip.frames + k];
      ASSERT_TRUE(loop[k].valid & PLUMB_VALID_COM_ACCELERATION) << "lag " << lag << " frame " << k;
      EXPECT_EQ(loop[k].valid, r.valid) << "lag " << lag << " frame " << k;
      for (int d = 0; d < 3; ++d) {
        err_loop = std::max(err_loop, std::fabs(loop[k].acc[d] - r.acc[d]));
        if (k < 10) err_plain = std::max(err_plain, std::fabs(plain[k].acc[d] - r.acc[d]));
        err_force = std::max({err_force, std::fabs(loop[k].fl[d] - r.fl[d]), std::fabs(loop[k].fr[d] - r.fr[d])});
      }
      for (size_t i = 0; i < loop[k].v.size(); ++i) err_loop = std::max(err_loop, std::fabs(loop[k].v[i] - r.v[i]));
      if (std::isfinite(r.score) || std::isfinite(loop[k].score))
        err_score = std::max(err_score, std::fabs(loop[k].score - r.score));
    }
    std::printf("[figure] real-time loop, lag %u: worst |loop - endless motion| %.3g (velocities m/s, CoM "
                "acceleration m/s^2), ground force %.3g N, frame score %.3g; no loop, first 10 frames: %.3g m/s^2 "
                "(bounce %.3g m/s^2)\n",
                lag, err_loop, err_force, err_score, err_plain, amp * w * w);
    EXPECT_LT(err_loop, 1e-9 * 100) << lag;  // 1e-9 of the cm-scale inputs, in SI
    EXPECT_LT(err_force, 1e-6) << lag;
    EXPECT_LT(err_score, 1e-9) << lag;
    EXPECT_GT(err_plain, 100 * std::max(err_loop, 1e-12)) << lag;
  }
  c.model_destroy(m);
}

// The clip score wraps its stencils and windows over the seam too. A "loop"
// that does not close: the root bounces 5 cm as cos over 1.5 periods, so it
// jumps 10 cm (cos 0 = 1 after cos 3 pi = -1) between the last frame and the
// first. With the flag the kinematic_noise residual at the seam is that of a
// step h = 10 cm under the fourth difference (1, -4, 6, -4, 1) / sqrt(70):
// at most |6 - 4 + 1| h = 3 h, 35.9 mm (the residual is held at its peak
// over the window, so the end frames show it; the smooth bounce adds < 0.01
// mm); without the flag the stencils are clamped inside and the seam unseen.
TEST(LoopAnalysis, ClipScoreSeesAPopAtTheSeam) {
  Session s;
  const plumb_core_v1& c = s.core();
  LoopClip clip(120);
  const double amp = 0.05, dt = 1 / kRate, w = 2 * kPi * 1.5 / (clip.frames * dt);
  for (size_t k = 0; k < clip.frames; ++k) clip.root[3 * k + 1] = 95 + 100 * amp * std::cos(w * k * dt);
  plumb_model_create_info info = clip.h.info(70);
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
  auto noise = [&](bool loop, std::vector<double>* out) {
    plumb_analysis* a = nullptr;
    plumb_message e{};
    const plumb_clip_desc cd = clip.desc(loop);
    ASSERT_EQ(c.analysis_create(m, nullptr, &cd, &a, &e), PLUMB_OK) << e.text;
    for (uint32_t f = 0; f < clip.frames; ++f) {
      plumb_frame_result r{};
      r.struct_size = sizeof r;
      ASSERT_EQ(c.analysis_get_frame(a, f, &r), PLUMB_OK);
      const plumb_criterion_score& k = r.criteria[PLUMB_CRITERION_KINEMATIC_NOISE];
      out->push_back(k.assessable ? k.value : std::nan(""));
    }
    c.analysis_destroy(a);
  };
  std::vector<double> loop, plain;
  noise(true, &loop);
  noise(false, &plain);
  ASSERT_EQ(loop.size(), clip.frames);
  const double step_mm = 3 * 2 * amp / std::sqrt(70.0) * 1000;
  const double seam_loop = std::max(loop.front(), loop.back());
  const double seam_plain = std::max(plain.front(), plain.back());
  const double middle = loop[clip.frames / 2];
  std::printf("[figure] pop of %.0f mm at the seam: kinematic_noise at the end frames %.2f mm (loop) vs %.3f mm "
              "(no loop); mid-cycle %.3f mm; expected %.1f mm\n",
              2 * amp * 1000, seam_loop, seam_plain, middle, step_mm);
  EXPECT_NEAR(seam_loop, step_mm, 0.5);
  EXPECT_LT(seam_plain, 1.0);
  EXPECT_LT(middle, 1.0);
  c.model_destroy(m);
}
