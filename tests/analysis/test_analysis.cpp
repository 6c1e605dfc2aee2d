// Whole-clip analysis through the ABI against closed-form cases: a body at
// rest carries exactly its weight, split by the lever rule; a body in free
// fall needs no ground reaction and leaves no residual; bad clips are refused
// with a reason.
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../abi/plugin_fixture.h"
#include "test_skeletons.h"

using namespace plumb_test;

namespace {

constexpr double g = 9.81;

struct ClipData {
  int n;
  size_t frames;
  std::vector<double> t, root, rot;
  std::vector<uint8_t> excluded;
  ClipData(int joints, size_t f, double rate) : n(joints), frames(f), t(f), root(3 * f), rot(4 * f * joints, 0.0) {
    for (size_t k = 0; k < f; ++k) {
      t[k] = k / rate;
      for (int j = 0; j < joints; ++j) rot[4 * (k * joints + j)] = 1;
    }
  }
  plumb_clip_desc desc() const {
    plumb_clip_desc d{};
    d.struct_size = sizeof d;
    d.frame_count = static_cast<uint32_t>(frames);
    d.times_s = t.data();
    d.root_translations = root.data();
    d.rotations = rot.data();
    d.excluded = excluded.empty() ? nullptr : excluded.data();
    return d;
  }
};

struct Results {
  std::vector<double> force, moment;
  plumb_frame_result r{};
  explicit Results(int n) : force(3 * n), moment(3 * n) {
    r.struct_size = sizeof r;
    r.joint_capacity = n;
    r.joint_force_n = force.data();
    r.joint_moment_nm = moment.data();
  }
};

}  // namespace

TEST(Analysis, StandingStillCarriesTheWeightSplitByTheLeverRule) {
  Session s;
  const plumb_core_v1& c = s.core();
  Humanoid h;
  const double mass = 70.0;
  plumb_model_create_info info = h.info(mass);
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
  ClipData clip(h.kJoints, 200, 100.0);
  for (size_t k = 0; k < clip.frames; ++k) clip.root[3 * k + 1] = 95;  // cm, Y up
  plumb_clip_desc cd = clip.desc();
  plumb_analysis* a = nullptr;
  ASSERT_EQ(c.analysis_create(m, nullptr, &cd, &a, &msg), PLUMB_OK) << msg.text;
  plumb_analysis_summary sum{};
  sum.struct_size = sizeof sum;
  ASSERT_EQ(c.analysis_get_summary(a, &sum), PLUMB_OK);
  EXPECT_EQ(sum.frame_count, 200u);
  EXPECT_STREQ(sum.contact_points, "heel+toe");
  Results res(h.kJoints);
  for (uint32_t f : {0u, 50u, 100u, 199u}) {
    ASSERT_EQ(c.analysis_get_frame(a, f, &res.r), PLUMB_OK);
    ASSERT_TRUE(res.r.valid & PLUMB_VALID_GROUND_REACTION);
    ASSERT_TRUE(res.r.left_foot.in_contact && res.r.right_foot.in_contact) << "frame " << f;
    // Host axes: y is up. Total = M g exactly (static), 1e-6 relative.
    const double total = res.r.left_foot.force_n[1] + res.r.right_foot.force_n[1];
    EXPECT_NEAR(total, mass * g, 1e-6 * mass * g) << "frame " << f;
    // The rig is left/right symmetric: the lever rule gives half each.
    EXPECT_NEAR(res.r.left_foot.force_n[1], mass * g / 2, 1e-3 * mass * g) << "frame " << f;
    for (int d : {0, 2}) EXPECT_NEAR(res.r.left_foot.force_n[d] + res.r.right_foot.force_n[d], 0, 1e-6);
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(res.r.root_residual_force_n[d], 0, 1e-6 * mass * g) << "residual force, frame " << f;
      EXPECT_NEAR(res.r.root_residual_moment_nm[d], 0, 1e-5 * mass * g) << "residual moment, frame " << f;
    }
    // Each centre of pressure lies under its foot, on the ground.
    EXPECT_GT(res.r.left_foot.cop_m[0], 0.0) << "left foot is at +x in this rig";
    EXPECT_LT(res.r.right_foot.cop_m[0], 0.0);
  }
  // The left hip carries the left leg's weight... minus what the ground
  // pushes up: F_hip (parent on child) = m_leg g (up) - GRF_left.
  uint32_t hip = 0;
  ASSERT_EQ(c.model_find_joint(m, "LeftUpLeg", &hip), PLUMB_OK);
  c.analysis_get_frame(a, 100, &res.r);
  double leg_mass = 0;
  plumb_model_info mi{};
  mi.struct_size = sizeof mi;
  c.model_get_info(m, &mi);
  for (uint32_t k = 0; k < mi.segment_count; ++k) {
    plumb_segment_info si{};
    si.struct_size = sizeof si;
    c.model_get_segment(m, k, &si);
    if (si.side == PLUMB_SIDE_LEFT &&
        (si.kind == PLUMB_SEGMENT_THIGH || si.kind == PLUMB_SEGMENT_SHANK || si.kind == PLUMB_SEGMENT_FOOT))
      leg_mass += si.mass_kg;
  }
  EXPECT_NEAR(res.force[3 * hip + 1], leg_mass * g - res.r.left_foot.force_n[1], 1e-6 * mass * g);
  c.analysis_destroy(a);
  c.model_destroy(m);
}

