#include "sim/session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/interrupt.h"
#include "model/mujoco_errors.h"
#include "ops/registry.h"
#include "orientation/rotation.h"

namespace ftlab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The sensed joints and TCP pose into a law input or a sample (both name them alike).
template <typename Record>
void CopySensed(const ArmState& s, Record* r) {
  r->q = s.q;
  r->qd = s.qd;
  r->p_BT = s.p_BT;
  r->R_BT = s.R_BT;
}

// The run's final commanded TCP pose: the last phase's goal that has one (a move's end, a
// joint_pd's pose target).
void FinalGoal(const Scenario& s, const RunPlan& plan, Sample* out) {
  for (size_t k = 0; k < s.phases.size(); ++k) {
    if (s.phases[k].spec->Goal(plan.phases[k], &out->p_goal, &out->R_goal)) out->has_goal = true;
  }
}

}  // namespace

MjModelPtr MakeRunModel(const Scenario& s, const ArmModel& arm, const Vec6& q0) {
  MjModelPtr model(mj_copyModel(nullptr, arm.model()));
  model->opt.timestep = s.timestep;
  if (s.contact_solimp) {  // (d0, d_width, width); midpoint and power stay the MJCF's
    for (int g = 0; g < model->ngeom; ++g) {
      for (int k = 0; k < 3; ++k) model->geom_solimp[mjNIMP * g + k] = (*s.contact_solimp)[k];
    }
  }
  if (s.contact_time_constant) {
    for (int g = 0; g < model->ngeom; ++g) model->geom_solref[2 * g] = *s.contact_time_constant;
    for (int e = 0; e < model->neq; ++e) model->eq_solref[2 * e] = *s.contact_time_constant;
  }
  if (s.impratio) model->opt.impratio = *s.impratio;
  if (s.noslip_iterations) model->opt.noslip_iterations = *s.noslip_iterations;
  if (s.condim) {  // MuJoCo takes the larger of a contact's two geoms: set every geom's
    for (int g = 0; g < model->ngeom; ++g) model->geom_condim[g] = *s.condim;
  }
  if (s.friction) {  // MuJoCo takes the larger of a contact's two geoms: set every geom's
    for (int g = 0; g < model->ngeom; ++g) model->geom_friction[3 * g] = *s.friction;
  }
  if (!s.fixture.empty()) {
    // Engage the fixture at the initial pose: the weld's relpose is body2's pose in body1 now.
    MjDataPtr d(mj_makeData(model.get()));
    for (int i = 0; i < kArmDof; ++i) d->qpos[arm.qpos_adr(i)] = q0[i];
    mj_kinematics(model.get(), d.get());
    const int eq = mj_name2id(model.get(), mjOBJ_EQUALITY, s.fixture.c_str());
    const int b1 = model->eq_obj1id[eq], b2 = model->eq_obj2id[eq];
    mjtNum dp[3], q1_inv[4];
    mju_sub3(dp, d->xpos + 3 * b2, d->xpos + 3 * b1);
    mju_rotVecMatT(model->eq_data + mjNEQDATA * eq + 3, dp, d->xmat + 9 * b1);
    mju_negQuat(q1_inv, d->xquat + 4 * b1);
    mju_mulQuat(model->eq_data + mjNEQDATA * eq + 6, q1_inv, d->xquat + 4 * b2);
    model->eq_active[eq] = 1;
  }
  return model;
}

void ApplyPlant(const PlantSpec& plant, const ArmModel& arm, mjModel* m, mjData* d) {
  auto scale_body = [&](int b, double mass_pct, double inertia_pct) {
    m->body_mass[b] *= 1.0 + 0.01 * mass_pct;
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] *= 1.0 + 0.01 * inertia_pct;
  };
  // The tool: every body of the FT body's subtree (the payload beyond the sensor).
  for (int b = 1; b < m->nbody; ++b) {
    if (!InSubtree(m, arm.ft_body(), b)) continue;
    scale_body(b, plant.tool_mass_error_pct, plant.tool_inertia_error_pct);
    for (int k = 0; k < 3; ++k) m->body_ipos[3 * b + k] += plant.tool_com_offset[k];
  }
  for (int i = 0; i < kArmDof; ++i) {
    const int b = m->jnt_bodyid[arm.joint(i)];
    scale_body(b, plant.link_mass_error_pct[i], plant.link_mass_error_pct[i]);
    m->dof_frictionloss[arm.dof_adr(i)] += plant.coulomb_friction[i];
    m->dof_damping[arm.dof_adr(i)] += plant.viscous_friction[i];
  }
  mj_setConst(m, d);  // subtree masses and the constraint solver's weights of the new masses
}

