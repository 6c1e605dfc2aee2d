// The C ABI: plumb_entry and the plumb.core/1 function table. Every
// function checks its arguments, returns a status and lets no exception out.
#include <atomic>
#include <cmath>
#include <cstring>
#include <new>
#include <string>

#include <plumb/plumb.h>

#include "abi_common.h"
#include "analysis_api.h"
#include "handles.h"
#include "score.h"
#include "log.h"
#include "memory.h"
#include "message.h"
#include "semantics.h"

using plumb::MessageWriter;

namespace {

std::atomic<int> g_init_count{0};   // changed by init/deinit ([main-thread]) only
std::atomic<int64_t> g_live_objects{0};

using plumb_abi::guarded;
using plumb_abi::live_model;
using plumb_abi::mark_dead;
using plumb_abi::put;
using plumb_abi::release_model;

bool live_validator(const plumb_validator* v) { return v && v->magic == kValidatorMagic; }

}  // namespace

namespace plumb_abi {
void note_object_created() noexcept { g_live_objects.fetch_add(1); }
void note_object_destroyed() noexcept { g_live_objects.fetch_sub(1); }
void release_model(plumb_model* m) noexcept {
  if (m->references.fetch_sub(1, std::memory_order_acq_rel) == 1) {
    m->~plumb_model();
    mark_dead(m);
    plumb::deallocate(m);
    g_live_objects.fetch_sub(1);
  }
}
}  // namespace plumb_abi

