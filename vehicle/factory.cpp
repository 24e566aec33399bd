#include <memory>

#include "vehicle/point_mass.h"
#include "vehicle/vehicle.h"

namespace ofn::vehicle {

std::unique_ptr<Vehicle> make_vehicle(core::Section& s, std::uint64_t /*seed*/) {
  const std::string model = s.choice("model", "point_mass", {"point_mass"},
                                     "vehicle model: point_mass (thesis Eq. 69-71)");
  if (s.schema_mode()) {
    parse_point_mass(s);
    return nullptr;
  }
  auto v = std::make_unique<PointMassVehicle>(parse_point_mass(s));
  s.finish();
  return v;
}

}  // namespace ofn::vehicle
