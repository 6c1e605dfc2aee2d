// plumb validate's score on the bundled real captures, as a user runs it:
// every capture scores plausible except where the capture itself is broken,
// and the score says where and why (docs/score.md). The levels asserted are
// those reached, with the margin stated beside each.
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace {

using nlohmann::json;
using plumb_cli_test::plumb;
using plumb_cli_test::Result;

std::string data(const std::string& rel) { return std::string(PLUMB_TEST_DATA_DIR) + "/" + rel; }
std::string out_dir(const std::string& name) {
  return std::string(::testing::TempDir()) + std::to_string(getpid()) + "_score_" + name;
}
json score_of(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return json::parse(in)["score"];
}

json validate(const std::string& args, const std::string& name, int expect_code = 0) {
  const std::string dir = out_dir(name);
  const Result r = plumb("validate " + args + " --out " + dir);
  EXPECT_EQ(r.code, expect_code) << r.err;
  return score_of(dir);
}

}  // namespace

TEST(ScoreCli, CmuWalkWithItsKneelIsPlausible) {
  const json s = validate(data("bvh/cmu_131_01_walk.bvh"), "walk");
  EXPECT_EQ(s["verdict"], "plausible");
  EXPECT_GT(s["clip"].get<double>(), 0.85);  // reached 0.878
  for (const auto& [name, v] : s["criteria"].items())
    EXPECT_TRUE(v.is_number()) << name << " is assessable on an overground walk";
  // The standing at the end on the balls of the feet is the highest stance
  // (docs/score.md): below the floating threshold.
  EXPECT_LT(s["details"]["floating"]["worst_value"].get<double>(), 80.0);
}

TEST(ScoreCli, CmuHopsWithFlightsAreBallistic) {
  const json s = validate(data("bvh/cmu_01_01_hops.bvh"), "hops");
  EXPECT_EQ(s["verdict"], "plausible");
  EXPECT_GT(s["clip"].get<double>(), 0.85);  // reached 0.906
  // The flights' raw CoM parabola: within 0.06 g of free fall (0.055 reached).
  EXPECT_LT(s["details"]["unexplained_wrench"]["worst_value"].get<double>(), 0.06);
}

TEST(ScoreCli, BoxingIsImplausibleWhereTheFileRepeatsFrames) {
  const json s = validate(data("bvh/boxing_toes.bvh"), "boxing");
  EXPECT_EQ(s["verdict"], "implausible");
  EXPECT_EQ(s["worst_window"]["criterion"], "kinematic_noise");
  const double t0 = s["worst_window"]["start"], t1 = s["worst_window"]["end"];
  // Independently of plumb: the frames of the file whose root position
  // (its first three channels) repeats the previous frame's while the body
  // keeps moving, around the worst window (100 Hz, frame k at k / 100 s).
  std::ifstream in(data("bvh/boxing_toes.bvh"));
  std::string line;
  while (std::getline(in, line) && line.rfind("Frame Time", 0) != 0) {
  }
  std::vector<std::vector<std::string>> root;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<std::string> v(3);
    if (ls >> v[0] >> v[1] >> v[2]) root.push_back(v);
  }
  int repeats = 0;
  for (size_t k = 1; k < root.size(); ++k) {
    const double t = k / 100.0;
    if (t >= t0 - 0.15 && t <= t1 + 0.15 && root[k] == root[k - 1]) ++repeats;
  }
  EXPECT_GE(repeats, 5) << "the worst window " << t0 << "-" << t1 << " s should hold the stutter";
  // Everything else about boxing is plausible: hands on the floor are carried.
  for (const char* c : {"floating", "ground_penetration", "foot_skating", "joint_load", "unexplained_wrench"})
    EXPECT_GT(s["criteria"][c].get<double>(), 0.6) << c;
}

TEST(ScoreCli, Subject01MarkersArePlausible) {
  const json s = validate(data("markers/subject01_walk1.trc") + " --static " + data("markers/subject01_static.trc") +
                              " --mass 72.6",
                          "s01");
  EXPECT_EQ(s["verdict"], "plausible");
  EXPECT_GT(s["clip"].get<double>(), 0.9);  // reached 0.949
}

