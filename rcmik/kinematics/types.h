// Common Eigen types and the one twist / Jacobian convention used in rcmik.
//
// Convention (everywhere in rcmik): a twist or a Jacobian row block is ordered
// [linear; angular]. A frame Jacobian J_F (6 x n) maps joint velocities to the
// linear velocity of frame F's origin (rows 0-2) and the angular velocity of F
// (rows 3-5), both expressed in the base frame B ("world-aligned at the frame
// origin", Pinocchio's LOCAL_WORLD_ALIGNED). Poses are named X_AB: the pose of
// frame B in frame A. Units: metres, radians, seconds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rcmik {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using VectorX = Eigen::VectorXd;
using MatrixX = Eigen::MatrixXd;
using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Pose = Eigen::Isometry3d;

}  // namespace rcmik
