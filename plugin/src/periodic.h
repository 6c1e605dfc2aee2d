// Looping clips (PLUMB_CLIP_LOOP, docs/inputs.md "Looping clips"): one
// period of a cycle, n uniform frames, the frame after the last being the
// first again. The offline filters and derivatives then wrap around the
// seam instead of treating the ends as boundaries.
//
// Periodic extension: sample k of the endless signal (any integer k) is
//     x[k mod n] * sign^q + q * delta,   q = floor(k / n),
// delta = the displacement per cycle (a root that travels: points only;
// 0 for in-place cycles), sign = +1, or -1 for a quaternion component whose
// continuous lift ends on -q[0] (the rotation closes, its quaternion sign
// flips over the cycle).
//
// Zero-phase filtering of that signal: filtfilt (filter.h) over the period
// padded on each side by P samples of the extension itself (the other end of
// the cycle, as often round as P needs), P such that the filter's impulse
// envelope |p|^P (|p| = sqrt(a2), the pole radius) is below 1e-12; the
// middle n samples are kept. What reaches them from filtfilt's own outer
// padding has decayed by that envelope, so the result is the circular
// (steady-state) filtering of the endless signal: for a sinusoid with an
// integer number of periods in the clip, the output is |H(f)|^2 times it at
// every frame, the ends included (tests/loop). A linear drift (delta) passes
// unchanged (the double pass has no group delay and unit DC gain).
//
// Derivatives: central differences on the filtered extension (x[-1] and
// x[n] are the extension's), i.e. modulo the frame count: no one-sided end
// formulas. Rotations: sign continuity along the cycle and across the seam,
// then as smooth_rotations_offline (rotation_filter.h) with the neighbours of
// frames 0 and n-1 taken across the seam.
//
// Offline, create time (allocates; never on the per-frame path).
#pragma once
#include <cstddef>
#include <vector>

#include "contact.h"
#include "filter.h"
#include "math.h"

namespace plumb {

// Samples of the periodic extension needed on each side (see above); at
// least 9 (scipy's filtfilt pad), may exceed n (the cycle is repeated).
size_t periodic_pad_length(const Biquad& f);

// Zero-phase filtering of one period x[0..n) of the extended signal (delta,
// sign as above). False (y untouched) when n < 2 or x is not finite. y may
// alias x.
bool filtfilt_periodic(const Biquad& f, const double* x, size_t n, double delta, double sign, double* y);

// Offline smoothing of one period of Vec3 trajectories (uniform frames at
// rate_hz; delta = displacement per cycle): filtfilt_periodic per
// coordinate, then central differences across the seam. Any output may be
// null; outputs are resized to x.size(). False on bad rate, cut-off, fewer
// than 3 frames or non-finite input.
bool smooth_points_periodic(const std::vector<Vec3>& x, const Vec3& delta, double rate_hz, double cutoff_hz,
                            std::vector<Vec3>* position, std::vector<Vec3>* velocity,
                            std::vector<Vec3>* acceleration);

// Offline smoothing of one period of orientations (world frame, either
// sign): as smooth_rotations_offline, periodic. False as that function, or
// with fewer than 3 frames.
bool smooth_rotations_periodic(const std::vector<Quat>& q, double rate_hz, double cutoff_hz,
                               std::vector<Quat>* orientation, std::vector<Vec3>* omega,
                               std::vector<Vec3>* omega_dot);

// The displacement per cycle of a root trajectory root[0..n) (one period,
// n >= 3, internal frame, Z up): either 0 (an in-place cycle: the frame
// after the last is root[0]) or the root-motion estimate, the horizontal
// part of (root[n-1] - root[0]) * n / (n - 1) (the net travel plus one
// frame's mean advance; vertically a cycle comes back to its height: a
// staircase loop is not supported), whichever makes the seam step
// root[0] + delta - root[n-1] continue the steps on either side best: the
// smaller |s_seam - s_before| + |s_after - s_seam| (s_before = root[n-1] -
// root[n-2], s_after = root[1] - root[0]), i.e. the smaller second
// difference at the seam. No threshold: each hypothesis is judged by the
// acceleration it would create at the seam. *root_motion says which.
Vec3 cycle_displacement(const std::vector<Vec3>& root, bool* root_motion);

// Stance phases of one period c (frames of one cycle; period_s its duration,
// delta the displacement per cycle, internal frame): detect_contacts over
// the cycle repeated before and after, the middle kept (contact_clip.cpp).
// Contact states, events and body states are the cycle's; a body-contact
// interval over the seam ends past the cycle's last frame (its frames wrap
// modulo the frame count). Errors as detect_contacts, or a period not
// longer than the frames' time span.
ContactResult detect_contacts_periodic(const ContactModel& cm, const ClipTrajectories& c,
                                       const ContactOptions& options, double period_s, const Vec3& delta);

}  // namespace plumb