// Kneeling at rest on the left knee, the right foot flat in front (the
// test humanoid: left knee down, left shank and foot raised behind, right
// thigh horizontal, trunk leaning 30 degrees forward, arms forward). The
// knee is a contact (plumb_frame_result.contacts) that carries part of the
// weight; the right foot carries the rest: total = M g (1e-6) with no
// residual, and the loads balance about the CoM (their weighted mean point
// is under the CoM, 1e-6 m): the lever rule between the knee and the foot.
// The left knee joint then passes the ground's push on the shank to the
// thigh: F_knee (thigh on shank) = m_shank+foot g - F_ground,knee (1e-6).
TEST(Analysis, KneelingAtRestCarriesTheWeightOnKneeAndFoot) {
  Session s;
  const plumb_core_v1& c = s.core();
  Humanoid h;
  const double mass = 70.0;
  plumb_model_create_info info = h.info(mass);
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
  ClipData clip(h.kJoints, 200, 100.0);
  const double q45 = std::sqrt(0.5), s15 = std::sin(M_PI / 12), c15 = std::cos(M_PI / 12);
  struct Turn {
    const char* joint;
    double w, x, y, z;
  } turns[] = {{"LeftLeg", q45, q45, 0, 0},      {"LeftFoot", q45, q45, 0, 0},     // about X: shank back, foot up
               {"RightUpLeg", q45, -q45, 0, 0},  {"RightLeg", q45, q45, 0, 0},     // thigh forward, shank down
               {"Spine", c15, s15, 0, 0},                                          // lean 30 degrees forward
               {"LeftArm", q45, 0, -q45, 0},     {"RightArm", q45, 0, q45, 0}};    // arms forward
  for (size_t k = 0; k < clip.frames; ++k) {
    clip.root[3 * k + 1] = 51;  // cm: hips 47 cm high, the left knee centre 5 cm above the floor
    for (const Turn& t : turns) {
      uint32_t j = 0;
      ASSERT_EQ(c.model_find_joint(m, t.joint, &j), PLUMB_OK) << t.joint;
      double* q = &clip.rot[4 * (k * h.kJoints + j)];
      q[0] = t.w, q[1] = t.x, q[2] = t.y, q[3] = t.z;
    }
  }
  plumb_clip_desc cd = clip.desc();
  plumb_analysis* a = nullptr;
  ASSERT_EQ(c.analysis_create(m, nullptr, &cd, &a, &msg), PLUMB_OK) << msg.text;
  uint32_t knee = 0;
  ASSERT_EQ(c.model_find_joint(m, "LeftLeg", &knee), PLUMB_OK);
  double shank_foot = 0;
  plumb_model_info mi{};
  mi.struct_size = sizeof mi;
  c.model_get_info(m, &mi);
  for (uint32_t k = 0; k < mi.segment_count; ++k) {
    plumb_segment_info si{};
    si.struct_size = sizeof si;
    c.model_get_segment(m, k, &si);
    if (si.side == PLUMB_SIDE_LEFT && (si.kind == PLUMB_SEGMENT_SHANK || si.kind == PLUMB_SEGMENT_FOOT))
      shank_foot += si.mass_kg;
  }
  Results res(h.kJoints);
  std::vector<plumb_contact_reaction> contacts(8);
  res.r.contacts = contacts.data();
  res.r.contact_capacity = 8;
  const double weight = mass * g;
  for (uint32_t f : {20u, 100u, 180u}) {
    ASSERT_EQ(c.analysis_get_frame(a, f, &res.r), PLUMB_OK);
    ASSERT_TRUE(res.r.valid & PLUMB_VALID_GROUND_REACTION);
    EXPECT_FALSE(res.r.left_foot.in_contact) << "frame " << f;
    ASSERT_TRUE(res.r.right_foot.in_contact) << "frame " << f;
    ASSERT_EQ(res.r.contact_count, 1u) << "frame " << f;
    const plumb_contact_reaction& k = contacts[0];
    EXPECT_EQ(k.body_point, PLUMB_ROLE_KNEE_L);
    const double* foot = res.r.right_foot.force_n;
    EXPECT_GT(k.force_n[1], 0.1 * weight) << "frame " << f;
    EXPECT_GT(foot[1], 0.1 * weight) << "frame " << f;
    EXPECT_NEAR(k.force_n[1] + foot[1], weight, 1e-6 * weight) << "frame " << f;
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(res.r.root_residual_force_n[d], 0, 1e-6 * weight) << "frame " << f;
      EXPECT_NEAR(res.r.root_residual_moment_nm[d], 0, 1e-5 * weight) << "frame " << f;
    }
    for (int d : {0, 2}) {
      const double mean = (k.force_n[1] * k.point_m[d] + foot[1] * res.r.right_foot.cop_m[d]) / weight;
      EXPECT_NEAR(mean, res.r.com_position_m[d], 1e-6) << "frame " << f << " axis " << d;
    }
    EXPECT_NEAR(res.force[3 * knee + 1], shank_foot * g - k.force_n[1], 1e-6 * weight) << "frame " << f;
    if (f == 100)
      std::printf("[figure] kneeling at rest: knee %.1f N (%.1f %% of M g) at (%.3f, %.3f), right foot %.1f N\n",
                  k.force_n[1], 100 * k.force_n[1] / weight, k.point_m[0], k.point_m[2], foot[1]);
  }
  c.analysis_destroy(a);
  c.model_destroy(m);
}

