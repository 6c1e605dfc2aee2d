// OpenSim MOT/STO table reader on arbitrary text (and the force plates taken
// from a table when it parses).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include <plumb_io/opensim_table.h>

#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  // --compare-plates reads a GRF .mot as plates (column groups found by name).
  PLUMB_FUZZ_EXPECT_INPUT_ERRORS(plumb_io::grf_plates_from_table(plumb_io::parse_opensim_table(in, "fuzz.mot")));
  return 0;
}
