// samples/blend_gate on the bundled walk and hops: the accepted motion reads
// back, the report names the criteria behind each cut, and the gate makes
// the blend score better than the plain blend.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <plumb_io/bvh.h>

namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

int run(const std::string& cmd, std::string* out) {
  const std::string log = std::string(SCORE_EVAL_WORK_DIR) + "_blend_gate.log";
  const int s = std::system((cmd + " >" + log + " 2>&1").c_str());
  *out = read_text(log);
  return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

const std::string kData = std::string(PLUMB_TEST_DATA_DIR) + "/bvh/";
const std::string kWalk = kData + "cmu_131_01_walk.bvh", kHops = kData + "cmu_01_01_hops.bvh";

// Mean offline frame score (plumb validate, score.csv) of a BVH file.
double mean_frame_score(const std::string& bvh, const std::string& dir) {
  std::string log;
  if (run(std::string(PLUMB_CLI) + " validate " + bvh + " --out " + dir, &log) != 0) {
    ADD_FAILURE() << log;
    return -1;
  }
  std::ifstream f(dir + "/score.csv");
  std::string line;
  std::getline(f, line);  // header: time,score,...
  double sum = 0;
  size_t n = 0;
  while (std::getline(f, line)) {
    const size_t a = line.find(',');
    const size_t b = line.find(',', a + 1);
    const std::string v = line.substr(a + 1, b - a - 1);
    if (v.empty()) continue;
    sum += std::stod(v);
    ++n;
  }
  return n ? sum / double(n) : -1;
}

TEST(BlendGate, WalkAndHopsRejectionsNamedAndOutputReadsBack) {
  const std::string dir = std::string(SCORE_EVAL_WORK_DIR) + "_blend";
  std::system(("mkdir -p " + dir).c_str());
  const std::string gated = dir + "/gated.bvh", plain = dir + "/plain.bvh";
  const std::string common = std::string(BLEND_GATE) + " " + kWalk + " " + kHops + " --start 0 --duration 7 --plugin " +
                             PLUMB_PLUGIN_PATH;
  std::string report, plain_report;
  ASSERT_EQ(run(common + " " + gated, &report), 0) << report;
  std::printf("%s", report.c_str());
  ASSERT_EQ(run(common + " " + plain + " --no-gate", &plain_report), 0) << plain_report;

  // At least one cut, each reported with a known criterion, its value and threshold.
  const std::regex line(
      "rejected frames [0-9]+-[0-9]+ .* criterion (unexplained_wrench|foot_skating|ground_penetration|floating|"
      "joint_load|joint_range|bone_length|kinematic_noise) value [-0-9.e+]+ [^\\n]* threshold [-0-9.e+]+");
  EXPECT_TRUE(std::regex_search(report, line)) << report;
  EXPECT_EQ(plain_report.find("rejected frames"), std::string::npos);

  const plumb_io::Motion a = plumb_io::read_bvh(kWalk), g = plumb_io::read_bvh(gated);
  EXPECT_EQ(g.skeleton.names, a.skeleton.names);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(report, m, std::regex("([0-9]+) frames at 120 Hz"))) << report;
  EXPECT_EQ(g.clip.frame_count(), std::stoul(m[1].str()));
  EXPECT_GT(g.clip.frame_count(), 800u);  // 7 s at 120 Hz
  EXPECT_DOUBLE_EQ(g.clip.rate_hz, 120.0);

  // The gate cuts where the real-time score says the blend fails, not
  // everywhere: measured 6 of 839 frames in 3 runs (the walk alone fails 8),
  // and holds the weight through the hops' flights (90 frames in 3 runs).
  ASSERT_TRUE(std::regex_search(report, m, std::regex("([0-9]+) of ([0-9]+) frames cut"))) << report;
  const int cut = std::stoi(m[1].str()), total = std::stoi(m[2].str());
  EXPECT_GT(cut, 0);
  EXPECT_LT(cut, total / 4);
  EXPECT_TRUE(std::regex_search(report, std::regex("held in flight frames [0-9]+-[0-9]+ .* weight held at [0-9.]+")))
      << report;
  // Offline (plumb validate, zero-phase filters, ballistic flights) the
  // gated motion scores better than the plain blend: measured mean frame
  // score 0.856 gated vs 0.839 plain (before the weight was held in flight:
  // 0.788 vs 0.836, the cuts in flight made the hops' flights less
  // ballistic; docs/score.md). Both clips are 0 at 1.86-2.10 s on
  // unexplained_wrench: a blend of the walk's stance and a hop's flight.
  const double sg = mean_frame_score(gated, dir + "/gated"), sp = mean_frame_score(plain, dir + "/plain");
  std::printf("mean offline frame score: gated %.3f, plain blend %.3f\n", sg, sp);
  EXPECT_GT(sg, sp + 0.01);
}

TEST(BlendGate, BadInputIsOneLineExitTwo) {
  std::string out;
  EXPECT_EQ(run(std::string(BLEND_GATE) + " " + kWalk + " " + kData + "boxing_toes.bvh " + SCORE_EVAL_WORK_DIR + "_x.bvh --plugin " +
                    PLUMB_PLUGIN_PATH,
                &out),
            2);
  EXPECT_NE(out.find("another hierarchy"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_EQ(run(std::string(BLEND_GATE) + " " + kWalk + " " + kHops + " " + SCORE_EVAL_WORK_DIR + "_x.bvh --low 0.9 --high 0.1", &out), 2);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}

}  // namespace
