// The real-time filter (filter.h RealtimeFilter): lag semantics, exactness,
// response, effective delay, probe, allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "alloc_counter.h"
#include "filter.h"
#include "rt_helpers.h"
#include "test_signals.h"

using namespace plumb;
using filter_test::kPi;
using filter_test::OwnedFilter;

namespace {

RealtimeDesign design(double rate, uint32_t lag, double fc = 6) {
  RealtimeDesign d;
  EXPECT_TRUE(realtime_design(rate, fc, lag, &d)) << rate << " " << lag;
  return d;
}

}  // namespace

TEST(RealtimeDesign, LagZeroIsCausalButterworthOthersPolynomial) {
  EXPECT_EQ(design(120, 0).kind, RealtimeKind::kButterworth);
  for (uint32_t lag : {1u, 2u, 5u, 16u}) {
    const RealtimeDesign d = design(120, lag);
    EXPECT_EQ(d.kind, RealtimeKind::kPolynomial);
    EXPECT_LE(d.fwd, d.lag);
    EXPECT_LE(d.fwd, d.back);
    EXPECT_GE(d.degree, 2);
  }
  RealtimeDesign d;
  EXPECT_FALSE(realtime_design(120, 60, 3, &d));
  EXPECT_FALSE(realtime_design(0, 6, 3, &d));
  EXPECT_FALSE(realtime_design(120, 6, 1000, &d));
}

TEST(RealtimeDesign, EveryOutputKeepsTheBandWithoutOvershoot) {
  // The design constraints, re-checked from the responses: for value,
  // velocity, acceleration |H| >= 1/sqrt2 up to fc, <= 1.05 everywhere
  // (+1e-9), and (lag >= 1) |delay| <= half a frame up to fc.
  for (double rate : {60.0, 100.0, 120.0})
    for (uint32_t lag : {0u, 1u, 2u, 3u, 4u, 6u, 8u, 12u, 16u}) {
      const RealtimeDesign d = design(rate, lag);
      for (int q = 0; q < 3; ++q) {
        EXPECT_GE(realtime_cutoff_hz(d, rate, q), 6.0 - 1e-6) << rate << " lag " << lag << " d" << q;
        for (double f = 0.1; f < rate / 2; f += 0.1) {
          const auto h = realtime_response(d, rate, f, q);
          EXPECT_LE(std::abs(h), 1.05 + 1e-9) << rate << " lag " << lag << " " << f;
          if (lag > 0 && f <= 6.0) {
            EXPECT_LE(std::fabs(std::arg(h)) / (2 * kPi * f), 0.5 / rate + 1e-12)
                << rate << " lag " << lag << " " << f << " d" << q;
          }
        }
      }
    }
}

TEST(Realtime, OutputIsForFrameTMinusLagAndTheFirstLagOutputsAreAbsent) {
  for (uint32_t lag : {0u, 1u, 3u, 8u}) {
    OwnedFilter o;
    ASSERT_TRUE(o.make(design(120, lag), 1, 1));
    std::vector<double> times;
    for (int k = 0; k < 40; ++k) {
      const double t = 0.5 + k / 120.0 + (k % 3) * 0.001;
      times.push_back(t);
      const Vec3 p(t, 2 * t, 0);
      const Quat q(1, 0, 0, 0);
      ASSERT_TRUE(o.f.push(t, &p, &q));
      Vec3 x;
      if (k < int(lag)) {
        EXPECT_EQ(o.f.output_frame(), -1);
        EXPECT_EQ(o.f.valid(), 0u);
        EXPECT_FALSE(o.f.get(0, &x, nullptr, nullptr));
        EXPECT_FALSE(o.f.get_rotation(0, nullptr, nullptr, nullptr));
      } else {
        EXPECT_EQ(o.f.output_frame(), k - int(lag));
        EXPECT_EQ(o.f.output_time(), times[k - lag]);
        EXPECT_TRUE(o.f.get(0, &x, nullptr, nullptr));
        EXPECT_TRUE(o.f.valid() & kHasValue);
      }
      EXPECT_EQ(o.f.count(), k + 1);
    }
    EXPECT_TRUE(o.f.valid() & kSteady);
    EXPECT_FALSE(o.f.get(1, nullptr, nullptr, nullptr));  // no such channel
  }
}

