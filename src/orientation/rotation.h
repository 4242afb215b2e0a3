// Rotation forms and exact conversions between them (pure math on Eigen; no MuJoCo).
//
// Forms: rotation matrix; unit quaternion (w, x, y, z); (o, a) vectors with n = o x a (the seed's
// eq. 1: columns of R = (n o a)); angle + direction cosines (theta, Vc) (eq. 2); the 6 proper Euler
// sequences (xyx xzx yxy yzy zxz zyz) and the 6 Cardan sequences (xyz xzy yxz yzx zxy zyx), each
// intrinsic (rotating axes) or extrinsic (fixed axes) (eq. 3); RPY (eq. 4) = extrinsic xyz:
// R = Rz(yaw) * Ry(pitch) * Rx(roll). Angles are in radians unless a function says otherwise.
#pragma once

#include "common/errors.h"
#include <stdexcept>
#include <string>
#include <vector>

#include "common/types.h"

namespace ftlab {

/// Invalid rotation input (non-unit axis or quaternion, non-orthogonal o/a or matrix, bad
/// sequence or form name). The message says what was expected and the offending value.
class OrientationError : public InputError {
 public:
  using InputError::InputError;
};

/// An Euler/Cardan axis sequence such as "zyz" or "xyz".
struct EulerSequence {
  int axis[3] = {0, 1, 2};  ///< 0 = x, 1 = y, 2 = z, in the order written
  bool extrinsic = false;   ///< false: intrinsic R = R_a(t1) R_b(t2) R_c(t3); true: R = R_c(t3) R_b(t2) R_a(t1)
  bool proper() const { return axis[0] == axis[2]; }  ///< proper Euler (first axis = last)
  std::string name() const;                           ///< e.g. "zyz"

  /// Parses "xyz", "zyz", ...; throws OrientationError for anything else (e.g. "xxy").
  static EulerSequence Parse(const std::string& seq, bool extrinsic);
};

/// Tolerance on unit length and orthogonality of inputs (o, a, axes, quaternions, matrices).
constexpr double kUnitTolerance = 1e-6;

/// Rotation about a principal axis (0 x, 1 y, 2 z) by `angle`.
Mat3 AxisRotation(int axis, double angle);

/// R from three angles of `seq`.
Mat3 EulerToMatrix(const Vec3& angles, const EulerSequence& seq);

/// Angles of `seq` for R. Ranges: first and third in (-pi, pi]; the middle one in [0, pi] for
/// proper Euler sequences and [-pi/2, pi/2] for Cardan ones. At gimbal lock (middle angle 0 or pi
/// for proper, +-pi/2 for Cardan) only a sum or difference of the outer angles is defined; the
/// canonical solution sets the third angle (as written) to 0 and *gimbal_lock = true.
/// Accurate near the lock: computed from the quaternion (Bernardes & Viollet, PLoS ONE 2022).
Vec3 MatrixToEuler(const Mat3& R, const EulerSequence& seq, bool* gimbal_lock = nullptr);

/// R = Rz(yaw) * Ry(pitch) * Rx(roll); rpy = (roll, pitch, yaw).
Mat3 RpyToMatrix(const Vec3& rpy);
/// Inverse of RpyToMatrix (extrinsic xyz), pitch in [-pi/2, pi/2]; at |pitch| = pi/2 yaw = 0.
Vec3 MatrixToRpy(const Mat3& R, bool* gimbal_lock = nullptr);

/// Checks that R is a rotation (R^T R = I, det +1, within kUnitTolerance); throws OrientationError.
void CheckRotation(const Mat3& R);

/// Unit quaternion -> R. q = (w, x, y, z); |q| must be 1 within kUnitTolerance.
Mat3 QuatToMatrix(const Eigen::Vector4d& wxyz);
/// R -> quaternion (w, x, y, z) with w >= 0 (and, for w = 0, the first non-zero of x, y, z > 0).
Eigen::Vector4d MatrixToQuat(const Mat3& R);

/// (o, a) -> R = (n o a), n = o x a. o and a must be unit and orthogonal within kUnitTolerance
/// (throws OrientationError naming the defect); the result is re-orthonormalised keeping a.
Mat3 OaToMatrix(const Vec3& o, const Vec3& a);

/// Angle + direction cosines (theta, Vc) -> R. |Vc| must be 1 within kUnitTolerance.
Mat3 AxisAngleToMatrix(double theta, const Vec3& axis);
/// R -> (theta, Vc) with theta in [0, pi]. theta = 0: Vc = (0, 0, 1) by convention; theta = pi:
/// Vc and -Vc are both valid, the canonical one has its first non-zero component > 0.
void MatrixToAxisAngle(const Mat3& R, double* theta, Vec3* axis);

/// Rotation vector phi = theta * Vc (the matrix logarithm) and its inverse (the exponential).
Vec3 MatrixToRotationVector(const Mat3& R);
Mat3 RotationVectorToMatrix(const Vec3& phi);

/// A direction on the cone about `normal`: d = cos(inclination) n + sin(inclination) (cos(azimuth) r
/// + sin(azimuth) n x r), with n = normal / |normal| and r the unit part of `reference` normal to n
/// (azimuth 0 leans towards `reference`, +90 deg towards n x reference). Angles in rad. Throws
/// OrientationError if normal is zero, reference is parallel to it, or an angle is not finite.
Vec3 ConeDirection(const Vec3& normal, const Vec3& reference, double inclination, double azimuth);

/// Inverse of the left Jacobian of SO(3): d(log R)/dt = JlInv(log R) * omega for dR/dt = [omega]x R.
/// Valid for |phi| < 2*pi.
Mat3 SO3LeftJacobianInverse(const Vec3& phi);

/// Geodesic angle between two rotations, in [0, pi].
double RotationDistance(const Mat3& A, const Mat3& B);

/// Wraps an angle to (-pi, pi].
double WrapAngle(double x);

/// Named orientation forms as the CLI and scenarios spell them: "matrix" (9 values, row-major),
/// "quat" (w x y z), "oa" (ox oy oz ax ay az), "axis-angle" (theta cx cy cz), "rpy" (roll pitch
/// yaw), "euler-SEQ" (proper: xyx ... zyz) and "cardan-SEQ" (xyz ... zyx), 3 angles.
struct OrientationForm {
  enum class Kind { kMatrix, kQuat, kOa, kAxisAngle, kRpy, kEuler, kCardan };
  Kind kind = Kind::kMatrix;
  EulerSequence seq;  ///< for kEuler / kCardan

  /// Parses a form name; `extrinsic` applies to euler-/cardan- sequences. Throws OrientationError
  /// listing the valid names.
  static OrientationForm Parse(const std::string& name, bool extrinsic = false);
  /// All form names (for help texts and the `orient` command).
  static std::vector<std::string> AllNames();
  std::string name() const;
  int value_count() const;     ///< number of values the form takes
  bool has_angles() const;     ///< values (or the first, for axis-angle) are angles
};

/// Values of `form` -> R. `degrees`: angle values are in degrees. Throws OrientationError for a
/// wrong count or invalid values.
Mat3 FormToMatrix(const OrientationForm& form, const std::vector<double>& values, bool degrees);

/// R -> values of `form` (canonical solutions as documented above); *gimbal_lock for Euler forms.
std::vector<double> MatrixToForm(const OrientationForm& form, const Mat3& R, bool degrees,
                                 bool* gimbal_lock = nullptr);

}  // namespace ftlab