// The run's scheduled controller samples.
long ScheduledSamples(const Scenario& s) {
  return (std::lround(s.duration / s.timestep) + s.substeps - 1) / s.substeps;
}

RunMetricsSetup MakeMetricsSetup(const Scenario& s, const RunPlan& plan) {
  RunMetricsSetup m;
  m.ts = s.controller_period;
  m.duration = s.duration;
  m.n_samples = ScheduledSamples(s);
  m.synthesised_sensor = !s.fixture.empty();
  m.q_min = plan.arm.q_min();
  m.q_max = plan.arm.q_max();
  m.joint_names = plan.arm.joint_names();
  for (size_t k = 0; k < s.phases.size(); ++k) {
    const Phase& ph = s.phases[k];
    RunMetricsSetup::PhaseInfo p;
    p.name = ph.name;
    p.k_start = std::lround(ph.start / s.controller_period);
    ph.spec->Describe(plan.phases[k], &p);
    m.phases.push_back(p);
  }
  for (const LoadEvent& l : s.loads) {
    m.loads.push_back({l.start, l.duration, l.after_touch, l.force.norm(), l.torque.norm()});
  }
  return m;
}

RunSession::RunSession(const Scenario& s, const RunPlan& plan)
    : s_(s),
      plan_(plan),
      arm_(plan.arm),
      model_(MakeRunModel(s, plan.arm, plan.q0)),
      data_(mj_makeData(model_.get())),
      m_(model_.get()),
      d_(data_.get()),
      mc_(m_),
      dc_(d_),
      drives_(s.drives, plan.arm, s.plant),
      loads_(s.loads, plan.arm, model_.get(), s.timestep),
      feedback_(plan.arm, s.sensor, !s.fixture.empty()),
      contacts_(plan.arm, model_.get()),
      metrics_(MakeMetricsSetup(s, plan)) {
  InstallMujocoHandlers();
  if (s.plant.separate_model) {
    // The controller keeps the nominal model; the plant takes the perturbations.
    ctrl_model_.reset(mj_copyModel(nullptr, m_));
    ctrl_data_.reset(mj_makeData(ctrl_model_.get()));
    mc_ = ctrl_model_.get();
    dc_ = ctrl_data_.get();
    ApplyPlant(s.plant, arm_, model_.get(), d_);
  }
  state_ring_.assign(static_cast<size_t>(s.plant.measurement_delay) + 1, ArmState{});
  fb_ring_.assign(state_ring_.size(), FtFeedback{});
  ops::PartRunSetup parts;  // what the parts' metrics need of the run
  for (const Phase& ph : s.phases) parts.phases.push_back(ph.spec->Core());
  parts.n_samples = ScheduledSamples(s);
  ops::AddPartAccumulators(&metrics_, parts);
  AddObserver(&metrics_);
  for (const Phase& ph : s.phases) {
    phase_start_k_.push_back(std::lround(ph.start / s.controller_period));
  }
  FinalGoal(s, plan, &sample_);
  sample_.rpy_goal = MatrixToRpy(sample_.R_goal);
  // Initial state: the robot holds its pose when the run starts (motors deliver the gravity
  // torques).
  mj_resetData(m_, d_);
  for (int i = 0; i < kArmDof; ++i) {
    d_->qpos[arm_.qpos_adr(i)] = plan.q0[i];
    d_->qvel[arm_.dof_adr(i)] = s.qd0[i];
  }
  std::string error = GuardedMjCall(mj_forward, m_, d_);
  Vec6 bias;
  for (int i = 0; i < kArmDof; ++i) bias[i] = d_->qfrc_bias[arm_.dof_adr(i)];
  drives_.Preset(bias, d_);
  tau_cmd_ = tau_applied_ = drives_.torque();
  cmd_ring_.assign(static_cast<size_t>(s.plant.actuation_delay) + 1, tau_cmd_);
  if (error.empty()) error = GuardedMjCall(mj_forward, m_, d_);
  if (StopOnMujocoError(error, 0.0)) return;
  contacts_.Measure(m_, d_, &contact_, &truth_);
  feedback_.Capture(d_);
  n_steps_ = std::lround(s.duration / s.timestep);
  faults_ = std::make_unique<FaultMonitor>(s, arm_, d_);
  in_.dt = s.controller_period;
  in_.torque_limit = arm_.torque_limit();
}