TEST(Realtime, PolynomialIsExactForAQuadraticOnJitteredTimes) {
  // Every polynomial design (degree >= 2) reproduces a quadratic exactly,
  // on non-uniform time stamps, from the first frame with an acceleration.
  std::mt19937 rng(11);
  for (double rate : {60.0, 120.0})
    for (uint32_t lag : {1u, 2u, 5u, 12u}) {
      OwnedFilter o;
      ASSERT_TRUE(o.make(design(rate, lag), 2, 0));
      std::uniform_real_distribution<double> jit(0.7 / rate, 1.3 / rate);
      std::vector<double> times;
      double t = 3.0;
      auto pos = [](double s) { return Vec3(1 + 2 * s - 3 * s * s, -0.5 * s * s, 4.0); };
      auto vel = [](double s) { return Vec3(2 - 6 * s, -s, 0); };
      const Vec3 acc(-6, -1, 0);
      for (int k = 0; k < 60; ++k) {
        t += jit(rng);
        times.push_back(t);
        const Vec3 p[2] = {pos(t), pos(t) + Vec3(100, -50, 10)};
        ASSERT_TRUE(o.f.push(t, p, nullptr));
        if (!(o.f.valid() & kHasAcceleration)) continue;
        const double te = o.f.output_time();
        for (uint32_t c = 0; c < 2; ++c) {
          Vec3 x, v, a;
          ASSERT_TRUE(o.f.get(c, &x, &v, &a));
          const Vec3 off = c ? Vec3(100, -50, 10) : Vec3::Zero();
          EXPECT_LT((x - pos(te) - off).norm(), 1e-9) << k;
          EXPECT_LT((v - vel(te)).norm(), 1e-7) << k;
          EXPECT_LT((a - acc).norm(), 1e-4) << k;
        }
      }
    }
}

TEST(Realtime, ButterworthFollowsARampExactlyWithItsDelay) {
  // lag 0: from the second frame the state is the ramp's steady state:
  // v = slope exactly, y = u - slope * sqrt2 / wa, acceleration 0.
  const double rate = 120, fc = 6;
  OwnedFilter o;
  ASSERT_TRUE(o.make(design(rate, 0, fc), 1, 0));
  const Vec3 slope(1.2, -0.3, 0.05);
  const double wa = 2 * rate * std::tan(kPi * fc / rate);
  for (int k = 0; k < 200; ++k) {
    const double t = k / rate;
    const Vec3 p = Vec3(0.1, 0.2, 0.9) + slope * t;
    ASSERT_TRUE(o.f.push(t, &p, nullptr));
    Vec3 x, v, a;
    ASSERT_TRUE(o.f.get(0, &x, &v, &a));
    if (k == 0) {
      EXPECT_EQ(o.f.valid(), uint32_t(kHasValue));
      continue;
    }
    EXPECT_LT((v - slope).norm(), 1e-12) << k;
    EXPECT_LT((x - (p - slope * std::sqrt(2.0) / wa)).norm(), 1e-12) << k;
    if (k >= 2) {
      EXPECT_LT(a.norm(), 1e-9) << k;
    }
  }
}

