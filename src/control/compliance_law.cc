#include "control/compliance_law.h"

#include <Eigen/Cholesky>

#include "orientation/rotation.h"

namespace ftlab {
namespace {
const std::string kName = "compliance";
}  // namespace

const std::string& ComplianceLaw::name() const { return kName; }

void ComplianceLaw::Reset(const LawInput& in) {
  // The virtual arm starts where the arm is, moving as it moves (no jerk at the touch).
  q_c_ = in.q;
  qd_c_ = in.qd;
  force_integral_.setZero();
  torque_integral_.setZero();
}

LawOutput ComplianceLaw::Update(const LawInput& in) {
  const Vec6 dq = q_c_ - in.q;
  const Vec6 twist_c = in.J * qd_c_;
  const Vec3 v_c = twist_c.head<3>(), w_c = twist_c.tail<3>();
  const Vec3 p_c = in.p_BT + in.J.topRows<3>() * dq;
  const Mat3 R_c = RotationVectorToMatrix(in.J.bottomRows<3>() * dq) * in.R_BT;
  Vec3 W_F, W_T = -p_.rotational_damping * w_c +
                  p_.orientation_stiffness * MatrixToRotationVector(in.R_hold * R_c.transpose());
  if (!in.in_contact) {
    W_F = p_.damping * (in.v_p - v_c);
  } else {
    Vec3 e_F = in.F_p - in.feedback.f;
    Mat3 P_n = Mat3::Identity();
    if (in.follow_path) P_n = in.force_axis * in.force_axis.transpose();
    e_F = P_n * e_F;
    const Vec3 e_T = in.T_p - in.feedback.t;
    if (in.regulate) {
      force_integral_ += in.dt * e_F;
      torque_integral_ += in.dt * e_T;
    }
    W_F = P_n * (p_.force_kp * (e_F + p_.force_ki * force_integral_) - p_.damping * v_c);
    if (in.follow_path) {
      W_F += (Mat3::Identity() - P_n) *
             (p_.path_stiffness * (in.p_p - p_c) + p_.damping * (in.v_p - v_c));
    }
    W_T += p_.torque_kp * (e_T + p_.torque_ki * torque_integral_);
  }
  Vec6 W;
  W << W_F, W_T;
  const Eigen::LDLT<Mat6> M(in.M);
  qd_c_ += in.dt * M.solve(in.J.transpose() * W);
  q_c_ += in.dt * qd_c_;
  const double w = p_.position_bandwidth;
  const Vec6 tau = in.M * (w * w * (q_c_ - in.q) + 2.0 * w * (qd_c_ - in.qd)) + in.bias;
  return {LawOutput::Kind::kJointTorque, tau.cwiseMax(-in.torque_limit).cwiseMin(in.torque_limit)};
}

namespace {

// The parameters as `law.params` declares them, each bound to its member (one list for the
// declaration and the reading).
struct Field {
  const char* name;
  const char* unit;
  double ComplianceParams::*member;
  double min, max;
  const char* meaning;
};
const Field kFields[] = {
    {"force_kp", "1", &ComplianceParams::force_kp, 0.0, 1e3,
     "K_pF: virtual wrench per newton of force error"},
    {"force_ki", "1/s", &ComplianceParams::force_ki, 0.0, 1e4, "K_iF: integral of the force error"},
    {"torque_kp", "1", &ComplianceParams::torque_kp, 0.0, 1e3,
     "K_pT: virtual torque per N*m of torque error"},
    {"torque_ki", "1/s", &ComplianceParams::torque_ki, 0.0, 1e4, "K_iT"},
    {"damping", "N*s/m", &ComplianceParams::damping, 0.0, 1e6, "D_t: on the virtual TCP's velocity"},
    {"rotational_damping", "N*m*s/rad", &ComplianceParams::rotational_damping, 0.0, 1e5, "D_r"},
    {"orientation_stiffness", "N*m/rad", &ComplianceParams::orientation_stiffness, 0.0, 1e6,
     "K_o: holds R_hold"},
    {"path_stiffness", "N/m", &ComplianceParams::path_stiffness, 0.0, 1e7,
     "K_x: in the motion directions"},
    {"position_bandwidth", "rad/s", &ComplianceParams::position_bandwidth, 1.0, 1e4,
     "w_q: the joint position tracking's (critically damped)"},
};

}  // namespace

LawFactory ComplianceLawFactory() {
  const ComplianceParams d;
  LawFactory f;
  f.name = kName;
  f.meaning =
      "baseline: forward-dynamics compliance control (FZI's design), a force loop through J^T "
      "driving a virtual arm whose joint positions a stiff joint position controller tracks";
  f.tasks = {"force_torque"};
  for (const Field& x : kFields) f.params.push_back({x.name, x.unit, d.*x.member, x.min, x.max, x.meaning});
  f.make = [](const LawParams& p, double) {
    ComplianceParams c;
    for (const Field& x : kFields) c.*x.member = p.at(x.name);
    return std::make_unique<ComplianceLaw>(c);
  };
  return f;
}

}  // namespace ftlab