void RunSession::Stop(RunStatus status, const std::string& what, double t) {
  char at[48];
  std::snprintf(at, sizeof(at), " at t = %.6f s", t);
  status_ = status;
  diagnostic_ = what + at;
  sim_time_ = t;  // (MuJoCo resets d->time on bad qacc)
}

bool RunSession::StopOnFault(const std::string& fault, double t) {
  if (fault.empty()) return false;
  Stop(RunStatus::kDiverged, fault, t);
  return true;
}

bool RunSession::StopOnMujocoError(const std::string& error, double t) {
  return StopOnFault(error.empty() ? error : "MuJoCo error: " + error, t);
}

bool RunSession::Step() {
  if (status_ != RunStatus::kRunning) return false;
  if (step_ >= n_steps_) {
    status_ = RunStatus::kDone;
    sim_time_ = d_->time;
    for (StepObserver* o : step_observers_) o->OnEnd(m_, d_);
    return false;
  }
  // Physics, first half: positions, velocities, inertia and bias forces at the current time.
  if (StopOnMujocoError(GuardedMjCall(mj_step1, m_, d_), d_->time)) return false;
  if (step_ % s_.substeps == 0 && !ControllerSample()) return false;

  // Torque Drives between the regulator and the motors; external loads on the tool.
  drives_.Step(tau_applied_, d_, s_.timestep);
  loads_.Apply(m_, d_, step_, &load_f_, &load_t_);
  for (StepObserver* o : step_observers_) o->OnStep(m_, d_, step_);
  // Physics, second half: accelerations (contacts, constraints) and integration.
  const double t = d_->time;
  if (StopOnMujocoError(GuardedMjCall(mj_step2, m_, d_), t)) return false;
  if (StopOnFault(faults_->CheckWarnings(d_), t)) return false;
  steps_ = ++step_;
  // The contacts and their forces are of one step only now (mj_step1 renews the contact list).
  if (step_ % s_.substeps == 0) {  // the sensor's readings are of this step's pose, too
    contacts_.Measure(m_, d_, &contact_, &truth_);
    feedback_.Capture(d_);
  }
  if (InterruptRequested()) {
    Stop(RunStatus::kInterrupted, "interrupted (signal " + std::to_string(InterruptSignal()) + ")",
         d_->time);
    return false;
  }
  return true;
}

bool RunSession::ControllerSample() {
  // The controller's clock counts samples: t = k Ts exactly (MuJoCo's d->time accumulates).
  const double t = k_ * s_.controller_period;
  in_.k = k_;
  in_.t = t;
  // Sense (the dynamics terms from the controller's model).
  if (dc_ != d_ && StopOnFault(SyncControllerModel(), t)) return false;
  SenseArm(arm_, d_, dc_, &state_);
  if (StopOnFault(faults_->CheckState(state_), t)) return false;
  // A phase starts from where the arm is seen. A law (a users' one, too) that throws, or
  // commands a non-finite value, stops the run with its message, as a diverged one.
  try {
    // Force-Torque Sensor: the feedback paths (the computed one from the torques the
    // controller infers from the motor currents).
    feedback_.Compute(m_, d_, dc_, state_, drives_.torque_estimate(), truth_, t,
                      s_.controller_period, &fb_);
    if (StopOnFault(faults_->CheckSensor(fb_.raw), t)) return false;
    Delay();
    while (phase_ + 1 < static_cast<int>(s_.phases.size()) && k_ >= phase_start_k_[phase_ + 1]) {
      if (!StartPhase(phase_ + 1)) return false;
    }
    Regulate();
  } catch (const Interrupted&) {
    throw;  // the user's interrupt (a Python law's KeyboardInterrupt), not the law's failure
  } catch (const std::exception& e) {
    Stop(RunStatus::kDiverged,
         "control law '" + s_.phases[std::max(phase_, 0)].law + "' failed: " + FoldLines(e.what()),
         t);
    return false;
  } catch (...) {
    // A law's own exception type (throw 42): the run's failure, never std::terminate.
    Stop(RunStatus::kDiverged,
         "control law '" + s_.phases[std::max(phase_, 0)].law +
             "' failed: it threw an exception that is no std::exception",
         t);
    return false;
  }
  if (!tau_cmd_.allFinite()) {
    Stop(RunStatus::kDiverged,
         "control law '" + s_.phases[phase_].law + "' commanded a non-finite torque", t);
    return false;
  }
  // The actuation delay: the command of sample k acts from sample k + n.
  const size_t n_cmd = cmd_ring_.size();
  cmd_ring_[static_cast<size_t>(k_) % n_cmd] = tau_cmd_;
  tau_applied_ = cmd_ring_[static_cast<size_t>(k_ + 1) % n_cmd];  // sample k - n (the preset
                                                                   // before the first n)
  Observe(t);
  ++k_;
  return true;
}

