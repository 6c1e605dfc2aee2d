// The JSON inputs (--map, --anthropometry, --markers, --dh) on text that
// nlohmann::json refuses with something other than a parse_error: a number
// beyond the range of double throws out_of_range.406, which escaped the
// readers as a stray exception (found by fuzz/fuzz_json; input kept in
// tests/data/fuzz). Each must now be an InputError naming the file.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>

#include <plumb_io/dh_model.h>
#include <plumb_io/json_inputs.h>
#include <plumb_io/markers_model.h>
#include <plumb_io/motion.h>

namespace {

using Reader = std::function<void(const std::string&)>;

// The reader must throw InputError (and nothing else) saying the JSON is bad.
void expect_bad_json(const Reader& read, const std::string& text, const char* what) {
  try {
    read(text);
    ADD_FAILURE() << what << ": accepted " << text;
  } catch (const plumb_io::InputError& e) {
    EXPECT_NE(e.message().find("not valid JSON"), std::string::npos) << what << ": " << e.message();
    EXPECT_NE(e.message().find("number overflow"), std::string::npos) << what << ": " << e.message();
  }
}

const Reader kReaders[] = {
    [](const std::string& t) { plumb_io::parse_joint_map(t, "map.json"); },
    [](const std::string& t) { plumb_io::parse_anthropometry(t, "anthro.json"); },
    [](const std::string& t) { plumb_io::parse_definitions(t, "markers.json"); },
    [](const std::string& t) { plumb_io::parse_dh_model(t, "dh.json"); },
};
const char* const kNames[] = {"joint map", "anthropometry", "marker definitions", "DH model"};

}  // namespace

TEST(HostileJson, ANumberBeyondDoubleIsAnInputErrorInEveryReader) {
  for (size_t i = 0; i < std::size(kReaders); ++i) {
    expect_bad_json(kReaders[i], R"({"x": 1E400})", kNames[i]);
    expect_bad_json(kReaders[i], R"({"x": [0, -1e99999]})", kNames[i]);
  }
}

TEST(HostileJson, TheFuzzInputReadsAsAnInputError) {
  std::ifstream in(std::string(PLUMB_TEST_DATA_DIR) + "/fuzz/json_anthropometry_number_overflow.bin", std::ios::binary);
  ASSERT_TRUE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  ASSERT_EQ(bytes[0], '\001');  // fuzz_json's selector: parse_anthropometry
  expect_bad_json(kReaders[1], bytes.substr(1), kNames[1]);
}
