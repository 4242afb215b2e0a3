#include "sim/runner.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "control/position_regulator.h"
#include "drives/dc_motor.h"
#include "ik/ik_json.h"
#include "io/atomic_file.h"
#include "io/timeseries_writer.h"
#include "metrics/positioning.h"
#include "orientation/rotation.h"
#include "sim/arm_state.h"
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
  // Positioning windows, one per move phase.
  std::vector<PositioningSeries> moves;
  std::vector<Vec3> move_p0;
  std::vector<Vec6> move_q0;
  double contour_max = 0.0;
  size_t contour_index = 0;
};

struct LoadSites {
  std::vector<int> site, body;
};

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

nlohmann::json OrNull(double x, bool applies) { return applies ? nlohmann::json(x) : nullptr; }
nlohmann::json OrNull(const std::optional<double>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}

// The phase controllers: joint PD (joint_pd), program following (move) and still hold (hold).
class PhaseControl {
 public:
  PhaseControl(const Scenario& s, const ArmModel& arm) : s_(s), arm_(arm) {}

  // Called at the first sample of phase `k`.
  void Start(int k, const ArmState& state) {
    phase_ = &s_.phases[k];
    t_start_ = phase_->start;
    if (const auto* pd = std::get_if<JointPdPhase>(&phase_->spec)) {
      q_ref_ = pd->target_q.value_or(state.q);
      return;
    }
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
      q_p = std::get<HoldPhase>(phase_->spec).q_hold;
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
  Vec6 q_ref_ = Vec6::Zero();
  JointPositionRegulator regulator_;
  PositionGains gains_;
  bool have_regulator_ = false;
};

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
  mj_forward(m, d);

  const FinalTarget target = FindFinalTarget(s);
  RunStats st;
  st.t_tail = 0.9 * s.duration;
  if (!s.loads.empty()) {
    st.t_load = s.loads[0].start;
    for (const Phase& ph : s.phases) {
      if (ph.start > st.t_load) st.t_next = std::min(st.t_next, ph.start);
    }
    for (size_t k = 1; k < s.loads.size(); ++k) {
      if (s.loads[k].start > st.t_load) st.t_next = std::min(st.t_next, s.loads[k].start);
    }
  }
  st.moves.resize(target.moves.size());
  st.move_p0.resize(target.moves.size());
  st.move_q0.resize(target.moves.size());
  const Vec3 gravity_W = Eigen::Map<const Vec3>(m->opt.gravity);

  const long n_steps = std::lround(s.duration / s.timestep);
  int phase = -1;
  PhaseControl control(s, arm);
  Vec6 q_ref = s.q0, tau_cmd = Vec6::Zero(), tau_act = Vec6::Zero();
  Vec3 p_ref = Vec3::Constant(kNaN);
  ArmState state;
  Vec3 load_f = Vec3::Zero(), load_t = Vec3::Zero();
  int warnings_before[mjNWARNING];
  for (int w = 0; w < mjNWARNING; ++w) warnings_before[w] = d->warning[w].number;
  long sample = 0;

  for (long step = 0; step < n_steps; ++step) {
    mj_step1(m, d);  // positions, velocities, inertia, bias forces at the current time
    const double t = d->time;

    if (step % s.substeps == 0) {
      // --- Sense.
      SenseArm(arm, d, &state);
      if (!state.q.allFinite() || !state.qd.allFinite()) {
        char buf[160];
        std::snprintf(buf, sizeof(buf), "non-finite joint state at t = %.6f s", t);
        result.status = RunResult::Status::kDiverged;
        result.diagnostic = buf;
        result.sim_time_s = t;
        break;
      }

      // --- Phase switch: a phase starts from where the arm is.
      while (phase + 1 < static_cast<int>(s.phases.size()) &&
             t >= s.phases[phase + 1].start - 1e-12) {
        ++phase;
        control.Start(phase, state);
      }

      // --- Compute errors and regulate (zero-order hold until the next sample).
      tau_cmd = control.Update(state, t, &q_ref, &p_ref);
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
        PositioningSeries& ps = st.moves[k];
        if (ps.t.empty()) st.move_p0[k] = state.p_BT, st.move_q0[k] = state.q;
        ps.t.push_back(t);
        ps.p.push_back(state.p_BT);
        ps.q.push_back(state.q);
      }
      if (in_move) {
        const size_t lo = st.contour_index > 50 ? st.contour_index - 50 : 0;
        st.contour_max = std::max(st.contour_max, DistanceToPolyline(target.planned_path, state.p_BT,
                                                                     lo, st.contour_index + 200,
                                                                     &st.contour_index));
      }
      Vec6 tau_ikine = Vec6::Constant(kNaN), tau_load = Vec6::Constant(kNaN);
      if (!s.loads.empty()) {
        tau_ikine = IkineFt(s.loads, load_ids, arm, m, d, t, &jac_scratch);
        tau_load = state.bias - tau_act;  // static estimate: qacc ~ 0 while the tool is held
        for (const LoadEvent& l : s.loads) {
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
    ApplyLoads(s.loads, load_ids, m, d, t, &load_f, &load_t);
    mj_step2(m, d);

    const std::string warning = NewWarning(d, warnings_before);
    if (!warning.empty()) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), " at t = %.6f s", t);
      result.status = RunResult::Status::kDiverged;
      result.diagnostic = warning + buf;
      result.sim_time_s = t;  // MuJoCo has reset d->time on bad qacc
      break;
    }
    result.steps = step + 1;
  }

  if (result.status == RunResult::Status::kDiverged) {
    // `log` is dropped uncommitted: no timeseries.csv appears.
    result.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return result;
  }
  result.sim_time_s = d->time;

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
    if (st.moves[k].t.empty()) continue;
    const Vec6 q1 = w.program->q.back();
    Vec6 q_extreme = q1;  // furthest planned value in each joint's step direction
    for (const Vec6& qp : w.program->q) {
      for (int j = 0; j < kArmDof; ++j) {
        const double dir = q1[j] >= st.move_q0[k][j] ? 1.0 : -1.0;
        if ((qp[j] - q_extreme[j]) * dir > 0) q_extreme[j] = qp[j];
      }
    }
    const PositioningMetrics pm = AnalyzePositioning(
        st.moves[k], st.move_p0[k], w.program->p_BT.back(), st.move_q0[k], q1, q_extreme, w.t0,
        w.t_end);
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
                  {"realtime_factor", result.sim_time_s / std::max(result.wall_time_s, 1e-9)}};
    log->Commit();
    WriteFileAtomic((fs::path(result.out_dir) / "scenario.yaml").string(), ResolvedYaml(s));
    WriteFileAtomic((fs::path(result.out_dir) / "metrics.json").string(), doc.dump(2) + "\n");
  }
  return result;
}

}  // namespace ftlab