TEST(Analysis, FreeFallNeedsNoGroundReaction) {
  Session s;
  const plumb_core_v1& c = s.core();
  Humanoid h;
  const double mass = 70.0;
  plumb_model_create_info info = h.info(mass);
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
  ClipData clip(h.kJoints, 120, 120.0);
  for (size_t k = 0; k < clip.frames; ++k) {
    const double t = clip.t[k];
    clip.root[3 * k + 0] = 100.0 * 1.5 * t;                // drifting forward at 1.5 m/s
    clip.root[3 * k + 1] = 1000.0 - 100.0 * 0.5 * g * t * t;  // cm: falling from 10 m
  }
  plumb_ground ground{};
  ground.struct_size = sizeof ground;
  ground.normal[1] = 1;  // the floor at y = 0, far below
  plumb_analysis_info ai{};
  ai.struct_size = sizeof ai;
  ai.ground = &ground;
  plumb_clip_desc cd = clip.desc();
  plumb_analysis* a = nullptr;
  ASSERT_EQ(c.analysis_create(m, &ai, &cd, &a, &msg), PLUMB_OK) << msg.text;
  Results res(h.kJoints);
  for (uint32_t f = 0; f < clip.frames; f += 7) {
    ASSERT_EQ(c.analysis_get_frame(a, f, &res.r), PLUMB_OK);
    EXPECT_FALSE(res.r.left_foot.in_contact || res.r.right_foot.in_contact) << "frame " << f;
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(res.r.left_foot.force_n[d], 0.0);
      // Filtfilt passes a parabola through (up to its recursion's rounding:
      // measured 1.1e-4 M g at the last frame, under 5e-6 M g inside), so
      // a = g and nothing is demanded of the ground: 2e-4 M g.
      EXPECT_NEAR(res.r.root_residual_force_n[d], 0, 2e-4 * mass * g) << "frame " << f;
      EXPECT_NEAR(res.force[3 * 1 + d], 0, 2e-4 * mass * g) << "hip force in free fall, frame " << f;
    }
    EXPECT_NEAR(res.r.com_acceleration_mps2[1], -g, 2e-3);
  }
  c.analysis_destroy(a);
  c.model_destroy(m);
}

