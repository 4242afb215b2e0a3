#include "sim/runner.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "control/ft_feedback.h"
#include "control/position_regulator.h"
#include "drives/dc_motor.h"
#include "ik/ik_json.h"
#include "io/atomic_file.h"
#include "io/timeseries_writer.h"
#include "metrics/positioning.h"
#include "metrics/streaming.h"
#include "metrics/vector_step.h"
#include "orientation/rotation.h"
#include "sim/arm_state.h"
#include "sim/interrupt.h"
#include "sim/mujoco_errors.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<Column> LogColumns() {
  std::vector<Column> c = {{"t", "s"}, {"phase", ""}};
  auto add6 = [&](const std::string& base, const std::string& unit) {
    for (int i = 1; i <= kArmDof; ++i) c.push_back({base + std::to_string(i), unit});
  };
  auto add3 = [&](const std::string& base, const char* axes, const std::string& unit) {
    for (int i = 0; i < 3; ++i) c.push_back({base + axes[i], unit});
  };
  add6("q", "rad");
  add6("qd", "rad/s");
  add6("tau", "N*m");
  add6("q_ref", "rad");
  add6("q_err", "rad");
  add3("tcp_", "xyz", "m");
  c.push_back({"tcp_roll", "rad"});
  c.push_back({"tcp_pitch", "rad"});
  c.push_back({"tcp_yaw", "rad"});
  add3("F_B", "xyz", "N");
  add3("T_B", "xyz", "N*m");
  add3("load_F_W", "xyz", "N");
  add3("load_T_W", "xyz", "N*m");
  add6("tau_act", "N*m");
  add6("i", "A");
  add6("u", "V");
  add6("tau_ikine", "N*m");
  add6("tau_load", "N*m");
  add3("tcp_ref_", "xyz", "m");
  // Force-torque control (base frame, wrench the tool exerts on the environment, about the TCP).
  add3("F_p", "xyz", "N");
  add3("T_p", "xyz", "N*m");
  add3("F_r", "xyz", "N");
  add3("T_r", "xyz", "N*m");
  add3("F_sensor", "xyz", "N");
  add3("T_sensor", "xyz", "N*m");
  add3("F_computed", "xyz", "N");
  add3("T_computed", "xyz", "N*m");
  add3("F_true", "xyz", "N");
  add3("T_true", "xyz", "N*m");
  add3("dF", "xyz", "N");
  add3("dT", "xyz", "N*m");
  c.push_back({"F_mod", "N"});
  c.push_back({"T_mod", "N*m"});
  c.push_back({"dF_mod", "N"});
  c.push_back({"dT_mod", "N*m"});
  c.push_back({"in_contact", ""});
  return c;
}

// Online accumulators of the run-level metrics (no per-sample storage: memory stays flat).
struct RunStats {
  double joint_err_max = 0.0;
  Vec6 joint_err_sq = Vec6::Zero();
  Vec6 joint_err_final = Vec6::Zero();
  long samples = 0;
  Vec3 p0 = Vec3::Zero();
  double drift_max = 0.0, drift_final = 0.0;
  double torque_max = 0.0;
  // Disturbance window [t_load, t_next) of the first load.
  double t_load = INFINITY, t_next = INFINITY;
  bool have_load_p = false;
  Vec3 p_load = Vec3::Zero();
  double disturbance_peak = 0.0;
  // Static-sensor window: the last 10% of the run.
  double t_tail = 0.0;
  double sensor_force_sum = 0.0, weight_err_sum = 0.0;
  long tail_samples = 0;
  // Drives.
  Vec6 current_peak = Vec6::Zero(), voltage_peak = Vec6::Zero();
  // ikine-FT prediction J^T W_L against the measured load torques, after each load settles.
  Vec6 ikine_err_sq = Vec6::Zero();
  long ikine_samples = 0;
  // Positioning windows, one per move phase (started at the window's first sample).
  std::vector<PositioningAccumulator> moves;
  double contour_max = 0.0;
  size_t contour_index = 0;
};

struct LoadSites {
  std::vector<int> site, body;
};

// The first load's disturbance window [t_load, t_next) (next phase or load start).
void UpdateLoadWindow(const std::vector<LoadEvent>& loads, const Scenario& s, RunStats* st) {
  st->t_load = INFINITY;
  st->t_next = INFINITY;
  for (const LoadEvent& l : loads) st->t_load = std::min(st->t_load, l.start);
  if (!std::isfinite(st->t_load)) return;
  for (const Phase& ph : s.phases) {
    if (ph.start > st->t_load) st->t_next = std::min(st->t_next, ph.start);
  }
  for (const LoadEvent& l : loads) {
    if (l.start > st->t_load) st->t_next = std::min(st->t_next, l.start);
  }
}

// Accumulates every load's wrench at time t into d->xfrc_applied (at the body's COM) and returns
// the total in world frame for the log.
void ApplyLoads(const std::vector<LoadEvent>& loads, const LoadSites& ids, const mjModel* m,
                mjData* d, double t, Vec3* f_total, Vec3* t_total) {
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  f_total->setZero();
  t_total->setZero();
  for (size_t k = 0; k < loads.size(); ++k) {
    const double shape = loads[k].Shape(t);
    if (shape == 0.0) continue;
    const int site = ids.site[k], body = ids.body[k];
    Vec3 f = shape * loads[k].force, tq = shape * loads[k].torque;
    if (loads[k].frame == LoadEvent::Frame::kTool) {
      const Mat3 R = SiteRotation(d, site);
      f = R * f;
      tq = R * tq;
    }
    const Vec3 p_site = Eigen::Map<const Vec3>(d->site_xpos + 3 * site);
    const Vec3 p_com = Eigen::Map<const Vec3>(d->xipos + 3 * body);
    Eigen::Map<Vec3>(d->xfrc_applied + 6 * body) += f;
    Eigen::Map<Vec3>(d->xfrc_applied + 6 * body + 3) += tq + (p_site - p_com).cross(f);
    *f_total += f;
    *t_total += tq;
  }
}

// Joint torques the active loads exert (the seed's ikine-FT: J^T (F_L; T_L) at each load site).
Vec6 IkineFt(const std::vector<LoadEvent>& loads, const LoadSites& ids, const ArmModel& arm,
             const mjModel* m, mjData* d, double t, std::vector<mjtNum>* jac) {
  Vec6 tau = Vec6::Zero();
  jac->resize(6 * static_cast<size_t>(m->nv));
  for (size_t k = 0; k < loads.size(); ++k) {
    const double shape = loads[k].Shape(t);
    if (shape == 0.0) continue;
    Vec3 f = shape * loads[k].force, tq = shape * loads[k].torque;
    if (loads[k].frame == LoadEvent::Frame::kTool) {
      const Mat3 R = SiteRotation(d, ids.site[k]);
      f = R * f;
      tq = R * tq;
    }
    mjtNum* jp = jac->data();
    mjtNum* jr = jp + 3 * m->nv;
    mj_jacSite(m, d, jp, jr, ids.site[k]);
    for (int i = 0; i < kArmDof; ++i) {
      const int c = arm.dof_adr(i);
      tau[i] += jp[c] * f[0] + jp[m->nv + c] * f[1] + jp[2 * m->nv + c] * f[2] +
                jr[c] * tq[0] + jr[m->nv + c] * tq[1] + jr[2 * m->nv + c] * tq[2];
    }
  }
  return tau;
}

