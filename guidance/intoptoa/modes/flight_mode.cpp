// make_flight_mode: the chapter-3 flight modes by kind.

#include "guidance/intoptoa/modes/flight_mode.h"
#include "core/config.h"
#include "guidance/intoptoa/modes/terrain_mode.h"
#include "guidance/intoptoa/modes/time_optimal_mode.h"

namespace ofn::intoptoa::modes {

std::unique_ptr<FlightMode> make_flight_mode(const ModeConfig& c, const Mission& m,
                                             const ofn_guidance_host* host) {
  if (m.waypoints.empty())
    throw core::ConfigError(core::in_code("Mission"), "waypoints",
                            "expected a mission with waypoints");
  if (c.kind == ModeKind::kTerrainFollowing) {
    return std::make_unique<TerrainMode>(c.terrain, m, host);
  }
  if (c.kind == ModeKind::kTimeOptimal) {
    return std::make_unique<TimeOptimalMode>(c.time_optimal, m, host);
  }
  throw core::ConfigError(core::in_code("ModeConfig"), "kind",
                          "expected a flight mode (receding_horizon is the planner, not a mode)");
}

}  // namespace ofn::intoptoa::modes
