// Plain data exchanged between modules through the kernel's bus. SI units throughout.
//
// Frames: W is the world (inertial) frame, right-handed with z up (z is height above the
// scene's datum); B is the body frame, x forward, y left, z up. `q_WB` rotates body vectors into
// the world frame. Heading (yaw) is the angle of the body x axis from world x, counter-clockwise
// seen from above.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace ofn::core {

/// Simulation time in integer ticks of the base step; t = tick * h.
using Tick = std::int64_t;

/// Rigid-body state of the vehicle as the kernel sees it (truth).
struct VehicleState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< position of the c.g. [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< velocity [m/s]
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();             ///< acceleration (kinematic) [m/s^2]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< attitude
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();             ///< body rates [rad/s]
  double rotor_speed_rad_s = 0.0;  ///< main rotor speed (0 for point mass)
  double power_W = 0.0;            ///< shaft power drawn (0 for point mass)
  bool on_ground = false;
};

/// Heading of a body attitude [rad], in (-pi, pi].
double yaw_of(const Eigen::Quaterniond& q_WB);

/// Unit vector of azimuth `az` (from world x toward y) and elevation `el` (above the horizon)
/// [rad], world frame z up.
Eigen::Vector3d direction_from_azimuth_elevation(double az, double el);

/// What the navigation sensor reports (perfect by default: equal to the truth).
struct NavState {
  double t_s = 0.0;  ///< time of validity [s]
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
};

/// One sample of the command trajectory that the guidance gives the controller.
struct CommandSample {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  ///< [m/s^2]
  double yaw = 0.0;                               ///< [rad]
  double yaw_rate = 0.0;                          ///< [rad/s]
  bool valid = false;  ///< false until the guidance has produced a command
};

/// One LIDAR beam return, in the world frame.
struct LidarReturn {
  double t_s = 0.0;    ///< time the beam was cast [s]
  double angle = 0.0;  ///< beam angle in the scan plane [rad]
  int layer = 0;       ///< scan layer index
  double range = 0.0;  ///< measured range [m] (max range when no hit)
  bool hit = false;    ///< true if a return was detected
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();   ///< hit point [m]; beam end if no hit
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  ///< beam origin [m]
  int object_class = -1;  ///< index into the scene's class table, -1 if none/false return
};

/// One complete scan as delivered on the bus.
struct LidarScan {
  std::uint64_t sequence = 0;  ///< increments with every scan
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  std::vector<LidarReturn> returns;
};

}  // namespace ofn::core