// First MuJoCo warning raised since `before`, as a diagnostic; "" if none.
std::string NewWarning(const mjData* d, const int* before) {
  static const char* kNames[mjNWARNING] = {"inertia", "contact buffer full",
                                           "constraint buffer full", "visual geom buffer full",
                                           "bad qpos", "bad qvel", "bad qacc", "bad ctrl"};
  for (int w = 0; w < mjNWARNING; ++w) {
    if (w == mjWARN_VGEOMFULL) continue;  // rendering only
    if (d->warning[w].number > before[w]) {
      const std::string text = LastMujocoWarning();
      return std::string("MuJoCo warning '") + kNames[w] + "'" + (text.empty() ? "" : ": " + text);
    }
  }
  return "";
}

// Peak resident memory of this process so far (VmHWM), MB; null where /proc is missing.
nlohmann::json PeakRssMb() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return nullptr;
  char line[256];
  nlohmann::json out = nullptr;
  while (std::fgets(line, sizeof(line), f)) {
    long kb = 0;
    if (std::sscanf(line, "VmHWM: %ld kB", &kb) == 1) out = kb / 1024.0;
  }
  std::fclose(f);
  return out;
}

nlohmann::json OrNull(double x, bool applies) { return applies ? nlohmann::json(x) : nullptr; }
nlohmann::json OrNull(const std::optional<double>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}

// The three force-torque feedback paths of one sample, all in B about the TCP: the FT sensor
// (through its realism model), eq. 12 from the joint torques, and MuJoCo's constraint forces.
struct FtFeedback {
  Mat6 J = Mat6::Zero();      // TCP Jacobian in B, rows (linear; angular)
  Vec6 twist = Vec6::Zero();  // TCP (v; w) in B
  Wrench sensor, computed, truth;
  Wrench raw;  // the sensor's raw reading in S (before its realism model)
};

void ComputeFeedback(const ArmModel& arm, const mjModel* m, mjData* d, const ArmState& state,
                     const Vec6& tau_act, double dt, bool weld_fixture, FtSensorModel* sensor_model,
                     std::vector<mjtNum>* scratch, FtFeedback* fb) {
  const Mat3 R_WB = BodyRotation(d, arm.base_body());
  scratch->resize(7 * static_cast<size_t>(m->nv));
  mjtNum* jp = scratch->data();
  mjtNum* jr = jp + 3 * m->nv;
  mjtNum* Mqacc = jr + 3 * m->nv;
  mj_jacSite(m, d, jp, jr, arm.tcp_site());
  for (int i = 0; i < kArmDof; ++i) {
    const int c = arm.dof_adr(i);
    fb->J.block<3, 1>(0, i) = R_WB.transpose() * Vec3(jp[c], jp[m->nv + c], jp[2 * m->nv + c]);
    fb->J.block<3, 1>(3, i) = R_WB.transpose() * Vec3(jr[c], jr[m->nv + c], jr[2 * m->nv + c]);
  }
  fb->twist = fb->J * state.qd;
  const Mat3 R_WS = SiteRotation(d, arm.ft_site());
  const Vec3 p_WS(d->site_xpos + 3 * arm.ft_site()), p_WT(d->site_xpos + 3 * arm.tcp_site());
  const Vec3 c_W(d->subtree_com + 3 * arm.ft_body()), g_W(m->opt.gravity);
  const double mass = arm.tool_mass();
  // Ground truth from the equations of motion: the generalized constraint force that produced
  // the last step's acceleration, M qacc - qfrc_smooth (contacts, fixture), is J^T W_env; the
  // tool's wrench on the environment is -J^-T of it. (d->qfrc_constraint and the site sensors are
  // inconsistent with qacc when a weld closes the loop: MuJoCo issue #2533.)
  mj_mulM(m, d, Mqacc, d->qacc);
  Vec6 Q_c;
  for (int i = 0; i < kArmDof; ++i) Q_c[i] = -(Mqacc[arm.dof_adr(i)] - d->qfrc_smooth[arm.dof_adr(i)]);
  const WrenchMap eq12(fb->J);
  const Wrench truth_B = eq12.Exact(Q_c);
  fb->truth = truth_B;
  // Sensor path: MuJoCo's site sensors, or with a weld fixture the reading the physics implies.
  Wrench raw{state.f_S, state.tau_S};
  if (weld_fixture) {
    const Wrench truth_W{R_WB * truth_B.f, R_WB * truth_B.t};
    SensorFromToolWrench(truth_W, R_WS, p_WS, p_WT, c_W, mass, g_W, &raw.f, &raw.t);
  }
  fb->raw = raw;
  const Wrench meas = sensor_model->Measure(raw, d->time, dt);
  const Wrench sensor_W = ToolWrenchFromSensor(meas.f, meas.t, R_WS, p_WS, p_WT, c_W, mass, g_W);
  fb->sensor = {R_WB.transpose() * sensor_W.f, R_WB.transpose() * sensor_W.t};
  // Computed path (eq. 12): the joint torques the drives deliver, less the model's gravity and
  // Coriolis torques and plus its passive (damping) torques, balance J^T W.
  Vec6 Q_r;
  for (int i = 0; i < kArmDof; ++i) {
    Q_r[i] = tau_act[i] + d->qfrc_passive[arm.dof_adr(i)] - state.bias[i];
  }
  fb->computed = eq12.Damped(Q_r);
}

Vec3 RotationError(const Mat3& R_ref, const Mat3& R) { return MatrixToRotationVector(R_ref * R.transpose()); }

// The phase controllers: joint PD (joint_pd), program following (move), still hold (hold), and
// force-torque control through J^T (force_torque).
class PhaseControl {
 public:
  PhaseControl(const Scenario& s, const ArmModel& arm) : s_(s), arm_(arm) {}

