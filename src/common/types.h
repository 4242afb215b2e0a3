// Fixed-size Eigen types shared by every module.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ftlab {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// A force (N) and a torque (N*m) about a stated point, in a stated frame.
struct Wrench {
  Vec3 f = Vec3::Zero();
  Vec3 t = Vec3::Zero();
};

}  // namespace ftlab
