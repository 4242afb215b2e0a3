#include "sim/timeseries_log.h"

#include <algorithm>
#include <limits>

#include "ops/registry.h"
#include "orientation/rotation.h"

namespace ftlab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> Joints(const std::string& base) {
  std::vector<std::string> n;
  for (int i = 1; i <= 6; ++i) n.push_back(base + std::to_string(i));
  return n;
}
std::vector<std::string> Axes(const std::string& base) { return {base + "x", base + "y", base + "z"}; }

template <int N, typename V>
void Put(const V& v, double* out) {
  for (int i = 0; i < N; ++i) out[i] = v[i];
}

// The regulated feedback, in force phases only (no wrench is regulated elsewhere).
Wrench Regulated(const Sample& s) {
  if (s.kind == TaskKind::kForceTorque) return s.feedback;
  return {Vec3::Constant(kNaN), Vec3::Constant(kNaN)};
}
Vec3 SetF(const Sample& s) { return s.kind == TaskKind::kForceTorque ? s.F_p : Vec3::Constant(kNaN); }
Vec3 SetT(const Sample& s) { return s.kind == TaskKind::kForceTorque ? s.T_p : Vec3::Constant(kNaN); }

}  // namespace

const std::vector<ColumnGroup>& LogColumnGroups() {
  static const std::vector<ColumnGroup> kGroups = {
      {{"t"}, "s", [](const Sample& s, double* o) { o[0] = s.t; }},
      {{"phase"}, "", [](const Sample& s, double* o) { o[0] = s.phase; }},
      {Joints("q"), "rad", [](const Sample& s, double* o) { Put<6>(s.q, o); }},
      {Joints("qd"), "rad/s", [](const Sample& s, double* o) { Put<6>(s.qd, o); }},
      {Joints("tau"), "N*m", [](const Sample& s, double* o) { Put<6>(s.tau_cmd, o); }},
      {Joints("q_ref"), "rad", [](const Sample& s, double* o) { Put<6>(s.q_ref, o); }},
      {Joints("q_err"), "rad", [](const Sample& s, double* o) { Put<6>(s.q_err, o); }},
      {{"tcp_x", "tcp_y", "tcp_z"}, "m", [](const Sample& s, double* o) { Put<3>(s.p_BT, o); }},
      {{"tcp_roll", "tcp_pitch", "tcp_yaw"}, "rad",
       [](const Sample& s, double* o) { Put<3>(MatrixToRpy(s.R_BT), o); }},
      {Axes("F_B"), "N", [](const Sample& s, double* o) { Put<3>(s.f_B, o); }},
      {Axes("T_B"), "N*m", [](const Sample& s, double* o) { Put<3>(s.tau_B, o); }},
      {Axes("load_F_W"), "N", [](const Sample& s, double* o) { Put<3>(s.load_f_W, o); }},
      {Axes("load_T_W"), "N*m", [](const Sample& s, double* o) { Put<3>(s.load_t_W, o); }},
      {Joints("tau_act"), "N*m", [](const Sample& s, double* o) { Put<6>(s.tau_act, o); }},
      {Joints("i"), "A", [](const Sample& s, double* o) { Put<6>(s.current, o); }},
      {Joints("u"), "V", [](const Sample& s, double* o) { Put<6>(s.voltage, o); }},
      {Joints("tau_ikine"), "N*m", [](const Sample& s, double* o) { Put<6>(s.tau_ikine, o); }},
      {Joints("tau_load"), "N*m", [](const Sample& s, double* o) { Put<6>(s.tau_load, o); }},
      {{"tcp_ref_x", "tcp_ref_y", "tcp_ref_z"}, "m",
       [](const Sample& s, double* o) { Put<3>(s.p_ref, o); }},
      // Force-torque control (B, the wrench the tool exerts on the environment, about the TCP).
      {Axes("F_p"), "N", [](const Sample& s, double* o) { Put<3>(SetF(s), o); }},
      {Axes("T_p"), "N*m", [](const Sample& s, double* o) { Put<3>(SetT(s), o); }},
      {Axes("F_r"), "N", [](const Sample& s, double* o) { Put<3>(Regulated(s).f, o); }},
      {Axes("T_r"), "N*m", [](const Sample& s, double* o) { Put<3>(Regulated(s).t, o); }},
      {Axes("F_sensor"), "N", [](const Sample& s, double* o) { Put<3>(s.sensor.f, o); }},
      {Axes("T_sensor"), "N*m", [](const Sample& s, double* o) { Put<3>(s.sensor.t, o); }},
      {Axes("F_computed"), "N", [](const Sample& s, double* o) { Put<3>(s.computed.f, o); }},
      {Axes("T_computed"), "N*m", [](const Sample& s, double* o) { Put<3>(s.computed.t, o); }},
      {Axes("F_true"), "N", [](const Sample& s, double* o) { Put<3>(s.truth.f, o); }},
      {Axes("T_true"), "N*m", [](const Sample& s, double* o) { Put<3>(s.truth.t, o); }},
      {Axes("F_tool_inertia"), "N", [](const Sample& s, double* o) { Put<3>(s.tool_inertia.f, o); }},
      {Axes("T_tool_inertia"), "N*m",
       [](const Sample& s, double* o) { Put<3>(s.tool_inertia.t, o); }},
      {Axes("dF"), "N", [](const Sample& s, double* o) { Put<3>(SetF(s) - Regulated(s).f, o); }},
      {Axes("dT"), "N*m", [](const Sample& s, double* o) { Put<3>(SetT(s) - Regulated(s).t, o); }},
      {{"F_mod"}, "N", [](const Sample& s, double* o) { o[0] = Regulated(s).f.norm(); }},
      {{"T_mod"}, "N*m", [](const Sample& s, double* o) { o[0] = Regulated(s).t.norm(); }},
      {{"dF_mod"}, "N", [](const Sample& s, double* o) { o[0] = (SetF(s) - Regulated(s).f).norm(); }},
      {{"dT_mod"}, "N*m", [](const Sample& s, double* o) { o[0] = (SetT(s) - Regulated(s).t).norm(); }},
      {{"in_contact"}, "", [](const Sample& s, double* o) { o[0] = s.touched ? 1.0 : 0.0; }},
      // What an independent recomputation of the metrics needs beside the signals above.
      {Axes("W_tool_B"), "N", [](const Sample& s, double* o) { Put<3>(s.weight_B, o); }},
      {{"goal_x", "goal_y", "goal_z"}, "m",
       [](const Sample& s, double* o) { Put<3>(s.has_goal ? s.p_goal : Vec3::Constant(kNaN), o); }},
      {{"goal_roll", "goal_pitch", "goal_yaw"}, "rad",
       [](const Sample& s, double* o) {
         Put<3>(s.has_goal ? s.rpy_goal : Vec3::Constant(kNaN), o);
       }},
      {{"loads_settled"}, "", [](const Sample& s, double* o) { o[0] = s.loads_settled ? 1.0 : 0.0; }},
      // Ground truth of the tool's contacts (MuJoCo's contact list; NaN point/normal without one).
      {{"contact_x", "contact_y", "contact_z"}, "m",
       [](const Sample& s, double* o) { Put<3>(s.contact.point_B, o); }},
      {{"contact_nx", "contact_ny", "contact_nz"}, "",
       [](const Sample& s, double* o) { Put<3>(s.contact.normal_B, o); }},
      {Axes("F_contact"), "N", [](const Sample& s, double* o) { Put<3>(s.contact.force_B, o); }},
      {{"F_contact_n"}, "N", [](const Sample& s, double* o) { o[0] = s.contact.normal_force; }},
      {{"F_contact_t"}, "N", [](const Sample& s, double* o) { o[0] = s.contact.tangential_force; }},
      {{"n_contacts"}, "", [](const Sample& s, double* o) { o[0] = s.contact.count; }},
      {{"t_touch"}, "s", [](const Sample& s, double* o) { o[0] = s.t_touch; }},
  };
  return kGroups;
}

