// Forward kinematics and the whole-body centre of mass. [real-time]
#pragma once
#include "model.h"

namespace plumb {

// World pose of every joint. `local_offsets_m` may be null (rest offsets).
// local_offsets_m[0] is ignored: the root sits at root_m.
void forward_kinematics(const Model& model, const Vec3& root_m, const Quat* local_rotations,
                        const Vec3* local_offsets_m, Vec3* world_position_m,
                        Quat* world_orientation);

// Mass-weighted mean of the segment CoMs. Requires model.has_body().
Vec3 body_com(const Model& model, const Vec3* world_position_m, const Quat* world_orientation);
// The same from the segment CoMs p_j + R_j c_local (world, [segments]) when
// they are at hand; `massless` when the body has no mass (the root).
Vec3 body_com(const Model& model, const Vec3* segment_com_m, const Vec3& massless);

}  // namespace plumb
