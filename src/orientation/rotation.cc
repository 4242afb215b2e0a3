#include "orientation/rotation.h"

#include <cmath>
#include <sstream>

namespace ftlab {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Middle angle this close to its lock value (rad): only a sum/difference of the outer ones exists.
constexpr double kLockTolerance = 1e-9;

std::string Str(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s.precision(9);
  s << "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << ")";
  return s.str();
}

void CheckUnit(const Eigen::VectorXd& v, const char* what) {
  const double n = v.norm();
  if (!std::isfinite(n) || std::abs(n - 1.0) > kUnitTolerance) {
    std::ostringstream s;
    s << what << " " << Str(v) << " has length " << n << ", expected a unit vector (within "
      << kUnitTolerance << ")";
    throw OrientationError(s.str());
  }
}

// Angle of a rotation M about principal axis i (M must be such a rotation).
double AngleAbout(const Mat3& M, int i) {
  return std::atan2(M((i + 2) % 3, (i + 1) % 3), M((i + 1) % 3, (i + 1) % 3));
}

// Canonical sign for a direction defined up to sign: first non-negligible component positive.
template <typename V>
void CanonicalSign(V* v) {
  for (int i = 0; i < v->size(); ++i) {
    if (std::abs((*v)[i]) > 1e-12) {
      if ((*v)[i] < 0) *v = -*v;
      return;
    }
  }
}

}  // namespace

double WrapAngle(double x) {
  x = std::remainder(x, 2.0 * M_PI);  // [-pi, pi]
  return x <= -M_PI ? x + 2.0 * M_PI : x;
}

std::string EulerSequence::name() const {
  std::string s;
  for (int a : axis) s += static_cast<char>('x' + a);
  return s;
}

EulerSequence EulerSequence::Parse(const std::string& seq, bool extrinsic) {
  EulerSequence e;
  e.extrinsic = extrinsic;
  bool ok = seq.size() == 3;
  for (int i = 0; ok && i < 3; ++i) {
    const char c = static_cast<char>(std::tolower(seq[i]));
    ok = c >= 'x' && c <= 'z';
    e.axis[i] = c - 'x';
  }
  ok = ok && e.axis[0] != e.axis[1] && e.axis[1] != e.axis[2];
  if (!ok) {
    throw OrientationError("'" + seq + "' is not an Euler/Cardan sequence; expected three of x, y, "
                           "z with no axis twice in a row (e.g. zyz, xyz)");
  }
  return e;
}

Mat3 AxisRotation(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Vec3::Unit(axis)).toRotationMatrix();
}

Mat3 EulerToMatrix(const Vec3& t, const EulerSequence& s) {
  const Mat3 A = AxisRotation(s.axis[0], t[0]);
  const Mat3 B = AxisRotation(s.axis[1], t[1]);
  const Mat3 C = AxisRotation(s.axis[2], t[2]);
  return s.extrinsic ? Mat3(C * B * A) : Mat3(A * B * C);
}

