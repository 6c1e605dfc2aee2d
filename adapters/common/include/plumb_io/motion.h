// What every adapter produces: a skeleton and a clip in the FILE's own units
// and axes, plus the conventions that tell the plugin how to read them.
// Host-side code (adapters are never linked into the plugin).
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <plumb/plumb.h>

namespace plumb_io {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

// An error in an input file: what, where and why. what() is one line
// "FILE:LINE: message" (LINE omitted when 0).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, size_t line, const std::string& message);
  const std::string& file() const { return file_; }
  size_t line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  size_t line_;
  std::string message_;
};

struct Diagnostic {
  std::string file;
  size_t line = 0;       // 0 = not tied to a line
  std::string message;   // one line
};

struct EndSite {
  int32_t parent = -1;
  Vec3 offset{0, 0, 0};  // file units and axes, parent frame
  std::string name;      // e.g. "LeftToe_end"; may be empty
};

struct Skeleton {
  std::vector<std::string> names;
  std::vector<int32_t> parents;       // topological: parents[0] = -1, parents[i] < i
  std::vector<Vec3> offsets;          // file units and axes
  std::vector<Quat> rest_rotations;   // empty = identity (BVH)
  std::vector<EndSite> end_sites;
  size_t joint_count() const { return names.size(); }
};

struct Conventions {
  double metres_per_unit = 1.0;
  plumb_axis up_axis = PLUMB_AXIS_Y;
  plumb_handedness handedness = PLUMB_RIGHT_HANDED;
  std::string units;        // "m", "cm", "mm", "inch", "cmu"
  std::string units_source; // "detected from ..." or "given"
  std::string up_source;    // "detected from ..." or "given"
};

struct Clip {
  double rate_hz = 0;                 // nominal frame rate
  size_t joint_count = 0;
  std::vector<double> times_s;        // per frame, on the file's clock
  std::vector<Vec3> root_translation; // per frame: world position of joint 0 (file units/axes)
  std::vector<Quat> rotations;        // [frame * joint_count + joint]: local rotations
  // Per-joint animated translations (replace the rest offset) for joints that
  // have them; empty when no joint except the root is translated.
  std::vector<Vec3> translations;     // [frame * joint_count + joint] or empty
  // Frames that should be left out of the analysis (bind pose, duplicate
  // last frame), with the reason; they stay in the arrays above.
  std::vector<size_t> excluded_frames;
  std::vector<std::string> exclusion_reasons;  // parallel to excluded_frames
  // A cycle (game loop): the frame after the last is the first again, so
  // derivatives should wrap around. Set by --loop or by an adapter's
  // detection; loop_source says which and on what figures.
  bool loop = false;
  std::string loop_source;

  size_t frame_count() const { return times_s.size(); }
  const Quat* frame_rotations(size_t f) const { return rotations.data() + f * joint_count; }
};

struct Motion {
  std::string source;       // file path
  std::string format;       // "bvh", "trc", "c3d", "gltf", ...
  Skeleton skeleton;
  Clip clip;
  Conventions conventions;
  std::vector<Diagnostic> warnings;
};

// Slerp from a to b (weight w in [0, 1]) along the arc their signs give: the
// longer one when a . b < 0, unlike Eigen's slerp, which always takes the
// shorter; a caller keeps the signs continuous in time to blend without
// flips. Normalised.
Quat slerp_along(const Quat& a, const Quat& b, double w);

}  // namespace plumb_io