std::string RunSession::SyncControllerModel() {
  mju_copy(dc_->qpos, d_->qpos, m_->nq);
  mju_copy(dc_->qvel, d_->qvel, m_->nv);
  dc_->time = d_->time;
  // What mj_step1 computes of the dynamics, without collision and constraints: kinematics,
  // centres of mass, the inertia M (CRB), then velocities, passive and bias torques (RNE).
  for (auto* fn : {mj_kinematics, mj_comPos, mj_crb, mj_fwdVelocity}) {
    const std::string error = GuardedMjCall(fn, mc_, dc_);
    if (!error.empty()) return "MuJoCo error in the controller's model: " + error;
  }
  return "";
}

void RunSession::Delay() {
  const size_t n = state_ring_.size();
  if (n == 1) {
    seen_ = &state_;
    seen_fb_ = &fb_;
    return;
  }
  const size_t slot = static_cast<size_t>(k_) % n;
  state_ring_[slot] = state_;
  fb_ring_[slot] = fb_;
  // Sample k - (n - 1), or the first one before that many were taken.
  const size_t old = static_cast<size_t>(k_) + 1 < n ? 0 : static_cast<size_t>(k_ + 1) % n;
  seen_ = &state_ring_[old];
  seen_now_ = fb_ring_[old];
  seen_now_.truth = fb_.truth;  // the physics is not delayed
  seen_now_.raw = fb_.raw;
  seen_fb_ = &seen_now_;
}

bool RunSession::StartPhase(int k) {
  const Phase* prev = phase_ >= 0 ? &s_.phases[phase_] : nullptr;
  const bool off_plan = prev && prev->spec->EndsOffPlan();
  phase_ = k;
  const Phase& ph = s_.phases[k];
  // The plan's program starts at the previous target; after a force phase the arm is elsewhere
  // (the touch's place, the slip, a lift-off), so a program is planned again from the joints
  // seen.
  std::shared_ptr<const JointProgram> program;
  if (off_plan) {
    if (!replanner_) replanner_ = std::make_unique<IkSolver>(arm_);
    const std::string phase = "phases." + std::to_string(k) + " '" + ph.name + "': the move ";
    const double t = k_ * s_.controller_period;
    try {
      program = ReplanPhase(s_, arm_, *replanner_, static_cast<size_t>(k), seen_->q);
    } catch (const std::exception& e) {
      Stop(RunStatus::kDiverged,
           phase + "cannot be planned from where the force phase left the arm: " +
               FoldLines(e.what()),
           t);
      return false;
    }
    if (program && ph.duration && program->duration() > *ph.duration + 1e-9) {
      char took[200];
      std::snprintf(took, sizeof(took),
                    "planned from where the force phase left the arm takes %.6f s within its "
                    "limits; expected a phase at least that long (duration %g s)",
                    program->duration(), *ph.duration);
      Stop(RunStatus::kDiverged, phase + took, t);
      return false;
    }
  }
  if (program) {
    replanned_.push_back(program);
    metrics_.ReplanMove(k, &program->q, &program->p_BT, program->duration());
  }
  task_ = MakeTask(s_, plan_, k, off_plan, program);
  computed_feedback_ = ph.spec->ComputedFeedback();
  in_.q = seen_->q;
  in_.R_BT = seen_->R_BT;
  task_->Start(*seen_, &in_);
  if (!(prev && law_ && KeepsLaw(*prev, ph))) {
    // A law from a library runs under the watchdog (law.update_timeout_s per call).
    law_.reset();
    watch_.reset();
    if (ph.user_law && !ph.user_law->library.empty()) {
      watch_ = std::make_unique<LawWatch>("'" + ph.law + "' (" + ph.user_law->library + ")",
                                          ph.law_timeout_s);
    }
    const double t = k_ * s_.controller_period;
    {
      const LawWatch::Call call(watch_.get(), t);
      law_ = MakeLaw(ph, s_.controller_period);
    }
    if (!law_) throw std::runtime_error("its factory made no law (make returned null)");
    const LawWatch::Call call(watch_.get(), t);
    law_->Reset(in_);
  }
  return true;
}

