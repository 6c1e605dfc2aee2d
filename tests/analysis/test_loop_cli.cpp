// plumb validate on looping clips: the loop flag reaches the plugin (glTF
// detection, --loop on any input) and summary.json says whether the clip
// was treated as a loop and why.
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../cli/cli_runner.h"

using nlohmann::json;
using plumb_cli_test::plumb;

namespace {
const std::string kData = PLUMB_TEST_DATA_DIR;

json summary(const std::string& args, const std::string& name) {
  const std::string out = std::string(::testing::TempDir()) + name;
  const auto r = plumb("validate " + args + " --out " + out);
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream in(out + "/summary.json");
  return json::parse(std::string(std::istreambuf_iterator<char>(in), {}), nullptr, false);
}
}  // namespace

// CesiumMan.glb: detected by the reader, analysed as an in-place cycle of
// its 48 frames (none repeats the first pose exactly enough to be dropped).
TEST(LoopCli, DetectedGltfLoopIsTreatedAsALoop) {
  const json s = summary(kData + "/gltf/CesiumMan.glb", "plumb_loop_cesium");
  ASSERT_TRUE(s.is_object());
  ASSERT_TRUE(s.contains("loop"));
  EXPECT_EQ(s["loop"]["treated_as_loop"], true);
  EXPECT_EQ(s["loop"]["source"].get<std::string>().rfind("detected: ", 0), 0u) << s["loop"];
  EXPECT_EQ(s["loop"]["filter"], "butterworth-2 zero-phase, periodic (loop, in place)");
  EXPECT_EQ(s["filter"]["kind"], s["loop"]["filter"]);
  EXPECT_EQ(s["loop"]["period_frames"], 48);
}

// A BVH is not a loop unless --loop says so.
TEST(LoopCli, LoopFlagOnBvh) {
  const std::string bvh = kData + "/bvh/cmu_01_01_hops.bvh";
  const json plain = summary(bvh, "plumb_loop_bvh_plain");
  ASSERT_TRUE(plain.is_object());
  EXPECT_EQ(plain["loop"]["treated_as_loop"], false);
  EXPECT_EQ(plain["filter"]["kind"], "butterworth-2 zero-phase (filtfilt, Winter-corrected cut-off)");
  const json loop = summary(bvh + " --loop", "plumb_loop_bvh_loop");
  ASSERT_TRUE(loop.is_object());
  EXPECT_EQ(loop["loop"]["treated_as_loop"], true);
  EXPECT_EQ(loop["loop"]["source"], "given (--loop)");
  EXPECT_NE(loop["loop"]["filter"].get<std::string>().find("periodic"), std::string::npos);
}

// --realtime on a detected loop: the stepped validator treats it as a loop
// too (a lap of warm-up), and says so.
TEST(LoopCli, RealTimeModeTreatsTheLoopAsALoop) {
  const json s = summary(kData + "/gltf/CesiumMan.glb --realtime --lag 2", "plumb_loop_cesium_rt");
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s["loop"]["treated_as_loop"], true);
  EXPECT_EQ(s["loop"]["filter"], "polynomial, fixed lag (real-time), loop, in place");
  EXPECT_EQ(s["loop"]["period_frames"], 48);
}