namespace {

// ------------------------------------------------------------------ names
uint32_t PLUMB_CALL get_version() { return PLUMB_VERSION; }

const char* PLUMB_CALL status_name(plumb_status s) {
  switch (s) {
    case PLUMB_OK: return "ok";
    case PLUMB_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case PLUMB_ERROR_STRUCT_SIZE: return "struct size too small";
    case PLUMB_ERROR_OUT_OF_MEMORY: return "out of memory";
    case PLUMB_ERROR_INCOMPATIBLE_VERSION: return "incompatible version";
    case PLUMB_ERROR_NOT_INITIALIZED: return "not initialized";
    case PLUMB_ERROR_ALREADY_INITIALIZED: return "already initialized with another host";
    case PLUMB_ERROR_INVALID_HANDLE: return "invalid handle";
    case PLUMB_ERROR_MODEL_MISMATCH: return "validator belongs to another model";
    case PLUMB_ERROR_INVALID_SKELETON: return "invalid skeleton";
    case PLUMB_ERROR_NOT_HUMANOID: return "not a humanoid";
    case PLUMB_ERROR_INVALID_POSE: return "invalid pose";
    case PLUMB_ERROR_OUT_OF_RANGE: return "index out of range";
    case PLUMB_ERROR_OBJECTS_ALIVE: return "objects still alive";
    case PLUMB_ERROR_UNSUPPORTED: return "unsupported";
    case PLUMB_ERROR_INTERNAL: return "internal error";
    default: return "unknown status";
  }
}

const char* PLUMB_CALL role_name(plumb_joint_role r) { return plumb::role_name(r); }
plumb_joint_role PLUMB_CALL role_from_name(const char* n) {
  return n ? plumb::role_from_name(n) : PLUMB_ROLE_AUTO;
}
const char* PLUMB_CALL segment_name(plumb_segment_kind k) { return plumb::segment_name(k); }
const char* PLUMB_CALL side_name(plumb_side s) { return plumb::side_name(s); }

// ------------------------------------------------------------------ model
plumb_status PLUMB_CALL model_create(const plumb_model_create_info* info, plumb_model** out,
                                     plumb_message* error) {
  put(error, "");
  if (out) *out = nullptr;
  if (g_init_count == 0) {
    put(error, "model_create: plumb is not initialised (call plumb_entry.init first)");
    return PLUMB_ERROR_NOT_INITIALIZED;
  }
  if (!info || !out) {
    put(error, "model_create: info and out_model must not be NULL");
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  if (info->struct_size < sizeof(plumb_model_create_info)) {
    put(error, "model_create: info.struct_size is smaller than plumb_model_create_info");
    return PLUMB_ERROR_STRUCT_SIZE;
  }
  return guarded(error, [&]() -> plumb_status {
    std::unique_ptr<plumb::Model> model;
    plumb::ModelError failure{PLUMB_OK, {}};
    if (!plumb::build_model(*info, &model, &failure)) {
      put(error, failure.message.c_str());
      return failure.status;
    }
    void* mem = plumb::allocate(sizeof(plumb_model), alignof(plumb_model));
    if (!mem) throw std::bad_alloc();
    auto* h = new (mem) plumb_model();
    h->model = std::move(model);
    g_live_objects.fetch_add(1);
    *out = h;
    if (spdlog::logger* log = plumb::logger()) {
      const plumb::Model& m = *h->model;
      log->info("model '{}': {} joints, {} segments, mass {:.1f} kg ({}), height {:.3f} m ({})",
                m.name, m.joint_count(), m.segment_joint.size(), m.body.mass_kg,
                m.body.mass_source == PLUMB_SOURCE_GIVEN ? "given" : "estimated", m.body.height_m,
                m.body.height_source == PLUMB_SOURCE_GIVEN ? "given" : "estimated");
      for (const plumb::SemanticNote& d : m.diagnostics)
        if (d.severity >= PLUMB_SEVERITY_WARNING) log->warn("model '{}': {}", m.name, d.message);
    }
    return PLUMB_OK;
  });
}

void PLUMB_CALL model_destroy(plumb_model* m) {
  if (!live_model(m)) return;
  release_model(m);
}

plumb_status PLUMB_CALL model_get_info(const plumb_model* h, plumb_model_info* out) {
  if (!live_model(h)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!out) return PLUMB_ERROR_INVALID_ARGUMENT;
  if (out->struct_size < sizeof(plumb_model_info)) return PLUMB_ERROR_STRUCT_SIZE;
  const plumb::Model& m = *h->model;
  const uint32_t size = out->struct_size;
  std::memset(out, 0, sizeof(plumb_model_info));
  out->struct_size = size;
  out->flags = m.flags;
  out->joint_count = static_cast<uint32_t>(m.joint_count());
  out->segment_count = static_cast<uint32_t>(m.segment_joint.size());
  out->end_site_count = static_cast<uint32_t>(m.skeleton.end_sites.size());
  out->diagnostic_count = static_cast<uint32_t>(m.diagnostics.size());
  out->sex = m.body.sex;
  out->mass_source = m.body.mass_source;
  out->height_source = m.body.height_source;
  out->mass_kg = m.body.mass_kg;
  out->height_m = m.body.height_m;
  out->metres_per_unit = m.conventions.metres_per_unit;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out->host_to_internal[3 * r + c] = m.conventions.host_to_internal(r, c);
  for (int i = 0; i < 3; ++i) out->rest_com_m[i] = m.body.rest_com_m[i];
  return PLUMB_OK;
}

plumb_status PLUMB_CALL model_get_joint(const plumb_model* h, uint32_t index,
                                        plumb_joint_info* out) {
  if (!live_model(h)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!out) return PLUMB_ERROR_INVALID_ARGUMENT;
  if (out->struct_size < sizeof(plumb_joint_info)) return PLUMB_ERROR_STRUCT_SIZE;
  const plumb::Model& m = *h->model;
  if (index >= m.joint_count()) return PLUMB_ERROR_OUT_OF_RANGE;
  out->parent = m.skeleton.parents[index];
  out->name = m.skeleton.names[index].c_str();
  const bool sem = !m.semantics.role.empty();
  out->role = sem ? m.semantics.role[index] : PLUMB_ROLE_NONE;
  out->segment = sem ? m.semantics.segment[index] : PLUMB_SEGMENT_NONE;
  out->side = sem ? m.semantics.side[index] : PLUMB_SIDE_CENTER;
  out->segment_index = -1;
  for (size_t s = 0; s < m.body.segments.size(); ++s) {
    const plumb::Segment& seg = m.body.segments[s];
    if (sem && seg.kind == out->segment && seg.side == out->side) out->segment_index = int32_t(s);
  }
  for (int i = 0; i < 3; ++i) out->rest_position_m[i] = m.skeleton.rest_position_m[index][i];
  m.conventions.write_quat(m.skeleton.rest_orientation[index], out->rest_orientation);
  return PLUMB_OK;
}

plumb_status PLUMB_CALL model_get_segment(const plumb_model* h, uint32_t index,
                                          plumb_segment_info* out) {
  if (!live_model(h)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!out) return PLUMB_ERROR_INVALID_ARGUMENT;
  if (out->struct_size < sizeof(plumb_segment_info)) return PLUMB_ERROR_STRUCT_SIZE;
  const plumb::Model& m = *h->model;
  if (index >= m.body.segments.size()) return PLUMB_ERROR_OUT_OF_RANGE;
  const plumb::Segment& s = m.body.segments[index];
  out->kind = s.kind;
  out->side = s.side;
  out->joint = s.joint;
  out->name = m.segment_names[index].c_str();
  out->length_m = s.length_m;
  out->mass_kg = s.mass_kg;
  for (int i = 0; i < 3; ++i) {
    out->com_local_m[i] = s.com_local_m[i];
    out->principal_inertia_kgm2[i] = s.principal_inertia_kgm2[i];
    out->rest_com_m[i] = s.rest_com_m[i];
    out->proximal_rest_m[i] = s.proximal_rest_m[i];
    out->distal_rest_m[i] = s.distal_rest_m[i];
    for (int c = 0; c < 3; ++c) out->inertia_local_kgm2[3 * i + c] = s.inertia_local_kgm2(i, c);
  }
  return PLUMB_OK;
}

plumb_status PLUMB_CALL model_get_diagnostic(const plumb_model* h, uint32_t index,
                                             plumb_diagnostic* out) {
  if (!live_model(h)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!out) return PLUMB_ERROR_INVALID_ARGUMENT;
  if (out->struct_size < sizeof(plumb_diagnostic)) return PLUMB_ERROR_STRUCT_SIZE;
  const plumb::Model& m = *h->model;
  if (index >= m.diagnostics.size()) return PLUMB_ERROR_OUT_OF_RANGE;
  out->severity = m.diagnostics[index].severity;
  out->joint = m.diagnostics[index].joint;
  out->message = m.diagnostics[index].message.c_str();
  return PLUMB_OK;
}

plumb_status PLUMB_CALL model_find_joint(const plumb_model* h, const char* name, uint32_t* out) {
  if (!live_model(h)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!name || !out) return PLUMB_ERROR_INVALID_ARGUMENT;
  const plumb::Model& m = *h->model;
  for (size_t i = 0; i < m.joint_count(); ++i)
    if (m.skeleton.names[i] == name) {
      *out = static_cast<uint32_t>(i);
      return PLUMB_OK;
    }
  return PLUMB_ERROR_OUT_OF_RANGE;
}

plumb_status PLUMB_CALL model_find_role(const plumb_model* h, plumb_joint_role role, uint32_t* out) {
  if (!live_model(h)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!out || role <= PLUMB_ROLE_NONE || role >= PLUMB_ROLE_COUNT) return PLUMB_ERROR_INVALID_ARGUMENT;
  const plumb::Model& m = *h->model;
  if (m.semantics.joint_of_role.empty()) return PLUMB_ERROR_OUT_OF_RANGE;
  const int32_t j = m.semantics.joint_of_role[role];
  if (j < 0) return PLUMB_ERROR_OUT_OF_RANGE;
  *out = static_cast<uint32_t>(j);
  return PLUMB_OK;
}

// -------------------------------------------------------------- validator
plumb_status PLUMB_CALL validator_create(const plumb_model* model,
                                         const plumb_validator_create_info* info,
                                         plumb_validator** out, plumb_message* error) {
  put(error, "");
  if (out) *out = nullptr;
  if (g_init_count == 0) {
    put(error, "validator_create: plumb is not initialised");
    return PLUMB_ERROR_NOT_INITIALIZED;
  }
  if (!live_model(model)) {
    put(error, "validator_create: model is not a live plumb model");
    return PLUMB_ERROR_INVALID_HANDLE;
  }
  if (!out) {
    put(error, "validator_create: out_validator is NULL");
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  plumb_validator_create_info defaults{};
  defaults.struct_size = sizeof defaults;
  if (!info) info = &defaults;
  if (info->struct_size < sizeof(plumb_validator_create_info)) {
    put(error, "validator_create: info.struct_size is smaller than plumb_validator_create_info");
    return PLUMB_ERROR_STRUCT_SIZE;
  }
  if (info->lag_frames > plumb::kMaxLagFrames) {
    char buf[128];
    MessageWriter(buf, sizeof buf).str("validator_create: lag_frames ").num(int64_t(info->lag_frames))
        .str(" is more than the maximum ").num(int64_t(plumb::kMaxLagFrames));
    put(error, buf);
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  if (info->output_frame != PLUMB_OUTPUT_INTERNAL && info->output_frame != PLUMB_OUTPUT_HOST_AXES) {
    put(error, "validator_create: output_frame must be PLUMB_OUTPUT_INTERNAL or PLUMB_OUTPUT_HOST_AXES");
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  return guarded(error, [&]() -> plumb_status {
    const plumb::Model& m = *model->model;
    const double rate = info->frame_rate_hz > 0 ? info->frame_rate_hz : 60.0;
    const double cutoff = info->cutoff_hz > 0 ? info->cutoff_hz : 6.0;
    plumb::RealtimeDesign design;
    if (!(std::isfinite(rate) && std::isfinite(cutoff)) ||
        !plumb::realtime_design(rate, cutoff, info->lag_frames, &design)) {
      put(error, "validator_create: no real-time filter for this frame_rate_hz and cutoff_hz "
                 "(the cut-off must be below half the frame rate)");
      return PLUMB_ERROR_INVALID_ARGUMENT;
    }
    const size_t head = (sizeof(plumb_validator) + 63) & ~size_t(63);
    const size_t state = (sizeof(plumb::MotionState) + 63) & ~size_t(63);
    const size_t arrays = plumb::MotionState::array_bytes(m, info->lag_frames, design);
    void* block = plumb::allocate(head + state + arrays, 64);
    if (!block) throw std::bad_alloc();
    auto* bytes = static_cast<unsigned char*>(block);
    auto* v = new (bytes) plumb_validator();
    v->state = new (bytes + head) plumb::MotionState(&m, info->lag_frames, info->output_frame, design,
                                                     bytes + head + state);
    v->state->configure_score(rate);
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(info->belt_velocity_mps[d])) {
        put(error, "validator_create: belt_velocity_mps is not finite");
        v->state->~MotionState();
        v->~plumb_validator();
        plumb::deallocate(block);
        return PLUMB_ERROR_INVALID_ARGUMENT;
      }
    v->state->set_belt_velocity(m.conventions.direction_to_internal(info->belt_velocity_mps));
    if (!v->state->set_ground(info->ground, v->last_error, sizeof v->last_error)) {
      put(error, (std::string("validator_create: ") + v->last_error).c_str());
      v->state->~MotionState();
      v->~plumb_validator();
      plumb::deallocate(block);
      return PLUMB_ERROR_INVALID_ARGUMENT;
    }
    v->owner = const_cast<plumb_model*>(model);
    v->owner->references.fetch_add(1, std::memory_order_relaxed);
    g_live_objects.fetch_add(1);
    *out = v;
    return PLUMB_OK;
  });
}

void PLUMB_CALL validator_destroy(plumb_validator* v) {
  if (!live_validator(v)) return;
  plumb_model* owner = v->owner;
  v->state->~MotionState();
  v->~plumb_validator();
  mark_dead(v);
  plumb::deallocate(v);
  g_live_objects.fetch_sub(1);
  release_model(owner);
}

const char* PLUMB_CALL validator_last_error(const plumb_validator* v) {
  if (!live_validator(v)) return "invalid validator handle";
  return v->last_error;
}

const plumb_model* PLUMB_CALL validator_model(const plumb_validator* v) {
  return live_validator(v) ? v->owner : nullptr;
}

plumb_status PLUMB_CALL validator_step(plumb_validator* v, const plumb_pose* pose,
                                       plumb_frame_result* result) {
  if (!live_validator(v)) return PLUMB_ERROR_INVALID_HANDLE;
  return v->state->step(pose, result, false, v->last_error, sizeof v->last_error);
}

plumb_status PLUMB_CALL validator_probe(plumb_validator* v, const plumb_pose* pose,
                                        plumb_frame_result* result) {
  if (!live_validator(v)) return PLUMB_ERROR_INVALID_HANDLE;
  return v->state->step(pose, result, true, v->last_error, sizeof v->last_error);
}

plumb_status PLUMB_CALL validator_reset(plumb_validator* v) {
  if (!live_validator(v)) return PLUMB_ERROR_INVALID_HANDLE;
  v->state->reset();
  v->last_error[0] = '\0';
  return PLUMB_OK;
}

plumb_status PLUMB_CALL validator_set_ground(plumb_validator* v, const plumb_ground* g) {
  if (!live_validator(v)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!g) {
    MessageWriter(v->last_error, sizeof v->last_error).str("set_ground: ground is NULL");
    return PLUMB_ERROR_INVALID_ARGUMENT;
  }
  return v->state->set_ground(g, v->last_error, sizeof v->last_error) ? PLUMB_OK
                                                                       : PLUMB_ERROR_INVALID_ARGUMENT;
}

plumb_status PLUMB_CALL step_many(const plumb_model* model, plumb_step_item* items, uint32_t count) {
  if (!live_model(model)) return PLUMB_ERROR_INVALID_HANDLE;
  if (count > 0 && !items) return PLUMB_ERROR_INVALID_ARGUMENT;
  plumb_status first = PLUMB_OK;
  // One step scratch for the batch (MotionState::step): the first
  // validator's, lent to the others of the model. The host gives this call
  // the batch's validators to itself, so no other thread steps them.
  const plumb::StepScratch* scratch = nullptr;
  for (uint32_t i = 0; i < count; ++i) {
    plumb_step_item& it = items[i];
    plumb_validator* v = it.validator;
    // The next validators' memory on its way while this one steps: the
    // handle two ahead, the state one ahead (a crowd outgrows the caches).
    if (i + 2 < count && items[i + 2].validator) __builtin_prefetch(items[i + 2].validator);
    if (i + 1 < count && live_validator(items[i + 1].validator))
      items[i + 1].validator->state->prefetch(items[i + 1].result);
    if (!live_validator(v)) {
      it.status = PLUMB_ERROR_INVALID_HANDLE;
    } else if (v->owner != model) {
      MessageWriter(v->last_error, sizeof v->last_error)
          .str("step_many: item ").num(int64_t(i)).str(": validator belongs to another model");
      it.status = PLUMB_ERROR_MODEL_MISMATCH;
    } else {
      if (!scratch) scratch = &v->state->scratch();
      it.status = v->state->step(it.pose, it.result, false, v->last_error, sizeof v->last_error, scratch);
    }
    if (it.status != PLUMB_OK && first == PLUMB_OK) first = it.status;
  }
  return first;
}

plumb_status PLUMB_CALL criterion_info(plumb_criterion id, plumb_criterion_info* out) {
  if (!out) return PLUMB_ERROR_INVALID_ARGUMENT;
  if (out->struct_size < sizeof(plumb_criterion_info)) return PLUMB_ERROR_STRUCT_SIZE;
  if (!plumb::criterion_spec(id)) return PLUMB_ERROR_OUT_OF_RANGE;
  plumb::fill_criterion_info(id, out);
  return PLUMB_OK;
}

plumb_status PLUMB_CALL validator_get_clip_score(const plumb_validator* v, plumb_clip_score* out) {
  if (!live_validator(v)) return PLUMB_ERROR_INVALID_HANDLE;
  if (!out) return PLUMB_ERROR_INVALID_ARGUMENT;
  if (out->struct_size < sizeof(plumb_clip_score)) return PLUMB_ERROR_STRUCT_SIZE;
  plumb::fill_clip_score(v->state->clip_score(), out);
  return PLUMB_OK;
}

const plumb_core_v1 kCore = {
    sizeof(plumb_core_v1), 0,
    get_version, status_name, role_name, role_from_name, segment_name, side_name,
    model_create, model_destroy, model_get_info, model_get_joint, model_get_segment,
    model_get_diagnostic, model_find_joint, model_find_role,
    validator_create, validator_destroy, validator_last_error, validator_model,
    validator_step, validator_probe, validator_reset, validator_set_ground, step_many,
    plumb_abi::analysis_create, plumb_abi::analysis_destroy, plumb_abi::analysis_get_summary,
    plumb_abi::analysis_get_frame, plumb_abi::analysis_get_event,
    criterion_info, validator_get_clip_score, plumb_abi::analysis_get_note,
};

// ------------------------------------------------------------------ entry
plumb_status PLUMB_CALL init(uint32_t host_version, const plumb_host* host, plumb_message* error) {
  put(error, "");
  if (PLUMB_VERSION_MAJOR_OF(host_version) != PLUMB_VERSION_MAJOR) {
    char buf[160];
    MessageWriter(buf, sizeof buf)
        .str("init: host built for plumb ABI ").num(int64_t(PLUMB_VERSION_MAJOR_OF(host_version)))
        .ch('.').num(int64_t(PLUMB_VERSION_MINOR_OF(host_version)))
        .str(", this plugin implements ABI ").num(int64_t(PLUMB_VERSION_MAJOR)).ch('.')
        .num(int64_t(PLUMB_VERSION_MINOR)).str(": major versions differ");
    put(error, buf);
    return PLUMB_ERROR_INCOMPATIBLE_VERSION;
  }
  if (host) {
    if (host->struct_size < sizeof(plumb_host)) {
      put(error, "init: host.struct_size is smaller than plumb_host");
      return PLUMB_ERROR_STRUCT_SIZE;
    }
    if ((host->allocate == nullptr) != (host->deallocate == nullptr)) {
      put(error, "init: give both allocate and deallocate, or neither");
      return PLUMB_ERROR_INVALID_ARGUMENT;
    }
  }
  if (g_init_count > 0) {
    if (!plumb::host_allocator_matches(host)) {
      put(error, "init: already initialised with a different allocator");
      return PLUMB_ERROR_ALREADY_INITIALIZED;
    }
    ++g_init_count;
    return PLUMB_OK;
  }
  plumb::set_host_allocator(host);
  try {
    plumb::log_start(host);
  } catch (...) {
    plumb::set_host_allocator(nullptr);
    put(error, "init: out of memory while starting the log");
    return PLUMB_ERROR_OUT_OF_MEMORY;
  }
  g_init_count = 1;
  return PLUMB_OK;
}

plumb_status PLUMB_CALL deinit() {
  if (g_init_count == 0) return PLUMB_ERROR_NOT_INITIALIZED;
  if (g_init_count == 1 && g_live_objects.load() != 0) return PLUMB_ERROR_OBJECTS_ALIVE;
  if (--g_init_count == 0) {
    plumb::log_stop();
    plumb::set_host_allocator(nullptr);
  }
  return PLUMB_OK;
}

const void* PLUMB_CALL get_factory(const char* id) {
  if (g_init_count == 0 || !id) return nullptr;
  if (std::strcmp(id, PLUMB_CORE_V1) == 0) return &kCore;
  return nullptr;
}

}  // namespace

extern "C" PLUMB_EXPORT const plumb_entry_t plumb_entry = {
    PLUMB_VERSION, 0, init, deinit, get_factory,
};