void RunSession::Regulate() {
  const ArmState& seen = *seen_;
  const FtFeedback& fb = *seen_fb_;
  CopySensed(seen, &in_);
  in_.M = seen.M;
  in_.bias = seen.bias;
  in_.J = fb.J;
  in_.twist = fb.twist;
  in_.feedback = computed_feedback_ ? fb.computed : fb.sensor;
  // Program: the task's setpoints (the motion fields only a force task with motion sets).
  task_status_.R_ref.setConstant(kNaN);
  task_status_.parts = ops::IdleRecord();
  task_->Program(seen, &in_, &task_status_);
  if (task_status_.touched_now) {
    loads_.Touch(step_);
    if (std::isnan(t_touch_)) t_touch_ = in_.t;
    LawInput restart = in_;
    restart.F_p = task_status_.reset.f;
    restart.T_p = task_status_.reset.t;
    const LawWatch::Call call(watch_.get(), in_.t);
    law_->Reset(restart);
  }
  // Regulator, then (15) Q_p = J^T (U_F; U_T) plus gravity/Coriolis compensation.
  LawOutput out;
  {
    const LawWatch::Call call(watch_.get(), in_.t);
    out = law_->Update(in_);
  }
  if (out.kind == LawOutput::Kind::kJointTorque) {
    tau_cmd_ = out.value;
  } else if (out.kind != LawOutput::Kind::kTcpWrench) {
    throw std::runtime_error("it returned a LawOutput of kind " +
                             std::to_string(static_cast<int>(out.kind)) +
                             " (expected kJointTorque or kTcpWrench)");
  } else {
    const Vec6 tau = fb.J.transpose() * out.value + seen.bias;
    tau_cmd_ = tau.cwiseMax(-arm_.torque_limit()).cwiseMin(arm_.torque_limit());
  }
}

void RunSession::Observe(double t) {
  Sample& x = sample_;
  x.k = k_;
  x.t = t;
  x.phase = phase_;
  x.kind = task_->kind();
  CopySensed(state_, &x);
  x.f_S = state_.f_S;
  x.f_B = state_.f_B;
  x.tau_B = state_.tau_B;
  const Vec3 g_W(m_->opt.gravity);
  const Vec3 weight_W = -arm_.tool_mass() * g_W;
  x.weight_S = SiteRotation(d_, arm_.ft_site()).transpose() * weight_W;
  x.weight_B = BodyRotation(d_, arm_.base_body()).transpose() * weight_W;
  const TaskStatus& ts = task_status_;
  if (ts.joint_reference) {
    x.q_ref = in_.q_p;
    x.q_err = in_.q_p - state_.q;
  } else {
    x.q_ref.setConstant(kNaN);
    x.q_err.setConstant(kNaN);
  }
  x.p_ref = ts.p_ref;
  x.R_ref = ts.R_ref;
  x.F_p = in_.F_p;
  x.T_p = in_.T_p;
  x.dir_F = ts.dir_F;
  x.dir_T = ts.dir_T;
  x.touched = ts.force && in_.in_contact;
  x.touched_now = ts.force && ts.touched_now;
  x.feedback = in_.feedback;
  x.sensor = seen_fb_->sensor;  // what the controller had (delayed); the truth is now
  x.computed = seen_fb_->computed;
  x.tool_inertia = seen_fb_->inertia;
  x.truth = fb_.truth;
  x.tau_cmd = tau_cmd_;
  x.tau_act = drives_.torque();
  x.current = drives_.current();
  x.voltage = drives_.voltage();
  x.load_f_W = load_f_;
  x.load_t_W = load_t_;
  if (!loads_.empty()) {
    x.tau_ikine = loads_.JointTorques(m_, d_, step_);
    x.tau_load = state_.bias - drives_.torque();  // static estimate: qacc ~ 0 while held
    x.loads_settled = loads_.Settled(step_);
  } else {
    x.tau_ikine.setConstant(kNaN);
    x.tau_load.setConstant(kNaN);
    x.loads_settled = false;
  }
  x.contact = contact_;
  x.t_touch = t_touch_;
  x.parts = ts.parts;
  // The joints the phase's parts watch: the physics' ground truth, now.
  for (const ProbePlan& p : plan_.phases[phase_].probes) {
    x.parts[p.q_slot] = d_->qpos[p.qpos_adr];
    x.parts[p.qd_slot] = d_->qvel[p.dof_adr];
  }
  for (SampleObserver* o : observers_) o->OnSample(x);
}

}  // namespace ftlab
