// The bundled real BVH files (tests/data/bvh, see ATTRIBUTION.md).
#include <chrono>
#include <fstream>
#include <sstream>

#include "bvh_test_util.h"

using namespace bvh_test;
using plumb_io::BvhOptions;
using plumb_io::read_bvh;

namespace {

struct Expect {
  const char* file;
  size_t frames;
  double rate;
  size_t joints;
  const char* units;
};

const Expect kFiles[] = {
    {"cmu_131_01_walk.bvh", 994, 120, 31, "cmu"},
    {"cmu_131_01_walk_metres.bvh", 995, 120, 31, "m"},  // 994 + duplicated last
    {"cmu_01_01_hops.bvh", 2752, 120, 31, "cmu"},
    {"boxing_toes.bvh", 3070, 100, 21, "cm"},           // header 3069, one extra line
};

bool has_warning(const Motion& m, size_t line, const std::string& word) {
  for (const auto& w : m.warnings)
    if (w.line == line && w.message.find(word) != std::string::npos) return true;
  return false;
}

double median_hips_height_m(const Motion& m) {
  std::vector<double> h;
  for (const Vec3& p : m.clip.root_translation) h.push_back(to_plumb(p, m.conventions).z());
  return median(h);
}

}  // namespace

TEST(BvhFiles, FrameCountsRatesAndUnits) {
  for (const Expect& e : kFiles) {
    SCOPED_TRACE(e.file);
    const Motion m = read_bvh(data(e.file));
    EXPECT_EQ(m.format, "bvh");
    EXPECT_EQ(m.clip.frame_count(), e.frames);
    EXPECT_NEAR(m.clip.rate_hz, e.rate, 1e-9);  // snapped to the integer rate
    EXPECT_EQ(m.skeleton.joint_count(), e.joints);
    EXPECT_EQ(m.clip.joint_count, e.joints);
    EXPECT_EQ(m.clip.rotations.size(), e.frames * e.joints);
    EXPECT_EQ(m.clip.root_translation.size(), e.frames);
    EXPECT_TRUE(m.clip.translations.empty());  // only the roots are translated
    EXPECT_NEAR(m.clip.times_s[1], 1.0 / e.rate, 1e-12);
    EXPECT_NEAR(m.clip.times_s.back(), double(e.frames - 1) / e.rate, 1e-9);
    EXPECT_EQ(m.conventions.units, e.units);
    EXPECT_EQ(m.conventions.up_axis, PLUMB_AXIS_Y);
    EXPECT_EQ(m.conventions.handedness, PLUMB_RIGHT_HANDED);
    EXPECT_NE(m.conventions.units_source.find("detected"), std::string::npos);
    EXPECT_NE(m.conventions.up_source.find("detected"), std::string::npos);
    for (size_t j = 1; j < m.skeleton.joint_count(); ++j)
      EXPECT_LT(m.skeleton.parents[j], int32_t(j));
    for (const Quat& q : m.clip.rotations) ASSERT_NEAR(q.norm(), 1.0, 1e-12);
  }
}

TEST(BvhFiles, HipsHeightIsHumanInMetres) {
  for (const Expect& e : kFiles) {
    SCOPED_TRACE(e.file);
    const Motion m = read_bvh(data(e.file));
    const double h = median_hips_height_m(m);
    EXPECT_GT(h, 0.8);
    EXPECT_LT(h, 1.1);
  }
}

TEST(BvhFiles, CmuUnitMatchesTheMetresVersion) {
  // The same clip in CMU units and in metres: the CMU constant must map one
  // onto the other (to the files' printed precision).
  const Motion cmu = read_bvh(data("cmu_131_01_walk.bvh"));
  const Motion met = read_bvh(data("cmu_131_01_walk_metres.bvh"));
  EXPECT_NEAR(cmu.conventions.metres_per_unit, 0.056444, 1e-6);
  ASSERT_EQ(cmu.clip.frame_count() + 1, met.clip.frame_count());
  double worst = 0, worst_deg = 0;
  for (size_t k = 0; k < cmu.clip.frame_count(); ++k) {
    const Vec3 a = to_plumb(cmu.clip.root_translation[k], cmu.conventions);
    const Vec3 b = to_plumb(met.clip.root_translation[k], met.conventions);
    worst = std::max(worst, (a - b).norm());
    for (size_t j = 0; j < cmu.clip.joint_count; ++j)
      worst_deg = std::max(worst_deg, angle_deg(cmu.clip.rotations[k * 31 + j],
                                                met.clip.rotations[k * 31 + j]));
  }
  EXPECT_LT(worst, 2e-4);     // metres
  EXPECT_LT(worst_deg, 1e-2);  // the metres file re-printed the angles
  for (size_t j = 0; j < 31; ++j)
    EXPECT_NEAR((cmu.skeleton.offsets[j] * cmu.conventions.metres_per_unit - met.skeleton.offsets[j]).norm(),
                0.0, 1e-5);
}