  // Called at the first sample of phase `k`.
  void Start(int k, const ArmState& state, double t) {
    const bool after_force = phase_ && std::holds_alternative<ForceTorquePhase>(phase_->spec);
    phase_ = &s_.phases[k];
    t_start_ = t;
    if (const auto* pd = std::get_if<JointPdPhase>(&phase_->spec)) {
      q_ref_ = pd->target_q.value_or(state.q);
      return;
    }
    if (const auto* ft = std::get_if<ForceTorquePhase>(&phase_->spec)) {
      ft_regulator_ = ForceTorqueRegulator(ft->gains);
      ft_regulator_.Reset(ft->force.initial * (ft->force.tool_frame ? Vec3(state.R_BT * ft->force.direction) : ft->force.direction),
                          ft->torque.initial * (ft->torque.tool_frame ? Vec3(state.R_BT * ft->torque.direction) : ft->torque.direction));
      R_hold_ = state.R_BT;
      q_ref_ = state.q;
      dir_F_ = ft->force.tool_frame ? Vec3(state.R_BT * ft->force.direction) : ft->force.direction;
      dir_T_ = ft->torque.tool_frame ? Vec3(state.R_BT * ft->torque.direction) : ft->torque.direction;
      touched_ = !ft->approach;
      t_contact_ = touched_ ? t : NAN;
      F0_ = ft->force.initial;
      have_regulator_ = false;  // a later position phase restarts its regulator
      return;
    }
    // A hold after force control holds where the contact left the arm (not the older target).
    hold_q_ = std::holds_alternative<HoldPhase>(phase_->spec) && !after_force
                  ? std::get<HoldPhase>(phase_->spec).q_hold
                  : state.q;
    const PositionGains& g = std::holds_alternative<MovePhase>(phase_->spec)
                                 ? std::get<MovePhase>(phase_->spec).gains
                                 : std::get<HoldPhase>(phase_->spec).gains;
    // Consecutive position phases with the same gains keep their regulator (bumpless).
    if (!have_regulator_ || g.bandwidth != gains_.bandwidth ||
        g.derivative_filter != gains_.derivative_filter ||
        g.inertia_compensation != gains_.inertia_compensation) {
      regulator_ = JointPositionRegulator(g, s_.controller_period);
      gains_ = g;
      have_regulator_ = true;
    }
  }

  bool is_force_phase() const { return std::holds_alternative<ForceTorquePhase>(phase_->spec); }
  bool touched() const { return touched_; }
  double t_contact() const { return t_contact_; }  // NaN before contact
  const Vec3& F_p() const { return F_p_; }
  const Vec3& T_p() const { return T_p_; }
  const Vec3& force_direction() const { return dir_F_; }   // unit, base frame
  const Vec3& torque_direction() const { return dir_T_; }

  // Force-torque phase: eqs. 11-15 as named steps. `fb` holds the sample's feedback paths.
  Vec6 UpdateForceTorque(const ArmState& state, const FtFeedback& fb, double t) {
    const auto& ft = std::get<ForceTorquePhase>(phase_->spec);
    const Wrench& W_r = ft.computed_feedback ? fb.computed : fb.sensor;
    // Touch detection (approach from free space): contact once |F_r| reaches the threshold; the
    // force setpoint then ramps from the measured force, so the transient cannot overshoot.
    if (!touched_ && W_r.f.norm() >= ft.touch_threshold) {
      touched_ = true;
      t_contact_ = t;
      F0_ = std::max(0.0, W_r.f.dot(dir_F_));
      ft_regulator_.Reset(F0_ * dir_F_, ft.torque.initial * dir_T_);
    }
    const Vec3 omega = fb.twist.tail<3>(), v = fb.twist.head<3>();
    Vec3 U_F, U_T;
    if (!touched_) {
      // Approach: Cartesian velocity control along the force direction.
      F_p_.setZero();
      T_p_.setZero();
      U_F = ft.translational_damping * (ft.approach_speed * dir_F_ - v);
      U_T = -ft.rotational_damping * omega + ft.orientation_stiffness * RotationError(R_hold_, state.R_BT);
    } else {
      // (11) setpoints, (13)-(14) errors and 3-D regulators.
      auto ramp = [&](double m0, double m1, double T) {
        if (T <= 0 || t - t_contact_ >= T) return m1;
        const double u = std::max(0.0, (t - t_contact_) / T);
        return m0 + (m1 - m0) * u * u * u * (10 + u * (-15 + 6 * u));
      };
      F_p_ = ramp(F0_, ft.force.magnitude, ft.force.ramp_time) * dir_F_;
      T_p_ = ramp(ft.torque.initial, ft.torque.magnitude, ft.torque.ramp_time) * dir_T_;
      const bool regulate = !ft.approach || t - t_contact_ >= ft.regulate_after_touch - 1e-12;
      ft_regulator_.Update(F_p_, T_p_, W_r.f, W_r.t, &U_F, &U_T, regulate);
      // Cartesian damping (zero at rest, so it does not bias the regulated wrench) and the
      // orientation hold for rotations the environment leaves free.
      U_F -= ft.translational_damping * v;
      U_T += -ft.rotational_damping * omega + ft.orientation_stiffness * RotationError(R_hold_, state.R_BT);
    }
    // (15) Q_p = J^T (U_F; U_T), plus gravity/Coriolis compensation.
    Vec6 U;
    U << U_F, U_T;
    const Vec6 tau = fb.J.transpose() * U + state.bias;
    return tau.cwiseMax(-arm_.torque_limit()).cwiseMin(arm_.torque_limit());
  }

  // tau* at time t; q_ref/p_ref get the reference for the log.
  Vec6 Update(const ArmState& state, double t, Vec6* q_ref, Vec3* p_ref) {
    if (const auto* pd = std::get_if<JointPdPhase>(&phase_->spec)) {
      *q_ref = q_ref_;
      p_ref->setConstant(kNaN);
      return JointPdTorque(pd->gains, q_ref_, state.q, state.qd, state.bias, arm_.torque_limit());
    }
    Vec6 q_p, qd_p = Vec6::Zero(), qdd_p = Vec6::Zero();
    if (const auto* mv = std::get_if<MovePhase>(&phase_->spec)) {
      const JointProgram& prog = *mv->program;
      const size_t k = prog.Index(t - t_start_);
      q_p = prog.q[k];
      qd_p = prog.qd[k];
      qdd_p = prog.qdd[k];
      *p_ref = prog.p_BT[k];
    } else {
      q_p = hold_q_;
      p_ref->setConstant(kNaN);
    }
    *q_ref = q_p;
    return regulator_.Update(q_p, qd_p, qdd_p, state.q, state.M, state.bias, arm_.torque_limit());
  }

 private:
  const Scenario& s_;
  const ArmModel& arm_;
  const Phase* phase_ = nullptr;
  double t_start_ = 0.0;
  Vec6 q_ref_ = Vec6::Zero(), hold_q_ = Vec6::Zero();
  JointPositionRegulator regulator_;
  PositionGains gains_;
  bool have_regulator_ = false;
  // Force-torque phase state.
  ForceTorqueRegulator ft_regulator_;
  Mat3 R_hold_ = Mat3::Identity();
  Vec3 dir_F_ = Vec3::UnitX(), dir_T_ = Vec3::UnitX(), F_p_ = Vec3::Zero(), T_p_ = Vec3::Zero();
  bool touched_ = false;
  double t_contact_ = NAN, F0_ = 0.0;
};

// The load a force-torque phase is judged against: the first one starting in [t0, t_end] (NaN:
// none), its moduli, and the end of its window (its release or the next load; exclusive).
struct PhaseLoad {
  double t_L = NAN, F_L = 0, T_L = 0, t_L_end = NAN;
};

