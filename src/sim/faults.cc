#include "sim/faults.h"

#include <cstdio>

#include "model/mujoco_errors.h"

namespace ftlab {

FaultMonitor::FaultMonitor(const Scenario& s, const ArmModel& arm, const mjData* d)
    : arm_(arm), max_joint_speed_(s.max_joint_speed), sensor_(s.sensor) {
  for (int w = 0; w < mjNWARNING; ++w) warnings_before_[w] = d->warning[w].number;
}

std::string FaultMonitor::CheckState(const ArmState& state) const {
  if (!state.q.allFinite() || !state.qd.allFinite()) return "non-finite joint state";
  if (max_joint_speed_ <= 0) return "";
  Eigen::Index j = 0;
  const double qd_max = state.qd.cwiseAbs().maxCoeff(&j);
  if (qd_max <= max_joint_speed_) return "";
  char buf[200];
  std::snprintf(buf, sizeof(buf),
                "joint '%s' overspeed: |qd| = %.3g rad/s > physics.max_joint_speed %.3g",
                arm_.joint_names()[j].c_str(), qd_max, max_joint_speed_);
  return buf;
}

std::string FaultMonitor::CheckSensor(const Wrench& raw) const {
  if (!arm_.has_ft_sensor()) return "";
  const double f = raw.f.cwiseAbs().maxCoeff(), tq = raw.t.cwiseAbs().maxCoeff();
  const bool over_f = sensor_.force_range > 0 && f > sensor_.force_range;
  const bool over_t = sensor_.torque_range > 0 && tq > sensor_.torque_range;
  if (!over_f && !over_t) return "";
  char buf[200];
  std::snprintf(buf, sizeof(buf), "FT sensor overload: |%s| = %.4g %s > sensor.%s %.4g",
                over_f ? "F" : "T", over_f ? f : tq, over_f ? "N" : "N*m",
                over_f ? "force_range" : "torque_range",
                over_f ? sensor_.force_range : sensor_.torque_range);
  return buf;
}

std::string FaultMonitor::CheckWarnings(const mjData* d) const {
  static const char* kNames[mjNWARNING] = {"inertia", "contact buffer full",
                                           "constraint buffer full", "visual geom buffer full",
                                           "bad qpos", "bad qvel", "bad qacc", "bad ctrl"};
  for (int w = 0; w < mjNWARNING; ++w) {
    if (w == mjWARN_VGEOMFULL) continue;  // rendering only
    if (d->warning[w].number > warnings_before_[w]) {
      const std::string text = LastMujocoWarning();
      return std::string("MuJoCo warning '") + kNames[w] + "'" + (text.empty() ? "" : ": " + text);
    }
  }
  return "";
}

}  // namespace ftlab
