// The whole-clip analysis through the ABI: clip and measured forces in the
// host's conventions in, per-frame results in the host's axes (SI) out.
#include "analysis_api.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>

#include "analysis.h"
#include "score_clip.h"
#include "filter.h"
#include "memory.h"
#include "motion_state.h"
#include "message.h"

namespace {

using plumb::MessageWriter;
using plumb::Quat;
using plumb::Vec3;

constexpr uint32_t kAnalysisMagic = 0x414D4C50u;  // "PLMA"

void say(plumb_message* m, const std::string& text) {
  if (m) MessageWriter(m->text, sizeof m->text).str(text.c_str());
}

void copy_text(char* dst, size_t cap, const std::string& s) {
  MessageWriter(dst, cap).str(s.c_str());
}

// Measured forces -> the clip's frames, internal frame. Each plate wrench is
// turned into force + moment about the origin (linear in the signals, so it
// can be filtered where the CoP is undefined), low-passed at the plate rate
// with the kinematics' filter (consistent filtering), sampled at the frame
// times, and turned back into a CoP on the ground plane and a free moment.
bool resample_measured(const plumb::Model& model, const plumb_measured_forces& in,
                       const std::vector<double>& frame_times, double cutoff_hz, double ground_height,
                       plumb::MeasuredInput* out, std::string* error) {
  const plumb::AxisConversion& c = model.conventions;
  const size_t ns = in.sample_count;
  if (ns < 4 || !in.times_s) {
    *error = "measured forces: at least 4 samples with time stamps are needed";
    return false;
  }
  for (size_t k = 1; k < ns; ++k)
    if (!(in.times_s[k] > in.times_s[k - 1])) {
      *error = "measured forces: sample " + std::to_string(k) + ": time is not after the previous";
      return false;
    }
  const double rate = (ns - 1) / (in.times_s[ns - 1] - in.times_s[0]);
  plumb::Biquad bq;
  const bool filter = plumb::butterworth2_filtfilt_design(cutoff_hz, rate, &bq);
  const double* force[2] = {in.left_force_n, in.right_force_n};
  const double* cop[2] = {in.left_cop_m, in.right_cop_m};
  const double* tz[2] = {in.left_free_moment_nm, in.right_free_moment_nm};
  const double sign_tz = c.mirrored ? -1.0 : 1.0;  // a moment about the vertical is axial
  for (int foot = 0; foot < 2; ++foot) {
    const size_t nf = frame_times.size();
    out->force_n[foot].assign(nf, Vec3::Zero());
    out->cop_m[foot].assign(nf, Vec3::Constant(std::nan("")));
    out->free_moment_nm[foot].assign(nf, 0.0);
    if (!force[foot]) continue;
    std::vector<double> ch[6];
    for (auto& v : ch) v.resize(ns);
    for (size_t k = 0; k < ns; ++k) {
      const Vec3 f = c.direction_to_internal(force[foot] + 3 * k);
      Vec3 p = Vec3::Zero();
      if (cop[foot] && std::isfinite(cop[foot][3 * k]) && std::isfinite(cop[foot][3 * k + 1]) &&
          std::isfinite(cop[foot][3 * k + 2]))
        p = c.direction_to_internal(cop[foot] + 3 * k);
      const double t = tz[foot] && std::isfinite(tz[foot][k]) ? sign_tz * tz[foot][k] : 0.0;
      if (!f.allFinite()) {
        *error = "measured forces: sample " + std::to_string(k) + " of the " +
                 (foot == 0 ? "left" : "right") + " foot is not finite";
        return false;
      }
      const Vec3 moment = p.cross(f) + Vec3(0, 0, t);  // about the origin
      for (int d = 0; d < 3; ++d) {
        ch[d][k] = f[d];
        ch[3 + d][k] = moment[d];
      }
    }
    if (filter)
      for (auto& v : ch) plumb::filtfilt(bq, v.data(), v.size(), v.data());
    size_t k = 0;
    for (size_t i = 0; i < nf; ++i) {
      const double t = frame_times[i];
      if (t < in.times_s[0] || t > in.times_s[ns - 1]) continue;  // no data: unloaded
      while (k + 2 < ns && in.times_s[k + 1] < t) ++k;
      const double u = (t - in.times_s[k]) / (in.times_s[k + 1] - in.times_s[k]);
      double v[6];
      for (int d = 0; d < 6; ++d) v[d] = ch[d][k] + u * (ch[d][k + 1] - ch[d][k]);
      const Vec3 f(v[0], v[1], v[2]), mo(v[3], v[4], v[5]);
      out->force_n[foot][i] = f;
      if (f.z() > 1e-6) {
        const double h = ground_height;
        const double px = (h * f.x() - mo.y()) / f.z();
        const double py = (mo.x() + h * f.y()) / f.z();
        out->cop_m[foot][i] = Vec3(px, py, h);
        out->free_moment_nm[foot][i] = mo.z() - (px * f.y() - py * f.x());
      }
    }
  }
  out->present = true;
  return true;
}

}  // namespace

