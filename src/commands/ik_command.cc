#include "commands/ik_command.h"

#include <cmath>
#include <cstdio>

#include "common/errors.h"
#include "ik/ik_json.h"
#include "model/arm_model.h"
#include "orientation/rotation.h"

namespace ftlab {
namespace {

bool AllFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

bool IkCommandOptions::IsValid(std::string* why) const {
  std::string w;
  if (position.size() != 3) {
    w = "ik: pos needs 3 values (x, y, z in m), got " + std::to_string(position.size());
  } else if (!AllFinite(position)) {
    w = "ik: pos has a non-finite value";
  } else if (!seed.empty() && seed.size() != 6) {
    w = "ik: seed needs 6 joint values, got " + std::to_string(seed.size());
  } else if (!AllFinite(seed)) {
    w = "ik: seed has a non-finite value (expected 6 finite joint values)";
  } else if (!AllFinite(values)) {
    w = "ik: orient has a non-finite value";
  } else if (!(budget_ms > 0) || !std::isfinite(budget_ms)) {
    w = "ik: budget_ms " + std::to_string(budget_ms) + ": expected a number > 0";
  }
  if (why) *why = w;
  return w.empty();
}

std::string IkCommandResult::BriefReport() const {
  char line[160];
  std::snprintf(line, sizeof(line),
                "%s: position error %.3g m, orientation error %.3g rad, %d iterations",
                result.converged ? "converged" : "not converged", result.position_error_m,
                result.orientation_error_rad, result.iterations);
  return line;
}

IkCommandResult RunIkCommand(const IkCommandOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  ArmNames names;
  names.mjcf = o.model;
  names.tcp_site = o.site;
  const ArmModel arm = ArmModel::Load(names);
  const OrientationForm f = OrientationForm::Parse(o.form, o.extrinsic);
  IkTarget target;
  target.p_BT = Vec3(o.position[0], o.position[1], o.position[2]);
  target.R_BT = FormToMatrix(f, o.values, o.degrees);
  IkOptions options;
  options.derivatives = ParseIkDerivatives(o.mode);
  options.form = o.residual.empty() ? DefaultIkResidualForm(f) : ParseIkResidualForm(o.residual);
  options.time_budget_s = o.budget_ms * 1e-3;
  Vec6 seed;
  for (size_t i = 0; i < o.seed.size(); ++i) seed[i] = o.seed[i] * (o.degrees ? M_PI / 180 : 1);
  IkSolver solver(arm);
  IkCommandResult out;
  out.result = solver.Solve(target, o.seed.empty() ? nullptr : &seed, options);
  out.json = IkResultJson(out.result, arm, options);
  return out;
}

}  // namespace ftlab