Vec3 MatrixToEuler(const Mat3& R, const EulerSequence& s, bool* gimbal_lock) {
  // Work on the extrinsic form R = R_k(g) R_j(b) R_i(a); an intrinsic sequence (a, b, c) with
  // angles (t1, t2, t3) is the extrinsic sequence (c, b, a) with angles (t3, t2, t1).
  const int i = s.extrinsic ? s.axis[0] : s.axis[2];
  const int j = s.axis[1];
  const bool proper = s.proper();
  const int k = proper ? 3 - i - j : (s.extrinsic ? s.axis[2] : s.axis[0]);
  const int sign = (i - j) * (j - k) * (k - i) / 2;  // +1 even, -1 odd permutation

  const Eigen::Quaterniond q(R);
  const double qv[3] = {q.x(), q.y(), q.z()};
  double a, b, c, d;
  if (proper) {
    a = q.w(), b = qv[i], c = qv[j], d = qv[k] * sign;
  } else {
    a = q.w() - qv[j], b = qv[i] + qv[k] * sign, c = qv[j] + q.w(), d = qv[k] * sign - qv[i];
  }
  double ang[3];
  ang[1] = 2.0 * std::atan2(std::hypot(c, d), std::hypot(a, b));
  const bool lock = std::abs(ang[1]) < kLockTolerance || std::abs(ang[1] - M_PI) < kLockTolerance;
  if (!proper) ang[1] -= M_PI / 2;
  if (!lock) {
    const double half_sum = std::atan2(b, a), half_diff = std::atan2(d, c);
    ang[0] = half_sum - half_diff;
    ang[2] = (half_sum + half_diff) * (proper ? 1 : sign);
  } else {
    // Canonical: the third angle as written is 0. Extrinsic: g = 0, so R_i(a) = R_j(b)^T R;
    // intrinsic: its third angle is the extrinsic a = 0, so R_k(g) = R R_j(b)^T.
    const int k_axis = proper ? i : k;
    const Mat3 Rj = AxisRotation(j, ang[1]);
    if (s.extrinsic) {
      ang[2] = 0.0;
      ang[0] = AngleAbout(Rj.transpose() * R, i);
    } else {
      ang[0] = 0.0;
      ang[2] = AngleAbout(R * Rj.transpose(), k_axis);
    }
  }
  if (gimbal_lock) *gimbal_lock = lock;
  const Vec3 ext(WrapAngle(ang[0]), ang[1], WrapAngle(ang[2]));
  return s.extrinsic ? ext : Vec3(ext[2], ext[1], ext[0]);
}

Mat3 RpyToMatrix(const Vec3& rpy) {
  return EulerToMatrix(rpy, EulerSequence::Parse("xyz", /*extrinsic=*/true));
}

Vec3 MatrixToRpy(const Mat3& R, bool* gimbal_lock) {
  static const EulerSequence kRpy = EulerSequence::Parse("xyz", true);
  return MatrixToEuler(R, kRpy, gimbal_lock);
}

void CheckRotation(const Mat3& R) {
  const double ortho = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  const double det = R.determinant();
  if (!std::isfinite(ortho) || ortho > kUnitTolerance || std::abs(det - 1.0) > kUnitTolerance) {
    std::ostringstream s;
    s << "matrix is not a rotation: max |R^T R - I| = " << ortho << ", det = " << det
      << "; expected an orthonormal matrix with det +1 (within " << kUnitTolerance << ")";
    throw OrientationError(s.str());
  }
}

Mat3 QuatToMatrix(const Eigen::Vector4d& wxyz) {
  CheckUnit(wxyz, "quaternion (w, x, y, z)");
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
}

Eigen::Vector4d MatrixToQuat(const Mat3& R) {
  const Eigen::Quaterniond q(R);
  Eigen::Vector4d out(q.w(), q.x(), q.y(), q.z());
  out.normalize();
  CanonicalSign(&out);
  return out;
}

Mat3 OaToMatrix(const Vec3& o, const Vec3& a) {
  CheckUnit(o, "o");
  CheckUnit(a, "a");
  const double dot = o.dot(a);
  if (std::abs(dot) > kUnitTolerance) {
    std::ostringstream s;
    s << "o " << Str(o) << " and a " << Str(a) << " are not orthogonal (o.a = " << dot
      << "); expected o.a = 0 within " << kUnitTolerance;
    throw OrientationError(s.str());
  }
  const Vec3 a_u = a.normalized();
  const Vec3 o_u = (o - o.dot(a_u) * a_u).normalized();
  Mat3 R;
  R << o_u.cross(a_u), o_u, a_u;
  return R;
}

