// IK benchmark on the TRAC-IK protocol: N random joint vectors within the limits, target = FK,
// seed = the nominal mid-range pose, success = pose error below 1e-5 (m and rad), 5 ms cap per
// solve, failures counted at their full time. Every residual form and derivative mode of the
// ftlab IK, side by side with orocos KDL's ChainIkSolverPos_NR_JL on a chain built from the same
// MJCF, on the same targets, in one run.
//
//   ftlab_bench_ik [--model mjcf/arm6.xml] [--site tcp] [--n 10000] [--seed 1]
#include <CLI/CLI.hpp>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "ik/ik_solver.h"
#include "orientation/rotation.h"
#include "model/arm_state.h"

namespace {

using namespace ftlab;
using Clock = std::chrono::steady_clock;
constexpr double kSuccessTol = 1e-5;  // m and rad
constexpr double kCapS = 0.005;       // per solve

KDL::Frame ToKdl(const Vec3& p, const Mat3& R) {
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

Mat3 QuatMat(const double* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix(); }

// The chain base body -> TCP site of the MJCF as KDL segments. A MuJoCo body with a hinge at
// (jnt_pos, jnt_axis) in its own frame becomes a KDL segment whose joint axis passes through
// body_pos + R_body * jnt_pos along R_body * jnt_axis in the parent frame.
KDL::Chain BuildChain(const ArmModel& arm) {
  const mjModel* m = arm.model();
  std::vector<int> bodies;
  for (int b = m->site_bodyid[arm.tcp_site()]; b != arm.base_body(); b = m->body_parentid[b]) {
    bodies.insert(bodies.begin(), b);
  }
  KDL::Chain chain;
  for (int b : bodies) {
    const Vec3 pos(m->body_pos + 3 * b);
    const Mat3 R = QuatMat(m->body_quat + 4 * b);
    const KDL::Frame f_tip = ToKdl(pos, R);
    if (m->body_jntnum[b] == 1) {
      const int j = m->body_jntadr[b];
      const Vec3 o = pos + R * Vec3(m->jnt_pos + 3 * j);
      const Vec3 axis = R * Vec3(m->jnt_axis + 3 * j);
      chain.addSegment(KDL::Segment(
          KDL::Joint(KDL::Vector(o.x(), o.y(), o.z()), KDL::Vector(axis.x(), axis.y(), axis.z()),
                     KDL::Joint::RotAxis),
          f_tip));
    } else {
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), f_tip));
    }
  }
  const int s = arm.tcp_site();
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                                ToKdl(Vec3(m->site_pos + 3 * s), QuatMat(m->site_quat + 4 * s))));
  return chain;
}

struct Stats {
  std::vector<double> times;
  int success = 0;
  void Add(bool ok, double t) {
    success += ok;
    times.push_back(t);
  }
  void Print(const char* name, double kdl_mean) {
    std::sort(times.begin(), times.end());
    double sum = 0;
    for (double t : times) sum += t;
    const double mean = sum / times.size();
    std::printf("%-32s %8.2f%% %10.4f %10.4f %10.4f %10.2f\n", name,
                100.0 * success / times.size(), mean * 1e3, times[times.size() / 2] * 1e3,
                times[std::min(times.size() - 1, static_cast<size_t>(0.99 * times.size()))] * 1e3,
                kdl_mean > 0 ? kdl_mean / mean : 1.0);
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string model = "mjcf/arm6.xml", site = "tcp";
  int n = 10000;
  uint64_t seed = 1;
  CLI::App app{"ftlab IK benchmark (TRAC-IK protocol) with KDL side by side"};
  app.add_option("--model", model, "MJCF file");
  app.add_option("--site", site, "TCP site");
  app.add_option("--n", n, "Number of random targets")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "Random seed");
  CLI11_PARSE(app, argc, argv);

  ArmNames names;
  names.mjcf = model;
  names.tcp_site = site;
  const ArmModel arm = ArmModel::Load(names);
  IkSolver solver(arm);
  const Vec6 nominal = solver.NominalPose();

  std::mt19937_64 rng(seed);
  std::vector<IkTarget> targets(n);
  for (auto& t : targets) {
    Vec6 q;
    for (int i = 0; i < kArmDof; ++i) {
      q[i] = std::uniform_real_distribution<double>(arm.q_min()[i], arm.q_max()[i])(rng);
    }
    solver.Fk(q, &t.p_BT, &t.R_BT);
  }

