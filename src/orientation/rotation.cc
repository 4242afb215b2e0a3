#include "orientation/rotation.h"

#include <cmath>

namespace ftlab {

Eigen::Matrix3d RpyToMatrix(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d MatrixToRpy(const Eigen::Matrix3d& R) {
  // R(2,0) = -sin(pitch); the cos(pitch) from the first column keeps accuracy near +-90 deg.
  const double cp = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cp);
  constexpr double kLock = 1e-12;
  if (cp < kLock) {
    // Gimbal lock: only yaw -/+ roll is defined; choose roll = 0.
    const double yaw = std::atan2(-R(0, 1), R(1, 1));
    return {0.0, pitch, yaw};
  }
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace ftlab
