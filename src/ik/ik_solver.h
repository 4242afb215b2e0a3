// Inverse kinematics as bounded nonlinear least squares, min ||F(q)||^2 with q within the joint
// limits (the seed's eqs. 5-10), solved with Ceres. The residual follows the orientation form.
#pragma once

#include <ceres/ceres.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "common/errors.h"
#include "common/types.h"
#include "orientation/rotation.h"
#include "model/arm_model.h"

namespace ftlab {

/// Residual F(q) = target - current, position first (m), then orientation scaled by
/// IkOptions::orientation_scale_m:
///   kOa            9x1: (P_p - P; L(o_p - o); L(a_p - a))                          (eq. 8)
///   kAxisAngle     7x1: (P_p - P; L(theta_p - theta); L(s_p V_p - s V)), s = 2 sin(theta/2),
///                  with (theta, V) the representation of R(q) nearest the target (+-theta,
///                  2 pi - theta with -V). Near the target the last rows are s_p (V_p - V): the
///                  seed's eq. 9 weighted so they stay smooth where V is undefined (theta ~ 0)
///   kRpy           6x1: (P_p - P; L wrap(RPY_p - RPY))                              (eq. 10);
///                  within 1 deg of pitch = +-90 deg (where RPY rates are undefined) the
///                  rotation-vector residual is used instead and IkResult::note says so
///   kRotationVector 6x1: (P_p - P; -L log(R(q) R_p^T)): smooth everywhere, no lock.
enum class IkResidualForm { kOa, kAxisAngle, kRpy, kRotationVector };

/// Jacobian-free: central differences of MuJoCo forward kinematics (the seed's method).
/// Analytic: mj_jacSite with the chain rule of the residual form.
enum class IkDerivatives { kJacobianFree, kAnalytic };

/// Parses "oa", "axis-angle", "rpy", "rotvec"; throws InputError.
IkResidualForm ParseIkResidualForm(const std::string& name);
std::string IkResidualFormName(IkResidualForm form);
/// Parses "jacobian-free", "analytic"; throws InputError.
IkDerivatives ParseIkDerivatives(const std::string& name);
std::string IkDerivativesName(IkDerivatives mode);
/// The residual the seed pairs with an orientation form: oa -> kOa, axis-angle -> kAxisAngle,
/// rpy -> kRpy, anything else -> kRotationVector.
IkResidualForm DefaultIkResidualForm(const OrientationForm& form);
/// Rows of F for a form: 9, 7, 6, 6.
int IkResidualSize(IkResidualForm form);

struct IkOptions {
  IkResidualForm form = IkResidualForm::kRotationVector;
  IkDerivatives derivatives = IkDerivatives::kAnalytic;
  /// m per rad: weights orientation against position (1 mrad counts like 0.2 mm at 0.2 m,
  /// about the tool's length).
  double orientation_scale_m = 0.2;
  double position_tolerance_m = 1e-6;       ///< converged when |P_p - P| <= this ...
  double orientation_tolerance_rad = 1e-6;  ///< ... and the rotation angle to R_p <= this
  int max_iterations = 100;                 ///< per seed
  double time_budget_s = 0.05;              ///< restarts stop when this is spent (never hangs)
  int max_restarts = 100;                   ///< random seeds after the given and nominal ones
  uint64_t random_seed = 1;                 ///< restarts are deterministic
  /// Try ceres::TinySolver (unbounded, allocation-free) first and keep its answer if it lies
  /// within the limits (after +-2 pi wraps); else solve with bounds (ceres::Solve).
  bool unbounded_first = true;

  /// False with a reason for non-positive tolerances, scale, iterations or budget.
  bool IsValid(std::string* error) const;
};

/// A target TCP pose in the robot base frame B.
struct IkTarget {
  Vec3 p_BT = Vec3::Zero();      ///< m
  Mat3 R_BT = Mat3::Identity();  ///< rotation
};

struct IkResult {
  Vec6 q = Vec6::Zero();         ///< rad: the solution, or the best pose found
  bool converged = false;
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int iterations = 0;            ///< over all seeds
  int restarts = 0;              ///< seeds tried after the first
  double time_s = 0.0;
  std::array<bool, kArmDof> at_lower{}, at_upper{};  ///< active joint limits of q
  std::string message;           ///< why it did not converge ("" when it did)
  std::string note;              ///< e.g. a residual form substituted near its singularity
};

/// Solves IK for one arm's TCP site. Owns a private mjData: one solver per thread.
class IkSolver {
 public:
  /// `arm` must outlive the solver.
  explicit IkSolver(const ArmModel& arm);
  ~IkSolver();

  /// Solves from `seed` (or, if null, the nominal mid-range pose), then random restarts within
  /// the limits until converged, out of budget or out of restarts. Throws InputError
  /// for invalid options; non-convergence is a status (IkResult::converged = false).
  IkResult Solve(const IkTarget& target, const Vec6* seed, const IkOptions& options);

  /// TCP pose in B at q (forward kinematics on the private mjData).
  void Fk(const Vec6& q, Vec3* p_BT, Mat3* R_BT);
  /// Residual F(q) of `form` for `target` (size IkResidualSize) and, if J is not null, its
  /// analytic Jacobian dF/dq (rows x 6, from mj_jacSite).
  void Residual(const IkTarget& target, IkResidualForm form, double orientation_scale_m,
                const Vec6& q, Eigen::VectorXd* F, Eigen::MatrixXd* J);

  /// Mid-range of the limits (0 where a joint is unlimited).
  Vec6 NominalPose() const;
  const ArmModel& arm() const { return arm_; }

 private:
  struct Impl;
  const ArmModel& arm_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftlab
