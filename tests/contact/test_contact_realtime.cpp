// The real-time velocity detector: same results as the offline method, frame
// t - lag, fixed size, no allocation.
#include "alloc_counter.h"
#include "contact_test_util.h"

using namespace contact_test;
using namespace plumb;

namespace {

RealtimeContactConfig config_from(const ContactModel& cm, const ContactResult& r) {
  RealtimeContactConfig c;
  c.points = r.points;
  c.velocity.confirm_frames = r.confirm_frames;
  c.ground = r.ground.plane;
  c.belt_velocity = r.frame.belt_velocity;
  c.learn_rest_levels = false;  // the offline levels: the same decisions
  for (int f = 0; f < 2; ++f)
    for (int p = 0; p < 3; ++p) {
      c.rest_level_m[f][p] = r.rest_level_m[f][p];
      c.nominal_height_m[f][p] = cm.foot[f].nominal_height_m[p];
    }
  return c;
}

struct Streamed {
  std::vector<uint8_t> contact[2];
  std::vector<GaitEvent> events;
  int late = 0;  // outputs not at newest - lag
  long allocations = 0;
};

Streamed stream(const ClipTrajectories& clip, const RealtimeContactConfig& cfg) {
  Streamed s;
  const size_t n = clip.frames();
  for (int f = 0; f < 2; ++f) s.contact[f].assign(n, 255);
  RealtimeContactDetector det;
  det.configure(cfg);
  auto take = [&](const RealtimeContactFrame& o) {
    const size_t i = static_cast<size_t>(o.frame);
    for (int f = 0; f < 2; ++f) {
      s.contact[f][i] = o.contact[f];
      if (o.event[f] >= 0) {
        GaitEvent e;
        e.foot = f;
        e.side = foot_side(f);
        e.kind = static_cast<GaitEventKind>(o.event[f]);
        e.frame = clip.first_frame + o.frame;
        e.time_s = o.time_s;
        e.point = static_cast<FootPoint>(o.point[f]);
        s.events.push_back(e);
      }
    }
  };
  RealtimeContactFrame out;
  long news = 0;
  for (size_t t = 0; t < n; ++t) {
    FootWorld feet[2] = {clip.feet[0][t], clip.feet[1][t]};
    count_allocations(true);
    const bool ready = det.step(clip.time_s[t], feet, &out);
    count_allocations(false);
    news += allocations();
    if (ready) {
      if (out.frame != static_cast<int64_t>(t) - det.lag()) ++s.late;
      take(out);
    } else if (static_cast<int64_t>(t) >= det.lag()) {
      ++s.late;
    }
  }
  for (;;) {
    count_allocations(true);
    const bool more = det.flush(&out);
    count_allocations(false);
    news += allocations();
    if (!more) break;
    take(out);
  }
  s.allocations = news;
  return s;
}

void expect_same(const ContactResult& r, const Streamed& s, size_t n) {
  for (int f = 0; f < 2; ++f) {
    int diff = 0;
    for (size_t i = 0; i < n; ++i) diff += r.contact[f][i] != s.contact[f][i];
    EXPECT_EQ(diff, 0) << foot_name(f);
  }
  ASSERT_EQ(s.events.size(), r.events.size());
  for (size_t i = 0; i < r.events.size(); ++i) {
    // Streamed events come frame by frame, left before right: the offline order.
    EXPECT_EQ(s.events[i].frame, r.events[i].frame) << i;
    EXPECT_EQ(s.events[i].foot, r.events[i].foot) << i;
    EXPECT_EQ(s.events[i].kind, r.events[i].kind) << i;
    EXPECT_EQ(s.events[i].point, r.events[i].point) << i;
    EXPECT_EQ(s.events[i].time_s, r.events[i].time_s) << i;
  }
}

ContactOptions velocity_only() {
  ContactOptions o;
  o.auto_method = false;
  o.method = ContactMethod::kVelocity;
  o.body_contacts = false;
  return o;
}

}  // namespace

TEST(ContactRealtime, AllocationCounterWorks) {
  count_allocations(true);
  int* p = new int(1);
  count_allocations(false);
  EXPECT_GE(allocations(), 1);
  delete p;
}

TEST(ContactRealtime, SameAsOfflineOnTheSyntheticGait) {
  const SyntheticGait g = make_gait(GaitMode::kOverground);
  const ContactResult r = detect_contacts(g.cm, g.clip, velocity_only());
  ASSERT_TRUE(r.ok);
  const Streamed s = stream(g.clip, config_from(g.cm, r));
  EXPECT_EQ(s.late, 0);
  EXPECT_EQ(s.allocations, 0);
  expect_same(r, s, g.clip.frames());
}

