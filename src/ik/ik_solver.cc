#include "ik/ik_solver.h"

#include "common/interrupt.h"

#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_cost_function_adapter.h>

#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "orientation/rotation.h"
#include "model/arm_state.h"

namespace ftlab {
namespace {

Mat3 Skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

using Clock = std::chrono::steady_clock;
constexpr double kRpyLockMargin = M_PI / 180.0;  // rad

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Target quantities each residual form compares against, computed once per solve.
struct PreparedTarget {
  Vec3 p;
  Mat3 R;
  Vec3 rpy;
  double theta = 0.0;
  Vec3 axis = Vec3::UnitZ();
  Vec3 u = Vec3::Zero();  // 2 sin(theta / 2) * axis

  explicit PreparedTarget(const IkTarget& t) : p(t.p_BT), R(t.R_BT), rpy(MatrixToRpy(t.R_BT)) {
    MatrixToAxisAngle(R, &theta, &axis);
    u = 2.0 * std::sin(theta / 2.0) * axis;
  }
};

// The bounded (Ceres trust-region) solve's options: tolerances far below the IK's, one thread.
ceres::Solver::Options BoundedSolverOptions(const IkOptions& options) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-16;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  so.update_state_every_iteration = true;
  return so;
}

// The unbounded first try's (TinySolver) options: it stops at a tenth of the IK's tolerance.
template <typename TinyOptions>
void SetUnboundedOptions(const IkOptions& options, TinyOptions* tiny) {
  tiny->max_num_iterations = options.max_iterations;
  const double tol = std::min(options.position_tolerance_m,
                              options.orientation_scale_m * options.orientation_tolerance_rad);
  tiny->cost_threshold = 0.5 * (0.1 * tol) * (0.1 * tol);
  tiny->gradient_tolerance = 1e-20;
  // TinySolver's function_tolerance is an absolute change of cost (default 1e-6), far above the
  // cost at 1e-6 m; rely on cost_threshold and the step size instead.
  tiny->function_tolerance = 0.0;
  tiny->parameter_tolerance = 1e-14;
}

// A restart's seed: uniform within each joint's limits (+-pi where a limit is infinite).
Vec6 RandomJointPose(const ArmModel& arm, std::mt19937_64* rng) {
  Vec6 q;
  for (int i = 0; i < kArmDof; ++i) {
    const bool finite = std::isfinite(arm.q_min()[i]) && std::isfinite(arm.q_max()[i]);
    std::uniform_real_distribution<double> u(finite ? arm.q_min()[i] : -M_PI,
                                             finite ? arm.q_max()[i] : M_PI);
    q[i] = u(*rng);
  }
  return q;
}

// Why a solve failed: its best errors, seeds and time, and the joints at a limit.
std::string NotReachedMessage(const IkResult& best, const ArmModel& arm) {
  std::ostringstream s;
  s.precision(3);
  s << "target not reached within the joint limits: best pose has position error "
    << best.position_error_m << " m and orientation error " << best.orientation_error_rad
    << " rad after " << best.restarts + 1 << " seeds (" << best.time_s * 1e3 << " ms)";
  std::string active;
  for (int i = 0; i < kArmDof; ++i) {
    if (best.at_lower[i] || best.at_upper[i]) {
      active += (active.empty() ? "" : ", ") + arm.joint_names()[i] +
                (best.at_lower[i] ? " at lower limit" : " at upper limit");
    }
  }
  if (!active.empty()) s << "; " << active;
  return s.str();
}

}  // namespace

IkResidualForm ParseIkResidualForm(const std::string& name) {
  if (name == "oa") return IkResidualForm::kOa;
  if (name == "axis-angle") return IkResidualForm::kAxisAngle;
  if (name == "rpy") return IkResidualForm::kRpy;
  if (name == "rotvec") return IkResidualForm::kRotationVector;
  throw InputError("unknown IK residual form '" + name +
                              "'; expected oa, axis-angle, rpy or rotvec");
}

std::string IkResidualFormName(IkResidualForm form) {
  switch (form) {
    case IkResidualForm::kOa: return "oa";
    case IkResidualForm::kAxisAngle: return "axis-angle";
    case IkResidualForm::kRpy: return "rpy";
    case IkResidualForm::kRotationVector: return "rotvec";
  }
  return "";
}

IkDerivatives ParseIkDerivatives(const std::string& name) {
  if (name == "jacobian-free") return IkDerivatives::kJacobianFree;
  if (name == "analytic") return IkDerivatives::kAnalytic;
  throw InputError("unknown IK mode '" + name + "'; expected jacobian-free or analytic");
}