TEST(Realtime, SimulatedResponseMatchesTheDesignResponse) {
  // Push cos(2 pi f t) and fit the outputs: amplitude and phase relative to
  // the true value, velocity, acceleration agree with realtime_response
  // within 2e-3 (so the -3 dB figures reported from it hold).
  const double rate = 120;
  for (uint32_t lag : {0u, 2u, 5u, 12u}) {
    const RealtimeDesign d = design(rate, lag);
    for (double f : {1.0, 3.0, 6.0, 10.0}) {
      OwnedFilter o;
      ASSERT_TRUE(o.make(d, 1, 0));
      std::vector<double> te, y[3];
      const double w = 2 * kPi * f;
      for (int k = 0; k < 1200; ++k) {
        const double t = k / rate;
        const Vec3 p(std::cos(w * t), 0, 0);
        ASSERT_TRUE(o.f.push(t, &p, nullptr));
        if (k < 240 || o.f.output_frame() < 0) continue;
        Vec3 x, v, a;
        o.f.get(0, &x, &v, &a);
        te.push_back(o.f.output_time());
        y[0].push_back(x.x());
        y[1].push_back(v.x());
        y[2].push_back(a.x());
      }
      for (int q = 0; q < 3; ++q) {
        // True derivative of cos: Re((jw)^q e^{jwt}).
        const std::complex<double> ideal = std::pow(std::complex<double>(0, w), q);
        const auto measured = filter_test::fit_phasor(te, y[q], f) / ideal;
        const auto expect = realtime_response(d, rate, f, q);
        EXPECT_LT(std::abs(measured - expect), 2e-3) << "lag " << lag << " f " << f << " d" << q;
      }
    }
  }
}

TEST(Realtime, EffectiveDelayAndCutoffPerRateAndLag) {
  // Walking-like signal (0.9 Hz and harmonics to 5.4 Hz), 12 s per run, the
  // first 2 s excluded. Delay = best shift of the truth (the continuous
  // cross-correlation peak) for value, velocity, acceleration; the declared
  // lag is not counted (outputs are labelled with frame t - lag).
  // Bounds: lag >= 1 |delay| < half a frame (+1 % for the estimate) for
  // all three (the design bound); lag 0 (Butterworth at 6 Hz, DC delay sqrt2/(2 pi 6) = 37.5 ms):
  // value and velocity 30..45 ms, acceleration 30..55 ms.
  const filter_test::Walking sig;
  std::printf("rate lag kind deg back fwd | -3dB value vel acc (Hz) | delay value vel acc (ms)\n");
  for (double rate : {60.0, 100.0, 120.0})
    for (uint32_t lag : {0u, 1u, 2u, 3u, 5u, 8u, 12u, 16u}) {
      const RealtimeDesign d = design(rate, lag);
      OwnedFilter o;
      ASSERT_TRUE(o.make(d, 1, 0));
      std::vector<double> te, y[3];
      for (int k = 0; k < int(12 * rate); ++k) {
        const double t = k / rate;
        const Vec3 p(sig.x(t), 0, 0);
        ASSERT_TRUE(o.f.push(t, &p, nullptr));
        if (o.f.output_frame() < 0 || o.f.output_time() < 2.0) continue;
        Vec3 x, v, a;
        o.f.get(0, &x, &v, &a);
        te.push_back(o.f.output_time());
        y[0].push_back(x.x());
        y[1].push_back(v.x());
        y[2].push_back(a.x());
      }
      double tau[3], cut[3];
      for (int q = 0; q < 3; ++q) {
        tau[q] = filter_test::estimate_delay(te, y[q], [&](double s) { return sig.x(s, q); });
        cut[q] = realtime_cutoff_hz(d, rate, q);
      }
      std::printf("%4.0f %3u %4s %3d %4u %3u | %5.2f %5.2f %5.2f | %6.2f %6.2f %6.2f\n", rate, lag,
                  d.kind == RealtimeKind::kButterworth ? "bw" : "poly", d.degree, d.back, d.fwd,
                  cut[0], cut[1], cut[2], 1e3 * tau[0], 1e3 * tau[1], 1e3 * tau[2]);
      if (lag == 0) {
        EXPECT_GT(tau[0], 0.030);
        EXPECT_LT(tau[0], 0.045);
        EXPECT_GT(tau[1], 0.030);
        EXPECT_LT(tau[1], 0.045);
        EXPECT_GT(tau[2], 0.030);
        EXPECT_LT(tau[2], 0.055);
      } else {
        for (int q = 0; q < 3; ++q) EXPECT_LT(std::fabs(tau[q]), 0.505 / rate) << rate << " " << lag;
      }
    }
}