TEST(ScoreCli, ScoreCsvHasOneColumnPerCriterionAndFailBelowSetsTheExitCode) {
  const std::string dir = out_dir("csv");
  Result r = plumb("validate " + data("bvh/cmu_131_01_walk.bvh") + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir + "/score.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "time,score,unexplained_wrench,foot_skating,ground_penetration,floating,joint_load,joint_range,"
            "bone_length,kinematic_noise");
  size_t rows = 0;
  for (std::string line; std::getline(in, line); ++rows) {
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');  // time
    while (std::getline(ss, cell, ',')) {
      if (cell.empty()) continue;
      const double v = std::stod(cell);
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
  }
  EXPECT_EQ(rows, 994u);
  // The walk scores 0.878: above 0.5 passes, above 0.95 fails with code 1.
  r = plumb("validate " + data("bvh/cmu_131_01_walk.bvh") + " --out " + dir + " --fail-below 0.5");
  EXPECT_EQ(r.code, 0) << r.err;
  r = plumb("validate " + data("bvh/cmu_131_01_walk.bvh") + " --out " + dir + " --fail-below 0.95");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("below --fail-below"), std::string::npos) << r.err;
}

namespace {

// The BVH at `src` with one frame in `every` kept (of the first
// `max_frames`), its frame time multiplied accordingly: the same capture at
// a game's frame rate.
std::string downsampled(const std::string& src, int every, size_t max_frames, const std::string& name) {
  std::ifstream in(src);
  std::string line, head, frames_text;
  double dt = 0;
  size_t kept = 0, k = 0;
  bool motion = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!motion) {
      if (line.rfind("Frames:", 0) == 0) continue;
      if (line.rfind("Frame Time:", 0) == 0) {
        dt = std::stod(line.substr(11));
        motion = true;
        continue;
      }
      head += line + "\n";
      continue;
    }
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (k < max_frames && k % static_cast<size_t>(every) == 0) {
      frames_text += line + "\n";
      ++kept;
    }
    ++k;
  }
  const std::string path = out_dir(name) + ".bvh";
  std::ofstream(path) << head << "Frames: " << kept << "\nFrame Time: " << dt * every << "\n" << frames_text;
  return path;
}

}  // namespace

// kinematic_noise at a game's frame rate: real motion's residual is a
// velocity kink times the frame interval, so the thresholds grow with the
// interval beyond 10 ms (docs/score.md). Before, the hops at 30 Hz scored
// 0.746 and the boxing at 25 Hz 0.46 (implausible) on this criterion alone.
TEST(ScoreCli, CapturesAtGameFrameRatesAreNotNoise) {
  struct Case {
    const char* file;
    int every;
    size_t frames;
    double median_threshold_mm;  // 5 mm x dt / 10 ms
  };
  for (const Case& c : {Case{"bvh/cmu_01_01_hops.bvh", 4, 100000, 5.0 * (4.0 / 120.0) / 0.01},   // 30 Hz
                        Case{"bvh/boxing_toes.bvh", 4, 2000, 5.0 * (4.0 / 100.0) / 0.01},        // 25 Hz, to 20 s
                        Case{"bvh/cmu_131_01_walk.bvh", 4, 100000, 5.0 * (4.0 / 120.0) / 0.01}}) {
    const std::string f = downsampled(data(c.file), c.every, c.frames, std::string("down_") + std::to_string(c.frames));
    const json s = validate(f, std::string("down_") + c.file[4]);
    const json& d = s["details"]["kinematic_noise"];
    EXPECT_EQ(s["criteria"]["kinematic_noise"].get<double>(), 1.0) << c.file;
    // The worst value is the median's (no threshold of 5 mm) or one joint's
    // (3 m/s x the interval): either way under its threshold.
    EXPECT_LT(d["worst_value"].get<double>(), d["threshold"].get<double>()) << c.file;
    EXPECT_TRUE(std::fabs(d["threshold"].get<double>() - c.median_threshold_mm) < 1e-6 ||
                std::fabs(d["threshold"].get<double>() - 3000.0 * c.every / (c.file[4] == 'b' ? 100.0 : 120.0)) < 1e-6)
        << c.file << ": " << d["threshold"];
  }
}

// The same captures through the real-time pipeline (the validator a host
// steps, lag 0): plausible where the offline score is, and the boxing's
// capture fault blamed at the same place. The levels reached: walk 0.723,
// hops 0.937 (session 8, the real-time flight tolerance 0.30; 0.677 with
// 0.15; 0.276 before flights averaged the causal filter's force over the
// judged flight: docs/score.md, Real time).
TEST(ScoreCli, CapturesScoreTheSameVerdictInRealTime) {
  const json walk = validate(data("bvh/cmu_131_01_walk.bvh") + " --realtime", "rt_walk");
  EXPECT_EQ(walk["verdict"], "plausible");
  EXPECT_GT(walk["clip"].get<double>(), 0.65);
  const json hops = validate(data("bvh/cmu_01_01_hops.bvh") + " --realtime", "rt_hops");
  EXPECT_EQ(hops["verdict"], "plausible");
  EXPECT_GT(hops["clip"].get<double>(), 0.85);
  const json boxing = validate(data("bvh/boxing_toes.bvh") + " --realtime", "rt_boxing");
  EXPECT_EQ(boxing["verdict"], "implausible");
  EXPECT_EQ(boxing["worst_window"]["criterion"], "kinematic_noise");
  EXPECT_GE(boxing["worst_window"]["start"].get<double>(), 23.5);  // the fault at 23.8 s
  EXPECT_LE(boxing["worst_window"]["start"].get<double>(), 24.2);
}

