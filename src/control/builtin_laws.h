// ftlab's built-in laws as factories with typed parameters, exactly as users' laws are made: the
// parameters are LawParams (a phase's `gains:`, or a joint_pd phase's kp / kd), declared once
// here with unit, default, range and meaning; the scenario's keys, the reference and the laws'
// typed parameter structs all derive from these declarations. Pure math.
#pragma once

#include "control/law_registry.h"
#include "control/laws.h"

namespace ftlab {

/// "joint_pd" (task joint_pd): kp, kd (per joint) and bias_compensation.
LawFactory JointPdLawFactory();
/// "joint_pid" (tasks move, hold): bandwidth, derivative_filter, inertia_compensation.
LawFactory JointPidLawFactory();
/// "ft_pid" (task force_torque): force.{kp,ki,kd,tf}, torque.{...}, the reference model,
/// the damping and the stiffnesses of FtLawParams.
LawFactory FtPidLawFactory();

/// The typed parameters from `params`, which has every parameter the factory declares (a
/// missing one is a program error: std::out_of_range).
JointPdGains JointPdGainsFrom(const LawParams& params);
PositionGains PositionGainsFrom(const LawParams& params);
/// `ts`: the controller period the PIDs sample at (s).
FtLawParams FtLawParamsFrom(const LawParams& params, double ts);

/// Every declared parameter at its default.
LawParams DefaultParams(const LawFactory& factory);

/// The task laws (joint_pd, joint_pid, ft_pid), one registry for the process.
const LawRegistry& TaskLaws();

/// The name of the task law serving `task` ("joint_pd" -> "joint_pd", "move" / "hold" ->
/// "joint_pid", "force_torque" -> "ft_pid", from the factories' own `tasks`): the scenario's
/// default for `law:`. Throws std::logic_error for a task no task law serves.
const std::string& BuiltInLawFor(const std::string& task);

}  // namespace ftlab
