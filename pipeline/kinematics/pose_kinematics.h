// The forward kinematics that inverse kinematics (inverse_kinematics.h) and the movement
// planner need: joint angles q ↦ peg pose in the hole frame, and its Jacobian.
//
// Pose vector p = [x, y, z, θx, θy, θz] (m, m, m, rad, rad, rad):
//   (x, y, z)    centre of the peg's bottom face in the hole frame (origin at the centre of
//                the hole's top surface, z up; docs/method.md §1);
//   (θx, θy, θz) orientation of the peg frame in the hole frame as body-fixed X-Y-Z Euler
//                angles, R_HP = Rx(θx)·Ry(θy)·Rz(θz) (euler_xyz.h).
// Jacobian J = ∂p/∂q [6 × n_q]: rows 0–2 in m/rad, rows 3–5 in rad/rad (Euler-angle rates,
// not angular velocity). Implementations give it analytically (no finite differences).
//
// Implementations: SerialChainKinematics (serial_chain.h, analytic test chain) and the
// adapter of the Simbody arm. Calls are const but need not be thread-safe (the arm adapter
// realises one cached Simbody state); use one instance per thread.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace msk {

using PoseVector = Eigen::Matrix<double, 6, 1>;
using PoseJacobianMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic>;

enum PoseComponent : int { kPoseX = 0, kPoseY, kPoseZ, kPoseThetaX, kPoseThetaY, kPoseThetaZ };

// {"x", "y", "z", "theta_x", "theta_y", "theta_z"} — the pose column names of movements.h5.
const std::array<std::string, 6>& PoseComponentNames();

class PoseKinematics {
 public:
  virtual ~PoseKinematics() = default;

  virtual int num_coordinates() const = 0;
  virtual std::vector<std::string> coordinate_names() const = 0;
  // Joint ranges [rad], size num_coordinates().
  virtual Eigen::VectorXd lower_limits() const = 0;
  virtual Eigen::VectorXd upper_limits() const = 0;

  // Pose at q (size num_coordinates()); also J = ∂pose/∂q when `jacobian` is not null.
  virtual void Evaluate(const Eigen::VectorXd& q, PoseVector* pose,
                        PoseJacobianMatrix* jacobian) const = 0;

  PoseVector Pose(const Eigen::VectorXd& q) const {
    PoseVector p;
    Evaluate(q, &p, nullptr);
    return p;
  }
  PoseJacobianMatrix PoseJacobian(const Eigen::VectorXd& q) const {
    PoseVector p;
    PoseJacobianMatrix j(6, num_coordinates());
    Evaluate(q, &p, &j);
    return j;
  }
};

}  // namespace msk
