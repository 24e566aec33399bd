// INTOPTOA as a guidance plug-in over include/ofnsim/guidance_plugin.h (built in as
// `guidance.plugin: builtin:intoptoa`). Per guidance step: LIDAR points go to the perception
// layer (grid, cuboids, global path), then the planner solves from the navigation state over the
// grid's height surface with the global path available as a guess; sample() gives the active
// trajectory (or the fallback). The scenario's `guidance` section holds `intoptoa:` (the
// PlannerParams keys, docs/intoptoa.md) and `perception:` (docs/perception.md).
#pragma once

#include "guidance/plugin_host.h"
#include "ofnsim/guidance_plugin.h"

namespace ofn::intoptoa {

/// The C API table of the INTOPTOA plug-in.
const ofn_guidance_api* intoptoa_guidance_api();

/// The built-in registration for the host (name "intoptoa", parser, table).
guidance::BuiltinGuidance intoptoa_guidance_builtin();

}  // namespace ofn::intoptoa