struct plumb_analysis {
  uint32_t magic = kAnalysisMagic;
  plumb_model* owner = nullptr;
  plumb::Analysis data;
  plumb::ClipScore score;
  plumb_score_ground score_ground = PLUMB_SCORE_GROUND_DECLARED;
  plumb::GroundPlane score_plane;   // internal: what penetration and floating were judged against
  std::vector<std::string> notes;   // the analysis' then the score's (analysis_get_note)
};

namespace plumb_abi {

plumb_status analysis_create(const plumb_model* model, const plumb_analysis_info* info,
                             const plumb_clip_desc* clip, plumb_analysis** out, plumb_message* error) {
  say(error, "");
  if (out) *out = nullptr;
  if (!live_model(model)) {
    say(error, "analysis_create: model is not a live plumb model");
    return PLUMB_ERROR_INVALID_HANDLE;
  }
  if (!clip || !out) {
    say(error, "analysis_create: clip and out_analysis must not be NULL");
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  plumb_analysis_info defaults{};
  defaults.struct_size = sizeof defaults;
  if (!info) info = &defaults;
  // plumb_clip_desc grew (flags, loop_period_s appended): a host built
  // against the older header passes the struct up to `excluded`; what it
  // does not pass reads as zero (no flags).
  constexpr size_t kClipDescV1 = offsetof(plumb_clip_desc, flags);
  if (info->struct_size < sizeof(plumb_analysis_info) || clip->struct_size < kClipDescV1) {
    say(error, "analysis_create: info or clip struct_size is too small (clip: at least " +
                   std::to_string(kClipDescV1) + " bytes, given " + std::to_string(clip->struct_size) + ")");
    return PLUMB_ERROR_STRUCT_SIZE;
  }
  plumb_clip_desc clip_copy{};
  std::memcpy(&clip_copy, clip, std::min<size_t>(clip->struct_size, sizeof clip_copy));
  clip_copy.struct_size = sizeof clip_copy;
  clip = &clip_copy;
  if (clip->flags & ~static_cast<uint32_t>(PLUMB_CLIP_LOOP)) {
    say(error, "analysis_create: clip flags " + std::to_string(clip->flags) +
                   " has bits that are not PLUMB_CLIP_* flags (only PLUMB_CLIP_LOOP = 1 is defined)");
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  if (clip->loop_period_s != 0 && !(clip->flags & PLUMB_CLIP_LOOP)) {
    say(error, "analysis_create: loop_period_s is only used with PLUMB_CLIP_LOOP");
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  const plumb::Model& m = *model->model;
  const size_t n = m.joint_count();
  const size_t frames = clip->frame_count;
  if (frames == 0 || !clip->times_s || !clip->root_translations || !clip->rotations) {
    say(error, "analysis_create: the clip needs frame_count > 0, times_s, root_translations and rotations");
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  return guarded(error, [&]() -> plumb_status {
    const plumb::AxisConversion& c = m.conventions;
    plumb::ClipInput in;
    in.frames = frames;
    in.time_s.assign(clip->times_s, clip->times_s + frames);
    in.root_m.resize(frames);
    in.local.resize(frames * n);
    if (clip->translations) in.offsets_m.resize(frames * n);
    if (clip->excluded) in.excluded.assign(clip->excluded, clip->excluded + frames);
    in.loop = (clip->flags & PLUMB_CLIP_LOOP) != 0;
    in.loop_period_s = clip->loop_period_s;
    for (size_t f = 0; f < frames; ++f) {
      if (!std::isfinite(in.time_s[f]) || (f > 0 && !(in.time_s[f] > in.time_s[f - 1]))) {
        say(error, "analysis_create: frame " + std::to_string(f) + ": time is not finite or not after the previous frame");
        return PLUMB_ERROR_INVALID_POSE;
      }
      const double* r = clip->root_translations + 3 * f;
      if (!std::isfinite(r[0]) || !std::isfinite(r[1]) || !std::isfinite(r[2])) {
        say(error, "analysis_create: frame " + std::to_string(f) + ": root translation is not finite");
        return PLUMB_ERROR_INVALID_POSE;
      }
      in.root_m[f] = c.position_to_internal(r);
      for (size_t j = 0; j < n; ++j) {
        const double* q = clip->rotations + 4 * (f * n + j);
        const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
        if (!std::isfinite(n2) || std::fabs(std::sqrt(n2) - 1.0) > 1e-2) {
          say(error, "analysis_create: frame " + std::to_string(f) + ": joint " + std::to_string(j) + " '" +
                         m.skeleton.names[j] + "': rotation is not a unit quaternion");
          return PLUMB_ERROR_INVALID_POSE;
        }
        in.local[f * n + j] = c.rotation_to_internal(q).normalized();
        if (clip->translations) {
          const double* t = clip->translations + 3 * (f * n + j);
          in.offsets_m[f * n + j] = c.position_to_internal(t);
          if (!in.offsets_m[f * n + j].allFinite()) {
            say(error, "analysis_create: frame " + std::to_string(f) + ": joint '" + m.skeleton.names[j] +
                           "': translation is not finite");
            return PLUMB_ERROR_INVALID_POSE;
          }
        }
      }
    }
    plumb::AnalysisOptions opt;
    if (info->cutoff_hz != 0) opt.cutoff_hz = info->cutoff_hz;
    opt.method = info->contact_method;
    if (opt.method < PLUMB_CONTACT_AUTO || opt.method > PLUMB_CONTACT_CONFIGURATION) {
      say(error, "analysis_create: contact_method is not a plumb_contact_method");
      return PLUMB_ERROR_INVALID_ARGUMENT;
    }
    opt.treadmill = info->treadmill;
    if (opt.treadmill < PLUMB_TREADMILL_AUTO || opt.treadmill > PLUMB_TREADMILL_GIVEN) {
      say(error, "analysis_create: treadmill is not a plumb_treadmill_mode");
      return PLUMB_ERROR_INVALID_ARGUMENT;
    }
    opt.belt_velocity = c.direction_to_internal(info->belt_velocity_mps);
    if (info->ground) {
      const plumb_ground& g = *info->ground;
      if (g.struct_size < sizeof(plumb_ground) || g.kind != PLUMB_GROUND_PLANE) {
        say(error, "analysis_create: ground must be a plumb_ground plane");
        return PLUMB_ERROR_INVALID_ARGUMENT;
      }
      char why[256] = {0};
      if (!plumb::ground_plane_to_internal(c, g, &opt.ground.point_m, &opt.ground.normal, why, sizeof why)) {
        say(error, std::string("analysis_create: ") + why);
        return PLUMB_ERROR_INVALID_ARGUMENT;
      }
      opt.has_ground = true;
    }
    const bool realtime = (info->flags & PLUMB_ANALYSIS_REALTIME) != 0;
    if (realtime && (info->flags & PLUMB_ANALYSIS_USE_MEASURED)) {
      say(error, "analysis_create: PLUMB_ANALYSIS_REALTIME cannot use measured forces (the real-time "
                 "pipeline estimates them); drop PLUMB_ANALYSIS_USE_MEASURED");
      return PLUMB_ERROR_INVALID_ARGUMENT;
    }
    if (!realtime && info->lag_frames != 0) {
      say(error, "analysis_create: lag_frames is only used with PLUMB_ANALYSIS_REALTIME");
      return PLUMB_ERROR_INVALID_ARGUMENT;
    }
    void* mem = plumb::allocate(sizeof(plumb_analysis), alignof(plumb_analysis));
    if (!mem) throw std::bad_alloc();
    auto* h = new (mem) plumb_analysis();
    std::string why;
    bool ok = true;
    if (realtime) {
      // The ground a host would give its validator: the one given, else the
      // offline estimate from the clip.
      plumb_ground g{};
      Vec3 belt = opt.treadmill == PLUMB_TREADMILL_GIVEN ? opt.belt_velocity : Vec3::Zero();
      if (info->ground && opt.treadmill != PLUMB_TREADMILL_AUTO) {
        g = *info->ground;
      } else {
        // The offline analysis gives what a host would know of its clip:
        // the ground (unless given) and, on a treadmill, the belt velocity.
        plumb::Analysis probe;
        ok = plumb::analyse_clip(m, in, opt, &probe, &why);
        if (ok && opt.treadmill == PLUMB_TREADMILL_AUTO) belt = probe.contacts.frame.belt_velocity;
        if (ok && info->ground) {
          g = *info->ground;
        } else if (ok) {
          g.struct_size = sizeof g;
          g.kind = PLUMB_GROUND_PLANE;
          const Vec3 p = c.vector_to_host(probe.ground.point_m) / c.metres_per_unit;
          const Vec3 nrm = c.vector_to_host(probe.ground.normal);
          for (int d = 0; d < 3; ++d) {
            g.point[d] = p[d];
            g.normal[d] = nrm[d];
          }
        }
      }
      if (ok) ok = plumb::analyse_clip_realtime(m, *clip, info->lag_frames, opt.cutoff_hz, g, belt, in.loop,
                                                 in.loop_period_s, &h->data, &why);
    } else if (info->measured) {
      if (info->measured->struct_size < sizeof(plumb_measured_forces)) {
        why = "measured.struct_size is too small";
        ok = false;
      } else {
        // The plates' CoP goes on the ground: estimate it first from the kinematics.
        plumb::Analysis probe;
        ok = plumb::analyse_clip(m, in, opt, &probe, &why);
        if (ok) {
          ok = resample_measured(m, *info->measured, in.time_s, opt.cutoff_hz, probe.ground.point_m.z(),
                                 &opt.measured, &why);
          opt.measured.use = (info->flags & PLUMB_ANALYSIS_USE_MEASURED) != 0;
          if (!opt.has_ground) {
            opt.has_ground = true;
            opt.ground = probe.ground;
          }
        }
      }
    }
    if (ok && !realtime) ok = plumb::analyse_clip(m, in, opt, &h->data, &why);
    if (ok) {
      // Penetration and floating are judged against the host's ground when
      // given, else the file's own ground plane (its origin, up axis). In
      // the real-time mode the same scorer runs over the real-time dynamics.
      // A file plane above the hips is not a floor (file_plane_can_be_floor):
      // then the clip's estimated ground, and a note says so.
      plumb::GroundPlane declared;
      std::string ground_note;
      if (info->ground) {
        declared = opt.ground;  // checked and converted above (ground_plane_to_internal)
      } else if (realtime) {
        declared = h->data.ground;  // what the validator was given (above)
        h->score_ground = PLUMB_SCORE_GROUND_ESTIMATED;
        ground_note = "floating, ground_penetration: judged against the ground estimated from the clip (real "
                      "time, none declared): a clip raised or sunk as a whole is not seen";
      } else {
        const double origin[3] = {0, 0, 0};
        double up[3] = {0, 0, 0};
        up[c.up_axis] = 1;
        declared.point_m = c.position_to_internal(origin);
        declared.normal = c.direction_to_internal(up).normalized();
        h->score_ground = PLUMB_SCORE_GROUND_FILE;
        double hip = 0;
        if (!plumb::file_plane_can_be_floor(m, h->data, declared, &hip)) {
          const double below = (h->data.ground.point_m - declared.point_m).dot(declared.normal);
          declared = h->data.ground;
          h->score_ground = PLUMB_SCORE_GROUND_ESTIMATED;
          char buf[480];
          std::snprintf(buf, sizeof buf,
                        "floating, ground_penetration: judged against the ground estimated from the clip, not "
                        "the file's ground plane: that plane lies above the hips (their median height on it "
                        "%.3f m; the estimated ground %.3f m along up), so it is not a floor (a root-centred "
                        "file); a clip raised or sunk as a whole is not seen: declare the floor (plumb "
                        "validate --ground, plumb_analysis_info.ground) to judge against it",
                        hip, below);
          ground_note = buf;
        }
      }
      h->score_plane = declared;
      if (realtime)
        h->score.clip = h->data.realtime.clip_score;  // the validator scored every frame
      else
        ok = plumb::score_clip(m, h->data, declared, h->score_ground == PLUMB_SCORE_GROUND_ESTIMATED, &h->score,
                               &why);
      if (ok) {
        h->notes = h->data.notes;
        if (!ground_note.empty()) h->notes.push_back(ground_note);
        h->notes.insert(h->notes.end(), h->score.notes.begin(), h->score.notes.end());
      }
    }
    if (!ok) {
      h->~plumb_analysis();
      plumb::deallocate(h);
      say(error, "analysis_create: " + why);
      return PLUMB_ERROR_INVALID_ARGUMENT;
    }
    h->owner = const_cast<plumb_model*>(model);
    h->owner->references.fetch_add(1, std::memory_order_relaxed);
    note_object_created();
    *out = h;
    return PLUMB_OK;
  });
}

void analysis_destroy(plumb_analysis* a) {
  if (!a || a->magic != kAnalysisMagic) return;
  plumb_model* owner = a->owner;
  a->~plumb_analysis();
  mark_dead(a);
  plumb::deallocate(a);
  note_object_destroyed();
  release_model(owner);
}

static bool live_analysis(const plumb_analysis* a) { return a && a->magic == kAnalysisMagic; }

// Real-time mode: the validator's result of that frame, copied into the
// caller's arrays (those it gives, when they fit). Arrays the caller does not
// give are not written, as in validator_step.
static plumb_status realtime_frame(const plumb::RealtimeRecord& rec, uint32_t frame, plumb_frame_result* r) {
  const plumb_frame_result& s = rec.result[frame];
  const size_t n = rec.joints;
  plumb_frame_result o = s;
  o.struct_size = r->struct_size;
  o.joint_capacity = r->joint_capacity;
  o.contact_capacity = r->contact_capacity;
  o.contacts = r->contacts;
  o.joint_position_m = r->joint_position_m;
  o.joint_orientation = r->joint_orientation;
  o.joint_velocity_mps = r->joint_velocity_mps;
  o.joint_angular_velocity_radps = r->joint_angular_velocity_radps;
  o.joint_force_n = r->joint_force_n;
  o.joint_moment_nm = r->joint_moment_nm;
  o.joint_moment_parent_nm = r->joint_moment_parent_nm;
  o.joint_moment_anatomical_nm = r->joint_moment_anatomical_nm;
  o.contact_count = 0;
  if (o.contacts)
    for (uint32_t k = 0; k < s.contact_count && k < o.contact_capacity; ++k)
      o.contacts[o.contact_count++] = rec.contacts[rec.contact_capacity * frame + k];
  if (r->joint_capacity >= n) {
    auto copy = [&](double* dst, const std::vector<double>& src, size_t width) {
      if (dst) std::memcpy(dst, &src[width * n * frame], width * n * sizeof(double));
    };
    // Only what the validator wrote for that frame (the rest of the caller's
    // arrays is left as it was, as validator_step leaves it).
    if (s.valid & PLUMB_VALID_POSE) {
      copy(o.joint_position_m, rec.position, 3);
      copy(o.joint_orientation, rec.orientation, 4);
    }
    if (s.valid & PLUMB_VALID_VELOCITY) {
      copy(o.joint_velocity_mps, rec.velocity, 3);
      copy(o.joint_angular_velocity_radps, rec.angular_velocity, 3);
    }
    if (s.valid & PLUMB_VALID_JOINT_LOADS) {
      copy(o.joint_force_n, rec.force, 3);
      copy(o.joint_moment_nm, rec.moment, 3);
      copy(o.joint_moment_parent_nm, rec.moment_parent, 3);
      copy(o.joint_moment_anatomical_nm, rec.moment_anatomical, 3);
    }
  }
  *r = o;
  return PLUMB_OK;
}

static void fill_summary(const plumb_analysis* a, plumb_analysis_summary* out);

plumb_status analysis_get_summary(const plumb_analysis* a, plumb_analysis_summary* out) {
  if (!live_analysis(a)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!out) return PLUMB_ERROR_INVALID_ARGUMENT;
  // 1.0's summary ended with `score`; what a host's struct does not cover
  // is neither read nor written.
  constexpr size_t kSummaryV1 = offsetof(plumb_analysis_summary, score_ground);
  if (out->struct_size < kSummaryV1) return PLUMB_ERROR_STRUCT_SIZE;
  const uint32_t size = out->struct_size;
  plumb_analysis_summary full{};
  full.struct_size = size;
  fill_summary(a, &full);
  std::memcpy(out, &full, std::min<size_t>(size, sizeof full));
  return PLUMB_OK;
}

static void fill_summary(const plumb_analysis* a, plumb_analysis_summary* out) {
  const plumb::Analysis& d = a->data;
  const plumb::AxisConversion& c = a->owner->model->conventions;
  out->frame_count = static_cast<uint32_t>(d.frames);
  out->event_count = static_cast<uint32_t>(d.contacts.events.size());
  switch (d.contacts.method) {
    case plumb::ContactMethod::kAmplitude: out->contact_method = PLUMB_CONTACT_AMPLITUDE; break;
    case plumb::ContactMethod::kConfiguration: out->contact_method = PLUMB_CONTACT_CONFIGURATION; break;
    default: out->contact_method = PLUMB_CONTACT_VELOCITY;
  }
  copy_text(out->contact_reason, sizeof out->contact_reason, d.contacts.reason);
  copy_text(out->contact_points, sizeof out->contact_points, plumb::point_set_name(d.contacts.points));
  copy_text(out->motion_kind, sizeof out->motion_kind, plumb::frame_kind_name(d.contacts.frame.kind));
  const Vec3 belt = c.vector_to_host(d.contacts.frame.belt_velocity);
  for (int i = 0; i < 3; ++i) out->belt_velocity_mps[i] = belt[i];
  copy_text(out->filter_kind, sizeof out->filter_kind, d.filter_kind);
  out->cutoff_hz = d.cutoff_hz;
  out->delay_ms = d.realtime.present ? d.realtime.delay_ms : 0;
  out->peak_vertical_n[0] = d.peak_vertical_n[plumb::kLeft];
  out->peak_vertical_n[1] = d.peak_vertical_n[plumb::kRight];
  out->ground_height_m = c.vector_to_host(d.ground.point_m).dot(c.vector_to_host(d.ground.normal));
  out->score.struct_size = sizeof(plumb_clip_score);
  plumb::fill_clip_score(a->score.clip, &out->score);
  out->score_ground = a->score_ground;
  out->note_count = static_cast<uint32_t>(a->notes.size());
  out->score_ground_height_m =
      c.vector_to_host(a->score_plane.point_m).dot(c.vector_to_host(a->score_plane.normal));
}

plumb_status analysis_get_note(const plumb_analysis* a, uint32_t index, const char** out) {
  if (!live_analysis(a)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!out) return PLUMB_ERROR_INVALID_ARGUMENT;
  *out = nullptr;
  if (index >= a->notes.size()) return PLUMB_ERROR_OUT_OF_RANGE;
  *out = a->notes[index].c_str();
  return PLUMB_OK;
}

plumb_status analysis_get_event(const plumb_analysis* a, uint32_t index, plumb_gait_event* out) {
  if (!live_analysis(a)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!out) return PLUMB_ERROR_INVALID_ARGUMENT;
  if (out->struct_size < sizeof(plumb_gait_event)) return PLUMB_ERROR_STRUCT_SIZE;
  const auto& ev = a->data.contacts.events;
  if (index >= ev.size()) return PLUMB_ERROR_OUT_OF_RANGE;
  out->foot = ev[index].foot == plumb::kLeft ? PLUMB_SIDE_LEFT : PLUMB_SIDE_RIGHT;
  out->kind = ev[index].kind == plumb::GaitEventKind::kHeelStrike ? PLUMB_EVENT_HEEL_STRIKE : PLUMB_EVENT_TOE_OFF;
  out->frame = ev[index].frame;
  out->time_s = ev[index].time_s;
  return PLUMB_OK;
}

plumb_status analysis_get_frame(const plumb_analysis* a, uint32_t frame, plumb_frame_result* r) {
  if (!live_analysis(a)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!r) return PLUMB_ERROR_INVALID_ARGUMENT;
  if (r->struct_size < sizeof(plumb_frame_result)) return PLUMB_ERROR_STRUCT_SIZE;
  const plumb::Analysis& d = a->data;
  if (frame >= d.frames) return PLUMB_ERROR_OUT_OF_RANGE;
  if (d.realtime.present) return realtime_frame(d.realtime, frame, r);
  const plumb::Model& m = *a->owner->model;
  const plumb::AxisConversion& c = m.conventions;
  const size_t n = d.joints;
  const size_t base = frame * n;
  const plumb::FrameDynamics& fd = d.frame[frame];
  r->frame = frame;
  r->time_s = d.time_s[frame];
  r->valid = PLUMB_VALID_POSE;
  const bool fits = r->joint_capacity >= n;
  auto put3 = [](double* o, const Vec3& v) {
    o[0] = v.x();
    o[1] = v.y();
    o[2] = v.z();
  };
  for (size_t j = 0; j < n && fits; ++j) {
    if (r->joint_position_m) put3(r->joint_position_m + 3 * j, c.vector_to_host(d.position_m[base + j]));
    if (r->joint_orientation) c.write_quat(c.rotation_to_host(d.orientation[base + j]), r->joint_orientation + 4 * j);
  }
  r->contact_count = 0;
  if (frame < a->score.frame.size())
    plumb::write_frame_score(a->score.frame[frame], a->score.running[frame], &c, r);
  if (!fd.analysed) return PLUMB_OK;
  r->valid |= PLUMB_VALID_VELOCITY | PLUMB_VALID_COM | PLUMB_VALID_COM_VELOCITY | PLUMB_VALID_COM_ACCELERATION |
              PLUMB_VALID_CONTACT | PLUMB_VALID_GROUND_REACTION | PLUMB_VALID_JOINT_LOADS;
  if (d.measured_used) r->valid |= PLUMB_VALID_MEASURED_FORCES;
  for (size_t j = 0; j < n && fits; ++j) {
    if (r->joint_velocity_mps) put3(r->joint_velocity_mps + 3 * j, c.vector_to_host(d.velocity[base + j]));
    if (r->joint_angular_velocity_radps)
      put3(r->joint_angular_velocity_radps + 3 * j, c.axial_to_host(d.omega[base + j]));
    const Vec3& F = d.joint_force_n[base + j];
    const Vec3& M = d.joint_moment_nm[base + j];
    if (r->joint_force_n) put3(r->joint_force_n + 3 * j, c.vector_to_host(F));
    if (r->joint_moment_nm) put3(r->joint_moment_nm + 3 * j, c.axial_to_host(M));
    const int32_t p = m.skeleton.parents[j];
    const Quat parent_rot = p >= 0 ? d.orientation[base + p] : Quat::Identity();
    const Vec3 m_parent = parent_rot.conjugate() * M;  // parent frame, internal axes
    if (r->joint_moment_parent_nm) put3(r->joint_moment_parent_nm + 3 * j, c.axial_to_host(m_parent));
    if (r->joint_moment_anatomical_nm) {
      const Vec3 anat = m.anatomical_axes_parent.empty() ? Vec3::Zero()
                                                         : Vec3(m.anatomical_axes_parent[j] * m_parent);
      put3(r->joint_moment_anatomical_nm + 3 * j, anat);
    }
  }
  put3(r->com_position_m, c.vector_to_host(fd.com_m));
  put3(r->com_velocity_mps, c.vector_to_host(fd.com_velocity));
  put3(r->com_acceleration_mps2, c.vector_to_host(fd.com_acceleration));
  plumb_foot_reaction* feet[2] = {&r->left_foot, &r->right_foot};
  for (int foot = 0; foot < 2; ++foot) {
    plumb_foot_reaction& o = *feet[foot];
    const plumb::FootReaction& fr = fd.feet[foot];
    o.in_contact = fd.in_contact[foot];
    put3(o.force_n, c.vector_to_host(fr.force_n));
    if (fd.in_contact[foot] && fr.cop_m.allFinite())
      put3(o.cop_m, c.vector_to_host(fr.cop_m));
    else
      o.cop_m[0] = o.cop_m[1] = o.cop_m[2] = std::nan("");
    const double tz = fr.free_moment_nm.dot(d.ground.normal);
    o.free_moment_nm = c.mirrored ? -tz : tz;
    o.cop_outside_m = fd.cop_outside_m[foot];
  }
  put3(r->root_residual_force_n, c.vector_to_host(fd.residual.force_n));
  put3(r->root_residual_moment_nm, c.axial_to_host(fd.residual.moment_nm));
  // Other contacts: knees, elbows, hands, pelvis in contact this frame, with
  // the share of their side's reaction they carry (analysis.cpp).
  if (r->contacts) {
    for (uint32_t b = 0; b < fd.body_count && r->contact_count < r->contact_capacity; ++b) {
      const plumb::BodyReaction& br = fd.body[b];
      plumb_contact_reaction& o = r->contacts[r->contact_count++];
      std::memset(&o, 0, sizeof o);
      o.body_point = br.role;
      put3(o.point_m, c.vector_to_host(br.point_m));
      put3(o.force_n, c.vector_to_host(br.force_n));
    }
  }
  return PLUMB_OK;
}

}  // namespace plumb_abi