Vec3 ConeDirection(const Vec3& normal, const Vec3& reference, double inclination, double azimuth) {
  if (!std::isfinite(inclination) || !std::isfinite(azimuth)) {
    throw OrientationError("the cone's inclination and azimuth must be finite");
  }
  if (!(normal.norm() > 1e-12) || !normal.allFinite()) {
    throw OrientationError("the cone's normal " + Str(normal) + " is not a direction");
  }
  const Vec3 n = normal.normalized();
  const Vec3 r_perp = reference - reference.dot(n) * n;
  if (!reference.allFinite() || r_perp.norm() < 1e-9 * std::max(1.0, reference.norm())) {
    throw OrientationError("the cone's reference " + Str(reference) +
                           " is parallel to its normal (expected a direction across it)");
  }
  const Vec3 r = r_perp.normalized();
  return std::cos(inclination) * n +
         std::sin(inclination) * (std::cos(azimuth) * r + std::sin(azimuth) * n.cross(r));
}

Mat3 AxisAngleToMatrix(double theta, const Vec3& axis) {
  CheckUnit(axis, "direction cosines Vc");
  if (!std::isfinite(theta)) throw OrientationError("angle theta is not finite");
  return Eigen::AngleAxisd(theta, axis.normalized()).toRotationMatrix();
}

void MatrixToAxisAngle(const Mat3& R, double* theta, Vec3* axis) {
  const Eigen::Vector4d q = MatrixToQuat(R);  // w >= 0
  const Vec3 v = q.tail<3>();
  const double s = v.norm();
  *theta = 2.0 * std::atan2(s, q[0]);
  if (s < 1e-300) {
    *axis = Vec3::UnitZ();
    return;
  }
  *axis = v / s;
  if (q[0] < 1e-12) CanonicalSign(axis);  // theta = pi: +-Vc are the same rotation
}

Vec3 MatrixToRotationVector(const Mat3& R) {
  double theta;
  Vec3 axis;
  MatrixToAxisAngle(R, &theta, &axis);
  return theta * axis;
}

