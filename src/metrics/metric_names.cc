#include "metrics/metric_names.h"

namespace ftlab {

const std::vector<MetricInfo>& KnownMetrics() {
  static const std::vector<MetricInfo> kMetrics = {
      {"joint_error_max_rad", "rad", "max over time and joints of |q_ref - q|"},
      {"joint_error_rms_rad", "rad", "max over joints of the RMS of q_ref - q over the run"},
      {"joint_error_final_rad", "rad", "max over joints of |q_ref - q| at the last sample"},
      {"tcp_drift_max_m", "m", "max distance of the TCP from its initial position"},
      {"tcp_drift_final_m", "m", "distance of the TCP from its initial position at the end"},
      {"tcp_disturbance_peak_m", "m",
       "max TCP displacement from its position at the first load's start, until the next event"},
      {"position_error_final_m", "m",
       "final |P_p - P| of the TCP against the final commanded pose (null without one)"},
      {"orientation_error_final_rad", "rad",
       "final rotation angle between the TCP and the final commanded pose"},
      {"position_overshoot_pct", "%", "TCP overshoot, max over the stepping axes X, Y, Z"},
      {"settling_spread_xyz_pct", "%", "(max - min) / max of the per-axis 2% settling times"},
      {"joint_overshoot_pct", "%", "joint overshoot, max over the stepping joints"},
      {"contour_error_max_m", "m", "max distance of the TCP from the planned path"},
      {"ikine_ft_error_Nm", "N*m",
       "RMS (max over joints) of J^T W_L (ikine-FT) minus the measured load torques, loads settled"},
      {"joint_torque_max_Nm", "N*m", "max over time and joints of |commanded joint torque|"},
      {"sensor_force_final_N", "N",
       "mean |raw FT sensor force| over the last 10% of the run (tool weight at rest)"},
      {"tool_weight_error_N", "N",
       "mean |F_sensor - tool weight| over the last 10% of the run (static check of the sensor)"},
  };
  return kMetrics;
}

bool IsKnownMetric(const std::string& name) {
  for (const auto& m : KnownMetrics()) {
    if (name == m.name) return true;
  }
  return false;
}

}  // namespace ftlab