TEST(Realtime, VariableFrameTimes) {
  // The same walking signal on time stamps jittered by +-30 % of a frame:
  // the polynomial fit uses the real times, so the error stays at the
  // uniform-rate level: max errors vs the truth at the output time bounded
  // by 2x the uniform-rate errors + 0.1 mm, + 2 mm/s, + 0.2 m/s^2 (lag 8 at
  // 120 Hz). The Butterworth (lag 0) re-discretises per step: its errors
  // (dominated by its 37 ms delay) grow by less than 10 %.
  const filter_test::Walking sig;
  for (uint32_t lag : {8u, 0u}) {
    double err[2][3] = {};
    for (int jittered = 0; jittered < 2; ++jittered) {
      std::mt19937 rng(5);
      std::uniform_real_distribution<double> jit(-0.3, 0.3);
      OwnedFilter o;
      ASSERT_TRUE(o.make(design(120, lag), 1, 0));
      for (int k = 0; k < 1200; ++k) {
        const double t = (k + (jittered ? jit(rng) : 0.0)) / 120.0;
        const Vec3 p(sig.x(t), 0, 0);
        ASSERT_TRUE(o.f.push(t, &p, nullptr));
        if (o.f.output_frame() < 0 || o.f.output_time() < 1.0) continue;
        Vec3 x, v, a;
        o.f.get(0, &x, &v, &a);
        const double te = o.f.output_time();
        err[jittered][0] = std::fmax(err[jittered][0], std::fabs(x.x() - sig.x(te)));
        err[jittered][1] = std::fmax(err[jittered][1], std::fabs(v.x() - sig.x(te, 1)));
        err[jittered][2] = std::fmax(err[jittered][2], std::fabs(a.x() - sig.x(te, 2)));
      }
    }
    std::printf("lag %u max error uniform %.2e %.2e %.2e jittered %.2e %.2e %.2e\n", lag,
                err[0][0], err[0][1], err[0][2], err[1][0], err[1][1], err[1][2]);
    if (lag > 0) {
      EXPECT_LT(err[1][0], 2 * err[0][0] + 1e-4);
      EXPECT_LT(err[1][1], 2 * err[0][1] + 2e-3);
      EXPECT_LT(err[1][2], 2 * err[0][2] + 0.2);
    } else {
      for (int q = 0; q < 3; ++q) EXPECT_LT(err[1][q], 1.1 * err[0][q]);
    }
  }
}