  // KDL chain from the same MJCF; check its FK against MuJoCo's first.
  KDL::Chain chain = BuildChain(arm);
  KDL::ChainFkSolverPos_recursive kdl_fk(chain);
  KDL::ChainIkSolverVel_pinv kdl_vel(chain);
  KDL::JntArray kmin(kArmDof), kmax(kArmDof), kq(kArmDof), kout(kArmDof);
  for (int i = 0; i < kArmDof; ++i) kmin(i) = arm.q_min()[i], kmax(i) = arm.q_max()[i];
  KDL::ChainIkSolverPos_NR_JL kdl_ik(chain, kmin, kmax, kdl_fk, kdl_vel, 100, kSuccessTol);
  double fk_diff = 0;
  for (int k = 0; k < 100; ++k) {
    Vec6 q = Vec6::Random() * 3;
    for (int i = 0; i < kArmDof; ++i) kq(i) = q[i];
    KDL::Frame f;
    kdl_fk.JntToCart(kq, f);
    Vec3 p;
    Mat3 R;
    solver.Fk(q, &p, &R);
    fk_diff = std::max(fk_diff, (Vec3(f.p.x(), f.p.y(), f.p.z()) - p).norm());
  }
  std::printf("model %s, site %s, %d targets, seed = nominal mid-range pose, success < %g m/rad, "
              "cap %g ms\nKDL chain vs MuJoCo FK: max position difference %.2e m\n\n",
              model.c_str(), site.c_str(), n, kSuccessTol, kCapS * 1e3, fk_diff);

  auto pose_ok = [&](const IkTarget& t, const Vec6& q) {
    Vec3 p;
    Mat3 R;
    solver.Fk(q, &p, &R);
    return (p - t.p_BT).norm() < kSuccessTol && RotationDistance(R, t.R_BT) < kSuccessTol;
  };

  // KDL first (its mean is the reference for the speed ratios).
  Stats kdl, kdl_rr;
  std::mt19937_64 rr_rng(seed + 1);
  for (const auto& t : targets) {
    const KDL::Frame f = ToKdl(t.p_BT, t.R_BT);
    for (int i = 0; i < kArmDof; ++i) kq(i) = nominal[i];
    const auto t0 = Clock::now();
    int rc = kdl_ik.CartToJnt(kq, f, kout);
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    Vec6 q;
    for (int i = 0; i < kArmDof; ++i) q[i] = kout(i);
    kdl.Add(rc >= 0 && pose_ok(t, q), std::min(dt, kCapS));
    // KDL with random restarts until the cap (the TRAC-IK paper's "KDL-RR").
    bool ok = rc >= 0 && pose_ok(t, q);
    while (!ok && std::chrono::duration<double>(Clock::now() - t0).count() < kCapS) {
      for (int i = 0; i < kArmDof; ++i) {
        kq(i) = std::uniform_real_distribution<double>(arm.q_min()[i], arm.q_max()[i])(rr_rng);
      }
      rc = kdl_ik.CartToJnt(kq, f, kout);
      for (int i = 0; i < kArmDof; ++i) q[i] = kout(i);
      ok = rc >= 0 && pose_ok(t, q);
    }
    kdl_rr.Add(ok, ok ? std::chrono::duration<double>(Clock::now() - t0).count() : kCapS);
  }
  double kdl_sum = 0;
  for (double x : kdl.times) kdl_sum += x;
  const double kdl_mean = kdl_sum / kdl.times.size();

  std::printf("%-32s %9s %10s %10s %10s %10s\n", "solver", "success", "mean ms", "median ms",
              "p99 ms", "KDL/this");
  kdl.Print("KDL NR_JL (one seed)", kdl_mean);
  kdl_rr.Print("KDL NR_JL + restarts (5 ms)", kdl_mean);
  for (IkResidualForm form : {IkResidualForm::kOa, IkResidualForm::kAxisAngle,
                              IkResidualForm::kRpy, IkResidualForm::kRotationVector}) {
    for (IkDerivatives mode : {IkDerivatives::kAnalytic, IkDerivatives::kJacobianFree}) {
      IkOptions o;
      o.form = form;
      o.derivatives = mode;
      o.position_tolerance_m = o.orientation_tolerance_rad = kSuccessTol;
      o.time_budget_s = kCapS;
      o.max_restarts = 1000000;
      o.random_seed = seed;
      Stats st;
      for (const auto& t : targets) {
        const IkResult r = solver.Solve(t, nullptr, o);
        const bool ok = r.converged && pose_ok(t, r.q);
        st.Add(ok, ok ? r.time_s : std::max(r.time_s, kCapS));
      }
      const std::string name = "ftlab " + IkResidualFormName(form) + " " + IkDerivativesName(mode);
      st.Print(name.c_str(), kdl_mean);
    }
  }
  return 0;
}