TEST(ContactRealtime, SameAsOfflineOnATreadmillInTheBeltFrame) {
  const SyntheticGait g = make_gait(GaitMode::kTreadmill);
  const ContactResult r = detect_contacts(g.cm, g.clip, velocity_only());
  ASSERT_EQ(r.frame.kind, MotionFrameKind::kTreadmill);
  const Streamed s = stream(g.clip, config_from(g.cm, r));
  EXPECT_EQ(s.allocations, 0);
  expect_same(r, s, g.clip.frames());
  // Without the belt the real-time detector misses most contacts.
  RealtimeContactConfig lab = config_from(g.cm, r);
  lab.belt_velocity = Vec3::Zero();
  const Streamed l = stream(g.clip, lab);
  size_t on = 0;
  for (int f = 0; f < 2; ++f) on += static_cast<size_t>(std::count(l.contact[f].begin(), l.contact[f].end(), 1));
  EXPECT_LT(on, g.clip.frames() / 4);
}

// Calls f(file, clip, offline velocity-method result) for each bundled BVH capture.
template <class F>
void for_each_real_clip(F&& f) {
  for (const char* file : {"cmu_131_01_walk.bvh", "cmu_01_01_hops.bvh", "boxing_toes.bvh"}) {
    SCOPED_TRACE(file);
    auto lc = load_bvh_clip(file);
    ASSERT_TRUE(lc);
    const ContactResult r = detect_contacts(lc->cm, lc->clip, velocity_only());
    ASSERT_TRUE(r.ok);
    f(file, lc.get(), r);
  }
}

// Real mocap noise: every frame and event identical on the bundled clips.
TEST(ContactRealtime, SameAsOfflineOnRealClips) {
  for_each_real_clip([](const char*, const LoadedClip* lc, const ContactResult& r) {
    const Streamed s = stream(lc->clip, config_from(lc->cm, r));
    EXPECT_EQ(s.late, 0);
    EXPECT_EQ(s.allocations, 0);
    expect_same(r, s, lc->clip.frames());
  });
}

TEST(ContactRealtime, LagIsTheConfirmationAndResetRestarts) {
  const SyntheticGait g = make_gait(GaitMode::kOverground);
  RealtimeContactConfig c;
  for (int confirm : {1, 3, 5}) {
    c.velocity.confirm_frames = confirm;
    RealtimeContactDetector d;
    d.configure(c);
    EXPECT_EQ(d.lag(), confirm);
    RealtimeContactFrame out;
    int first_output = -1;
    for (size_t t = 0; t < 40; ++t) {
      FootWorld feet[2] = {g.clip.feet[0][t], g.clip.feet[1][t]};
      if (d.step(g.clip.time_s[t], feet, &out) && first_output < 0) {
        first_output = static_cast<int>(t);
        EXPECT_EQ(out.frame, 0);
      }
    }
    EXPECT_EQ(first_output, confirm);  // frame 0 comes out with frame `lag`
    d.reset();
    FootWorld feet[2] = {g.clip.feet[0][0], g.clip.feet[1][0]};
    EXPECT_FALSE(d.step(0.0, feet, &out));  // restarted: nothing yet
  }
  c.velocity.confirm_frames = 0;  // 0 = default
  RealtimeContactDetector d;
  d.configure(c);
  EXPECT_EQ(d.lag(), 3);
  c.velocity.confirm_frames = 1000;
  d.configure(c);
  EXPECT_EQ(d.lag(), contact_rules::kMaxConfirmFrames);
}

// Hysteresis of a one-point set (heel only): the contact starts when the
// speed falls below 0.73 m/s and ends only above 0.73; speeds wandering in the
// 0.39-0.73 band keep the current state.
TEST(ContactRealtime, OnePointSetHysteresis) {
  RealtimeContactConfig c;
  c.points = ContactPointSet::kHeelOnly;
  c.velocity.confirm_frames = 1;
  RealtimeContactDetector d;
  d.configure(c);
  const double dt = 0.01;
  std::vector<double> v;  // speed per frame, along x on the ground
  for (double s : {0.2, 0.6, 0.9, 0.6, 0.45}) v.insert(v.end(), 20, s);
  std::vector<double> pos(v.size(), 0.0);
  for (size_t i = 1; i < v.size(); ++i) pos[i] = pos[i - 1] + v[i] * dt;
  std::vector<int> contact(v.size(), -1);
  RealtimeContactFrame out;
  for (size_t t = 0; t < v.size(); ++t) {
    FootWorld f[2];
    f[0].at(FootPoint::kHeel) = Vec3(pos[t], 0, 0);
    f[1].at(FootPoint::kHeel) = Vec3(0, 1, 0);
    if (d.step(static_cast<double>(t) * dt, f, &out)) contact[static_cast<size_t>(out.frame)] = out.contact[0];
  }
  while (d.flush(&out)) contact[static_cast<size_t>(out.frame)] = out.contact[0];
  EXPECT_EQ(contact[10], 1);  // 0.2: at rest
  EXPECT_EQ(contact[30], 1);  // 0.6: inside the band, still in contact
  EXPECT_EQ(contact[50], 0);  // 0.9 > 0.73: off
  EXPECT_EQ(contact[70], 1);  // fell below 0.73: heel strike
  EXPECT_EQ(contact[90], 1);  // 0.45: in the band
  EXPECT_EQ(contact[99], 1);
  for (int x : contact) EXPECT_NE(x, -1);
}