TEST(Realtime, ProbeLeavesTheStateBitIdenticalAndMatchesPush) {
  for (uint32_t lag : {0u, 1u, 5u, 12u}) {
    OwnedFilter o;
    ASSERT_TRUE(o.make(design(100, lag), 3, 2));
    auto frame = [](int k, Vec3* p, Quat* q) {
      const double t = k / 100.0;
      for (int i = 0; i < 3; ++i) p[i] = Vec3(std::sin(t + i), std::cos(2 * t), 0.1 * i * t);
      for (int i = 0; i < 2; ++i)
        q[i] = Quat(Eigen::AngleAxisd(0.7 * t + i, Vec3(1, 2, 3 - i).normalized()));
    };
    Vec3 p[3];
    Quat q[2];
    for (int k = 0; k < 30; ++k) {
      frame(k, p, q);
      ASSERT_TRUE(o.f.push(k / 100.0, p, q));
    }
    Vec3 before[3];
    o.f.get(1, &before[0], &before[1], &before[2]);
    const auto snapshot = o.state();
    frame(30, p, q);
    for (int rep = 0; rep < 3; ++rep) ASSERT_TRUE(o.f.probe(30 / 100.0, p, q));
    const auto after = o.state();
    ASSERT_EQ(snapshot.size(), after.size());
    EXPECT_EQ(std::memcmp(snapshot.data(), after.data(), after.size()), 0) << "lag " << lag;
    Vec3 still[3];
    o.f.get(1, &still[0], &still[1], &still[2]);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(still[i], before[i]);
    EXPECT_EQ(o.f.count(), 30);
    // The probe's outputs are those the push of the same frame gives, bit for bit.
    Vec3 pv[3], cv[3];
    Quat pq, cq;
    Vec3 pw[2], cw[2];
    ASSERT_TRUE(o.f.get(2, &pv[0], &pv[1], &pv[2], true));
    ASSERT_TRUE(o.f.get_rotation(1, &pq, &pw[0], &pw[1], true));
    const int64_t pframe = o.f.output_frame(true);
    ASSERT_TRUE(o.f.push(30 / 100.0, p, q));
    ASSERT_TRUE(o.f.get(2, &cv[0], &cv[1], &cv[2]));
    ASSERT_TRUE(o.f.get_rotation(1, &cq, &cw[0], &cw[1]));
    EXPECT_EQ(o.f.output_frame(), pframe);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(pv[i], cv[i]) << "lag " << lag;
    for (int i = 0; i < 2; ++i) EXPECT_EQ(pw[i], cw[i]) << "lag " << lag;
    EXPECT_EQ(pq.coeffs(), cq.coeffs());
    // Rejected input leaves the state unchanged too.
    const auto s2 = o.state();
    frame(31, p, q);
    EXPECT_FALSE(o.f.push(30 / 100.0, p, q));  // same time
    EXPECT_FALSE(o.f.probe(0.1, p, q));        // earlier
    Vec3 bad[3] = {p[0], Vec3(NAN, 0, 0), p[2]};
    EXPECT_FALSE(o.f.push(0.31, bad, q));
    Quat zero[2] = {q[0], Quat(0, 0, 0, 0)};
    EXPECT_FALSE(o.f.push(0.31, p, zero));
    EXPECT_FALSE(o.f.push(0.31, nullptr, q));
    EXPECT_FALSE(o.f.push(NAN, p, q));
    const auto s3 = o.state();
    EXPECT_EQ(std::memcmp(s2.data(), s3.data(), s3.size()), 0);
  }
}

TEST(Realtime, ResetStartsOver) {
  OwnedFilter a, b;
  const RealtimeDesign d = design(120, 4);
  ASSERT_TRUE(a.make(d, 1, 1));
  ASSERT_TRUE(b.make(d, 1, 1));
  auto run = [](RealtimeFilter& f, double t0, int n) {
    for (int k = 0; k < n; ++k) {
      const double t = t0 + k / 120.0;
      const Vec3 p(std::sin(3 * t), t, 0);
      const Quat q(Eigen::AngleAxisd(t, Vec3::UnitY()));
      f.push(t, &p, &q);
    }
  };
  run(a.f, 5.0, 50);
  a.f.reset();
  EXPECT_EQ(a.f.count(), 0);
  EXPECT_EQ(a.f.output_frame(), -1);
  run(a.f, 1.0, 20);  // earlier times are fine after a reset
  run(b.f, 1.0, 20);
  Vec3 x1, v1, x2, v2;
  a.f.get(0, &x1, &v1, nullptr);
  b.f.get(0, &x2, &v2, nullptr);
  EXPECT_EQ(x1, x2);
  EXPECT_EQ(v1, v2);
}

TEST(Realtime, InitRejectsBadDesignsAndMemory) {
  RealtimeFilter f;
  RealtimeDesign d = design(120, 3);
  alignas(64) static unsigned char mem[1 << 16];
  const size_t n = RealtimeFilter::bytes_needed(d, 2, 2);
  ASSERT_GT(n, 0u);
  ASSERT_LT(n, sizeof(mem));
  EXPECT_FALSE(f.init(d, 2, 2, nullptr, n));
  EXPECT_FALSE(f.init(d, 2, 2, mem, n - 1));
  EXPECT_FALSE(f.init(d, 2, 2, mem + 8, n));
  RealtimeDesign bad = d;
  bad.fwd = bad.lag + 1;
  EXPECT_EQ(RealtimeFilter::bytes_needed(bad, 2, 2), 0u);
  EXPECT_FALSE(f.init(bad, 2, 2, mem, sizeof(mem)));
  bad = d;
  bad.degree = 9;
  EXPECT_FALSE(f.init(bad, 2, 2, mem, sizeof(mem)));
  bad = design(120, 0);
  bad.lag = 2;
  EXPECT_FALSE(f.init(bad, 2, 2, mem, sizeof(mem)));
  EXPECT_TRUE(f.init(d, 2, 2, mem, n));
}