// In real time the CLI gives the validator the ground a host would know:
// by default the offline estimate from the clip, which rises with a clip
// raised as a whole — so a raised clip does not float there; `--ground H`
// declares the floor instead (the file's own plane at 0 here), as a host
// declares its own, and the same clip floats. The boxing's first 20 s (its
// feet rest on its ground): raised 15 cm by `plumb corrupt --kind float`.
TEST(ScoreCli, RealTimeJudgesFloatingAgainstTheGroundDeclared) {
  const std::string boxing = downsampled(data("bvh/boxing_toes.bvh"), 1, 2000, "boxing20");
  const std::string raised = out_dir("boxing20_float") + ".bvh";
  const Result c = plumb("corrupt --kind float " + boxing + " " + raised);
  ASSERT_EQ(c.code, 0) << c.err;
  const json est = validate(raised + " --realtime", "rt_float_estimate");
  EXPECT_EQ(est["verdict"], "plausible");  // 0.636 reached: the estimate rose with the clip
  EXPECT_LT(est["details"]["floating"]["worst_value"].get<double>(), 80.0);
  const json floor = validate(raised + " --realtime --ground 0", "rt_float_ground0");
  EXPECT_EQ(floor["verdict"], "implausible");
  EXPECT_EQ(floor["worst_window"]["criterion"], "floating");
  EXPECT_GT(floor["details"]["floating"]["worst_value"].get<double>(), 150.0);
  // The clip itself against the same floor: plausible (0.636 reached).
  const json original = validate(boxing + " --realtime --ground 0", "rt_boxing_ground0");
  EXPECT_EQ(original["verdict"], "plausible");
  EXPECT_LT(original["details"]["floating"]["worst_value"].get<double>(), 80.0);
  // A bad value is refused with the option's name.
  const Result bad = plumb("validate " + boxing + " --ground nope --out " + out_dir("bad_ground"));
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("--ground"), std::string::npos) << bad.err;
}

// Real time at other frame rates and under mild edits: the hops taken one
// frame in four (30 Hz) scored 0.112, implausible, before session 8 (a
// stance carried over by the detector's latency at a take-off judged as
// floating 150 mm up, and a flight's averaged force, 0.435, against 0.15);
// the ±5 % time warp 0.189. The flights' real-time tolerance is 0.30 and a
// foot in stance above the detector's 10 cm gate is its latency, not
// floating (docs/score.md, Real time): 0.761 and 0.939 now. Playback 1.25 x
// faster stays implausible in real time (its flights fall at 1.56 g).
TEST(ScoreCli, RealTimeHopsAtAGameFrameRateAndTimeWarpedArePlausible) {
  const std::string hops30 = downsampled(data("bvh/cmu_01_01_hops.bvh"), 4, 100000, "hops30");
  const json h30 = validate(hops30 + " --realtime", "rt_hops30");
  EXPECT_EQ(h30["verdict"], "plausible");
  EXPECT_GT(h30["clip"].get<double>(), 0.7);  // 0.761 reached
  // plumb corrupt ARGS on the hops into NAME.bvh, then validated in real time.
  auto corrupted_rt = [](const std::string& args, const std::string& name) {
    const std::string bvh = out_dir(name) + ".bvh";
    const Result r = plumb("corrupt " + args + " " + data("bvh/cmu_01_01_hops.bvh") + " " + bvh);
    EXPECT_EQ(r.code, 0) << r.err;
    return validate(bvh + " --realtime", "rt_" + name);
  };
  const json tw = corrupted_rt("--kind timewarp", "hops_timewarp");
  EXPECT_EQ(tw["verdict"], "plausible");
  EXPECT_GT(tw["clip"].get<double>(), 0.85);  // 0.939 reached
  const json fs = corrupted_rt("--kind fast --amount 1.25", "hops_fast125");
  EXPECT_EQ(fs["verdict"], "implausible");
  EXPECT_EQ(fs["worst_window"]["criterion"], "unexplained_wrench");
}