PhaseLoad FindPhaseLoad(const std::vector<LoadEvent>& loads, double t0, double t_end) {
  PhaseLoad pl;
  pl.t_L_end = t_end;
  for (const LoadEvent& l : loads) {
    if (l.start >= t0 && l.start <= t_end && (std::isnan(pl.t_L) || l.start < pl.t_L)) {
      pl.t_L = l.start;
      pl.F_L = l.force.norm();
      pl.T_L = l.torque.norm();
      pl.t_L_end = std::min(t_end, l.start + l.duration);
    }
  }
  for (const LoadEvent& l : loads) {
    if (!std::isnan(pl.t_L) && l.start > pl.t_L) pl.t_L_end = std::min(pl.t_L_end, l.start);
  }
  return pl;
}

// One force-torque phase from its contact time t0, analysed online per METRICS.md.
struct ForcePhaseLog {
  const Phase* phase = nullptr;
  double t0 = NAN, t_end = NAN;       // contact time; the phase's scheduled end
  Vec3 F1 = Vec3::Zero(), T1 = Vec3::Zero();  // y1: final setpoints
  PhaseLoad load;
  VectorStepAccumulator F, T;
  long samples = 0;
  double sensor_err_f = 0, sensor_err_t = 0, computed_err_f = 0, computed_err_t = 0;
};

// Scheduled end of phase k: the next phase's start, or the run's end.
double PhaseEnd(const Scenario& s, int k) {
  return k + 1 < static_cast<int>(s.phases.size()) ? s.phases[k + 1].start : s.duration;
}

// One move phase's positioning step: from the phase start until the next move starts, a load
// starts, or the run ends.
struct MoveWindow {
  const Phase* phase = nullptr;
  const JointProgram* program = nullptr;
  double t0 = 0.0, t_end = 0.0;
};

// The final commanded TCP pose and joint target, if the run has one (last move, or last pose
// target of a joint PD phase), and the move windows.
struct FinalTarget {
  bool has_pose = false;
  Vec3 p = Vec3::Zero();
  Mat3 R = Mat3::Identity();
  std::vector<MoveWindow> moves;
  std::vector<Vec3> planned_path;  // all moves' planned TCP positions, in order
};

FinalTarget FindFinalTarget(const Scenario& s) {
  FinalTarget f;
  for (const Phase& ph : s.phases) {
    if (const auto* mv = std::get_if<MovePhase>(&ph.spec)) {
      f.has_pose = true;
      f.p = mv->program->p_BT.back();
      f.R = mv->program->R_end;
      if (!f.moves.empty()) f.moves.back().t_end = std::min(f.moves.back().t_end, ph.start);
      double t_end = s.duration;
      for (const LoadEvent& l : s.loads) {
        if (l.start >= ph.start) t_end = std::min(t_end, l.start);
      }
      f.moves.push_back({&ph, mv->program.get(), ph.start, t_end});
      f.planned_path.insert(f.planned_path.end(), mv->program->p_BT.begin(),
                            mv->program->p_BT.end());
    } else if (const auto* pd = std::get_if<JointPdPhase>(&ph.spec); pd && pd->target_pose) {
      f.has_pose = true;
      f.p = pd->target_pose->position;
      f.R = pd->target_pose->R;
    }
  }
  return f;
}

}  // namespace

int RunResult::ExitCode() const {
  switch (status) {
    case Status::kOk: return 0;
    case Status::kExpectFailed: return 1;
    case Status::kDiverged: return 3;
    case Status::kInterrupted: return 128 + (InterruptSignal() ? InterruptSignal() : 2);
  }
  return 3;
}

std::vector<CheckResult> CheckBounds(const std::vector<Bound>& bounds,
                                     const nlohmann::json& metrics) {
  std::vector<CheckResult> out;
  for (const Bound& b : bounds) {
    CheckResult c;
    c.bound = b;
    const auto it = metrics.find(b.metric);
    if (it != metrics.end() && it->is_number()) c.value = it->get<double>();
    c.pass = c.value && std::isfinite(*c.value) && (!b.min || *c.value >= *b.min) &&
             (!b.max || *c.value <= *b.max);
    out.push_back(c);
  }
  return out;
}