TEST(Analysis, BadClipsAreRefusedWithAReason) {
  Session s;
  const plumb_core_v1& c = s.core();
  Humanoid h;
  plumb_model_create_info info = h.info();
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK);
  plumb_analysis* a = nullptr;
  ClipData clip(h.kJoints, 50, 100.0);
  for (size_t k = 0; k < clip.frames; ++k) clip.root[3 * k + 1] = 95;
  plumb_clip_desc cd = clip.desc();
  EXPECT_EQ(c.analysis_create(m, nullptr, nullptr, &a, &msg), PLUMB_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(c.analysis_create(nullptr, nullptr, &cd, &a, &msg), PLUMB_ERROR_INVALID_HANDLE);
  ClipData gap = clip;
  gap.excluded.assign(50, 0);
  gap.excluded[20] = 1;
  cd = gap.desc();
  EXPECT_LT(c.analysis_create(m, nullptr, &cd, &a, &msg), 0);
  EXPECT_NE(std::string(msg.text).find("frame 20 is excluded"), std::string::npos) << msg.text;
  ClipData uneven = clip;
  uneven.t[30] += 0.004;
  cd = uneven.desc();
  EXPECT_LT(c.analysis_create(m, nullptr, &cd, &a, &msg), 0);
  EXPECT_NE(std::string(msg.text).find("uniform frame rate"), std::string::npos) << msg.text;
  ClipData nanq = clip;
  nanq.rot[4 * (10 * h.kJoints + 3)] = std::nan("");
  cd = nanq.desc();
  EXPECT_EQ(c.analysis_create(m, nullptr, &cd, &a, &msg), PLUMB_ERROR_INVALID_POSE);
  EXPECT_NE(std::string(msg.text).find("frame 10: joint 3 'LeftFoot'"), std::string::npos) << msg.text;
  plumb_analysis_info ai{};
  ai.struct_size = sizeof ai;
  ai.cutoff_hz = 80;  // above Nyquist at 100 Hz
  cd = clip.desc();
  EXPECT_LT(c.analysis_create(m, &ai, &cd, &a, &msg), 0);
  EXPECT_NE(std::string(msg.text).find("half the frame rate"), std::string::npos) << msg.text;
  // A declared ground that is not a plane plumb can use: refused, with why
  // (the validator's ground is checked by the same function).
  {
    struct Bad {
      double point[3], normal[3];
      const char* why;
    } bad[] = {{{0, 0, 0}, {0, 0, 0}, "plane normal is zero"},
               {{0, std::nan(""), 0}, {0, 1, 0}, "must be finite"},
               {{0, 0, 0}, {0, INFINITY, 0}, "must be finite"},
               {{0, 2e9, 0}, {0, 1, 0}, "beyond plumb's range"},  // cm: 2e7 m
               {{0, 0, 0}, {0, -1, 0}, "points down"}};
    for (const Bad& b : bad) {
      plumb_ground g{};
      g.struct_size = sizeof g;
      g.kind = PLUMB_GROUND_PLANE;
      for (int d = 0; d < 3; ++d) g.point[d] = b.point[d], g.normal[d] = b.normal[d];
      plumb_analysis_info gi{};
      gi.struct_size = sizeof gi;
      gi.ground = &g;
      cd = clip.desc();
      EXPECT_EQ(c.analysis_create(m, &gi, &cd, &a, &msg), PLUMB_ERROR_INVALID_ARGUMENT) << b.why;
      EXPECT_NE(std::string(msg.text).find(b.why), std::string::npos) << msg.text;
      EXPECT_NE(std::string(msg.text).find("analysis_create: ground"), std::string::npos) << msg.text;
    }
  }
  // Leading/trailing exclusions are fine.
  ClipData ends = clip;
  ends.excluded.assign(50, 0);
  ends.excluded[0] = ends.excluded[49] = 1;
  cd = ends.desc();
  ASSERT_EQ(c.analysis_create(m, nullptr, &cd, &a, &msg), PLUMB_OK) << msg.text;
  Results res(h.kJoints);
  ASSERT_EQ(c.analysis_get_frame(a, 0, &res.r), PLUMB_OK);
  EXPECT_EQ(res.r.valid, static_cast<uint32_t>(PLUMB_VALID_POSE)) << "excluded frame: pose only";
  EXPECT_EQ(c.analysis_get_frame(a, 50, &res.r), PLUMB_ERROR_OUT_OF_RANGE);
  plumb_gait_event ev{};
  ev.struct_size = sizeof ev;
  EXPECT_EQ(c.analysis_get_event(a, 1000, &ev), PLUMB_ERROR_OUT_OF_RANGE);
  c.analysis_destroy(a);
  // A kinematics-only model cannot be analysed.
  Chain chain;
  plumb_model_create_info ci = chain.info(si_z_up());
  plumb_model* km = nullptr;
  ASSERT_EQ(c.model_create(&ci, &km, &msg), PLUMB_OK);
  ClipData kc(3, 10, 100);
  cd = kc.desc();
  EXPECT_LT(c.analysis_create(km, nullptr, &cd, &a, &msg), 0);
  EXPECT_NE(std::string(msg.text).find("kinematics-only"), std::string::npos) << msg.text;
  c.model_destroy(km);
  c.model_destroy(m);
}

