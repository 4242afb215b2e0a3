#include "metrics/run_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "metrics/metric_names.h"
#include "orientation/rotation.h"

namespace ftlab {
namespace {

constexpr long kNever = std::numeric_limits<long>::max();

nlohmann::json OrNull(const std::optional<double>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}
nlohmann::json OrNull(double x, bool applies) { return applies ? nlohmann::json(x) : nullptr; }
std::optional<double> Scaled(const std::optional<double>& samples, double ts) {
  if (!samples) return std::nullopt;
  return *samples * ts;
}

void Set(nlohmann::json* mt, MetricId id, nlohmann::json v) { (*mt)[MetricName(id)] = std::move(v); }

// The worst over phases; a phase that never settles (recovers) makes the worst "never": null.
struct Worst {
  std::optional<double> v;
  bool never = false;
  void Add(const std::optional<double>& x) {
    if (x) v = std::max(v.value_or(-INFINITY), *x);
  }
  void Never(bool yes = true) { never = never || yes; }
  std::optional<double> Get() const { return never ? std::nullopt : v; }
};

// Settling counted from the sample k_reach at which the program reaches its final value (the
// step's settling is from k0), in s.
std::optional<double> SettleAfterSetpoint(const std::optional<double>& settle, long k0,
                                          long k_reach, double ts) {
  if (!settle || k_reach < 0) return std::nullopt;
  return std::max(0.0, *settle + static_cast<double>(k0 - k_reach)) * ts;
}

// One force phase's entry of metrics.json's force_phases.
nlohmann::json PhaseSummary(const std::string& name, double t_contact, const nlohmann::json& t_load,
                            const VectorStepMetrics& fm, const VectorStepMetrics& tm, double ts) {
  return {{"phase", name},
          {"t_contact_s", t_contact},
          {"t_load_s", t_load},
          {"force_never_settles", fm.never_settles},
          {"torque_never_settles", tm.never_settles},
          {"force_settling_time_s", OrNull(Scaled(fm.settling_time_s, ts))},
          {"torque_settling_time_s", OrNull(Scaled(tm.settling_time_s, ts))}};
}

}  // namespace

RunMetrics::RunMetrics(RunMetricsSetup setup) : setup_(std::move(setup)) {
  k_tail_ = Snap(0.9 * setup_.duration);
  for (const auto& l : setup_.loads) load_start_.push_back(l.after_touch ? kNever : Snap(l.start));
  ResolveLoadWindow();
  // Move windows: from the move's start until the next move starts, a (scheduled) load starts,
  // or the run ends.
  for (size_t p = 0; p < setup_.phases.size(); ++p) {
    const auto& ph = setup_.phases[p];
    if (ph.kind != TaskKind::kMove) continue;
    if (!moves_.empty()) moves_.back().k_end = std::min(moves_.back().k_end, ph.k_start);
    long k_end = setup_.n_samples;
    for (size_t l = 0; l < setup_.loads.size(); ++l) {
      if (load_start_[l] >= ph.k_start) k_end = std::min(k_end, load_start_[l]);
    }
    moves_.push_back({static_cast<int>(p), ph.k_start, k_end, {}});
  }
  JoinPlannedPath();
}

// The contour's reference: every move's planned TCP positions, in phase order.
void RunMetrics::JoinPlannedPath() {
  planned_path_.clear();
  for (const auto& ph : setup_.phases) {
    if (ph.kind == TaskKind::kMove) {
      planned_path_.insert(planned_path_.end(), ph.p_program->begin(), ph.p_program->end());
    }
  }
}

void RunMetrics::ReplanMove(int phase, const std::vector<Vec6>* q_program,
                            const std::vector<Vec3>* p_program, double duration) {
  auto& ph = setup_.phases.at(static_cast<size_t>(phase));
  ph.q_program = q_program;
  ph.p_program = p_program;
  ph.program_duration = duration;
  JoinPlannedPath();
}

long RunMetrics::Snap(double t) const {
  if (!std::isfinite(t)) return kNever;
  return std::lround(t / setup_.ts);
}

long RunMetrics::PhaseEnd(int phase) const {
  return phase + 1 < static_cast<int>(setup_.phases.size()) ? setup_.phases[phase + 1].k_start
                                                              : setup_.n_samples;
}

// The first load's disturbance window [k_load, k_next): until the next phase or load starts.
void RunMetrics::ResolveLoadWindow() {
  k_load_ = kNever;
  k_next_ = kNever;
  for (long k : load_start_) k_load_ = std::min(k_load_, k);
  if (k_load_ == kNever) return;
  for (const auto& ph : setup_.phases) {
    if (ph.k_start > k_load_) k_next_ = std::min(k_next_, ph.k_start);
  }
  for (long k : load_start_) {
    if (k > k_load_) k_next_ = std::min(k_next_, k);
  }
}

void RunMetrics::OnSample(const Sample& s) {
  const long k = s.k;
  const bool contact = s.truth.f.norm() >= kContactForceThreshold;
  if (s.touched_now && touch_k_ < 0) {
    touch_k_ = k;
    for (size_t l = 0; l < setup_.loads.size(); ++l) {
      if (setup_.loads[l].after_touch) load_start_[l] = k + Snap(setup_.loads[l].start);
    }
    ResolveLoadWindow();
  }
  // Joint tracking: only where the task has a joint reference.
  if (s.kind != TaskKind::kForceTorque) {
    ++joint_samples_;
    joint_err_max_ = std::max(joint_err_max_, s.q_err.cwiseAbs().maxCoeff());
    joint_err_sq_ += s.q_err.cwiseAbs2();
    joint_err_final_ = s.q_err.cwiseAbs().maxCoeff();
  } else {
    joint_err_final_.reset();
  }
  if (s.kind == TaskKind::kForceTorque) {  // the parts are a force phase's
    for (const Part& p : parts_) p.acc->Add(s, s.parts.data() + p.offset, setup_.ts);
  }
  bool at_limit = false;
  for (int j = 0; j < 6; ++j) {
    if (s.q[j] <= setup_.q_max[j] && s.q[j] >= setup_.q_min[j]) continue;
    at_limit = true;
    if (limit_joint_ < 0) limit_joint_ = j, limit_t_ = s.t, limit_q_ = s.q[j];
  }
  limit_samples_ += at_limit;
  if (!have_p0_) p0_ = s.p_BT, have_p0_ = true;
  drift_final_ = (s.p_BT - p0_).norm();
  drift_max_ = std::max(drift_max_, drift_final_);
  torque_max_ = std::max(torque_max_, s.tau_cmd.cwiseAbs().maxCoeff());
  if (k >= k_load_ && k < k_next_) {
    if (!have_p_load_) p_load_ = s.p_BT, have_p_load_ = true;
    disturbance_peak_ = std::max(disturbance_peak_, (s.p_BT - p_load_).norm());
  }
  if (k >= k_tail_) {
    sensor_force_sum_ += s.f_S.norm();
    weight_err_sum_ += (s.f_S - s.weight_S).norm();
    // The weight checks the sensor only while nothing but gravity acts on the tool.
    tail_contact_ = tail_contact_ || contact || !s.load_f_W.isZero(0) || !s.load_t_W.isZero(0);
    ++tail_samples_;
  }
  if (s.loads_settled && !contact) {
    ikine_err_sq_ += (s.tau_ikine - s.tau_load).cwiseAbs2();
    ++ikine_samples_;
  }
  AddMove(s);
  if (s.kind == TaskKind::kForceTorque) AddForce(s);
  last_ = s;
  any_sample_ = true;
}

void RunMetrics::AddMove(const Sample& s) {
  bool in_move = false;
  for (MoveLog& w : moves_) {
    if (s.k < w.k0 || s.k >= w.k_end) continue;
    in_move = true;
    if (w.acc.empty()) {  // the step starts from where the arm is at the window's first sample
      const auto& prog = *setup_.phases[w.phase].q_program;
      const Vec6 q1 = prog.back();
      Vec6 q_extreme = q1;  // furthest planned value in each joint's step direction
      for (const Vec6& qp : prog) {
        for (int j = 0; j < 6; ++j) {
          const double dir = q1[j] >= s.q[j] ? 1.0 : -1.0;
          if ((qp[j] - q_extreme[j]) * dir > 0) q_extreme[j] = qp[j];
        }
      }
      w.acc = PositioningAccumulator(s.p_BT, setup_.phases[w.phase].p_program->back(), s.q, q1,
                                     q_extreme, static_cast<double>(w.k0),
                                     static_cast<double>(w.k_end - 1));
    }
    w.acc.Add(static_cast<double>(s.k), s.p_BT, s.q);
  }
  if (!in_move) return;
  // Nearest segment near the last one; the window widens while the nearest point sits on its
  // edge, so this is the path's local minimum around the tool.
  size_t lo = contour_index_ > 8 ? contour_index_ - 8 : 0, hi = contour_index_ + 24;
  double dist = DistanceToPolyline(planned_path_, s.p_BT, lo, hi, &contour_index_);
  while ((contour_index_ == lo && lo > 0) ||
         (contour_index_ + 1 >= hi && hi + 1 < planned_path_.size())) {
    lo = lo > 32 ? lo - 32 : 0;
    hi += 32;
    dist = DistanceToPolyline(planned_path_, s.p_BT, lo, hi, &contour_index_);
  }
  contour_max_ = std::max(contour_max_, dist);
}

void RunMetrics::StartForceLog(const Sample& s) {
  ForceLog& fl = force_.back();
  const auto& ph = setup_.phases[s.phase];
  fl.k0 = s.k;
  // A part's event (the motion's start) ends the step: it is judged up to its last sample
  // before it (the motion is judged by the motion metrics).
  if (std::isfinite(ph.step_ends_after)) {
    fl.k_end = std::min(fl.k_end, fl.k0 + Snap(ph.step_ends_after) + 1);
  }
  const Vec3 F0 = ph.from_free_space ? Vec3::Zero() : Vec3(ph.F_initial * s.dir_F);
  const Vec3 T0 = ph.from_free_space ? Vec3::Zero() : Vec3(ph.T_initial * s.dir_T);
  fl.F1 = ph.F_magnitude * s.dir_F;
  fl.T1 = ph.T_magnitude * s.dir_T;
  // The load judged: the first one starting in [k0, k_end]; its window ends at its release or
  // the next load's start.
  double F_L = 0, T_L = 0;
  fl.k_L_end = fl.k_end;
  for (size_t l = 0; l < setup_.loads.size(); ++l) {
    const long kl = load_start_[l];
    if (kl >= fl.k0 && kl <= fl.k_end && (fl.k_L < 0 || kl < fl.k_L)) {
      fl.k_L = kl;
      F_L = setup_.loads[l].F_mod;
      T_L = setup_.loads[l].T_mod;
      const long dur = Snap(setup_.loads[l].duration);
      fl.k_L_end = dur == kNever ? fl.k_end : std::min(fl.k_end, kl + dur);
    }
  }
  for (long kl : load_start_) {
    if (fl.k_L >= 0 && kl > fl.k_L) fl.k_L_end = std::min(fl.k_L_end, kl);
  }
  // Settling and steady state up to the sample before the load; its response until its end.
  const double k_settle_last = static_cast<double>(fl.k_L >= 0 ? fl.k_L - 1 : fl.k_end - 1);
  const double k_L = fl.k_L >= 0 ? static_cast<double>(fl.k_L) : NAN;
  // Recovery bands: 2% of the load's force (torque), or - for a load without one - of the
  // setpoint (at least 1 N, 0.1 N*m), so both recoveries are defined for any load.
  const double F_base = F_L > 0 ? F_L : std::max(fl.F1.norm(), 1.0);
  const double T_base = T_L > 0 ? T_L : std::max(fl.T1.norm(), 0.1);
  const double k0 = static_cast<double>(fl.k0), k_last = static_cast<double>(fl.k_end - 1);
  const double k_L_end = static_cast<double>(fl.k_L_end);
  fl.F = VectorStepAccumulator(F0, fl.F1, k0, k_settle_last, k_last, k_L, F_base, k_L_end);
  fl.T = VectorStepAccumulator(T0, fl.T1, k0, k_settle_last, k_last, k_L, T_base, k_L_end);
  fl.true_F = fl.F;
  fl.true_T = fl.T;
  if (fl.k_L >= 0) {
    fl.contact_F = DisturbanceAccumulator(0.0, k_L, k_L_end, 0.02 * F_base);
    fl.contact_T = DisturbanceAccumulator(0.0, k_L, k_L_end, 0.02 * T_base);
  }
}

void RunMetrics::AddForce(const Sample& s) {
  if (force_.empty() || force_.back().phase != s.phase) {
    force_.emplace_back();
    force_.back().phase = s.phase;
    force_.back().k_end = PhaseEnd(s.phase);
  }
  ForceLog& fl = force_.back();
  if (!s.touched) {
    const double f = s.feedback.f.norm();
    if (f > fl.approach_peak_f) fl.approach_peak_f = f, fl.approach_peak_t = s.t;
    return;
  }
  if (fl.k0 < 0) StartForceLog(s);
  // A part's event (a screw's release, a lift-off) ends the step: it is judged up to the sample
  // before.
  bool stepping = true;
  for (const Part& p : parts_) stepping = stepping && !p.acc->EndsStep(s.parts.data() + p.offset);
  if (stepping) {
    fl.F.Add(static_cast<double>(s.k), s.feedback.f, s.F_p);
    fl.T.Add(static_cast<double>(s.k), s.feedback.t, s.T_p);
    fl.true_F.Add(static_cast<double>(s.k), s.truth.f, s.F_p);
    fl.true_T.Add(static_cast<double>(s.k), s.truth.t, s.T_p);
  }
  if (fl.k_L >= 0 && stepping) {
    fl.contact_F.Add(static_cast<double>(s.k), (s.truth.f - fl.F1).norm());
    fl.contact_T.Add(static_cast<double>(s.k), (s.truth.t - fl.T1).norm());
  }
  if (fl.k_reach_F < 0 && s.F_p == fl.F1) fl.k_reach_F = s.k;
  if (fl.k_reach_T < 0 && s.T_p == fl.T1) fl.k_reach_T = s.k;
  ++fl.samples;
  fl.sensor_err_f += (s.sensor.f - s.truth.f).squaredNorm();
  fl.sensor_err_t += (s.sensor.t - s.truth.t).squaredNorm();
  fl.computed_err_f += (s.computed.f - s.truth.f).squaredNorm();
  fl.computed_err_t += (s.computed.t - s.truth.t).squaredNorm();
}

std::vector<std::string> RunMetrics::Failures() const {
  std::vector<std::string> out;
  for (const ForceLog& fl : force_) {
    if (fl.k0 >= 0) continue;
    const auto& ph = setup_.phases[fl.phase];
    char buf[320];
    std::snprintf(buf, sizeof(buf),
                  "phase '%s' never touched the surface: the largest |F_r| during the approach "
                  "was %.4g N at t = %.4f s, below approach.touch_threshold %.4g N",
                  ph.name.c_str(), fl.approach_peak_f, fl.approach_peak_t, ph.touch_threshold);
    out.push_back(buf);
  }
  if (limit_joint_ >= 0) {
    const int j = limit_joint_;
    const std::string name = j < static_cast<int>(setup_.joint_names.size()) ? setup_.joint_names[j] : "";
    char buf[400];
    std::snprintf(buf, sizeof(buf),
                  "joint %d '%s' reached its limit at t = %.4f s (q = %.6g rad, range [%.6g, %.6g]) "
                  "and stayed beyond it for %.4g s: the limit's constraint force acted on the arm "
                  "beside the controller's",
                  j + 1, name.c_str(), limit_t_, limit_q_, setup_.q_min[j], setup_.q_max[j],
                  limit_samples_ * setup_.ts);
    out.push_back(buf);
  }
  for (const Part& p : parts_) {
    for (std::string& f : p.acc->Failures()) out.push_back(std::move(f));
  }
  return out;
}

void RunMetrics::AddPart(std::unique_ptr<PartAccumulator> acc, int offset) {
  parts_.push_back({std::move(acc), offset});
}

nlohmann::json RunMetrics::Result(const std::optional<Vec6>& current_peak,
                                  const std::optional<Vec6>& voltage_peak) const {
  nlohmann::json mt;
  PutRunLevel(current_peak, voltage_peak, &mt);
  PutMoves(&mt);
  PutForcePhases(&mt);
  for (const Part& p : parts_) p.acc->Put(&mt);
  return mt;
}

// Joint tracking, drift, loads, the static sensor check, the final pose, drives, ikine-FT.
void RunMetrics::PutRunLevel(const std::optional<Vec6>& current_peak,
                             const std::optional<Vec6>& voltage_peak, nlohmann::json* out) const {
  nlohmann::json& mt = *out;
  using M = MetricId;
  const bool joints = joint_samples_ > 0;
  Set(out, M::kJointErrorMaxRad, OrNull(joint_err_max_, joints));
  Set(out, M::kJointErrorRmsRad,
      OrNull((joint_err_sq_ / std::max<double>(joint_samples_, 1)).cwiseSqrt().maxCoeff(), joints));
  Set(out, M::kJointErrorFinalRad, OrNull(joint_err_final_));
  // A drift applies to runs that hold still: no move, joint target or approach is planned.
  bool still = true;
  for (const auto& ph : setup_.phases) still = still && !ph.moves;
  Set(out, M::kTcpDriftMaxM, OrNull(drift_max_, still && any_sample_));
  Set(out, M::kTcpDriftFinalM, OrNull(drift_final_, still && any_sample_));
  Set(out, M::kTcpDisturbancePeakM, OrNull(disturbance_peak_, have_p_load_));
  Set(out, M::kJointTorqueMaxNm, OrNull(torque_max_, any_sample_));
  const double tail_n = static_cast<double>(tail_samples_);
  Set(out, M::kSensorForceFinalN, OrNull(sensor_force_sum_ / tail_n, tail_samples_ > 0));
  // The tool's weight checks the sensor only while the tool touches nothing.
  Set(out, M::kToolWeightErrorN, OrNull(weight_err_sum_ / tail_n, tail_samples_ > 0 && !tail_contact_));
  Set(out, M::kPositionErrorFinalM, OrNull((last_.p_BT - last_.p_goal).norm(), last_.has_goal));
  Set(out, M::kOrientationErrorFinalRad,
      OrNull(RotationDistance(last_.R_BT, last_.R_goal), last_.has_goal));
  auto vec = [](const std::optional<Vec6>& v) {
    return v ? nlohmann::json(std::vector<double>(v->data(), v->data() + 6))
             : nlohmann::json(nullptr);
  };
  mt["motor_current_peak_A"] = vec(current_peak);
  mt["motor_voltage_peak_V"] = vec(voltage_peak);
  Set(out, M::kIkineFtErrorNm,
      OrNull((ikine_err_sq_ / std::max<long>(ikine_samples_, 1)).cwiseSqrt().maxCoeff(),
             ikine_samples_ > 0));
}

nlohmann::json RunMetrics::Ranking() const {
  using M = MetricId;
  const double ts = setup_.ts;
  Worst f_settle, f_rec, t_settle, t_rec, c_f_settle, c_f_rec, c_t_settle, c_t_rec;
  for (const ForceLog& fl : force_) {
    if (fl.samples == 0) continue;
    const VectorStepMetrics fm = fl.F.Result(), tm = fl.T.Result();
    f_settle.Add(Scaled(fm.settling_time_interp_s, ts)), f_rec.Add(Scaled(fm.recovery_time_interp_s, ts));
    t_settle.Add(Scaled(tm.settling_time_interp_s, ts)), t_rec.Add(Scaled(tm.recovery_time_interp_s, ts));
    // The ground truth's (tune --truth).
    c_f_settle.Add(Scaled(fl.true_F.Result().settling_time_interp_s, ts));
    c_t_settle.Add(Scaled(fl.true_T.Result().settling_time_interp_s, ts));
    if (fl.k_L >= 0) {
      c_f_rec.Add(Scaled(fl.contact_F.Result().recovery_interp_s, ts));
      c_t_rec.Add(Scaled(fl.contact_T.Result().recovery_interp_s, ts));
    }
  }
  std::array<Worst, 3> xyz;
  for (const MoveLog& w : moves_) {
    if (w.acc.empty()) continue;
    const PositioningMetrics pm = w.acc.Result();
    for (int c = 0; c < 3; ++c) xyz[c].Add(Scaled(pm.settling_xyz_interp_s[c], ts));
  }
  return {{MetricName(M::kForceSettlingTimeS), OrNull(f_settle.v)},
          {MetricName(M::kForceRecoveryTimeS), OrNull(f_rec.v)},
          {MetricName(M::kTorqueSettlingTimeS), OrNull(t_settle.v)},
          {MetricName(M::kTorqueRecoveryTimeS), OrNull(t_rec.v)},
          {MetricName(M::kContactForceSettlingTimeS), OrNull(c_f_settle.v)},
          {MetricName(M::kContactForceRecoveryTimeS), OrNull(c_f_rec.v)},
          {MetricName(M::kContactTorqueSettlingTimeS), OrNull(c_t_settle.v)},
          {MetricName(M::kContactTorqueRecoveryTimeS), OrNull(c_t_rec.v)},
          {"settling_time_xyz_s", {OrNull(xyz[0].v), OrNull(xyz[1].v), OrNull(xyz[2].v)}}};
}

void RunMetrics::PutMoves(nlohmann::json* out) const {
  nlohmann::json& mt = *out;
  const double ts = setup_.ts;
  using M = MetricId;
  // Positioning (the seed's Fig. 3), per move; top-level values are the worst over moves.
  nlohmann::json moves = nlohmann::json::array();
  Worst overshoot, spread, joint_overshoot;
  std::array<Worst, 3> settling;
  for (const MoveLog& w : moves_) {
    if (w.acc.empty()) continue;
    const PositioningMetrics pm = w.acc.Result();
    overshoot.Add(pm.position_overshoot_pct);
    spread.Add(pm.settling_spread_xyz_pct);
    joint_overshoot.Add(pm.joint_overshoot_pct);
    nlohmann::json xyz = nlohmann::json::array();
    for (int c = 0; c < 3; ++c) {
      settling[c].Add(Scaled(pm.settling_xyz_s[c], ts));
      settling[c].Never(pm.settling_miss_xyz[c].has_value());
      xyz.push_back(OrNull(Scaled(pm.settling_xyz_s[c], ts)));
    }
    moves.push_back({{"phase", setup_.phases[w.phase].name},
                     {"move_duration_s", setup_.phases[w.phase].program_duration},
                     {"position_overshoot_pct", OrNull(pm.position_overshoot_pct)},
                     {"settling_time_xyz_s", xyz},
                     {"settling_spread_xyz_pct", OrNull(pm.settling_spread_xyz_pct)},
                     {"joint_overshoot_pct", OrNull(pm.joint_overshoot_pct)},
                     {"never_settles", pm.never_settles}});
  }
  const bool has_moves = !moves_.empty();
  Set(out, M::kPositionOvershootPct, OrNull(overshoot.v));
  mt["settling_time_xyz_s"] = has_moves ? nlohmann::json({OrNull(settling[0].Get()),
                                                           OrNull(settling[1].Get()),
                                                           OrNull(settling[2].Get())})
                                        : nlohmann::json(nullptr);
  Set(out, M::kSettlingSpreadXyzPct, OrNull(spread.v));
  Set(out, M::kJointOvershootPct, OrNull(joint_overshoot.v));
  Set(out, M::kContourErrorMaxM, OrNull(contour_max_, has_moves));
  mt["moves"] = moves;
}

void RunMetrics::PutForcePhases(nlohmann::json* out) const {
  nlohmann::json& mt = *out;
  const double ts = setup_.ts;
  using M = MetricId;
  // Force-torque phases (the seed's Figs. 4-6); top-level values are the worst over phases.
  nlohmann::json ft_phases = nlohmann::json::array();
  Worst f_os, f_sse, f_sse_abs, f_settle, f_after, f_rms, f_peak, f_rec, f_spread, t_os, t_sse,
      t_sse_abs, t_settle, t_after, t_rms, t_peak, t_rec, t_spread, ratio, c_f_peak, c_f_rec,
      c_t_peak, c_t_rec, fb_sf, fb_cf, fb_st, fb_ct, c_f_os, c_f_sse, c_f_settle, c_t_os,
      c_t_sse, c_t_settle;
  for (const ForceLog& fl : force_) {
    if (fl.samples == 0) continue;
    const VectorStepMetrics fm = fl.F.Result();
    const VectorStepMetrics tm = fl.T.Result();
    const std::optional<double> f_settle_s = Scaled(fm.settling_time_s, ts);
    const std::optional<double> t_settle_s = Scaled(tm.settling_time_s, ts);
    auto after = [&](const std::optional<double>& settle, long k_reach) {
      return SettleAfterSetpoint(settle, fl.k0, k_reach, ts);
    };
    const double n_fb = static_cast<double>(fl.samples);
    std::optional<double> r;
    if (f_settle_s && t_settle_s && *t_settle_s > 0) r = *f_settle_s / *t_settle_s;
    f_os.Add(fm.overshoot_pct), f_sse.Add(fm.steady_state_error_pct);
    f_sse_abs.Add(fm.steady_state_error_abs), f_settle.Add(f_settle_s);
    f_after.Add(after(fm.settling_time_s, fl.k_reach_F));
    f_rms.Add(fm.error_rms), f_peak.Add(fm.disturbance_peak);
    f_rec.Add(Scaled(fm.recovery_time_s, ts)), f_spread.Add(fm.axis_spread_pct);
    t_os.Add(tm.overshoot_pct), t_sse.Add(tm.steady_state_error_pct);
    t_sse_abs.Add(tm.steady_state_error_abs), t_settle.Add(t_settle_s);
    t_after.Add(after(tm.settling_time_s, fl.k_reach_T));
    t_rms.Add(tm.error_rms), t_peak.Add(tm.disturbance_peak);
    t_rec.Add(Scaled(tm.recovery_time_s, ts)), t_spread.Add(tm.axis_spread_pct);
    ratio.Add(r);
    // A phase that never settles (recovers) makes these "never" for the run.
    for (Worst* w : {&f_sse, &f_sse_abs, &f_settle, &f_after, &f_spread}) w->Never(fm.never_settles);
    for (Worst* w : {&t_sse, &t_sse_abs, &t_settle, &t_after, &t_spread}) w->Never(tm.never_settles);
    ratio.Never(fm.never_settles || tm.never_settles);
    f_rec.Never(fm.recovery_miss.has_value()), t_rec.Never(tm.recovery_miss.has_value());
    const VectorStepMetrics cfm = fl.true_F.Result(), ctm = fl.true_T.Result();
    for (Worst* w : {&c_f_sse, &c_f_settle}) w->Never(cfm.never_settles);
    for (Worst* w : {&c_t_sse, &c_t_settle}) w->Never(ctm.never_settles);
    c_f_os.Add(cfm.overshoot_pct), c_f_sse.Add(cfm.steady_state_error_pct);
    c_f_settle.Add(Scaled(cfm.settling_time_s, ts));
    c_t_os.Add(ctm.overshoot_pct), c_t_sse.Add(ctm.steady_state_error_pct);
    c_t_settle.Add(Scaled(ctm.settling_time_s, ts));
    if (fl.k_L >= 0) {
      const DisturbanceMetrics cf = fl.contact_F.Result(), ct = fl.contact_T.Result();
      c_f_peak.Add(cf.peak), c_f_rec.Add(Scaled(cf.recovery_s, ts));
      c_t_peak.Add(ct.peak), c_t_rec.Add(Scaled(ct.recovery_s, ts));
      c_f_rec.Never(cf.recovery_miss.has_value()), c_t_rec.Never(ct.recovery_miss.has_value());
    }
    if (!setup_.synthesised_sensor) {
      fb_sf.Add(std::sqrt(fl.sensor_err_f / n_fb));
      fb_st.Add(std::sqrt(fl.sensor_err_t / n_fb));
    }
    fb_cf.Add(std::sqrt(fl.computed_err_f / n_fb));
    fb_ct.Add(std::sqrt(fl.computed_err_t / n_fb));
    ft_phases.push_back(PhaseSummary(setup_.phases[fl.phase].name, fl.k0 * ts,
                                     OrNull(fl.k_L * ts, fl.k_L >= 0), fm, tm, ts));
  }
  const std::pair<MetricId, const Worst*> worst[] = {
      {M::kForceOvershootPct, &f_os},
      {M::kForceSteadyStateErrorPct, &f_sse},
      {M::kForceSteadyStateErrorAbsN, &f_sse_abs},
      {M::kForceSettlingTimeS, &f_settle},
      {M::kForceSettleAfterSetpointS, &f_after},
      {M::kForceErrorRmsN, &f_rms},
      {M::kForceDisturbancePeakN, &f_peak},
      {M::kForceRecoveryTimeS, &f_rec},
      {M::kForceAxisSettlingSpreadPct, &f_spread},
      {M::kTorqueOvershootPct, &t_os},
      {M::kTorqueSteadyStateErrorPct, &t_sse},
      {M::kTorqueSteadyStateErrorAbsNm, &t_sse_abs},
      {M::kTorqueSettlingTimeS, &t_settle},
      {M::kTorqueSettleAfterSetpointS, &t_after},
      {M::kTorqueErrorRmsNm, &t_rms},
      {M::kTorqueDisturbancePeakNm, &t_peak},
      {M::kTorqueRecoveryTimeS, &t_rec},
      {M::kTorqueAxisSettlingSpreadPct, &t_spread},
      {M::kForceTorqueSettlingRatio, &ratio},
      {M::kContactForceDisturbancePeakN, &c_f_peak},
      {M::kContactForceRecoveryTimeS, &c_f_rec},
      {M::kContactTorqueDisturbancePeakNm, &c_t_peak},
      {M::kContactTorqueRecoveryTimeS, &c_t_rec},
      {M::kContactForceOvershootPct, &c_f_os},
      {M::kContactForceSteadyStateErrorPct, &c_f_sse},
      {M::kContactForceSettlingTimeS, &c_f_settle},
      {M::kContactTorqueOvershootPct, &c_t_os},
      {M::kContactTorqueSteadyStateErrorPct, &c_t_sse},
      {M::kContactTorqueSettlingTimeS, &c_t_settle},
      {M::kFeedbackErrorSensorN, &fb_sf},
      {M::kFeedbackErrorComputedN, &fb_cf},
      {M::kFeedbackErrorSensorNm, &fb_st},
      {M::kFeedbackErrorComputedNm, &fb_ct},
  };
  for (const auto& [id, w] : worst) Set(out, id, OrNull(w->Get()));
  mt["force_phases"] = ft_phases;
}

}  // namespace ftlab