RunResult RunScenario(const Scenario& s, const ArmModel& arm, const RunOptions& options) {
  InstallMujocoHandlers();
  const auto wall_start = std::chrono::steady_clock::now();
  // The model is shared and immutable; the scenario's timestep lives in a private copy of opt.
  MjModelPtr local_model(mj_copyModel(nullptr, arm.model()));
  local_model->opt.timestep = s.timestep;
  if (s.contact_time_constant) {
    for (int g = 0; g < local_model->ngeom; ++g) local_model->geom_solref[2 * g] = *s.contact_time_constant;
    for (int e = 0; e < local_model->neq; ++e) local_model->eq_solref[2 * e] = *s.contact_time_constant;
  }
  const mjModel* m = local_model.get();
  MjDataPtr data_owner(mj_makeData(m));
  mjData* d = data_owner.get();

  RunResult result;
  result.out_dir = options.write_outputs ? (options.out_dir.empty() ? s.out_dir : options.out_dir)
                                         : "";
  const std::vector<Column> columns = LogColumns();
  std::unique_ptr<TimeseriesWriter> log;
  if (options.write_outputs) {
    MakeDirectories(result.out_dir);
    for (const char* f : {"metrics.json", "timeseries.csv", "scenario.yaml"}) {
      fs::remove(fs::path(result.out_dir) / f);  // never leave an older run's results beside ours
    }
    log = std::make_unique<TimeseriesWriter>((fs::path(result.out_dir) / "timeseries.csv").string(),
                                             columns);
  }
  std::vector<double> row(columns.size(), 0.0);

  LoadSites load_ids;
  for (const LoadEvent& l : s.loads) {
    const int site = mj_name2id(m, mjOBJ_SITE, l.site.c_str());
    load_ids.site.push_back(site);
    load_ids.body.push_back(m->site_bodyid[site]);
  }
  std::vector<mjtNum> jac_scratch;
  std::vector<LoadEvent> loads = s.loads;  // touch-relative starts are resolved at first touch
  for (LoadEvent& l : loads) {
    if (l.after_touch) l.start = INFINITY;
  }
  bool first_touch_done = false;
  FtSensorModel sensor_model(s.sensor);
  FtFeedback fb;
  std::vector<ForcePhaseLog> force_logs;

  // Torque drives (or an ideal torque source).
  std::array<TorqueDrive, kArmDof> drives;
  for (int i = 0; i < kArmDof; ++i) {
    const MotorParams& mp = s.drives.motors[i];
    drives[i] = TorqueDrive(mp, CurrentLoopGains::ForBandwidth(mp, s.drives.current_bandwidth,
                                                               s.drives.current_loop_period));
  }

  // Initial state.
  mj_resetData(m, d);
  for (int i = 0; i < kArmDof; ++i) {
    d->qpos[arm.qpos_adr(i)] = s.q0[i];
    d->qvel[arm.dof_adr(i)] = s.qd0[i];
  }
  if (!s.fixture.empty()) {
    // Engage the fixture at the initial pose: the weld's relpose is body2's pose in body1 now.
    const int eq = mj_name2id(m, mjOBJ_EQUALITY, s.fixture.c_str());
    mj_kinematics(m, d);
    const int b1 = m->eq_obj1id[eq], b2 = m->eq_obj2id[eq];
    mjtNum dp[3], q1_inv[4];
    mju_sub3(dp, d->xpos + 3 * b2, d->xpos + 3 * b1);
    mju_rotVecMatT(local_model->eq_data + mjNEQDATA * eq + 3, dp, d->xmat + 9 * b1);
    mju_negQuat(q1_inv, d->xquat + 4 * b1);
    mju_mulQuat(local_model->eq_data + mjNEQDATA * eq + 6, q1_inv, d->xquat + 4 * b2);
    local_model->eq_active[eq] = 1;
  }
  // The robot holds its initial pose when the run starts: motors deliver the gravity torques.
  mj_forward(m, d);
  Vec6 tau_act = Vec6::Zero();
  for (int i = 0; i < kArmDof; ++i) {
    tau_act[i] = std::clamp(d->qfrc_bias[arm.dof_adr(i)], -arm.torque_limit()[i], arm.torque_limit()[i]);
    d->ctrl[arm.actuator(i)] = tau_act[i] / arm.gear(i);
    drives[i].Preset(tau_act[i]);
  }
  mj_forward(m, d);
  PhysicsRecord* rec = options.record;
  if (rec) {
    rec->model.reset(mj_copyModel(nullptr, m));
    rec->initial.reset(mj_makeData(m));
    mj_copyData(rec->initial.get(), m, d);
  }

  const FinalTarget target = FindFinalTarget(s);
  RunStats st;
  st.t_tail = 0.9 * s.duration;
  UpdateLoadWindow(loads, s, &st);
  st.moves.resize(target.moves.size());
  const Vec3 gravity_W = Eigen::Map<const Vec3>(m->opt.gravity);

  const long n_steps = std::lround(s.duration / s.timestep);
  const size_t n_inputs = static_cast<size_t>(m->nu + 6 * m->nbody);
  if (rec) rec->inputs.assign(n_inputs * static_cast<size_t>(n_steps), 0.0);  // touched before timing
  int phase = -1;
  PhaseControl control(s, arm);
  Vec6 q_ref = s.q0, tau_cmd = tau_act;
  Vec3 p_ref = Vec3::Constant(kNaN);
  ArmState state;
  Vec3 load_f = Vec3::Zero(), load_t = Vec3::Zero();
  int warnings_before[mjNWARNING];
  for (int w = 0; w < mjNWARNING; ++w) warnings_before[w] = d->warning[w].number;
  long sample = 0;

  // Ends the run early: a divergence or fault (the diagnostic names the quantity) or an interrupt.
  auto stop = [&](RunResult::Status status, const std::string& what, double t_stop) {
    char at[48];
    std::snprintf(at, sizeof(at), " at t = %.6f s", t_stop);
    result.status = status;
    result.diagnostic = what + at;
    result.sim_time_s = t_stop;  // (MuJoCo resets d->time on bad qacc)
  };
  const auto loop_start = std::chrono::steady_clock::now();
  for (long step = 0; step < n_steps; ++step) {
    mj_step1(m, d);  // positions, velocities, inertia, bias forces at the current time
    const double t = d->time;

    if (step % s.substeps == 0) {
      // --- Sense.
      SenseArm(arm, d, &state);
      if (!state.q.allFinite() || !state.qd.allFinite()) {
        stop(RunResult::Status::kDiverged, "non-finite joint state", t);
        break;
      }

      // --- Faults a real arm would stop on: joint overspeed (below).
      if (s.max_joint_speed > 0) {
        Eigen::Index j = 0;
        const double qd_max = state.qd.cwiseAbs().maxCoeff(&j);
        if (qd_max > s.max_joint_speed) {
          char buf[200];
          std::snprintf(buf, sizeof(buf),
                        "joint '%s' overspeed: |qd| = %.3g rad/s > physics.max_joint_speed %.3g",
                        arm.joint_names()[j].c_str(), qd_max, s.max_joint_speed);
          stop(RunResult::Status::kDiverged, buf, t);
          break;
        }
      }

      // --- Phase switch: a phase starts from where the arm is.
      while (phase + 1 < static_cast<int>(s.phases.size()) &&
             t >= s.phases[phase + 1].start - 1e-12) {
        ++phase;
        control.Start(phase, state, t);
        if (control.is_force_phase()) {
          force_logs.emplace_back();
          force_logs.back().phase = &s.phases[phase];
        }
      }

      // --- Force-torque feedback paths (sensor, eq. 12, ground truth).
      ComputeFeedback(arm, m, d, state, tau_act, s.controller_period, !s.fixture.empty(),
                      &sensor_model, &jac_scratch, &fb);

      // FT sensor overload: the raw load on the sensor beyond its rated range, per axis.
      if (arm.has_ft_sensor()) {
        const double f = fb.raw.f.cwiseAbs().maxCoeff(), tq = fb.raw.t.cwiseAbs().maxCoeff();
        const bool over_f = s.sensor.force_range > 0 && f > s.sensor.force_range;
        const bool over_t = s.sensor.torque_range > 0 && tq > s.sensor.torque_range;
        if (over_f || over_t) {
          char buf[200];
          std::snprintf(buf, sizeof(buf), "FT sensor overload: |%s| = %.4g %s > sensor.%s %.4g",
                        over_f ? "F" : "T", over_f ? f : tq, over_f ? "N" : "N*m",
                        over_f ? "force_range" : "torque_range",
                        over_f ? s.sensor.force_range : s.sensor.torque_range);
          stop(RunResult::Status::kDiverged, buf, t);
          break;
        }
      }

      // --- Compute errors and regulate (zero-order hold until the next sample).
      const bool was_touched = control.is_force_phase() && control.touched();
      if (control.is_force_phase()) {
        tau_cmd = control.UpdateForceTorque(state, fb, t);
        q_ref = state.q;
        p_ref.setConstant(kNaN);
      } else {
        tau_cmd = control.Update(state, t, &q_ref, &p_ref);
      }
      if (control.is_force_phase() && control.touched()) {
        ForcePhaseLog& fl = force_logs.back();
        const auto& ft = std::get<ForceTorquePhase>(fl.phase->spec);
        if (!was_touched || std::isnan(fl.t0)) {
          fl.t0 = t;
          fl.t_end = PhaseEnd(s, phase);
          const bool from_free_space = ft.approach;
          // y0: 0 at first touch (free space -> contact), else the initial setpoint.
          const Vec3 F0 = from_free_space ? Vec3::Zero() : Vec3(ft.force.initial * control.force_direction());
          const Vec3 T0 = from_free_space ? Vec3::Zero() : Vec3(ft.torque.initial * control.torque_direction());
          fl.F1 = ft.force.magnitude * control.force_direction();
          fl.T1 = ft.torque.magnitude * control.torque_direction();
          if (!first_touch_done) {
            first_touch_done = true;
            for (size_t k = 0; k < loads.size(); ++k) {
              if (s.loads[k].after_touch) loads[k].start = t + s.loads[k].start;
            }
            UpdateLoadWindow(loads, s, &st);
          }
          // Settling and steady state up to the load; its response until the next event.
          fl.load = FindPhaseLoad(loads, fl.t0, fl.t_end);
          const PhaseLoad& pl = fl.load;
          const double t_settle_end = std::isnan(pl.t_L) ? fl.t_end : pl.t_L;
          // Recovery bands: 2% of the load's force (torque), or - for a load without one - of the
          // setpoint (at least 1 N, 0.1 N*m), so both recoveries are defined for any load.
          const double F_band_base = pl.F_L > 0 ? pl.F_L : std::max(fl.F1.norm(), 1.0);
          const double T_band_base = pl.T_L > 0 ? pl.T_L : std::max(fl.T1.norm(), 0.1);
          fl.F = VectorStepAccumulator(F0, fl.F1, fl.t0, t_settle_end, fl.t_end, pl.t_L, F_band_base,
                                       pl.t_L_end);
          fl.T = VectorStepAccumulator(T0, fl.T1, fl.t0, t_settle_end, fl.t_end, pl.t_L, T_band_base,
                                       pl.t_L_end);
        }
        fl.F.Add(t, ft.computed_feedback ? fb.computed.f : fb.sensor.f);
        fl.T.Add(t, ft.computed_feedback ? fb.computed.t : fb.sensor.t);
        ++fl.samples;
        fl.sensor_err_f += (fb.sensor.f - fb.truth.f).squaredNorm();
        fl.sensor_err_t += (fb.sensor.t - fb.truth.t).squaredNorm();
        fl.computed_err_f += (fb.computed.f - fb.truth.f).squaredNorm();
        fl.computed_err_t += (fb.computed.t - fb.truth.t).squaredNorm();
      }
      const Vec6 q_err = q_ref - state.q;

      // --- Metrics (online).
      st.joint_err_max = std::max(st.joint_err_max, q_err.cwiseAbs().maxCoeff());
      st.joint_err_sq += q_err.cwiseAbs2();
      st.joint_err_final = q_err;
      if (sample == 0) st.p0 = state.p_BT;
      st.drift_final = (state.p_BT - st.p0).norm();
      st.drift_max = std::max(st.drift_max, st.drift_final);
      st.torque_max = std::max(st.torque_max, tau_cmd.cwiseAbs().maxCoeff());
      if (t >= st.t_load && t < st.t_next) {
        if (!st.have_load_p) st.p_load = state.p_BT, st.have_load_p = true;
        st.disturbance_peak = std::max(st.disturbance_peak, (state.p_BT - st.p_load).norm());
      }
      if (t >= st.t_tail) {
        const Mat3 R_WS = SiteRotation(d, arm.ft_site());
        const Vec3 expected_S = R_WS.transpose() * (-arm.tool_mass() * gravity_W);
        st.sensor_force_sum += state.f_S.norm();
        st.weight_err_sum += (state.f_S - expected_S).norm();
        ++st.tail_samples;
      }
      bool in_move = false;
      for (size_t k = 0; k < target.moves.size(); ++k) {
        const MoveWindow& w = target.moves[k];
        if (t < w.t0 - 1e-12 || t > w.t_end + 1e-12) continue;
        in_move = true;
        PositioningAccumulator& acc = st.moves[k];
        if (acc.empty()) {  // the step starts from where the arm is at the window's first sample
          const Vec6 q1 = w.program->q.back();
          Vec6 q_extreme = q1;  // furthest planned value in each joint's step direction
          for (const Vec6& qp : w.program->q) {
            for (int j = 0; j < kArmDof; ++j) {
              const double dir = q1[j] >= state.q[j] ? 1.0 : -1.0;
              if ((qp[j] - q_extreme[j]) * dir > 0) q_extreme[j] = qp[j];
            }
          }
          acc = PositioningAccumulator(state.p_BT, w.program->p_BT.back(), state.q, q1, q_extreme,
                                       w.t0, w.t_end);
        }
        acc.Add(t, state.p_BT, state.q);
      }
      if (in_move) {
        // Nearest segment near the last one; the window widens while the nearest point sits on its
        // edge, so this is the path's local minimum around the tool, for a fraction of the cost of
        // a wide fixed window.
        const std::vector<Vec3>& path = target.planned_path;
        size_t lo = st.contour_index > 8 ? st.contour_index - 8 : 0, hi = st.contour_index + 24;
        double dist = DistanceToPolyline(path, state.p_BT, lo, hi, &st.contour_index);
        while ((st.contour_index == lo && lo > 0) || (st.contour_index + 1 >= hi && hi + 1 < path.size())) {
          lo = lo > 32 ? lo - 32 : 0;
          hi += 32;
          dist = DistanceToPolyline(path, state.p_BT, lo, hi, &st.contour_index);
        }
        st.contour_max = std::max(st.contour_max, dist);
      }
      Vec6 tau_ikine = Vec6::Constant(kNaN), tau_load = Vec6::Constant(kNaN);
      if (!loads.empty()) {
        tau_ikine = IkineFt(loads, load_ids, arm, m, d, t, &jac_scratch);
        tau_load = state.bias - tau_act;  // static estimate: qacc ~ 0 while the tool is held
        for (const LoadEvent& l : loads) {
          // Compare once the load has settled (100 ms after it starts, while it lasts).
          if (t >= l.start + 0.1 && t < l.start + l.duration && l.Shape(t) == 1.0) {
            st.ikine_err_sq += (tau_ikine - tau_load).cwiseAbs2();
            ++st.ikine_samples;
            break;
          }
        }
      }
      ++st.samples;

      // --- Log.
      if (log && sample % s.log_decimation == 0) {
        const Vec3 rpy = MatrixToRpy(state.R_BT);
        Vec6 current, voltage;
        for (int i = 0; i < kArmDof; ++i) {
          current[i] = s.drives.dc_motor ? drives[i].current() : kNaN;
          voltage[i] = s.drives.dc_motor ? drives[i].voltage() : kNaN;
        }
        double* r = row.data();
        *r++ = t;
        *r++ = phase;
        for (const Vec6* v : std::initializer_list<const Vec6*>{&state.q, &state.qd, &tau_cmd, &q_ref, &q_err}) {
          for (int i = 0; i < kArmDof; ++i) *r++ = (*v)[i];
        }
        for (const Vec3* v : std::initializer_list<const Vec3*>{&state.p_BT, &rpy, &state.f_B, &state.tau_B, &load_f, &load_t}) {
          for (int i = 0; i < 3; ++i) *r++ = (*v)[i];
        }
        for (const Vec6* v : std::initializer_list<const Vec6*>{&tau_act, &current, &voltage, &tau_ikine, &tau_load}) {
          for (int i = 0; i < kArmDof; ++i) *r++ = (*v)[i];
        }
        for (int i = 0; i < 3; ++i) *r++ = p_ref[i];
        const bool ft_phase = control.is_force_phase();
        const Wrench& W_r = ft_phase && std::get<ForceTorquePhase>(s.phases[phase].spec).computed_feedback
                                ? fb.computed : fb.sensor;
        const Vec3 F_p = ft_phase ? control.F_p() : Vec3::Constant(kNaN);
        const Vec3 T_p = ft_phase ? control.T_p() : Vec3::Constant(kNaN);
        const Vec3 dF = F_p - W_r.f, dT = T_p - W_r.t;
        for (const Vec3* v : std::initializer_list<const Vec3*>{&F_p, &T_p, &W_r.f, &W_r.t, &fb.sensor.f, &fb.sensor.t, &fb.computed.f, &fb.computed.t, &fb.truth.f, &fb.truth.t, &dF, &dT}) {
          for (int i = 0; i < 3; ++i) *r++ = (*v)[i];
        }
        *r++ = W_r.f.norm();
        *r++ = W_r.t.norm();
        *r++ = dF.norm();
        *r++ = dT.norm();
        *r++ = ft_phase && control.touched() ? 1.0 : 0.0;
        log->WriteRow(row.data());
      }
      ++sample;
    }

    // --- Drive: torque drives between the regulator and the motors; external loads on the tool.
    for (int i = 0; i < kArmDof; ++i) {
      if (s.drives.dc_motor) {
        drives[i].Step(tau_cmd[i], d->qvel[arm.dof_adr(i)], s.timestep);
        tau_act[i] = drives[i].torque();
        st.current_peak[i] = std::max(st.current_peak[i], std::abs(drives[i].current()));
        st.voltage_peak[i] = std::max(st.voltage_peak[i], std::abs(drives[i].voltage()));
      } else {
        tau_act[i] = tau_cmd[i];
      }
      d->ctrl[arm.actuator(i)] = tau_act[i] / arm.gear(i);
    }
    ApplyLoads(loads, load_ids, m, d, t, &load_f, &load_t);
    if (rec) {
      mjtNum* in = rec->inputs.data() + n_inputs * static_cast<size_t>(step);
      mju_copy(in, d->ctrl, m->nu);
      mju_copy(in + m->nu, d->xfrc_applied, 6 * m->nbody);
    }
    mj_step2(m, d);

    const std::string warning = NewWarning(d, warnings_before);
    if (!warning.empty()) {
      stop(RunResult::Status::kDiverged, warning, t);
      break;
    }
    result.steps = step + 1;
    if (InterruptRequested()) {
      stop(RunResult::Status::kInterrupted, "interrupted (signal " + std::to_string(InterruptSignal()) + ")",
           d->time);
      break;
    }
  }
  result.loop_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();

  if (result.status == RunResult::Status::kDiverged ||
      result.status == RunResult::Status::kInterrupted) {
    // `log` is dropped uncommitted: no timeseries.csv appears.
    result.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return result;
  }
  result.sim_time_s = d->time;
  if (rec) {
    rec->final_qpos.assign(d->qpos, d->qpos + m->nq);
    rec->final_qvel.assign(d->qvel, d->qvel + m->nv);
  }

  // --- Metrics (deterministic: sim quantities only).
  nlohmann::json& mt = result.metrics;
  const double n = static_cast<double>(std::max<long>(st.samples, 1));
  mt["joint_error_max_rad"] = st.joint_err_max;
  mt["joint_error_rms_rad"] = (st.joint_err_sq / n).cwiseSqrt().maxCoeff();
  mt["joint_error_final_rad"] = st.joint_err_final.cwiseAbs().maxCoeff();
  mt["tcp_drift_max_m"] = st.drift_max;
  mt["tcp_drift_final_m"] = st.drift_final;
  mt["tcp_disturbance_peak_m"] = OrNull(st.disturbance_peak, st.have_load_p);
  mt["joint_torque_max_Nm"] = st.torque_max;
  const double tail_n = static_cast<double>(st.tail_samples);
  mt["sensor_force_final_N"] = OrNull(st.sensor_force_sum / tail_n, st.tail_samples > 0);
  mt["tool_weight_error_N"] = OrNull(st.weight_err_sum / tail_n, st.tail_samples > 0);
  // Final TCP pose against the final commanded pose.
  mt["position_error_final_m"] = OrNull((state.p_BT - target.p).norm(), target.has_pose);
  mt["orientation_error_final_rad"] = OrNull(RotationDistance(state.R_BT, target.R), target.has_pose);
  // Positioning (the seed's Fig. 3), per move phase; top-level values are the worst over moves.
  nlohmann::json moves = nlohmann::json::array();
  std::optional<double> overshoot, spread, joint_overshoot;
  std::array<std::optional<double>, 3> settling;
  auto worst = [](std::optional<double>* acc, const std::optional<double>& x) {
    if (x) *acc = std::max(acc->value_or(-INFINITY), *x);
  };
  for (size_t k = 0; k < target.moves.size(); ++k) {
    const MoveWindow& w = target.moves[k];
    if (st.moves[k].empty()) continue;
    const PositioningMetrics pm = st.moves[k].Result();
    worst(&overshoot, pm.position_overshoot_pct);
    worst(&spread, pm.settling_spread_xyz_pct);
    worst(&joint_overshoot, pm.joint_overshoot_pct);
    for (int c = 0; c < 3; ++c) worst(&settling[c], pm.settling_xyz_s[c]);
    moves.push_back({{"phase", w.phase->name},
                     {"move_duration_s", w.program->duration()},
                     {"position_overshoot_pct", OrNull(pm.position_overshoot_pct)},
                     {"settling_time_xyz_s",
                      {OrNull(pm.settling_xyz_s[0]), OrNull(pm.settling_xyz_s[1]),
                       OrNull(pm.settling_xyz_s[2])}},
                     {"settling_spread_xyz_pct", OrNull(pm.settling_spread_xyz_pct)},
                     {"joint_overshoot_pct", OrNull(pm.joint_overshoot_pct)},
                     {"never_settles", pm.never_settles}});
  }
  const bool has_moves = !target.moves.empty();
  mt["position_overshoot_pct"] = OrNull(overshoot);
  mt["settling_time_xyz_s"] = has_moves ? nlohmann::json({OrNull(settling[0]), OrNull(settling[1]),
                                                           OrNull(settling[2])})
                                        : nlohmann::json(nullptr);
  mt["settling_spread_xyz_pct"] = OrNull(spread);
  mt["joint_overshoot_pct"] = OrNull(joint_overshoot);
  mt["contour_error_max_m"] = OrNull(st.contour_max, has_moves);
  mt["moves"] = moves;
  if (s.drives.dc_motor) {
    mt["motor_current_peak_A"] = std::vector<double>(st.current_peak.data(), st.current_peak.data() + 6);
    mt["motor_voltage_peak_V"] = std::vector<double>(st.voltage_peak.data(), st.voltage_peak.data() + 6);
  } else {
    mt["motor_current_peak_A"] = nullptr;
    mt["motor_voltage_peak_V"] = nullptr;
  }
  mt["ikine_ft_error_Nm"] =
      OrNull((st.ikine_err_sq / std::max<long>(st.ikine_samples, 1)).cwiseSqrt().maxCoeff(),
             st.ikine_samples > 0);

  // Force-torque phases (the seed's Figs. 4-6); top-level values are the worst over phases.
  nlohmann::json ft_phases = nlohmann::json::array();
  struct Worst {
    std::optional<double> v;
    void Add(const std::optional<double>& x) {
      if (x) v = std::max(v.value_or(-INFINITY), *x);
    }
  };
  Worst f_os, f_sse, f_settle, f_rms, f_peak, f_rec, f_spread, t_os, t_sse, t_settle, t_rms, t_peak,
      t_rec, t_spread, ratio, fb_sf, fb_cf, fb_st, fb_ct;
  bool any_force_phase = false;
  for (const ForcePhaseLog& fl : force_logs) {
    if (fl.samples == 0) continue;
    any_force_phase = true;
    const double t_L = fl.load.t_L;
    const VectorStepMetrics fm = fl.F.Result();
    const VectorStepMetrics tm = fl.T.Result();
    const double n_fb = static_cast<double>(std::max<long>(fl.samples, 1));
    const double sf = std::sqrt(fl.sensor_err_f / n_fb), cf = std::sqrt(fl.computed_err_f / n_fb);
    const double stq = std::sqrt(fl.sensor_err_t / n_fb), ctq = std::sqrt(fl.computed_err_t / n_fb);
    std::optional<double> r;
    if (fm.settling_time_s && tm.settling_time_s && *tm.settling_time_s > 0) {
      r = *fm.settling_time_s / *tm.settling_time_s;
    }
    f_os.Add(fm.overshoot_pct), f_sse.Add(fm.steady_state_error_pct), f_settle.Add(fm.settling_time_s);
    f_rms.Add(fm.error_rms), f_peak.Add(fm.disturbance_peak), f_rec.Add(fm.recovery_time_s);
    f_spread.Add(fm.axis_spread_pct);
    t_os.Add(tm.overshoot_pct), t_sse.Add(tm.steady_state_error_pct), t_settle.Add(tm.settling_time_s);
    t_rms.Add(tm.error_rms), t_peak.Add(tm.disturbance_peak), t_rec.Add(tm.recovery_time_s);
    t_spread.Add(tm.axis_spread_pct);
    ratio.Add(r);
    fb_sf.Add(sf), fb_cf.Add(cf), fb_st.Add(stq), fb_ct.Add(ctq);
    ft_phases.push_back({{"phase", fl.phase->name},
                         {"t_contact_s", fl.t0},
                         {"t_load_s", OrNull(t_L, !std::isnan(t_L))},
                         {"force_never_settles", fm.never_settles},
                         {"torque_never_settles", tm.never_settles},
                         {"force_settling_time_s", OrNull(fm.settling_time_s)},
                         {"torque_settling_time_s", OrNull(tm.settling_time_s)}});
  }
  auto put = [&](const char* name, const Worst& w) { mt[name] = OrNull(w.v); };
  put("force_overshoot_pct", f_os);
  put("force_steady_state_error_pct", f_sse);
  put("force_settling_time_s", f_settle);
  put("force_error_rms_N", f_rms);
  put("force_disturbance_peak_N", f_peak);
  put("force_recovery_time_s", f_rec);
  put("force_axis_settling_spread_pct", f_spread);
  put("torque_overshoot_pct", t_os);
  put("torque_steady_state_error_pct", t_sse);
  put("torque_settling_time_s", t_settle);
  put("torque_error_rms_Nm", t_rms);
  put("torque_disturbance_peak_Nm", t_peak);
  put("torque_recovery_time_s", t_rec);
  put("torque_axis_settling_spread_pct", t_spread);
  put("force_torque_settling_ratio", ratio);
  put("feedback_error_sensor_N", fb_sf);
  put("feedback_error_computed_N", fb_cf);
  put("feedback_error_sensor_Nm", fb_st);
  put("feedback_error_computed_Nm", fb_ct);
  mt["force_phases"] = ft_phases;
  (void)any_force_phase;

  result.checks = CheckBounds(s.expect, mt);
  for (const CheckResult& c : result.checks) {
    if (!c.pass) result.status = RunResult::Status::kExpectFailed;
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  if (options.write_outputs) {
    nlohmann::json doc;
    doc["scenario"] = s.name;
    doc["file"] = s.file;
    doc["status"] = result.status == RunResult::Status::kOk ? "ok" : "expect_failed";
    doc["metrics"] = mt;
    nlohmann::json checks = nlohmann::json::array();
    for (const CheckResult& c : result.checks) {
      checks.push_back({{"metric", c.bound.metric},
                        {"value", OrNull(c.value)},
                        {"min", OrNull(c.bound.min)},
                        {"max", OrNull(c.bound.max)},
                        {"pass", c.pass}});
    }
    doc["checks"] = checks;
    nlohmann::json ik = nlohmann::json::array();
    for (const IkReport& r : s.ik_reports) {
      nlohmann::json j = IkResultJson(r.result, arm, r.options);
      j.erase("time_ms");  // not deterministic
      j["key"] = r.key;
      ik.push_back(j);
    }
    doc["ik"] = ik;
    doc["run"] = {{"steps", result.steps},
                  {"sim_time_s", result.sim_time_s},
                  {"timestep_s", s.timestep},
                  {"controller_period_s", s.controller_period},
                  {"wall_time_s", result.wall_time_s},
                  {"loop_time_s", result.loop_time_s},
                  {"max_contacts", d->maxuse_con},       // against the MJCF's nconmax
                  {"max_constraint_rows", d->maxuse_efc},  // against njmax
                  {"max_stack_mjtnums", d->maxuse_stack},
                  {"peak_rss_mb", PeakRssMb()},  // the whole process, at the end of the run
                  {"realtime_factor", result.sim_time_s / std::max(result.wall_time_s, 1e-9)}};
    log->Commit();
    WriteFileAtomic((fs::path(result.out_dir) / "scenario.yaml").string(), ResolvedYaml(s));
    WriteFileAtomic((fs::path(result.out_dir) / "metrics.json").string(), doc.dump(2) + "\n");
  }
  return result;
}

}  // namespace ftlab