std::string IkDerivativesName(IkDerivatives mode) {
  return mode == IkDerivatives::kAnalytic ? "analytic" : "jacobian-free";
}

IkResidualForm DefaultIkResidualForm(const OrientationForm& form) {
  switch (form.kind) {
    case OrientationForm::Kind::kOa: return IkResidualForm::kOa;
    case OrientationForm::Kind::kAxisAngle: return IkResidualForm::kAxisAngle;
    case OrientationForm::Kind::kRpy: return IkResidualForm::kRpy;
    default: return IkResidualForm::kRotationVector;
  }
}

int IkResidualSize(IkResidualForm form) {
  switch (form) {
    case IkResidualForm::kOa: return 9;
    case IkResidualForm::kAxisAngle: return 7;
    default: return 6;
  }
}

bool IkOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(orientation_scale_m > 0)) return fail("orientation_scale_m must be > 0");
  if (!(position_tolerance_m > 0) || !(orientation_tolerance_rad > 0)) {
    return fail("tolerances must be > 0");
  }
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(time_budget_s > 0)) return fail("time_budget_s must be > 0");
  if (max_restarts < 0) return fail("max_restarts must be >= 0");
  return true;
}

struct IkSolver::Impl {
  const ArmModel& arm;
  const mjModel* m;
  MjDataPtr data;
  Mat3 R_WB;
  Vec3 p_WB;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp, jacr;  // 3 x nv (MuJoCo layout)

  // The problem being solved (read by the cost functions).
  const PreparedTarget* target = nullptr;
  IkResidualForm form = IkResidualForm::kRotationVector;
  double scale = 0.2;
  double q_param[kArmDof] = {};  // Ceres parameter block (fixed address)

  explicit Impl(const ArmModel& a) : arm(a), m(a.model()), data(a.MakeData()) {
    mj_kinematics(m, data.get());
    R_WB = BodyRotation(data.get(), arm.base_body());
    p_WB = Eigen::Map<const Vec3>(data->xpos + 3 * arm.base_body());
    jacp.resize(3, m->nv);
    jacr.resize(3, m->nv);
  }

  void SetQ(const double* q) {
    for (int i = 0; i < kArmDof; ++i) data->qpos[arm.qpos_adr(i)] = q[i];
  }

  void Fk(const double* q, Vec3* p, Mat3* R) {
    SetQ(q);
    mj_kinematics(m, data.get());
    *p = R_WB.transpose() * (Eigen::Map<const Vec3>(data->site_xpos + 3 * arm.tcp_site()) - p_WB);
    *R = R_WB.transpose() * SiteRotation(data.get(), arm.tcp_site());
  }