Mat3 RotationVectorToMatrix(const Vec3& phi) {
  const double theta = phi.norm();
  if (theta < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(theta, phi / theta).toRotationMatrix();
}

Mat3 SO3LeftJacobianInverse(const Vec3& phi) {
  Mat3 P;
  P << 0, -phi.z(), phi.y(), phi.z(), 0, -phi.x(), -phi.y(), phi.x(), 0;
  const double theta = phi.norm();
  // (1 + cos t) / (2 t sin t) = cot(t/2) / (2 t): finite at t = pi.
  const double c = theta < 1e-6 ? 1.0 / 12.0 + theta * theta / 720.0
                                : 1.0 / (theta * theta) - 1.0 / (2.0 * theta * std::tan(theta / 2));
  return Mat3::Identity() - 0.5 * P + c * P * P;
}

double RotationDistance(const Mat3& A, const Mat3& B) {
  return MatrixToRotationVector(A.transpose() * B).norm();
}

OrientationForm OrientationForm::Parse(const std::string& name, bool extrinsic) {
  OrientationForm f;
  using K = Kind;
  if (name == "matrix") return f.kind = K::kMatrix, f;
  if (name == "quat") return f.kind = K::kQuat, f;
  if (name == "oa") return f.kind = K::kOa, f;
  if (name == "axis-angle") return f.kind = K::kAxisAngle, f;
  if (name == "rpy") return f.kind = K::kRpy, f.seq = EulerSequence::Parse("xyz", true), f;
  for (const char* prefix : {"euler-", "cardan-"}) {
    const std::string p(prefix);
    if (name.rfind(p, 0) != 0) continue;
    f.seq = EulerSequence::Parse(name.substr(p.size()), extrinsic);
    f.kind = p == "euler-" ? K::kEuler : K::kCardan;
    if (f.seq.proper() != (f.kind == K::kEuler)) {
      throw OrientationError("'" + name + "': " +
                             (f.kind == K::kEuler ? "proper Euler sequences repeat the first axis "
                                                    "(xyx xzx yxy yzy zxz zyz)"
                                                  : "Cardan sequences use three different axes "
                                                    "(xyz xzy yxz yzx zxy zyx)"));
    }
    return f;
  }
  std::string all;
  for (const auto& n : AllNames()) all += (all.empty() ? "" : ", ") + n;
  throw OrientationError("unknown orientation form '" + name + "'; expected one of " + all);
}

std::vector<std::string> OrientationForm::AllNames() {
  std::vector<std::string> names = {"matrix", "quat", "oa", "axis-angle", "rpy"};
  for (const char* s : {"xyx", "xzx", "yxy", "yzy", "zxz", "zyz"}) names.push_back("euler-" + std::string(s));
  for (const char* s : {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"}) names.push_back("cardan-" + std::string(s));
  return names;
}

std::string OrientationForm::name() const {
  switch (kind) {
    case Kind::kMatrix: return "matrix";
    case Kind::kQuat: return "quat";
    case Kind::kOa: return "oa";
    case Kind::kAxisAngle: return "axis-angle";
    case Kind::kRpy: return "rpy";
    case Kind::kEuler: return "euler-" + seq.name();
    case Kind::kCardan: return "cardan-" + seq.name();
  }
  return "";
}

int OrientationForm::value_count() const {
  switch (kind) {
    case Kind::kMatrix: return 9;
    case Kind::kQuat: return 4;
    case Kind::kOa: return 6;
    case Kind::kAxisAngle: return 4;
    default: return 3;
  }
}

bool OrientationForm::has_angles() const {
  return kind != Kind::kMatrix && kind != Kind::kQuat && kind != Kind::kOa;
}

Mat3 FormToMatrix(const OrientationForm& f, const std::vector<double>& v, bool degrees) {
  if (static_cast<int>(v.size()) != f.value_count()) {
    throw OrientationError("orientation form '" + f.name() + "' takes " +
                           std::to_string(f.value_count()) + " values, got " +
                           std::to_string(v.size()));
  }
  for (double x : v) {
    if (!std::isfinite(x)) throw OrientationError("orientation values must be finite numbers");
  }
  const double u = degrees ? kDeg : 1.0;
  using K = OrientationForm::Kind;
  switch (f.kind) {
    case K::kMatrix: {
      const Mat3 R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.data());
      CheckRotation(R);
      // Project onto SO(3) so tiny input rounding does not propagate.
      return Eigen::Quaterniond(R).normalized().toRotationMatrix();
    }
    case K::kQuat: return QuatToMatrix(Eigen::Vector4d(v[0], v[1], v[2], v[3]));
    case K::kOa: return OaToMatrix(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]));
    case K::kAxisAngle: return AxisAngleToMatrix(v[0] * u, Vec3(v[1], v[2], v[3]));
    default: return EulerToMatrix(Vec3(v[0], v[1], v[2]) * u, f.seq);
  }
}

std::vector<double> MatrixToForm(const OrientationForm& f, const Mat3& R, bool degrees,
                                 bool* gimbal_lock) {
  const double u = degrees ? 1.0 / kDeg : 1.0;
  if (gimbal_lock) *gimbal_lock = false;
  using K = OrientationForm::Kind;
  switch (f.kind) {
    case K::kMatrix: {
      std::vector<double> out;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) out.push_back(R(r, c));
      }
      return out;
    }
    case K::kQuat: {
      const Eigen::Vector4d q = MatrixToQuat(R);
      return {q[0], q[1], q[2], q[3]};
    }
    case K::kOa:
      return {R(0, 1), R(1, 1), R(2, 1), R(0, 2), R(1, 2), R(2, 2)};
    case K::kAxisAngle: {
      double theta;
      Vec3 axis;
      MatrixToAxisAngle(R, &theta, &axis);
      return {theta * u, axis.x(), axis.y(), axis.z()};
    }
    default: {
      const Vec3 a = MatrixToEuler(R, f.seq, gimbal_lock) * u;
      return {a[0], a[1], a[2]};
    }
  }
}

}  // namespace ftlab
