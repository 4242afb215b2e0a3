#include "control/laws.h"

#include "orientation/rotation.h"

namespace ftlab {
namespace {

const std::string kJointPd = "joint_pd", kJointPid = "joint_pid", kFtPid = "ft_pid";

// Rotation vector taking R to R_ref (rad, in B).
Vec3 RotationError(const Mat3& R_ref, const Mat3& R) {
  return MatrixToRotationVector(R_ref * R.transpose());
}

}  // namespace

const std::string& JointPdLaw::name() const { return kJointPd; }
const std::string& JointPidLaw::name() const { return kJointPid; }
const std::string& ForceTorquePidLaw::name() const { return kFtPid; }

LawOutput JointPdLaw::Update(const LawInput& in) {
  return {LawOutput::Kind::kJointTorque,
          JointPdTorque(gains_, in.q_p, in.q, in.qd, in.bias, in.torque_limit)};
}

LawOutput JointPidLaw::Update(const LawInput& in) {
  return {LawOutput::Kind::kJointTorque,
          regulator_.Update(in.q_p, in.qd_p, in.qdd_p, in.q, in.M, in.bias, in.torque_limit)};
}

namespace ft_pid {

Vec3 FreeRotation(const FtLawParams& p, const LawInput& in, const Vec3& w_p) {
  return p.rotational_damping * (w_p - in.twist.tail<3>()) +
         p.orientation_stiffness * RotationError(in.R_hold, in.R_BT);
}

void ApproachPush::Reset() {
  lag_.setZero();
  joint_lag_.setZero();
}

void ApproachPush::Update(const FtLawParams& p, const LawInput& in, Vec3* U_F, Vec3* U_T) {
  const Vec3 v = in.twist.head<3>();
  *U_F = p.translational_damping * (in.v_p - v);
  if (p.approach_stiffness > 0) {
    lag_ += (in.v_p - v) * in.dt;
    *U_F += p.approach_stiffness * lag_;
  }
  *U_T = FreeRotation(p, in);
  if (p.approach_joint_stiffness > 0) {
    Vec6 twist_p;
    twist_p << in.v_p, Vec3::Zero();
    const Eigen::PartialPivLU<Mat6> lu(in.J);
    const Vec6 qd_p = lu.solve(twist_p);
    joint_lag_ += (qd_p - in.qd) * in.dt;
    // The joints' push, a critically damped joint PD on the lag (D_q = 2 sqrt(K_q M_jj)): the
    // damping brakes the lurch when a joint breaks away from its stiction. The wrench whose
    // J^T is that push: J^-T tau.
    const Vec6 damping = (4.0 * p.approach_joint_stiffness * in.M.diagonal()).cwiseSqrt();
    const Vec6 tau =
        p.approach_joint_stiffness * joint_lag_ + damping.cwiseProduct(qd_p - in.qd);
    const Vec6 U = lu.transpose().solve(tau);
    *U_F += U.head<3>();
    *U_T += U.tail<3>();
  }
}

void HoldContact(const FtLawParams& p, const LawInput& in, ForceTorqueRegulator* regulator,
                 Vec3* U_F, Vec3* U_T) {
  regulator->Update(in.F_p, in.T_p, in.feedback.f, in.feedback.t, U_F, U_T, in.regulate);
  *U_F -= p.translational_damping * in.twist.head<3>();
  *U_T += FreeRotation(p, in);
}

void PathFollowing::Update(const FtLawParams& p, const LawInput& in,
                           ForceTorqueRegulator* regulator, Vec3* U_F, Vec3* U_T) {
  const Vec3 v = in.twist.head<3>();
  const Vec3& n = in.force_axis;
  const Mat3 P_n = n * n.transpose(), P_t = Mat3::Identity() - P_n;
  regulator->Update(in.F_p, in.T_p, in.feedback.f, in.feedback.t, U_F, U_T, in.regulate, &P_n);
  const Vec3 e = P_t * (in.p_p - in.p_BT);
  // The integral acts across the path only while it moves: a lag along it is no path error,
  // and integrating the friction's lag would push the tool past the path's end when it stops.
  const double speed = in.v_p.norm();
  const Vec3 e_across = speed > 1e-9 ? Vec3(e - e.dot(in.v_p / speed) * in.v_p / speed) : e;
  if (in.regulate) integral_ += e_across * in.dt;
  const Vec3 U_t = p.path_stiffness * (e + p.path_integral * integral_) +
                   p.translational_damping * (in.v_p - v);
  *U_F = P_n * (*U_F - p.translational_damping * v) + P_t * U_t;
  // The held orientation's rate, from the last sample's (none at the first).
  const Vec3 w_p =
      in.k == k_last_ + 1 ? Vec3(RotationError(in.R_hold, R_last_) / in.dt) : Vec3::Zero();
  R_last_ = in.R_hold;
  k_last_ = in.k;
  *U_T += FreeRotation(p, in, w_p);
  // Only while the surface holds the tool (the sensed push at least half the setpoint's): it
  // is what the decoupling assumes, and a contact that opens and closes (chatter) would feed
  // its jumping sensed wrench back through it.
  if (p.inertial_decoupling && in.feedback.f.dot(n) >= 0.5 * in.F_p.norm()) {
    // The net wrench on the arm outside the force axis, the command less the contact's sensed
    // share, accelerates it there; through the arm's inertia that pushes along n too. Against
    // a surface that holds n still the push is c^T L W / c^T L c (L = J M^-1 J^T, the inverse
    // operational inertia; c = (n; 0)); the command takes it away.
    Vec6 c, W;
    c << n, Vec3::Zero();
    W << P_t * (*U_F - in.feedback.f), *U_T - in.feedback.t;
    const Vec6 L_c = in.J * in.M.ldlt().solve(in.J.transpose() * c);  // L is symmetric
    const double L_nn = L_c.dot(c);  // 0 only if the arm cannot move along n at all
    if (L_nn > 1e-12) *U_F -= (L_c.dot(W) / L_nn) * n;
  }
}

}  // namespace ft_pid

LawOutput ForceTorquePidLaw::Update(const LawInput& in) {
  Vec3 U_F, U_T;
  if (!in.in_contact) {
    approach_.Update(p_, in, &U_F, &U_T);
  } else if (!in.follow_path) {
    ft_pid::HoldContact(p_, in, &regulator_, &U_F, &U_T);
  } else {
    path_.Update(p_, in, &regulator_, &U_F, &U_T);
  }
  LawOutput out{LawOutput::Kind::kTcpWrench, Vec6::Zero()};
  out.value << U_F, U_T;
  return out;
}


}  // namespace ftlab
