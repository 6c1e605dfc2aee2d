// The score of a whole analysed clip (offline; allocates, create time only).
#pragma once
#include <string>
#include <vector>

#include "analysis.h"
#include "score.h"

namespace plumb {

struct ClipScore {
  std::vector<FrameScore> frame;   // [frames]; excluded frames: nothing assessable
  std::vector<double> running;     // [frames] the clip score after each frame
  ClipScoreState clip;
  std::vector<std::string> notes;  // why a criterion is not assessable, ...
};

// Whether the file's own ground plane (`file`: its origin, normal along its
// up axis) can be the floor the clip stands on, when the host declares none.
// Not when it lies above the hips: over the analysed frames the median
// height on it of the hip joints' midpoint (raw kinematics) is below zero.
// A plane through the pelvis is a root-centred file's origin; a stance a
// leg length below its floor is no motion to judge (a `sink` by a whole
// leg), so the clip's estimated ground is the one to use. *hip_height_m:
// that median (NaN without a hip joint: then true, nothing to tell by).
bool file_plane_can_be_floor(const Model& model, const Analysis& analysis, const GroundPlane& file,
                             double* hip_height_m);

// `declared`: the ground the motion is judged against for penetration and
// floating (the host's, else the file's origin plane); the analysis' own
// ground (estimated from the clip) is used for stance and skating.
// `clip` gives the raw motion (the analysis keeps its raw kinematics too).
// `against_estimate`: `declared` is the analysis' own estimated ground (none
// declared, the file's plane not a floor): penetration is judged against
// kEstimatedGroundPenetrationMm.
bool score_clip(const Model& model, const Analysis& analysis, const GroundPlane& declared, bool against_estimate,
                ClipScore* out, std::string* error);

}  // namespace plumb
