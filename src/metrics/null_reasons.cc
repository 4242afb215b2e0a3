// Why a timed metric is null when it does apply: the signal never settled (recovered) within
// its window (docs/metrics.md: "null plus a failed check wherever a bound asks for it, and the
// reason in metrics.json").
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "metrics/metric_names.h"
#include "metrics/run_metrics.h"

namespace ftlab {
namespace {

// "F_r's z" / "|F_r - F_1|": the signal a miss is on.
std::string Signal(const char* name, int axis) {
  if (axis < 0) return std::string("|") + name + " - " + name[0] + "_1|";
  return std::string(name) + "'s " + "xyz"[axis];
}

std::string Why(const char* what, const std::string& phase, const std::string& signal,
                const BandMiss& m, double ts, const char* unit) {
  char buf[400];
  std::snprintf(buf, sizeof(buf),
                "never %s in phase '%s': %s was %.4g %s from its final value at the window's end "
                "(t = %.4f s), outside its band of %.4g %s since t = %.4f s",
                what, phase.c_str(), signal.c_str(), m.error, unit, m.t_end * ts, m.band, unit,
                m.t_left * ts);
  return buf;
}

}  // namespace

std::map<std::string, std::string> RunMetrics::NullReasons() const {
  using M = MetricId;
  const double ts = setup_.ts;
  std::map<std::string, std::string> out;  // the first phase's reason stands for the run
  auto put = [&](const std::vector<M>& ids, const std::string& why) {
    for (M id : ids) out.emplace(MetricName(id), why);
  };
  for (const ForceLog& fl : force_) {
    if (fl.samples == 0) continue;
    const std::string& phase = setup_.phases[fl.phase].name;
    struct Path {
      VectorStepMetrics m;
      const char* name;
      const char* unit;
      std::vector<M> settle, recover;  // the metrics a miss makes null
    };
    const Path paths[] = {
        {fl.F.Result(),
         "F_r",
         "N",
         {M::kForceSettlingTimeS, M::kForceSettleAfterSetpointS, M::kForceSteadyStateErrorPct,
          M::kForceSteadyStateErrorAbsN, M::kForceAxisSettlingSpreadPct,
          M::kForceTorqueSettlingRatio},
         {M::kForceRecoveryTimeS}},
        {fl.T.Result(),
         "T_r",
         "N*m",
         {M::kTorqueSettlingTimeS, M::kTorqueSettleAfterSetpointS, M::kTorqueSteadyStateErrorPct,
          M::kTorqueSteadyStateErrorAbsNm, M::kTorqueAxisSettlingSpreadPct,
          M::kForceTorqueSettlingRatio},
         {M::kTorqueRecoveryTimeS}},
        {fl.true_F.Result(),
         "F_true",
         "N",
         {M::kContactForceSettlingTimeS, M::kContactForceSteadyStateErrorPct},
         {}},
        {fl.true_T.Result(),
         "T_true",
         "N*m",
         {M::kContactTorqueSettlingTimeS, M::kContactTorqueSteadyStateErrorPct},
         {}},
    };
    for (const Path& p : paths) {
      if (p.m.settling_miss) {
        put(p.settle, Why("settles", phase, Signal(p.name, p.m.settling_miss->axis),
                          *p.m.settling_miss, ts, p.unit));
      }
      if (p.m.recovery_miss) {
        put(p.recover, Why("recovers from the load", phase, Signal(p.name, -1), *p.m.recovery_miss,
                           ts, p.unit));
      }
    }
    if (fl.k_L < 0) continue;
    const DisturbanceMetrics cf = fl.contact_F.Result(), ct = fl.contact_T.Result();
    if (cf.recovery_miss) {
      put({M::kContactForceRecoveryTimeS},
          Why("recovers from the load", phase, Signal("F_true", -1), *cf.recovery_miss, ts, "N"));
    }
    if (ct.recovery_miss) {
      put({M::kContactTorqueRecoveryTimeS},
          Why("recovers from the load", phase, Signal("T_true", -1), *ct.recovery_miss, ts, "N*m"));
    }
  }
  for (const MoveLog& w : moves_) {
    if (w.acc.empty()) continue;
    const PositioningMetrics pm = w.acc.Result();
    for (int c = 0; c < 3; ++c) {
      if (!pm.settling_miss_xyz[c]) continue;
      out.emplace("settling_time_xyz_s", Why("settles", setup_.phases[w.phase].name,
                                             Signal("tcp", c), *pm.settling_miss_xyz[c], ts, "m"));
    }
  }
  for (const Part& p : parts_) out.merge(p.acc->NullReasons());
  return out;
}

}  // namespace ftlab