// OnlineRestLevel against a reference written here from its definition: the
// sample of rank floor(q (n - 1)) among the samples so far, each clamped to
// +-5 cm and rounded to the millimetre; NaN ignored; 0 before any sample.
TEST(ContactRealtime, OnlineRestLevelIsThePercentileOfTheSamplesSoFar) {
  OnlineRestLevel r;
  EXPECT_EQ(r.value(), 0.0);
  std::vector<double> seen;  // clamped, in mm
  uint64_t x = 88172645463325252ull;
  for (int i = 0; i < 3000; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;  // xorshift64
    // Mostly a stance level near +12 mm, a fifth far below or above the clamp.
    double e = 0.012 + 1e-3 * (static_cast<double>(x % 2001) / 100.0 - 10.0);
    if (i % 5 == 0) e = (x >> 20) % 2 ? -0.2 : 0.3;
    if (i == 7) e = std::nan("");
    r.add(e);
    if (std::isfinite(e)) seen.push_back(std::lround(std::clamp(e, -0.05, 0.05) * 1000.0));
    ASSERT_EQ(r.count(), seen.size());
    std::vector<double> s = seen;
    std::sort(s.begin(), s.end());
    const size_t k = static_cast<size_t>(std::floor(contact_rules::kOnlineRestPercentile * (s.size() - 1)));
    ASSERT_NEAR(r.value(), s[k] / 1000.0, 1e-12) << "after " << i + 1 << " samples";
  }
}

// Learnt resting levels on real captures: the detector decides as the
// offline velocity method (which knows the whole clip's levels) on most
// frames, also against a declared floor 4 cm below where the feet rest,
// where resting levels of zero miss much of the stance.
TEST(ContactRealtime, LearntRestLevelsDecideAsTheOfflineMethod) {
  for_each_real_clip([](const char* file, const LoadedClip* lc, const ContactResult& r) {
    const size_t n = lc->clip.frames();
    auto agreement = [&](const RealtimeContactConfig& cfg) {
      const Streamed s = stream(lc->clip, cfg);
      EXPECT_EQ(s.allocations, 0);
      size_t same = 0;
      for (int f = 0; f < 2; ++f)
        for (size_t i = 0; i < n; ++i) same += r.contact[f][i] == s.contact[f][i];
      return static_cast<double>(same) / (2.0 * n);
    };
    RealtimeContactConfig learnt = config_from(lc->cm, r);
    learnt.learn_rest_levels = true;
    const double a = agreement(learnt);
    EXPECT_GT(a, 0.98) << "learnt, on the estimated ground";  // 0.991-1.000 reached
    // The floor declared 4 cm below the estimate (the CMU feet rest 33-47 mm
    // above their file's floor).
    RealtimeContactConfig lower = learnt;
    lower.ground.point -= 0.04 * lower.ground.normal;
    const double b = agreement(lower);
    EXPECT_GT(b, 0.95) << "learnt, the floor 4 cm below";  // 0.960-0.998 reached
    RealtimeContactConfig fixed0 = lower;
    fixed0.learn_rest_levels = false;
    for (auto& foot : fixed0.rest_level_m)
      for (double& v : foot) v = 0;
    const double c = agreement(fixed0);
    RealtimeContactConfig zero_est = fixed0;
    zero_est.ground = learnt.ground;
    const double d = agreement(zero_est);
    std::printf("%s: learnt %.3f, the floor 4 cm below %.3f; levels of zero %.3f, there %.3f\n", file, a, b, d, c);
    EXPECT_GT(b, c + 0.2) << "learning gains little over levels of zero";  // 0.43-0.71 with zeros
    // On the estimated ground zeros are near the levels already (the boxing's
    // feet rest on it: 0.993 with zeros, 0.991 learnt; the walk 0.794, 0.999).
    EXPECT_GE(a, d - 0.01) << "on the estimated ground";
  });
}
