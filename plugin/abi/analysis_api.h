// plumb.core/1 whole-clip analysis entry points (analysis_api.cpp).
#pragma once
#include <plumb/plumb.h>

#include "abi_common.h"

namespace plumb_abi {
plumb_status analysis_create(const plumb_model* model, const plumb_analysis_info* info,
                             const plumb_clip_desc* clip, plumb_analysis** out, plumb_message* error);
void analysis_destroy(plumb_analysis* analysis);
plumb_status analysis_get_summary(const plumb_analysis* analysis, plumb_analysis_summary* out);
plumb_status analysis_get_frame(const plumb_analysis* analysis, uint32_t frame, plumb_frame_result* out);
plumb_status analysis_get_event(const plumb_analysis* analysis, uint32_t index, plumb_gait_event* out);
plumb_status analysis_get_note(const plumb_analysis* analysis, uint32_t index, const char** out);
}  // namespace plumb_abi
