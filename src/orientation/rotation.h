// Rotation forms and exact conversions (pure math on Eigen; no MuJoCo).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ftlab {

/// R = Rz(yaw) * Ry(pitch) * Rx(roll); rpy = (roll, pitch, yaw), rad.
Eigen::Matrix3d RpyToMatrix(const Eigen::Vector3d& rpy);

/// Inverse of RpyToMatrix with pitch in [-pi/2, pi/2]. At gimbal lock (|pitch| = pi/2) the
/// canonical solution has roll = 0 and puts the whole rotation about the locked axis into yaw.
Eigen::Vector3d MatrixToRpy(const Eigen::Matrix3d& R);

}  // namespace ftlab