// Which ground floating and penetration are judged against, and what the
// analysis notes (plumb_analysis_summary 1.1, analysis_get_note). Standing
// on the file's floor: the file's plane. The same clip with the root at the
// file's origin (a root-centred file: the floor 95 cm below, the hips 4 cm
// below the plane): that plane lies above the hips, so it is no floor; the
// clip's own ground is used and noted, and the clip scores as it does
// standing on the file's floor. A host built against 1.0 passes the summary
// up to `score`: served, nothing written past it.
TEST(Analysis, AFilePlaneAboveTheHipsIsNotTheFloor) {
  Session s;
  const plumb_core_v1& c = s.core();
  ASSERT_GE(c.struct_size, offsetof(plumb_core_v1, analysis_get_note) + sizeof c.analysis_get_note);
  Humanoid h;
  plumb_model_create_info info = h.info();
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
  auto run = [&](double root_y_cm, const plumb_ground* ground, plumb_analysis** a) {
    ClipData clip(h.kJoints, 200, 100.0);
    for (size_t k = 0; k < clip.frames; ++k) clip.root[3 * k + 1] = root_y_cm;
    const plumb_clip_desc cd = clip.desc();
    plumb_analysis_info ai{};
    ai.struct_size = sizeof ai;
    ai.ground = ground;
    EXPECT_EQ(c.analysis_create(m, &ai, &cd, a, &msg), PLUMB_OK) << msg.text;
    plumb_analysis_summary sum{};
    sum.struct_size = sizeof sum;
    EXPECT_EQ(c.analysis_get_summary(*a, &sum), PLUMB_OK);
    return sum;
  };
  auto notes = [&](plumb_analysis* a, uint32_t count) {
    std::string all;
    for (uint32_t i = 0; i < count; ++i) {
      const char* t = nullptr;
      EXPECT_EQ(c.analysis_get_note(a, i, &t), PLUMB_OK);
      all += t ? t : "(null)";
      all += "\n";
    }
    const char* t = "x";
    EXPECT_EQ(c.analysis_get_note(a, count, &t), PLUMB_ERROR_OUT_OF_RANGE);
    EXPECT_EQ(t, nullptr);
    EXPECT_EQ(c.analysis_get_note(a, 0, nullptr), PLUMB_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(c.analysis_get_note(nullptr, 0, &t), PLUMB_ERROR_INVALID_HANDLE);
    return all;
  };
  plumb_analysis* on_floor = nullptr;
  const plumb_analysis_summary a = run(95, nullptr, &on_floor);
  EXPECT_EQ(a.score_ground, PLUMB_SCORE_GROUND_FILE);
  EXPECT_EQ(a.score_ground_height_m, 0.0);
  EXPECT_EQ(notes(on_floor, a.note_count).find("above the hips"), std::string::npos);
  plumb_analysis* centred = nullptr;
  const plumb_analysis_summary b = run(0, nullptr, &centred);
  EXPECT_EQ(b.score_ground, PLUMB_SCORE_GROUND_ESTIMATED);
  // The soles rest 95 cm below the root; the ground estimated there.
  EXPECT_NEAR(b.score_ground_height_m, a.ground_height_m - 0.95, 1e-6);
  EXPECT_NEAR(b.ground_height_m, a.ground_height_m - 0.95, 1e-6);
  const std::string said = notes(centred, b.note_count);
  EXPECT_NE(said.find("that plane lies above the hips (their median height on it -0.040 m"), std::string::npos)
      << said;
  EXPECT_EQ(b.score.verdict, a.score.verdict);
  EXPECT_NEAR(b.score.score, a.score.score, 1e-9);
  for (int k = 0; k < PLUMB_CRITERION_COUNT; ++k)
    EXPECT_NEAR(b.score.criteria[k].score, a.score.criteria[k].score, 1e-9) << "criterion " << k;
  // The floor declared where the feet are: judged against it, nothing noted.
  plumb_ground g{};
  g.struct_size = sizeof g;
  g.kind = PLUMB_GROUND_PLANE;
  g.point[1] = -95;
  g.normal[1] = 1;
  plumb_analysis* declared = nullptr;
  const plumb_analysis_summary d = run(0, &g, &declared);
  EXPECT_EQ(d.score_ground, PLUMB_SCORE_GROUND_DECLARED);
  EXPECT_NEAR(d.score_ground_height_m, -0.95, 1e-12);
  EXPECT_EQ(notes(declared, d.note_count).find("ground"), std::string::npos);
  // A 1.0 host: the struct ends at `score`.
  constexpr size_t kV1 = offsetof(plumb_analysis_summary, score_ground);
  std::vector<unsigned char> buf(sizeof(plumb_analysis_summary) + 16, 0xAB);
  plumb_analysis_summary* old = reinterpret_cast<plumb_analysis_summary*>(buf.data());
  old->struct_size = static_cast<uint32_t>(kV1);
  ASSERT_EQ(c.analysis_get_summary(centred, old), PLUMB_OK);
  EXPECT_EQ(old->frame_count, 200u);
  EXPECT_EQ(old->score.score, b.score.score);
  for (size_t i = kV1; i < buf.size(); ++i) ASSERT_EQ(buf[i], 0xAB) << "byte " << i << " written past a 1.0 summary";
  old->struct_size = static_cast<uint32_t>(kV1 - 1);
  EXPECT_EQ(c.analysis_get_summary(centred, old), PLUMB_ERROR_STRUCT_SIZE);
  c.analysis_destroy(on_floor);
  c.analysis_destroy(centred);
  c.analysis_destroy(declared);
  c.model_destroy(m);
}

TEST(Realtime, StandingStillCarriesTheWeightAtEveryLag) {
  // The same closed form through validator_step: once the filter and the
  // contact detector have warmed up, both feet carry M g and nothing is left
  // at the root.
  Session s;
  const plumb_core_v1& c = s.core();
  Humanoid h;
  const double mass = 70.0;
  plumb_model_create_info info = h.info(mass);
  plumb_model* m = nullptr;
  plumb_message msg{};
  ASSERT_EQ(c.model_create(&info, &m, &msg), PLUMB_OK) << msg.text;
  for (uint32_t lag : {0u, 1u, 5u}) {
    plumb_validator_create_info vi{};
    vi.struct_size = sizeof vi;
    vi.lag_frames = lag;
    vi.frame_rate_hz = 100;
    vi.output_frame = PLUMB_OUTPUT_HOST_AXES;
    plumb_validator* v = nullptr;
    ASSERT_EQ(c.validator_create(m, &vi, &v, &msg), PLUMB_OK) << msg.text;
    std::vector<double> rot(4 * h.kJoints, 0.0);
    for (int j = 0; j < h.kJoints; ++j) rot[4 * j] = 1;
    Results res(h.kJoints);
    plumb_pose p{};
    p.struct_size = sizeof p;
    p.joint_count = h.kJoints;
    p.rotations = rot.data();
    p.root_translation[1] = 95;
    int with_loads = 0;
    for (int f = 0; f < 100; ++f) {
      p.time_s = f / 100.0;
      ASSERT_EQ(c.validator_step(v, &p, &res.r), PLUMB_OK) << c.validator_last_error(v);
      if (!(res.r.valid & PLUMB_VALID_JOINT_LOADS)) continue;
      ++with_loads;
      EXPECT_EQ(res.r.frame, f - static_cast<int>(lag));
      ASSERT_TRUE(res.r.left_foot.in_contact && res.r.right_foot.in_contact) << "lag " << lag << " frame " << f;
      EXPECT_NEAR(res.r.left_foot.force_n[1] + res.r.right_foot.force_n[1], mass * g, 1e-6 * mass * g);
      EXPECT_NEAR(res.r.left_foot.force_n[1], mass * g / 2, 1e-3 * mass * g);
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(res.r.root_residual_force_n[d], 0, 1e-6 * mass * g);
    }
    EXPECT_GT(with_loads, 80) << "lag " << lag << ": loads appear once the detector has decided";
    c.validator_destroy(v);
  }
  c.model_destroy(m);
}

namespace {
struct Terrain {
  int calls = 0;
  double last_point[3] = {0, 0, 0};
  static double height(void* user, const double point[3], double normal_out[3]) {
    auto* t = static_cast<Terrain*>(user);
    ++t->calls;
    for (int i = 0; i < 3; ++i) t->last_point[i] = point[i];
    normal_out[0] = 0;
    normal_out[1] = 1;  // host Y up
    normal_out[2] = 0;
    return 1.0;  // cm: a floor 1 cm up
  }
};
}  // namespace

TEST(Realtime, HostHeightQueryPlacesTheCentreOfPressure) {
  Session s;
  const plumb_core_v1& c = s.core();
  Humanoid h;
  plumb_model_create_info info = h.info(70.0);
  plumb_model* m = nullptr;
  ASSERT_EQ(c.model_create(&info, &m, nullptr), PLUMB_OK);
  Terrain terrain;
  plumb_ground g{};
  g.struct_size = sizeof g;
  g.kind = PLUMB_GROUND_HEIGHT_QUERY;
  g.height = &Terrain::height;
  g.height_user = &terrain;
  plumb_validator_create_info vi{};
  vi.struct_size = sizeof vi;
  vi.lag_frames = 2;
  vi.frame_rate_hz = 100;
  vi.output_frame = PLUMB_OUTPUT_HOST_AXES;
  vi.ground = &g;
  plumb_validator* v = nullptr;
  ASSERT_EQ(c.validator_create(m, &vi, &v, nullptr), PLUMB_OK);
  std::vector<double> rot(4 * h.kJoints, 0.0);
  for (int j = 0; j < h.kJoints; ++j) rot[4 * j] = 1;
  Results res(h.kJoints);
  plumb_pose p{};
  p.struct_size = sizeof p;
  p.joint_count = h.kJoints;
  p.rotations = rot.data();
  p.root_translation[1] = 95;
  for (int f = 0; f < 60; ++f) {
    p.time_s = f / 100.0;
    ASSERT_EQ(c.validator_step(v, &p, &res.r), PLUMB_OK);
  }
  ASSERT_TRUE(res.r.valid & PLUMB_VALID_GROUND_REACTION);
  EXPECT_GT(terrain.calls, 0);
  EXPECT_GT(terrain.last_point[1], 50.0) << "queried under the CoM, in host units (cm)";
  EXPECT_NEAR(res.r.left_foot.cop_m[1], 0.01, 1e-9) << "the CoP lies on the host's terrain";
  c.validator_destroy(v);
  c.model_destroy(m);
}
