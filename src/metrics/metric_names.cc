#include "metrics/metric_names.h"

namespace ftlab {

const std::vector<MetricInfo>& KnownMetrics() {
  static const std::vector<MetricInfo> kMetrics = {
      {"joint_error_max_rad", "rad",
       "max over time and joints of |q_ref - q|"},
      {"joint_error_rms_rad", "rad",
       "max over joints of the RMS of q_ref - q over the run"},
      {"joint_error_final_rad", "rad",
       "max over joints of |q_ref - q| at the last sample"},
      {"tcp_drift_max_m", "m",
       "max distance of the TCP from its initial position"},
      {"tcp_drift_final_m", "m",
       "distance of the TCP from its initial position at the end"},
      {"tcp_disturbance_peak_m", "m",
       "max TCP displacement from its position at the first load's start, until the next event"},
      {"position_error_final_m", "m",
       "final |P_p - P| of the TCP against the final commanded pose (null without one)"},
      {"orientation_error_final_rad", "rad",
       "final rotation angle between the TCP and the final commanded pose"},
      {"position_overshoot_pct", "%",
       "TCP overshoot, max over the stepping axes X, Y, Z"},
      {"settling_spread_xyz_pct", "%",
       "(max - min) / max of the per-axis 2% settling times"},
      {"joint_overshoot_pct", "%",
       "joint overshoot, max over the stepping joints"},
      {"contour_error_max_m", "m",
       "max distance of the TCP from the planned path"},
      {"ikine_ft_error_Nm", "N*m",
       "RMS (max over joints) of J^T W_L (ikine-FT) minus the measured load torques, loads settled"},
      {"joint_torque_max_Nm", "N*m",
       "max over time and joints of |commanded joint torque|"},
      {"sensor_force_final_N", "N",
       "mean |raw FT sensor force| over the last 10% of the run (tool weight at rest)"},
      {"tool_weight_error_N", "N",
       "mean |F_sensor - tool weight| over the last 10% of the run (static check of the sensor)"},
      {"force_overshoot_pct", "%",
       "force overshoot, max over stepping components"},
      {"force_steady_state_error_pct", "%",
       "100 mean|F_r - F_p| (last 10% settled) / |F_p|"},
      {"force_settling_time_s", "s",
       "2% settling of the force from contact (or its step)"},
      {"force_error_rms_N", "N",
       "RMS of |F_r - F_p| over the force phase"},
      {"force_disturbance_peak_N", "N",
       "max |F_r - F_p| after the load at t_L"},
      {"force_recovery_time_s", "s",
       "from t_L until |F_r - F_p| stays within 2% of |Force_L|"},
      {"force_axis_settling_spread_pct", "%",
       "(max - min)/max of the per-axis force settling"},
      {"torque_overshoot_pct", "%",
       "torque overshoot, max over stepping components"},
      {"torque_steady_state_error_pct", "%",
       "100 mean|T_r - T_p| (last 10% settled) / |T_p|"},
      {"torque_settling_time_s", "s",
       "2% settling of the torque"},
      {"torque_error_rms_Nm", "N*m",
       "RMS of |T_r - T_p| over the phase"},
      {"torque_disturbance_peak_Nm", "N*m",
       "max |T_r - T_p| after the load at t_L"},
      {"torque_recovery_time_s", "s",
       "from t_L until |T_r - T_p| stays within 2% of the band"},
      {"torque_axis_settling_spread_pct", "%",
       "(max - min)/max of the per-axis torque settling"},
      {"force_torque_settling_ratio", "",
       "force settling time / torque settling time"},
      {"feedback_error_sensor_N", "N",
       "RMS |F_sensor - F_true| over the contact phase"},
      {"feedback_error_computed_N", "N",
       "RMS |F_computed - F_true| over the contact phase"},
      {"feedback_error_sensor_Nm", "N*m",
       "RMS |T_sensor - T_true| over the contact phase"},
      {"feedback_error_computed_Nm", "N*m",
       "RMS |T_computed - T_true| over the contact phase"},
      {"force_steady_state_error_abs_N", "N",
       "mean|F_r - F_p| over the last 10% of the settled window (the _pct form's twin)"},
      {"torque_steady_state_error_abs_Nm", "N*m",
       "mean|T_r - T_p| over the last 10% of the settled window (the _pct form's twin)"},
      {"force_settle_after_setpoint_s", "s",
       "force settling measured from the sample at which the program F_p reaches its final value"},
      {"torque_settle_after_setpoint_s", "s",
       "torque settling measured from the sample at which the program T_p reaches its final value"},
      {"contact_force_disturbance_peak_N", "N",
       "max |F_true - F_p| after the load at t_L: what the workpiece feels (physics)"},
      {"contact_force_recovery_time_s", "s",
       "from t_L until |F_true - F_p| stays within the force recovery band"},
      {"contact_torque_disturbance_peak_Nm", "N*m",
       "max |T_true - T_p| after the load at t_L (physics)"},
      {"contact_torque_recovery_time_s", "s",
       "from t_L until |T_true - T_p| stays within the torque recovery band"},
  };
  static_assert(static_cast<int>(MetricId::kCount) > 0);
  return kMetrics;
}

const char* MetricName(MetricId id) { return KnownMetrics()[static_cast<size_t>(id)].name; }

bool IsKnownMetric(const std::string& name) {
  for (const auto& m : KnownMetrics()) {
    if (name == m.name) return true;
  }
  return false;
}

}  // namespace ftlab