TEST(Realtime, PushProbeGetResetDoNotAllocate) {
  for (uint32_t lag : {0u, 6u}) {
    OwnedFilter o;
    ASSERT_TRUE(o.make(design(120, lag), 4, 4));
    Vec3 p[4];
    Quat q[4];
    Vec3 x, v, a;
    Quat r;
    const size_t before = filter_test::allocation_count();
    for (int k = 0; k < 300; ++k) {
      const double t = k / 120.0;
      for (int i = 0; i < 4; ++i) {
        p[i] = Vec3(std::sin(t * (i + 1)), t, 1);
        q[i] = Quat(Eigen::AngleAxisd(t * (i + 1), Vec3::UnitZ()));
      }
      o.f.probe(t, p, q);
      o.f.push(t, p, q);
      for (uint32_t i = 0; i < 4; ++i) {
        o.f.get(i, &x, &v, &a);
        o.f.get(i, &x, &v, &a, true);
        o.f.get_rotation(i, &r, &v, &a);
        o.f.get_rotation(i, &r, &v, &a, true);
      }
      if (k == 150) o.f.reset();
    }
    const size_t after = filter_test::allocation_count();
    EXPECT_EQ(after, before) << "lag " << lag;
  }
  // The counter works: a vector allocates.
  const size_t c0 = filter_test::allocation_count();
  std::vector<int> probe_vector(10);
  EXPECT_GT(filter_test::allocation_count(), c0);
}

// get_dynamics (what the real-time step reads for inverse dynamics, every
// channel in one call) gives get's and get_rotation's values bit for bit,
// for the Butterworth (lag 0) and the polynomial (lag >= 1), step and probe;
// nothing before the first output.
TEST(Realtime, GetDynamicsEqualsThePerChannelGetters) {
  for (uint32_t lag : {0u, 3u}) {
    OwnedFilter o;
    ASSERT_TRUE(o.make(design(100, lag), 3, 2));
    Vec3 acc[3], w[2], wd[2];
    EXPECT_FALSE(o.f.get_dynamics(acc, w, wd));
    Vec3 p[3];
    Quat q[2];
    for (int k = 0; k < 25; ++k) {
      const double t = k / 100.0;
      for (int i = 0; i < 3; ++i) p[i] = Vec3(std::sin(3 * t + i), std::cos(2 * t), 0.1 * i * t * t);
      for (int i = 0; i < 2; ++i)
        q[i] = Quat(Eigen::AngleAxisd(1.5 * t * t + i, Vec3(1, 2, 3 - i).normalized()));
      const bool probe = k == 24;
      ASSERT_TRUE(probe ? o.f.probe(t, p, q) : o.f.push(t, p, q));
      if (o.f.output_frame(probe) < 0) continue;
      ASSERT_TRUE(o.f.get_dynamics(acc, w, wd, probe));
      for (uint32_t i = 0; i < 3; ++i) {
        Vec3 a;
        ASSERT_TRUE(o.f.get(i, nullptr, nullptr, &a, probe));
        EXPECT_EQ(acc[i], a) << "lag " << lag << " frame " << k;
      }
      for (uint32_t i = 0; i < 2; ++i) {
        Vec3 a, b;
        ASSERT_TRUE(o.f.get_rotation(i, nullptr, &a, &b, probe));
        EXPECT_EQ(w[i], a) << "lag " << lag << " frame " << k;
        EXPECT_EQ(wd[i], b) << "lag " << lag << " frame " << k;
      }
    }
  }
}
