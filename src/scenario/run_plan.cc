#include "scenario/run_plan.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace ftlab {
namespace {

// What the phase kinds are given to plan phase k (`solve`: for pose targets).
ops::PlanContext MakePlanContext(const Scenario& s, const ArmModel& arm, IkSolver& solver,
                                 size_t k) {
  ops::PlanContext ctx;
  ctx.arm = &arm;
  ctx.solver = &solver;
  ctx.file = s.file;
  ctx.key = "phases." + std::to_string(k);
  ctx.controller_period = s.controller_period;
  ctx.duration = s.phases.at(k).duration;
  return ctx;
}

// The drive's reflected rotor inertia is the MJCF armature; they must agree.
void CheckDrivesAgainstModel(const Scenario& s, const ArmModel& arm) {
  for (int i = 0; i < kArmDof; ++i) {
    const double armature = arm.model()->dof_armature[arm.dof_adr(i)];
    const double reflected = s.drives.motors[i].ReflectedInertia();
    if (std::abs(reflected - armature) > 0.05 * std::max(armature, reflected)) {
      std::ostringstream msg;
      msg << s.file << ": drives.rotor_inertia." << i << ": J_m N^2 = " << reflected
          << " kg*m^2 but the MJCF armature of joint '" << arm.joint_names()[i] << "' is "
          << armature << " (they describe the same rotor; expected within 5%)";
      throw ScenarioError(msg.str());
    }
    std::string why;
    if (!s.drives.motors[i].IsValid(&why)) throw ScenarioError(s.file + ": drives: " + why);
  }
}

}  // namespace

namespace {

// A start pose whose arm is inside the floor or the workpiece would "diverge" at the first step
// with a 30 kN sensor overload and no hint about the start: refused here, naming the geoms.
// (Contacts of a fixture's weld, engaged at the start, are left to it.)
void CheckInitialPenetration(const Scenario& s, const ArmModel& arm, const Vec6& q0) {
  constexpr double kMaxPenetration = 0.002;  // m: deeper than any resting contact's
  const mjModel* m = arm.model();
  MjDataPtr d = arm.MakeData();
  for (int i = 0; i < kArmDof; ++i) d->qpos[arm.qpos_adr(i)] = q0[i];
  mj_kinematics(m, d.get());
  mj_collision(m, d.get());
  const int weld = s.fixture.empty() ? -1 : mj_name2id(m, mjOBJ_EQUALITY, s.fixture.c_str());
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.dist > -kMaxPenetration) continue;
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    if (weld >= 0) {
      const int w1 = m->eq_obj1id[weld], w2 = m->eq_obj2id[weld];
      if (b1 == w1 || b1 == w2 || b2 == w1 || b2 == w2) continue;
    }
    auto name = [&](int g) {
      const char* n = mj_id2name(m, mjOBJ_GEOM, g);
      const char* b = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
      return std::string(n ? n : "geom " + std::to_string(g)) + " (body " + (b ? b : "?") + ")";
    };
    char depth[32];
    std::snprintf(depth, sizeof(depth), "%.1f mm", -con.dist * 1e3);
    throw ScenarioError((s.initial_pose ? s.initial_pose->where + ": initial.pose"
                                        : s.file + ": initial.q") +
                        ": the start pose puts " + name(con.geom1) + " " + depth + " inside " +
                        name(con.geom2) + "; expected the arm clear of the floor and the "
                        "workpiece at the start (back the pose off along the tool axis)");
  }
}

}  // namespace

std::vector<ProbePlan> ResolveProbes(const Scenario& s, const ArmModel& arm, size_t k) {
  std::vector<ProbePlan> probes;
  const mjModel* m = arm.model();
  for (const ops::PartUse& use : s.phases.at(k).spec->Parts()) {
    const ops::ForcePart& part = *use.registered->part;
    for (const ops::JointProbe& probe : part.Probes(*use.spec)) {
      const int j = mj_name2id(m, mjOBJ_JOINT, probe.joint.c_str());
      bool arm_joint = false;
      for (int i = 0; i < kArmDof; ++i) arm_joint |= j >= 0 && m->jnt_qposadr[j] == arm.qpos_adr(i);
      if (j < 0 || m->jnt_type[j] != mjJNT_HINGE || arm_joint) {
        throw ScenarioError(s.file + ": phases." + std::to_string(k) + "." + part.Key().name + "." +
                            probe.key + ": '" + probe.joint + "' is not a hinge joint of " +
                            s.model.mjcf + " outside the arm (expected " + probe.expected + ")");
      }
      const int first = use.registered->offset;
      probes.push_back(
          {first + probe.q_slot, first + probe.qd_slot, m->jnt_qposadr[j], m->jnt_dofadr[j]});
    }
  }
  return probes;
}

