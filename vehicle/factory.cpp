#include <memory>

#include "vehicle/point_mass.h"
#include "vehicle/rmax_vehicle.h"
#include "vehicle/vehicle.h"

namespace ofn::vehicle {

std::unique_ptr<Vehicle> make_vehicle(core::Section& s, std::uint64_t seed) {
  const std::string model =
      s.choice("model", "rmax", {"point_mass", "rmax"},
               "vehicle model: point_mass (thesis Eq. 69-71) or rmax (6-DOF RMAX-class "
               "helicopter under the adaptive controller, docs/controller.md)");
  if (s.schema_mode()) {
    parse_point_mass(s);
    parse_rmax_vehicle(s);
    return nullptr;
  }
  if (model == "rmax") return std::make_unique<RmaxVehicle>(parse_rmax_vehicle(s), seed);
  auto v = std::make_unique<PointMassVehicle>(parse_point_mass(s));
  s.finish();
  return v;
}

}  // namespace ofn::vehicle
