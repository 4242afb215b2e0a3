#include "sim/runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ik/ik_json.h"
#include "io/atomic_file.h"
#include "io/timeseries_writer.h"
#include "orientation/rotation.h"
#include "sim/arm_state.h"
#include "sim/mujoco_errors.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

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
  const mjModel* m = arm.model();
  // The model is shared and immutable; the scenario's timestep lives in a private copy of opt.
  MjModelPtr local_model(mj_copyModel(nullptr, m));
  local_model->opt.timestep = s.timestep;
  m = local_model.get();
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

  // Initial state.
  mj_resetData(m, d);
  for (int i = 0; i < kArmDof; ++i) {
    d->qpos[arm.qpos_adr(i)] = s.q0[i];
    d->qvel[arm.dof_adr(i)] = s.qd0[i];
  }
  mj_forward(m, d);

  // Phase schedule.
  std::vector<double> phase_start;
  double t_acc = 0.0;
  for (const Phase& p : s.phases) {
    phase_start.push_back(t_acc);
    t_acc += p.duration.value_or(INFINITY);
  }

  RunStats st;
  st.t_tail = 0.9 * s.duration;
  if (!s.loads.empty()) {
    st.t_load = s.loads[0].start;
    for (double ps : phase_start) {
      if (ps > st.t_load) st.t_next = std::min(st.t_next, ps);
    }
    for (size_t k = 1; k < s.loads.size(); ++k) {
      if (s.loads[k].start > st.t_load) st.t_next = std::min(st.t_next, s.loads[k].start);
    }
  }
  const Vec3 gravity_W = Eigen::Map<const Vec3>(m->opt.gravity);

  const long n_steps = std::lround(s.duration / s.timestep);
  int phase = -1;
  Vec6 q_ref = s.q0;
  Vec6 tau_cmd = Vec6::Zero();
  ArmState state;
  Vec3 load_f = Vec3::Zero(), load_t = Vec3::Zero();
  int warnings_before[mjNWARNING];
  for (int w = 0; w < mjNWARNING; ++w) warnings_before[w] = d->warning[w].number;
  long sample = 0;

  for (long step = 0; step < n_steps; ++step) {
    mj_step1(m, d);  // positions, velocities, bias forces at the current time
    const double t = d->time;

    if (step % s.substeps == 0) {
      // --- Sense.
      SenseArm(arm, d, &state);
      for (int i = 0; i < kArmDof; ++i) {
        if (!std::isfinite(state.q[i]) || !std::isfinite(state.qd[i])) {
          char buf[160];
          std::snprintf(buf, sizeof(buf), "non-finite joint state (q%d = %g, qd%d = %g) at t = %.6f s",
                        i + 1, state.q[i], i + 1, state.qd[i], t);
          result.status = RunResult::Status::kDiverged;
          result.diagnostic = buf;
          result.sim_time_s = t;
          break;
        }
      }
      if (result.status == RunResult::Status::kDiverged) break;

      // --- Phase switch: a phase starts from where the arm is.
      while (phase + 1 < static_cast<int>(s.phases.size()) && t >= phase_start[phase + 1] - 1e-12) {
        ++phase;
        if (const auto* pd = std::get_if<JointPdPhase>(&s.phases[phase].spec)) {
          q_ref = pd->target_q.value_or(state.q);
        }
      }

      // --- Compute errors and regulate (zero-order hold until the next sample).
      const Vec6 q_err = q_ref - state.q;
      if (const auto* pd = std::get_if<JointPdPhase>(&s.phases[phase].spec)) {
        tau_cmd = JointPdTorque(pd->gains, q_ref, state.q, state.qd, state.bias, arm.torque_limit());
      }

      // --- Metrics (online).
      const double e_max = q_err.cwiseAbs().maxCoeff();
      st.joint_err_max = std::max(st.joint_err_max, e_max);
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
      ++st.samples;

      // --- Log.
      if (log && sample % s.log_decimation == 0) {
        const Vec3 rpy = MatrixToRpy(state.R_BT);
        double* r = row.data();
        *r++ = t;
        *r++ = phase;
        for (const Vec6* v : std::initializer_list<const Vec6*>{&state.q, &state.qd, &tau_cmd, &q_ref, &q_err}) {
          for (int i = 0; i < kArmDof; ++i) *r++ = (*v)[i];
        }
        for (const Vec3* v : std::initializer_list<const Vec3*>{&state.p_BT, &rpy, &state.f_B, &state.tau_B, &load_f, &load_t}) {
          for (int i = 0; i < 3; ++i) *r++ = (*v)[i];
        }
        log->WriteRow(row.data());
      }
      ++sample;
    }

    // --- Drive: torque commands to the motors; external loads on the tool.
    for (int i = 0; i < kArmDof; ++i) d->ctrl[arm.actuator(i)] = tau_cmd[i] / arm.gear(i);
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
  // Final TCP pose against the pose target of the phase active at the end (if it has one).
  const PoseSpec* final_pose = nullptr;
  if (const auto* pd = std::get_if<JointPdPhase>(&s.phases.back().spec); pd && pd->target_pose) {
    final_pose = &*pd->target_pose;
  }
  mt["tcp_position_error_final_m"] =
      OrNull(final_pose ? (state.p_BT - final_pose->position).norm() : 0.0, final_pose);
  mt["tcp_orientation_error_final_rad"] =
      OrNull(final_pose ? RotationDistance(state.R_BT, final_pose->R) : 0.0, final_pose);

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
                        {"value", c.value ? nlohmann::json(*c.value) : nlohmann::json(nullptr)},
                        {"min", c.bound.min ? nlohmann::json(*c.bound.min) : nlohmann::json(nullptr)},
                        {"max", c.bound.max ? nlohmann::json(*c.bound.max) : nlohmann::json(nullptr)},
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