std::vector<Column> LogColumns() {
  std::vector<Column> c;
  for (const ColumnGroup& g : LogColumnGroups()) {
    for (const std::string& n : g.names) c.push_back({n, g.unit});
  }
  for (const ops::PartColumn& p : ops::PartColumns()) c.push_back({p.name, p.unit});
  return c;
}

TimeseriesLog::TimeseriesLog(const std::string& path, int decimation, TimeseriesTable* table)
    : writer_(path.empty() ? nullptr : std::make_unique<TimeseriesWriter>(path, LogColumns())),
      table_(table),
      decimation_(decimation),
      row_(LogColumns().size()),
      parts_(ops::PartColumns().size()) {
  if (table_) table_->columns = LogColumns();
}

void TimeseriesLog::OnSample(const Sample& s) {
  if (s.k % decimation_ != 0) return;
  double* r = row_.data();
  for (const ColumnGroup& g : LogColumnGroups()) {
    g.get(s, r);
    r += g.names.size();
  }
  std::copy(s.parts.begin(), s.parts.begin() + parts_, r);  // the parts' slots, in order
  if (writer_) writer_->WriteRow(row_.data());
  if (table_) table_->values.insert(table_->values.end(), row_.begin(), row_.end());
}

void WriteTimeseriesCsv(const std::string& path, const TimeseriesTable& table) {
  TimeseriesWriter w(path, table.columns);
  const size_t n = table.columns.size();
  for (size_t i = 0; i < table.rows(); ++i) w.WriteRow(table.values.data() + i * n);
  w.Commit();
}

}  // namespace ftlab