  // F (size n) and, if J != null, row-major n x 6 Jacobian.
  void Evaluate(const PreparedTarget& t, IkResidualForm f, double L, const double* q, double* F,
                double* J) {
    Vec3 p;
    Mat3 R;
    Fk(q, &p, &R);
    Eigen::Matrix<double, 3, kArmDof> Jp, Jr;
    if (J) {
      mj_comPos(m, data.get());  // cdof and subtree_com, which mj_jacSite needs
      mj_jacSite(m, data.get(), jacp.data(), jacr.data(), arm.tcp_site());
      for (int i = 0; i < kArmDof; ++i) {
        Jp.col(i) = R_WB.transpose() * jacp.col(arm.dof_adr(i));
        Jr.col(i) = R_WB.transpose() * jacr.col(arm.dof_adr(i));
      }
    }
    const int n = IkResidualSize(f);
    Eigen::Map<Eigen::VectorXd> r(F, n);
    r.head<3>() = t.p - p;
    // dF/dq; at most 9 rows, on the stack (no allocation per iteration).
    Eigen::Matrix<double, Eigen::Dynamic, kArmDof, 0, 9, kArmDof> D(n, kArmDof);
    if (J) D.topRows<3>() = -Jp;
    switch (f) {
      case IkResidualForm::kOa: {
        const Vec3 o = R.col(1), a = R.col(2);
        r.segment<3>(3) = L * (t.R.col(1) - o);
        r.segment<3>(6) = L * (t.R.col(2) - a);
        // d(o)/dt = omega x o = -[o]x omega.
        if (J) D.middleRows<3>(3) = L * Skew(o) * Jr, D.middleRows<3>(6) = L * Skew(a) * Jr;
        break;
      }
      case IkResidualForm::kRpy: {
        const Vec3 rpy = MatrixToRpy(R);
        for (int k = 0; k < 3; ++k) r[3 + k] = L * WrapAngle(t.rpy[k] - rpy[k]);
        if (J) {
          // omega = E * d(rpy)/dt, E = [Rz Ry e_x, Rz e_y, e_z] for R = Rz(yaw) Ry(pitch) Rx(roll).
          const Mat3 Rz = AxisRotation(2, rpy.z());
          Mat3 E;
          E << Rz * AxisRotation(1, rpy.y()) * Vec3::UnitX(), Rz * Vec3::UnitY(), Vec3::UnitZ();
          D.bottomRows<3>() = -L * E.inverse() * Jr;
        }
        break;
      }
      case IkResidualForm::kRotationVector: {
        const Vec3 phi = MatrixToRotationVector(R * t.R.transpose());
        r.tail<3>() = -L * phi;
        if (J) D.bottomRows<3>() = -L * SO3LeftJacobianInverse(phi) * Jr;
        break;
      }
      case IkResidualForm::kAxisAngle: {
        double theta;
        Vec3 V;
        MatrixToAxisAngle(R, &theta, &V);
        // Equivalent (theta', V') of R(q): (theta, V), (-theta, -V), (2pi - theta, -V),
        // (theta - 2pi, V); the one nearest the target keeps F continuous at the target. The axis
        // rows compare u = 2 sin(theta'/2) V' (twice the quaternion's vector part, +-): near the
        // target that is 2 sin(theta_p/2) (V_p - V'), the seed's eq. 9, and it stays smooth and
        // full rank where the axis is undefined (theta ~ 0).
        const Vec3 u = 2.0 * std::sin(theta / 2.0) * V;
        const double cand_theta[4] = {theta, -theta, 2 * M_PI - theta, theta - 2 * M_PI};
        const double theta_sign[4] = {1, -1, -1, 1};  // d(theta')/d(theta)
        const double u_sign[4] = {1, 1, -1, -1};      // u' = u_sign * u
        int best = 0;
        double best_d = INFINITY;
        for (int c = 0; c < 4; ++c) {
          const double dt = t.theta - cand_theta[c];
          const double d = dt * dt + (t.u - u_sign[c] * u).squaredNorm();
          if (d < best_d) best_d = d, best = c;
        }
        r[3] = L * (t.theta - cand_theta[best]);
        r.segment<3>(4) = L * (t.u - u_sign[best] * u);
        if (J) {
          const Eigen::Matrix<double, 3, kArmDof> dphi = SO3LeftJacobianInverse(theta * V) * Jr;
          if (theta > 1e-9) {
            const Eigen::Matrix<double, 1, kArmDof> dtheta = V.transpose() * dphi;
            const Mat3 P = Mat3::Identity() - V * V.transpose();
            // u = f(theta) V, f = 2 sin(theta/2): du = f' V dtheta + f dV, dV = P dphi / theta.
            const Eigen::Matrix<double, 3, kArmDof> du =
                std::cos(theta / 2.0) * V * dtheta + (2.0 * std::sin(theta / 2.0) / theta) * P * dphi;
            D.row(3) = -L * theta_sign[best] * dtheta;
            D.middleRows<3>(4) = -L * u_sign[best] * du;
          } else {
            // theta = 0: |phi| has no derivative (use 0); u = phi to first order.
            D.row(3).setZero();
            D.middleRows<3>(4) = -L * u_sign[best] * dphi;
          }
        }
        break;
      }
    }
    if (J) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, kArmDof, Eigen::RowMajor>>(J, n, kArmDof) = D;
    }
  }

  void Errors(const PreparedTarget& t, const double* q, double* pos_err, double* ori_err) {
    Vec3 p;
    Mat3 R;
    Fk(q, &p, &R);
    *pos_err = (t.p - p).norm();
    *ori_err = RotationDistance(t.R, R);
  }

  // --- Ceres cost functions over the current problem (target, form, scale).
  class AnalyticCost : public ceres::CostFunction {
   public:
    explicit AnalyticCost(Impl* impl, int n) : impl_(impl) {
      set_num_residuals(n);
      mutable_parameter_block_sizes()->push_back(kArmDof);
    }
    bool Evaluate(double const* const* params, double* residuals,
                  double** jacobians) const override {
      impl_->Evaluate(*impl_->target, impl_->form, impl_->scale, params[0], residuals,
                      jacobians ? jacobians[0] : nullptr);
      return true;
    }

   private:
    Impl* impl_;
  };

  struct FkResidualFunctor {
    Impl* impl;
    bool operator()(const double* q, double* residuals) const {
      impl->Evaluate(*impl->target, impl->form, impl->scale, q, residuals, nullptr);
      return true;
    }
  };

  // Stops ceres::Solve as soon as the pose is within tolerance.
  class ToleranceCallback : public ceres::IterationCallback {
   public:
    ToleranceCallback(Impl* impl, double pos_tol, double ori_tol,
                      std::chrono::steady_clock::time_point deadline)
        : impl_(impl), pos_tol_(pos_tol), ori_tol_(ori_tol), deadline_(deadline) {}
    ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
      double pe, oe;
      impl_->Errors(*impl_->target, impl_->q_param, &pe, &oe);
      if (pe <= pos_tol_ && oe <= ori_tol_) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      // The time budget and an interrupt end the solve between iterations (best pose kept).
      return std::chrono::steady_clock::now() > deadline_ || InterruptRequested()
                 ? ceres::SOLVER_ABORT
                 : ceres::SOLVER_CONTINUE;
    }

   private:
    Impl* impl_;
    double pos_tol_, ori_tol_;
    std::chrono::steady_clock::time_point deadline_;
  };

  // One bounded Ceres problem and one TinySolver per (form, mode), built on first use.
  struct Problems {
    std::unique_ptr<ceres::CostFunction> cost;
    std::unique_ptr<ceres::Problem> problem;
    using Adapter = ceres::TinySolverCostFunctionAdapter<Eigen::Dynamic, kArmDof>;
    std::unique_ptr<Adapter> adapter;
    std::unique_ptr<ceres::TinySolver<Adapter>> tiny;
  };
  Problems problems[4][2];

  Problems& Get(IkResidualForm f, IkDerivatives mode) {
    Problems& p = problems[static_cast<int>(f)][static_cast<int>(mode)];
    if (p.problem) return p;
    const int n = IkResidualSize(f);
    if (mode == IkDerivatives::kAnalytic) {
      p.cost = std::make_unique<AnalyticCost>(this, n);
    } else {
      p.cost = std::make_unique<
          ceres::NumericDiffCostFunction<FkResidualFunctor, ceres::FORWARD, ceres::DYNAMIC, kArmDof>>(
          new FkResidualFunctor{this}, ceres::TAKE_OWNERSHIP, n);
    }
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    p.problem = std::make_unique<ceres::Problem>(po);
    p.problem->AddResidualBlock(p.cost.get(), nullptr, q_param);
    for (int i = 0; i < kArmDof; ++i) {
      if (std::isfinite(arm.q_min()[i])) p.problem->SetParameterLowerBound(q_param, i, arm.q_min()[i]);
      if (std::isfinite(arm.q_max()[i])) p.problem->SetParameterUpperBound(q_param, i, arm.q_max()[i]);
    }
    p.adapter = std::make_unique<Problems::Adapter>(*p.cost);
    p.tiny = std::make_unique<ceres::TinySolver<Problems::Adapter>>();
    return p;
  }

  // Brings revolute joints into their limits by whole turns; false if some joint cannot be.
  bool WrapIntoLimits(Vec6* q) const {
    for (int i = 0; i < kArmDof; ++i) {
      double& x = (*q)[i];
      // An unbounded solve toward a target far out of reach can leave angles of 1e12 rad: not
      // wrapped turn by turn (that loop would run for minutes); the bounded solve takes over.
      if (!(std::abs(x) < 1e3)) return false;
      while (x > arm.q_max()[i] && x - 2 * M_PI >= arm.q_min()[i]) x -= 2 * M_PI;
      while (x < arm.q_min()[i] && x + 2 * M_PI <= arm.q_max()[i]) x += 2 * M_PI;
      if (x < arm.q_min()[i] || x > arm.q_max()[i]) return false;
    }
    return true;
  }
};