std::shared_ptr<const JointProgram> ReplanPhase(const Scenario& s, const ArmModel& arm,
                                                IkSolver& solver, size_t k, const Vec6& q_start) {
  return s.phases.at(k).spec->Replan(MakePlanContext(s, arm, solver, k), q_start);
}

RunPlan PlanScenario(const Scenario& s) {
  RunPlan plan(ArmModel::Load(s.model));
  const ArmModel& arm = plan.arm;
  IkSolver solver(arm);
  // Each pose is solved from its own seed, else from the previous joint target (continuity).
  auto solve = [&](const PoseSpec& pose, const std::string& key, const Vec6* previous) {
    IkTarget target{pose.position, pose.R};
    if (pose.seed) {
      // A seed outside the joints' range would be clamped silently by the bounded solver.
      for (int i = 0; i < kArmDof; ++i) {
        const double q = (*pose.seed)[i];
        if (q < arm.q_min()[i] - 1e-12 || q > arm.q_max()[i] + 1e-12) {
          char buf[200];
          std::snprintf(buf, sizeof(buf), "%s.seed[%d] = %.6g rad (%.6g deg) is outside joint %s's range "
                        "[%.6g, %.6g] deg", key.c_str(), i, q, q * 180 / M_PI,
                        arm.joint_names()[i].c_str(), arm.q_min()[i] * 180 / M_PI,
                        arm.q_max()[i] * 180 / M_PI);
          throw ScenarioError(pose.where + ": " + buf);
        }
      }
    }
    const Vec6* seed = pose.seed ? &*pose.seed : previous;
    const IkResult r = solver.Solve(target, seed, pose.ik);
    if (!r.converged) {
      throw ScenarioError(pose.where + ": " + key + ": unreachable pose (" + pose.form +
                          " target): " + r.message);
    }
    plan.ik_reports.push_back({key, r, pose.ik});
    return r.q;
  };
  plan.q0 = s.initial_pose ? solve(*s.initial_pose, "initial.pose", nullptr) : s.q0;
  plan.phases.resize(s.phases.size());
  const Vec6* previous = &plan.q0;
  for (size_t k = 0; k < s.phases.size(); ++k) {
    ops::PlanContext ctx = MakePlanContext(s, arm, solver, k);
    ctx.solve = solve;
    PhasePlan& pp = plan.phases[k];
    pp = s.phases[k].spec->Plan(ctx, *previous);
    pp.probes = ResolveProbes(s, arm, k);
    // The next phase starts where this one's plan ends: its program's end, or its target.
    if (pp.program) {
      previous = &pp.program->q.back();
    } else if (pp.target_q) {
      previous = &*pp.target_q;
    }
  }
  if (s.drives.dc_motor) CheckDrivesAgainstModel(s, arm);
  if (!s.fixture.empty()) {
    const int eq = mj_name2id(arm.model(), mjOBJ_EQUALITY, s.fixture.c_str());
    if (eq < 0 || arm.model()->eq_type[eq] != mjEQ_WELD) {
      throw ScenarioError(s.file + ": fixture: '" + s.fixture + "' is not a weld equality of " +
                          s.model.mjcf);
    }
  }
  auto check_limits = [&](const Vec6& q, const std::string& where) {
    for (int i = 0; i < kArmDof; ++i) {
      if (q[i] < arm.q_min()[i] || q[i] > arm.q_max()[i]) {
        std::ostringstream msg;
        msg << s.file << ": " << where << "." << i << ": " << q[i] << " rad is outside joint '"
            << arm.joint_names()[i] << "' range [" << arm.q_min()[i] << ", " << arm.q_max()[i]
            << "] of " << s.model.mjcf;
        throw ScenarioError(msg.str());
      }
    }
  };
  check_limits(plan.q0, "initial.q");
  CheckInitialPenetration(s, arm, plan.q0);
  for (size_t k = 0; k < s.phases.size(); ++k) {
    if (plan.phases[k].target_q) {
      check_limits(*plan.phases[k].target_q, "phases." + std::to_string(k) + ".target_q");
    }
  }
  for (size_t k = 0; k < s.loads.size(); ++k) {
    if (mj_name2id(arm.model(), mjOBJ_SITE, s.loads[k].site.c_str()) < 0) {
      throw ScenarioError(s.file + ": loads." + std::to_string(k) + ".site: site '" +
                          s.loads[k].site + "' not found in " + s.model.mjcf);
    }
  }
  return plan;
}

}  // namespace ftlab
