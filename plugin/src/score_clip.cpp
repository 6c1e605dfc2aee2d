#include "score_clip.h"

#include <algorithm>
#include <cmath>

#include "score_frame.h"

namespace plumb {

bool file_plane_can_be_floor(const Model& model, const Analysis& a, const GroundPlane& file,
                             double* hip_height_m) {
  *hip_height_m = std::nan("");
  const std::vector<int32_t>& role = model.semantics.joint_of_role;
  const int32_t hips[2] = {role.size() > PLUMB_ROLE_HIP_L ? role[PLUMB_ROLE_HIP_L] : -1,
                           role.size() > PLUMB_ROLE_HIP_R ? role[PLUMB_ROLE_HIP_R] : -1};
  if ((hips[0] < 0 && hips[1] < 0) || a.frames == 0 || a.last < a.first) return true;
  const Vec3 up = file.normal.normalized();
  std::vector<double> h;
  h.reserve(a.last - a.first + 1);
  for (size_t f = a.first; f <= a.last; ++f) {
    if (!a.frame[f].analysed) continue;
    Vec3 mid = Vec3::Zero();
    int count = 0;
    for (const int32_t j : hips)
      if (j >= 0) {
        mid += a.position_m[f * a.joints + static_cast<size_t>(j)];
        ++count;
      }
    h.push_back((mid / count - file.point_m).dot(up));
  }
  if (h.empty()) return true;
  const auto mid = h.begin() + static_cast<std::ptrdiff_t>(h.size() / 2);
  std::nth_element(h.begin(), mid, h.end());
  *hip_height_m = *mid;
  return *mid >= 0;
}

bool score_clip(const Model& model, const Analysis& a, const GroundPlane& declared, bool against_estimate,
                ClipScore* out, std::string* error) {
  *out = ClipScore{};
  ScoreModel sm;
  build_score_model(model, &sm);
  if (!sm.valid) {
    *error = "score: the model has no body or no contact model";
    return false;
  }
  const ContactModel& cm = *model.contact;
  const size_t frames = a.frames, n = a.joints;
  out->frame.assign(frames, FrameScore{});
  for (FrameScore& f : out->frame) finish_frame_score(&f);
  out->running.assign(frames, std::nan(""));
  if (frames == 0) return true;
  const size_t first = a.first, last = a.last;
  const double dt = 1.0 / a.rate_hz;
  ContactPlane est;
  est.point = a.ground.point_m;
  est.normal = a.ground.normal.normalized();
  ContactPlane decl;
  decl.point = declared.point_m;
  decl.normal = declared.normal.normalized();
  const Vec3 belt = a.contacts.frame.belt_velocity;
  const bool wrench_ok = a.contacts.frame.fore_aft_assessable && !a.measured_used;
  if (!a.contacts.frame.fore_aft_assessable)
    out->notes.push_back("unexplained_wrench: not assessable, the root is locked in place (in-place cycle): "
                         "the horizontal forces and the moments they make cannot be judged");
  if (a.measured_used)
    out->notes.push_back("unexplained_wrench: not assessable with measured forces (the root residual of "
                         "measured-force inverse dynamics is a data-consistency figure, see loads)");

  // Foot points of every analysed frame (raw kinematics).
  std::vector<FootWorld> feet(2 * frames);
  for (size_t f = first; f <= last; ++f)
    foot_points_world(cm, &a.position_m[f * n], &a.orientation[f * n], &feet[2 * f]);

  // A looping clip (the analysis' a.loop): stencils and windows wrap around
  // the seam, positions one cycle away shifted by the cycle's displacement,
  // as the analysis' derivatives do. wrap(k): the cycle frame of first + k
  // for any integer k, and how many cycles away it lies.
  const size_t m = last - first + 1;
  const bool loop = a.loop;
  const Vec3 delta = a.loop_displacement_m;
  auto wrap = [&](long k, size_t* f) {
    const long mm = static_cast<long>(m);
    const long lap = k >= 0 ? k / mm : -((-k + mm - 1) / mm);
    *f = first + static_cast<size_t>(k - lap * mm);
    return static_cast<double>(lap);
  };
  // Calls take(g) for the frames f + from .. f + to (offsets): around the
  // cycle on a looping clip, clipped to [first, last] otherwise. Returns
  // how many it visited.
  auto visit = [&](size_t f, long from, long to, auto&& take) -> long {
    long count = 0;
    if (loop) {
      for (long k = from; k <= to; ++k, ++count) {
        size_t g = 0;
        wrap(static_cast<long>(f - first) + k, &g);
        take(g);
      }
    } else {
      const long lo = std::max(static_cast<long>(first), static_cast<long>(f) + from);
      const long hi = std::min(static_cast<long>(last), static_cast<long>(f) + to);
      for (long k = lo; k <= hi; ++k, ++count) take(static_cast<size_t>(k));
    }
    return count;
  };

  // Kinematic noise per frame (the whole body's or the worst joint's), then
  // held at its peak, the frame furthest beyond its threshold, over the
  // window (a short fault must empty a window, docs/score.md).
  std::vector<CriterionValue> noise(frames);
  if (m >= 5) {
    std::vector<Vec3> shifted(loop ? 5 * n : 0);
    for (size_t f = first; f <= last; ++f) {
      const Vec3* p[5];
      if (loop) {
        for (int k = 0; k < 5; ++k) {
          size_t g = 0;
          const double lap = wrap(static_cast<long>(f - first) + k - 2, &g);
          p[k] = &a.position_m[g * n];
          if (lap != 0) {
            for (size_t j = 0; j < n; ++j) shifted[k * n + j] = a.position_m[g * n + j] + lap * delta;
            p[k] = &shifted[k * n];
          }
        }
      } else {
        size_t c = f;
        if (c < first + 2) c = first + 2;
        if (c + 2 > last) c = last - 2;
        for (int k = 0; k < 5; ++k) p[k] = &a.position_m[(c - 2 + k) * n];
      }
      score_kinematic_noise(noise_residuals(p, n), dt, model, &noise[f]);
      if (!std::isfinite(noise[f].value)) noise[f].assessable = false;
    }
  }
  const double noise_t = criterion_spec(PLUMB_CRITERION_KINEMATIC_NOISE)->threshold;
  auto beyond = [noise_t](const CriterionValue& c) { return c.value / (c.threshold > 0 ? c.threshold : noise_t); };
  const int w = std::max(1, std::min(kMaxWindowFrames, static_cast<int>(std::lround(kWindowSeconds * a.rate_hz))));
  std::vector<CriterionValue> noise_held(frames);
  for (size_t f = first; f <= last; ++f) {
    CriterionValue peak;
    auto take = [&](size_t k) {
      if (noise[k].assessable && (!peak.assessable || beyond(noise[k]) > beyond(peak))) peak = noise[k];
    };
    visit(f, -(w / 2), w / 2, take);
    noise_held[f] = peak;
  }

  // Skating: slide speed of the most planted point, summed over the last
  // kSkateWindowS.
  const int half = std::max(1, static_cast<int>(std::lround(kSkateHalfBaseS * a.rate_hz)));
  std::vector<double> slide(frames, std::nan(""));
  for (size_t f = first; f <= last; ++f) {
    if (loop && m > static_cast<size_t>(2 * half)) {
      FootWorld ends[2][2];  // [before, after][foot], one cycle away shifted
      for (int e = 0; e < 2; ++e) {
        size_t g = 0;
        const double lap = wrap(static_cast<long>(f - first) + (e ? half : -half), &g);
        for (int ft = 0; ft < 2; ++ft) {
          ends[e][ft] = feet[2 * g + ft];
          for (int p = 0; p < 3; ++p)
            if (cm.foot[ft].has(static_cast<FootPoint>(p))) ends[e][ft].p[p] += lap * delta;
        }
      }
      slide[f] = planted_slide_speed(cm, sm, &feet[2 * f], ends[0], ends[1], 2 * half * dt, est,
                                     a.contacts.rest_level_m, belt, a.frame[f].in_contact);
      continue;
    }
    const size_t i0 = f >= first + half ? f - half : first;
    const size_t i1 = std::min(last, f + half);
    if (i1 <= i0) continue;
    slide[f] = planted_slide_speed(cm, sm, &feet[2 * f], &feet[2 * i0], &feet[2 * i1], (i1 - i0) * dt, est,
                                   a.contacts.rest_level_m, belt, a.frame[f].in_contact);
  }
  const int skate_frames = std::max(1, static_cast<int>(std::lround(kSkateWindowS * a.rate_hz)));

  // Flight (no contact anywhere): the raw CoM must be ballistic. The
  // filtered accelerations smear take-off and landing into the flight, so
  // each flight interval is judged by the least-squares parabola through its
  // raw CoM instead: unexplained force = m |a_fit - g|.
  std::vector<double> flight_force(frames, std::nan(""));
  std::vector<size_t> flight_first(frames, 0), flight_last(frames, 0);  // the flight a frame is in
  // A judged flight whose body is held up (held_up).
  std::vector<uint8_t> flight_held(frames, 0);
  {
    size_t f = first;
    while (f <= last) {
      auto airborne = [&](size_t k) {
        const FrameDynamics& d = a.frame[k];
        if (!d.analysed || d.in_contact[0] || d.in_contact[1]) return false;
        const size_t nb = cm.body.size();
        for (size_t b = 0; b < nb; ++b)
          if (a.contacts.body_state.size() == m * nb && a.contacts.body_state[(k - first) * nb + b]) return false;
        return true;
      };
      if (!airborne(f)) {
        ++f;
        continue;
      }
      size_t e = f;
      while (e + 1 <= last && airborne(e + 1)) ++e;
      const size_t len = e - f + 1;
      // A flight is judged only when the feet are clear of the ground in its
      // middle frame (above the landing gate of contact.h); otherwise the
      // stance detector may have missed a support and nothing is asserted.
      bool clear = true;
      {
        const size_t mid = (f + e) / 2;
        for (int ft = 0; ft < 2; ++ft)
          for (int p = 0; p < 3; ++p) {
            if (!cm.foot[ft].has(static_cast<FootPoint>(p))) continue;
            const double h = est.height(feet[2 * mid + ft].p[p]) - cm.foot[ft].nominal_height_m[p] -
                             a.contacts.rest_level_m[ft][p];
            if (h < contact_rules::kFootLandingGate) clear = false;
          }
      }
      if (len >= 5 && clear) {
        // Fit c(t) = c0 + v t + a t^2 / 2 per axis (normal equations, t from the middle).
        const double tm = 0.5 * (a.time_s[f] + a.time_s[e]);
        Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
        Eigen::Matrix<double, 3, 3> B = Eigen::Matrix<double, 3, 3>::Zero();
        for (size_t k = f; k <= e; ++k) {
          const double t = a.time_s[k] - tm;
          const Eigen::Vector3d phi(1.0, t, 0.5 * t * t);
          N += phi * phi.transpose();
          B += phi * a.frame[k].com_m.transpose();
        }
        const Eigen::Matrix3d X = N.ldlt().solve(B);  // rows: c0, v, a
        const Vec3 acc = X.row(2).transpose();
        const Vec3 g(0, 0, -9.81);
        const double v = (acc - g).norm() / 9.81;
        const bool held = held_up((acc.z() - g.z()) / 9.81, kFlightGravityTolerance);
        for (size_t k = f; k <= e; ++k) {
          flight_force[k] = v;
          flight_first[k] = f;
          flight_last[k] = e;
          flight_held[k] = held;
        }
      } else {
        for (size_t k = f; k <= e; ++k) flight_force[k] = -1;  // too short to judge
      }
      f = e + 1;
    }
  }

  // Stance: the moment part of the residual, sustained over the window (the
  // smallest per-frame fraction over the w frames centred on the frame,
  // each in stance with every possible support seen), so that the filter's
  // smear of a change of support is not judged (score_frame.h).
  std::vector<double> stance_moment(frames, std::nan("")), sustained(frames, 0.0);
  if (wrench_ok) {
    for (size_t f = first; f <= last; ++f)
      if (a.frame[f].analysed && !std::isfinite(flight_force[f]) &&
          supports_all_seen(cm, &feet[2 * f], est, a.contacts.rest_level_m, a.frame[f].in_contact))
        stance_moment[f] = com_moment_fraction(sm, a.frame[f].residual, a.frame[f].com_m, est.height(a.frame[f].com_m));
    for (size_t f = first; f <= last; ++f) {
      double low = INFINITY;
      bool whole = true;
      auto take = [&](size_t k) {
        if (std::isfinite(stance_moment[k])) low = std::min(low, stance_moment[k]);
        else whole = false;
      };
      // A whole window: not at the ends of a clip, not on a cycle shorter
      // than the window.
      const long count = visit(f, -(w / 2), w / 2, take);
      whole = whole && count == 2 * (w / 2) + 1 && !(loop && m < static_cast<size_t>(w));
      sustained[f] = whole ? low : 0.0;
    }
  }

  ClipScoreAccumulator acc;
  acc.configure(a.rate_hz);
  for (size_t f = first; f <= last; ++f) {
    const FrameDynamics& fd = a.frame[f];
    FrameScore& fs = out->frame[f];
    const Vec3* pos = &a.position_m[f * n];
    const Quat* rot = &a.orientation[f * n];
    if (fd.analysed) {
      // A judged flight's frame beyond the filter's reach of its take-off
      // and landing (kFlightEdgeS).
      const bool inner_flight = flight_force[f] >= 0 && a.time_s[f] - a.time_s[flight_first[f]] >= kFlightEdgeS &&
                                a.time_s[flight_last[f]] - a.time_s[f] >= kFlightEdgeS;
      if (wrench_ok) {
        const double h = est.height(fd.com_m);
        CriterionValue& uw = fs.c[PLUMB_CRITERION_UNEXPLAINED_WRENCH];
        const double moment = score_unexplained(sm, fd.residual, fd.com_m, h, &uw, &fs);
        if (std::isfinite(flight_force[f])) {
          uw.assessable = flight_force[f] >= 0;
          uw.value = flight_force[f] >= 0 ? flight_force[f] : 0.0;
          uw.threshold = kFlightGravityTolerance;
          // The angular momentum about the CoM, conserved in flight: judged
          // from the filtered kinematics beyond the filter's reach of the
          // flight's ends.
          if (inner_flight) uw.value = std::max(uw.value, moment);
        } else {
          combine_stance_moment(sustained[f], &uw);
        }
      }
      fs.cop_outside_m = std::max(fd.cop_outside_m[0], fd.cop_outside_m[1]);
      // A frame of a held flight, beyond the filter's reach of its ends,
      // that itself demands support: floating on either foot.
      const bool held = wrench_ok && flight_held[f] && inner_flight &&
                        held_up(fd.residual.force_n.z() / sm.weight_n, kFlightGravityTolerance);
      const double low[2] = {lowest_foot_height(cm, sm, pos, feet[2 * f], decl, a.contacts.rest_level_m[0], 0),
                             lowest_foot_height(cm, sm, pos, feet[2 * f + 1], decl, a.contacts.rest_level_m[1], 1)};
      score_ground(low, fd.in_contact, held, INFINITY, &fs.c[PLUMB_CRITERION_GROUND_PENETRATION],
                   &fs.c[PLUMB_CRITERION_FLOATING], &fs.height_offset_m);
      if (against_estimate) fs.c[PLUMB_CRITERION_GROUND_PENETRATION].threshold = kEstimatedGroundPenetrationMm;
      score_joint_load(sm, model, rot, &a.joint_moment_nm[f * n], &fs.c[PLUMB_CRITERION_JOINT_LOAD]);
    }
    if (std::isfinite(slide[f])) {
      double sum = 0;
      // The sustained part: the window's slowest frame, every frame of a
      // full window planted with a foot in stance (score_frame.h).
      double low = INFINITY;
      long counted = 0;
      const auto take = [&](size_t g) {
        if (std::isfinite(slide[g])) sum += slide[g] * dt;
        const uint8_t* in = a.frame[g].in_contact;
        if (std::isfinite(slide[g]) && (in[0] || in[1])) {
          low = std::min(low, slide[g]);
          ++counted;
        }
      };
      // The last skate_frames frames (on a loop, over the seam: at most one cycle).
      const long back = loop ? std::min<long>(skate_frames, static_cast<long>(m)) : skate_frames;
      const long frames_in = visit(f, 1 - back, 0, take);
      CriterionValue& c = fs.c[PLUMB_CRITERION_FOOT_SKATING];
      c.assessable = true;
      c.value = sum * 1000.0;
      if (frames_in == skate_frames && counted == frames_in)
        combine_sustained_slide(low * kSkateWindowS * 1000.0, &c);
    }
    score_joint_range(sm, model, pos, rot, &fs.c[PLUMB_CRITERION_JOINT_RANGE]);
    if (a.joint_offsets)
      score_bone_length(model, pos, &fs.c[PLUMB_CRITERION_BONE_LENGTH]);
    else
      score_bone_length_rest(model, &fs.c[PLUMB_CRITERION_BONE_LENGTH]);
    if (noise_held[f].assessable) fs.c[PLUMB_CRITERION_KINEMATIC_NOISE] = noise_held[f];
    finish_frame_score(&fs);
    acc.push(a.time_s[f], fs);
    out->running[f] = acc.state().score;
  }
  out->clip = acc.state();
  return true;
}

}  // namespace plumb