IkSolver::IkSolver(const ArmModel& arm) : arm_(arm), impl_(std::make_unique<Impl>(arm)) {}
IkSolver::~IkSolver() = default;

void IkSolver::Fk(const Vec6& q, Vec3* p_BT, Mat3* R_BT) { impl_->Fk(q.data(), p_BT, R_BT); }

void IkSolver::Residual(const IkTarget& target, IkResidualForm form, double scale, const Vec6& q,
                        Eigen::VectorXd* F, Eigen::MatrixXd* J) {
  const PreparedTarget t(target);
  const int n = IkResidualSize(form);
  F->resize(n);
  Eigen::Matrix<double, Eigen::Dynamic, kArmDof, Eigen::RowMajor> Jrm(n, kArmDof);
  impl_->Evaluate(t, form, scale, q.data(), F->data(), J ? Jrm.data() : nullptr);
  if (J) *J = Jrm;
}

Vec6 IkSolver::NominalPose() const {
  Vec6 q;
  for (int i = 0; i < kArmDof; ++i) {
    const double lo = arm_.q_min()[i], hi = arm_.q_max()[i];
    q[i] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : 0.0;
  }
  return q;
}

IkResult IkSolver::Solve(const IkTarget& target, const Vec6* seed, const IkOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("IkOptions: " + why);
  if (!target.p_BT.allFinite() || !target.R_BT.allFinite()) {
    throw InputError("IK target has a non-finite position or orientation");
  }
  const auto start = Clock::now();
  Impl& im = *impl_;
  const PreparedTarget t(target);
  im.target = &t;
  // RPY rates are undefined at pitch = +-90 deg: within 1 deg of it the RPY residual loses a
  // degree of freedom, so the (equivalent at the solution) rotation-vector residual is used.
  const bool rpy_at_lock = options.form == IkResidualForm::kRpy &&
                           std::abs(std::abs(t.rpy.y()) - M_PI / 2) < kRpyLockMargin;
  im.form = rpy_at_lock ? IkResidualForm::kRotationVector : options.form;
  im.scale = options.orientation_scale_m;
  Impl::Problems& pr = im.Get(im.form, options.derivatives);

  ceres::Solver::Options so = BoundedSolverOptions(options);
  const auto deadline =
      start + std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double>(options.time_budget_s));
  so.max_solver_time_in_seconds = options.time_budget_s;
  Impl::ToleranceCallback callback(&im, options.position_tolerance_m,
                                   options.orientation_tolerance_rad, deadline);
  so.callbacks.push_back(&callback);

  auto& tiny = *pr.tiny;
  SetUnboundedOptions(options, &tiny.options);
  std::mt19937_64 rng(options.random_seed);
  const Vec6 nominal = NominalPose();
  auto clamp = [&](Vec6 q) { return Vec6(q.cwiseMax(arm_.q_min()).cwiseMin(arm_.q_max())); };

  IkResult best;
  // No pose is "reached" until one is: a solve that only ever gives non-finite angles (a
  // target at 1e300 m) reports infinite errors, never a pose with zero error.
  best.position_error_m = INFINITY;
  best.orientation_error_rad = INFINITY;
  double best_score = INFINITY;
  for (int attempt = 0;; ++attempt) {
    Vec6 q0;
    if (attempt == 0) {
      q0 = seed ? clamp(*seed) : nominal;
    } else if (attempt == 1 && seed) {
      q0 = nominal;
    } else {
      q0 = RandomJointPose(arm_, &rng);
    }
    Vec6 q = q0;
    bool inside = false;
    if (options.unbounded_first) {
      Eigen::Matrix<double, kArmDof, 1> x = q;
      const auto& summary = tiny.Solve(*pr.adapter, &x);
      best.iterations += summary.iterations;
      q = x;
      inside = q.allFinite() && im.WrapIntoLimits(&q);
    }
    if (!inside) {
      so.max_solver_time_in_seconds = std::max(1e-6, options.time_budget_s - Seconds(start));
      for (int i = 0; i < kArmDof; ++i) im.q_param[i] = q0[i];
      ceres::Solver::Summary summary;
      ceres::Solve(so, pr.problem.get(), &summary);
      best.iterations += static_cast<int>(summary.iterations.size());
      q = Eigen::Map<const Vec6>(im.q_param);
    }
    double pe, oe;
    im.Errors(t, q.data(), &pe, &oe);
    const double score = pe + options.orientation_scale_m * oe;
    if (q.allFinite() && score < best_score) {
      best_score = score;
      best.q = q;
      best.position_error_m = pe;
      best.orientation_error_rad = oe;
    }
    best.converged = best.position_error_m <= options.position_tolerance_m &&
                     best.orientation_error_rad <= options.orientation_tolerance_rad;
    best.restarts = attempt;
    if (best.converged || attempt >= options.max_restarts + (seed ? 1 : 0) ||
        Seconds(start) > options.time_budget_s || InterruptRequested()) {
      break;
    }
  }
  im.target = nullptr;
  if (InterruptRequested()) throw Interrupted("interrupted while solving the inverse kinematics");
  for (int i = 0; i < kArmDof; ++i) {
    best.at_lower[i] = best.q[i] <= arm_.q_min()[i] + 1e-9;
    best.at_upper[i] = best.q[i] >= arm_.q_max()[i] - 1e-9;
  }
  best.time_s = Seconds(start);
  if (rpy_at_lock) best.note = "target within 1 deg of the RPY singularity: solved with rotvec";
  if (!best.converged) best.message = NotReachedMessage(best, arm_);
  return best;
}

}  // namespace ftlab
