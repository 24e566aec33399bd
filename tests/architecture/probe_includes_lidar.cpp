// Compiled only by the Layering.* tests: includes a header of ofn::sensors. Linked with
// ofn::vehicle (which does not depend on sensors) it must not compile; with ofn::sensors it must.
#include "sensors/lidar.h"

int ofn_layering_probe() {
  return sizeof(ofn::sensors::LidarParams) > 0 ? 0 : 1;
}