TEST(BvhFiles, BindPoseDetectedOnlyInHops) {
  const Motion hops = read_bvh(data("cmu_01_01_hops.bvh"));
  ASSERT_EQ(hops.clip.excluded_frames.size(), 1u);
  EXPECT_EQ(hops.clip.excluded_frames[0], 0u);
  EXPECT_NE(hops.clip.exclusion_reasons[0].find("bind pose"), std::string::npos);
  EXPECT_TRUE(has_warning(hops, 188, "bind pose"));  // frame 0 is on line 188

  for (const char* f : {"cmu_131_01_walk.bvh", "cmu_131_01_walk_metres.bvh", "boxing_toes.bvh"}) {
    SCOPED_TRACE(f);
    const Motion m = read_bvh(data(f));
    for (const std::string& r : m.clip.exclusion_reasons)
      EXPECT_EQ(r.find("bind pose"), std::string::npos);
    for (const auto& w : m.warnings) EXPECT_EQ(w.message.find("bind pose"), std::string::npos);
  }

  BvhOptions keep;
  keep.keep_bind_pose = true;
  const Motion kept = read_bvh(data("cmu_01_01_hops.bvh"), keep);
  EXPECT_TRUE(kept.clip.excluded_frames.empty());
  EXPECT_TRUE(has_warning(kept, 188, "kept"));
}

TEST(BvhFiles, DuplicateLastFrameDetectedOnlyInMetresFile) {
  const Motion m = read_bvh(data("cmu_131_01_walk_metres.bvh"));
  ASSERT_EQ(m.clip.excluded_frames.size(), 1u);
  EXPECT_EQ(m.clip.excluded_frames[0], 994u);
  EXPECT_NE(m.clip.exclusion_reasons[0].find("duplicate"), std::string::npos);
  EXPECT_TRUE(has_warning(m, 1182, "duplicate"));  // the last line

  for (const char* f : {"cmu_131_01_walk.bvh", "cmu_01_01_hops.bvh", "boxing_toes.bvh"}) {
    SCOPED_TRACE(f);
    const Motion o = read_bvh(data(f));
    for (const std::string& r : o.clip.exclusion_reasons)
      EXPECT_EQ(r.find("duplicate"), std::string::npos);
  }
  BvhOptions keep;
  keep.keep_duplicate_last = true;
  EXPECT_TRUE(read_bvh(data("cmu_131_01_walk_metres.bvh"), keep).clip.excluded_frames.empty());
}

TEST(BvhFiles, BoxingExtraFrameLineIsWarnedAndKept) {
  const Motion m = read_bvh(data("boxing_toes.bvh"));
  EXPECT_EQ(m.clip.frame_count(), 3070u);
  EXPECT_TRUE(has_warning(m, 3199, "3069"));  // the first line beyond the header count
  EXPECT_TRUE(m.clip.excluded_frames.empty());
  ASSERT_EQ(m.warnings.size(), 1u);
  // The extra line continues the motion (it is data, not junk): its root
  // moves about as much as between the two previous frames.
  const auto& rt = m.clip.root_translation;
  const double last = (rt[3069] - rt[3068]).norm(), before = (rt[3068] - rt[3067]).norm();
  EXPECT_LT(last, 3 * before + 0.1);
}

TEST(BvhFiles, CleanFilesHaveNoWarnings) {
  EXPECT_TRUE(read_bvh(data("cmu_131_01_walk.bvh")).warnings.empty());
}

TEST(BvhFiles, EndSitesAndNames) {
  const Motion m = read_bvh(data("cmu_131_01_walk.bvh"));
  EXPECT_EQ(m.skeleton.names[0], "Hips");
  EXPECT_EQ(m.skeleton.parents[0], -1);
  bool toe_end = false;
  for (const auto& e : m.skeleton.end_sites) {
    ASSERT_GE(e.parent, 0);
    EXPECT_EQ(e.name, m.skeleton.names[size_t(e.parent)] + "_end");
    toe_end |= e.name == "LeftToe_end";
  }
  EXPECT_TRUE(toe_end);
}

TEST(BvhFiles, MixedLineEndingsGiveTheSameMotionAsLf) {
  // cmu_131_01_walk.bvh has CRLF and LF lines; stripping the CRs changes nothing.
  std::ifstream f(data("cmu_131_01_walk.bvh"), std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string crlf = ss.str();
  ASSERT_NE(crlf.find("\r\n"), std::string::npos);
  const std::string lf = replace_all(crlf, "\r\n", "\n");
  const Motion a = plumb_io::parse_bvh(crlf, "a"), b = plumb_io::parse_bvh(lf, "b");
  ASSERT_EQ(a.clip.frame_count(), b.clip.frame_count());
  for (size_t i = 0; i < a.clip.rotations.size(); ++i)
    ASSERT_EQ(a.clip.rotations[i].coeffs(), b.clip.rotations[i].coeffs());
}

// The largest bundled file (2.7 MB, 3 070 frames) reads whole. How fast is
// a benchmark's question (bench/: BM_BvhParse, MB/s), not a unit test's.
TEST(BvhFiles, ParsesTheLargestFile) {
  std::ifstream f(data("boxing_toes.bvh"), std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  ASSERT_GT(text.size(), 2u << 20);
  const Motion m = plumb_io::parse_bvh(text, "boxing");
  ASSERT_EQ(m.clip.frame_count(), 3070u);
  ASSERT_EQ(m.clip.rotations.size(), m.clip.frame_count() * m.skeleton.joint_count());
  for (const auto& q : m.clip.rotations) ASSERT_NEAR(q.norm(), 1.0, 1e-9);
}
