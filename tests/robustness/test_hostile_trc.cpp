// TRC and OpenSim (MOT/STO) header counts and frame numbers beyond size_t:
// the readers cast them to size_t / long long, undefined behaviour that UBSan
// caught in fuzz/fuzz_trc and fuzz/fuzz_opensim (inputs kept in
// tests/data/fuzz). They are now compared and printed as the doubles they
// were read as.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include <plumb_io/motion.h>
#include <plumb_io/opensim_table.h>
#include <plumb_io/trc.h>

namespace {

std::string slurp(const std::string& rel) {
  std::ifstream in(std::string(PLUMB_TEST_DATA_DIR) + "/" + rel, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool warned(const plumb_io::MarkerData& md, const std::string& text) {
  for (const auto& w : md.warnings)
    if (w.message.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(HostileTrc, CountsBeyondSizeTAreWarnedWithTheirValue) {
  std::string text = slurp("markers/std_walking2_markers.trc");
  ASSERT_FALSE(text.empty());
  // The header row "250.000000\t250.000000\t126\t44\tmm..." (NumFrames 126,
  // NumMarkers 44) with both counts set to 1e30; the first Frame# to 1e300.
  const std::string header = "250.000000\t250.000000\t126\t44\tmm";
  const size_t h = text.find(header);
  ASSERT_NE(h, std::string::npos);
  text.replace(h, header.size(), "250.000000\t250.000000\t1e30\t1e30\tmm");
  const size_t f = text.find("\n1\t0\t");
  ASSERT_NE(f, std::string::npos);
  text.replace(f, 5, "\n1e300\t0\t");
  std::istringstream in(text);
  const plumb_io::MarkerData md = plumb_io::parse_trc(in, "huge_counts.trc");
  EXPECT_TRUE(warned(md, "NumMarkers says 1e+30 but the file labels 44 markers"));
  EXPECT_TRUE(warned(md, "NumFrames says 1e+30 but the file has 126"));
  EXPECT_EQ(md.first_frame, 0u);  // as for a negative Frame#
  EXPECT_EQ(md.times_s.size(), 126u);
}

TEST(HostileTrc, TheFuzzInputReadsOrIsAnInputError) {
  std::istringstream in(slurp("fuzz/trc_huge_num_markers.trc"));
  try {
    const plumb_io::MarkerData md = plumb_io::parse_trc(in, "trc_huge_num_markers.trc");
    EXPECT_TRUE(warned(md, "NumMarkers says 4.46666666666666")) << md.warnings.size();
  } catch (const plumb_io::InputError& e) {
    EXPECT_FALSE(e.message().empty());
  }
}

TEST(HostileOpenSim, CountsBeyondSizeTAreWarnedWithTheirValue) {
  std::string text = slurp("markers/subject01_walk1_grf.mot");
  ASSERT_FALSE(text.empty());
  for (const char* key : {"nRows=1501", "nColumns=19"}) {
    const size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    text.replace(at, std::string(key).size(), std::string(key).substr(0, std::string(key).find('=') + 1) + "1e30");
  }
  std::istringstream in(text);
  const plumb_io::OpenSimTable t = plumb_io::parse_opensim_table(in, "huge_counts.mot");
  EXPECT_EQ(t.columns.size(), 19u);
  EXPECT_EQ(t.row_count(), 1501u);
  auto has = [&](const std::string& w) {
    for (const auto& d : t.warnings)
      if (d.message.find(w) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has("header declares 1e+30 columns but the labels row has 19"));
  EXPECT_TRUE(has("header declares 1e+30 rows but the file has 1501"));
}

TEST(HostileOpenSim, TheFuzzInputReadsOrIsAnInputError) {
  std::istringstream in(slurp("fuzz/mot_huge_ncolumns.mot"));
  try {
    plumb_io::parse_opensim_table(in, "mot_huge_ncolumns.mot");
  } catch (const plumb_io::InputError& e) {
    EXPECT_FALSE(e.message().empty());
  }
}