// A root-centred file (its origin at the hips, the floor a leg length below
// it; here the walk moved down 1.5 m): the file's plane lies above the hips
// and cannot be the floor, so floating and penetration are judged against the
// clip's own estimated ground, the summary says so, and the clip scores as
// the walk does on its floor. The same file with its floor declared is sunk.
TEST(ScoreCli, ARootCentredFileIsJudgedAgainstItsOwnGround) {
  const json walk = validate(data("bvh/cmu_131_01_walk_metres.bvh"), "walk_file_ground");
  EXPECT_EQ(walk["ground"]["judged_against"], "file");
  EXPECT_EQ(walk["ground"]["height_m"].get<double>(), 0.0);
  const std::string low = out_dir("walk_low") + ".bvh";
  const Result c = plumb("corrupt --kind sink --amount 1.5 " + data("bvh/cmu_131_01_walk_metres.bvh") + " " + low);
  ASSERT_EQ(c.code, 0) << c.err;
  const std::string dir = out_dir("walk_low");
  const Result r = plumb("validate " + low + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("note: floating, ground_penetration: judged against the ground estimated"), std::string::npos)
      << r.out;
  std::ifstream in(dir + "/summary.json");
  const json sum = json::parse(in);
  const json& s = sum["score"];
  EXPECT_EQ(s["ground"]["judged_against"], "estimated");
  // The estimate: the walk's own (+33 mm above its file's floor) moved down 1.5 m.
  EXPECT_NEAR(s["ground"]["height_m"].get<double>(), 0.033 - 1.5, 0.002);
  EXPECT_EQ(s["verdict"], "plausible");
  EXPECT_NEAR(s["clip"].get<double>(), walk["clip"].get<double>(), 1e-3);  // 0.878 both
  // Against the estimate a sole may lie up to 97 mm below it (the hops' 85 mm).
  EXPECT_EQ(s["details"]["ground_penetration"]["threshold"].get<double>(), 97.0);
  bool noted = false;
  for (const auto& n : sum["notes"]) noted |= n.get<std::string>().find("above the hips") != std::string::npos;
  EXPECT_TRUE(noted) << sum["notes"].dump();
  // Declared, the floor at the file's 0 again: 1.5 m down is penetration.
  const json declared = validate(low + " --ground 0", "walk_low_ground0");
  EXPECT_EQ(declared["ground"]["judged_against"], "declared");
  EXPECT_EQ(declared["verdict"], "implausible");
  EXPECT_EQ(declared["worst_window"]["criterion"], "ground_penetration");
  // A clip sunk 0.3 m (its hips still above the plane) is judged against the file's floor.
  const std::string sunk = out_dir("walk_sunk03") + ".bvh";
  ASSERT_EQ(plumb("corrupt --kind sink --amount 0.3 " + data("bvh/cmu_131_01_walk_metres.bvh") + " " + sunk).code, 0);
  const json s03 = validate(sunk, "walk_sunk03");
  EXPECT_EQ(s03["ground"]["judged_against"], "file");
  EXPECT_EQ(s03["worst_window"]["criterion"], "ground_penetration");
}

// Real time against the file's floor, as a game host declares its own: the
// CMU feet rest 33-47 mm above it (their heel 5 cm above their toe), so with
// resting levels of zero the stance detector missed much of the stance (the
// walk scored 0.259 on joint_load, the hops 0). It learns the levels online
// now (OnlineRestLevel): the walk 0.822 and the hops 0.998 reached, as on the
// estimated ground; the walk held in place still slides.
TEST(ScoreCli, RealTimeAgainstTheFileFloorUnderRestingFeet) {
  const json walk = validate(data("bvh/cmu_131_01_walk_metres.bvh") + " --realtime --ground 0", "rt_walk_ground0");
  EXPECT_EQ(walk["verdict"], "plausible");
  EXPECT_GT(walk["clip"].get<double>(), 0.75);
  EXPECT_EQ(walk["ground"]["judged_against"], "declared");
  const json hops = validate(data("bvh/cmu_01_01_hops.bvh") + " --realtime --ground 0", "rt_hops_ground0");
  EXPECT_EQ(hops["verdict"], "plausible");
  EXPECT_GT(hops["clip"].get<double>(), 0.9);
  const std::string held = out_dir("walk_in_place") + ".bvh";
  ASSERT_EQ(plumb("corrupt --kind in_place " + data("bvh/cmu_131_01_walk_metres.bvh") + " " + held).code, 0);
  const json ip = validate(held + " --realtime --ground 0", "rt_in_place_ground0");
  EXPECT_EQ(ip["verdict"], "implausible");
  EXPECT_EQ(ip["worst_window"]["criterion"], "foot_skating");
}
