#include "control/builtin_laws.h"

#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace ftlab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Type = LawParam::Type;

// One declared parameter bound to the member of the law's typed parameters it sets.
template <class P>
struct Binding {
  LawParam param;
  double* (*number)(P&) = nullptr;
  bool* (*flag)(P&) = nullptr;
  Vec6* (*joints)(P&) = nullptr;
};

template <class P>
Binding<P> Number(std::string name, std::string unit, double* (*member)(P&), std::string meaning,
                  bool positive = false) {
  Binding<P> b;
  b.param = {std::move(name), std::move(unit), 0.0, 0.0, kInf, std::move(meaning)};
  b.param.min_open = positive;
  b.number = member;
  return b;
}

template <class P>
Binding<P> Flag(std::string name, bool* (*member)(P&), std::string meaning) {
  Binding<P> b;
  b.param = {std::move(name), "", 0.0, 0.0, 1.0, std::move(meaning), Type::kFlag};
  b.flag = member;
  return b;
}

template <class P>
Binding<P> Joints(std::string name, std::string unit, Vec6* (*member)(P&), std::string meaning) {
  Binding<P> b;
  b.param = {std::move(name), std::move(unit), 0.0, 0.0, kInf, std::move(meaning), Type::kJoints};
  b.joints = member;
  return b;
}

// The declarations with their defaults, taken from the typed struct's own (once).
template <class P>
std::vector<LawParam> Declare(const std::vector<Binding<P>>& bindings) {
  P d;
  std::vector<LawParam> out;
  for (const Binding<P>& b : bindings) {
    LawParam p = b.param;
    if (b.number) p.def = *b.number(d);
    if (b.flag) p.def = *b.flag(d) ? 1.0 : 0.0;
    if (b.joints) {
      p.def = (*b.joints(d))[0];
      if (!b.joints(d)->isConstant(p.def))
        throw std::logic_error(p.name + ": defaults differ by joint");
    }
    out.push_back(std::move(p));
  }
  return out;
}

template <class P>
P Bind(const std::vector<Binding<P>>& bindings, const LawParams& values) {
  P out;
  for (const Binding<P>& b : bindings) {
    if (b.number) *b.number(out) = values.at(b.param.name);
    if (b.flag) *b.flag(out) = values.at(b.param.name) != 0.0;
    if (b.joints) {
      for (int i = 0; i < 6; ++i) (*b.joints(out))[i] = values.at(JointParamName(b.param.name, i));
    }
  }
  return out;
}

const std::vector<Binding<JointPdGains>>& JointPdBindings() {
  using G = JointPdGains;
  static const auto* b = new std::vector<Binding<G>>{
      Joints<G>(
          "kp", "N·m/rad", [](G& g) { return &g.kp; }, "stiffness per joint (6)"),
      Joints<G>(
          "kd", "N·m·s/rad", [](G& g) { return &g.kd; }, "damping per joint (6)"),
      Flag<G>(
          "bias_compensation", [](G& g) { return &g.bias_compensation; },
          "adds MuJoCo's gravity and Coriolis torques `qfrc_bias`"),
  };
  return *b;
}

const std::vector<Binding<PositionGains>>& JointPidBindings() {
  using G = PositionGains;
  static const auto* b = new std::vector<Binding<G>>{
      Number<G>(
          "bandwidth", "rad/s", [](G& g) { return &g.bandwidth; },
          "ω: k_d = 3ω, k_p = 3ω², k_i = ω³", true),
      Number<G>(
          "derivative_filter", "s", [](G& g) { return &g.derivative_filter; },
          "derivative low-pass time constant"),
      Flag<G>(
          "inertia_compensation", [](G& g) { return &g.inertia_compensation; },
          "τ* = M(q)·u + bias; false: diag(M)·u + bias"),
  };
  return *b;
}

// A PID's four gains, `group.kp` .. `group.tf`, bound through `pid`.
template <PidGains FtRegulatorGains::*pid>
void AddPid(const std::string& group, std::vector<Binding<FtLawParams>>* b) {
  using P = FtLawParams;
  b->push_back(Number<P>(
      group + ".kp", "", [](P& p) { return &(p.gains.*pid).kp; }, "proportional gain"));
  b->push_back(Number<P>(
      group + ".ki", "1/s", [](P& p) { return &(p.gains.*pid).ki; }, "integral gain"));
  b->push_back(Number<P>(
      group + ".kd", "s", [](P& p) { return &(p.gains.*pid).kd; }, "derivative gain"));
  b->push_back(Number<P>(
      group + ".tf", "s", [](P& p) { return &(p.gains.*pid).tf; },
      "derivative filter time constant"));
}

const std::vector<Binding<FtLawParams>>& FtPidBindings() {
  using P = FtLawParams;
  static const auto* b = [] {
    auto* v = new std::vector<Binding<P>>;
    AddPid<&FtRegulatorGains::force>("force", v);
    AddPid<&FtRegulatorGains::torque>("torque", v);
    v->insert(
        v->end(),
        {Flag<P>(
             "feedforward", [](P& p) { return &p.gains.feedforward; },
             "J^T·(shaped) setpoint feed-forward"),
         Number<P>(
             "reference_time_constant", "s", [](P& p) { return &p.gains.reference_time_constant; },
             "τ_m: the force response to a J^T command modelled as 1/(τ_m s+1)²; 0 = plain "
             "eq. 13"),
         Number<P>(
             "response_time_constant", "s", [](P& p) { return &p.gains.response_time_constant; },
             "τ_d: the desired response 1/(τ_d s+1)²"),
         Number<P>(
             "translational_damping", "N·s/m", [](P& p) { return &p.translational_damping; },
             "Cartesian damping (zero at rest)"),
         Number<P>(
             "rotational_damping", "N·m·s/rad", [](P& p) { return &p.rotational_damping; },
             "Cartesian angular damping"),
         Number<P>(
             "orientation_stiffness", "N·m/rad", [](P& p) { return &p.orientation_stiffness; },
             "holds the start orientation in rotations the environment leaves free (a "
             "point contact)"),
         Number<P>(
             "approach_stiffness", "N/m", [](P& p) { return &p.approach_stiffness; },
             "K_a: before the touch U_F = D_t (v_p − v) + K_a ∫(v_p − v) dt on the lag "
             "behind the approach's planned advance, so dry joint friction cannot stall it"),
         Number<P>(
             "approach_joint_stiffness", "N·m/rad",
             [](P& p) { return &p.approach_joint_stiffness; },
             "K_q: before the touch each joint pushes with a critically damped PD on its own "
             "lag behind the planned advance, τ = K_q ∫(q̇_p − q̇) dt + 2√(K_q M_jj)(q̇_p − "
             "q̇) with q̇_p = J⁻¹(v_p; 0), commanded as the wrench J⁻ᵀτ, so each joint "
             "breaks its own stiction"),
         Number<P>(
             "path_stiffness", "N/m", [](P& p) { return &p.path_stiffness; },
             "with motion: K_p of the motion directions' PD + I, K_p (e + K_i ∫e_across) + "
             "`translational_damping` (v_p − v)"),
         Number<P>(
             "path_integral", "1/s", [](P& p) { return &p.path_integral; },
             "with motion: K_i, the integral across the path while it moves (all of the "
             "error at rest)"),
         Flag<P>(
             "inertial_decoupling", [](P& p) { return &p.inertial_decoupling; },
             "with motion: subtract from the normal command the push c^T L W / c^T L c that "
             "the net wrench outside the force axis, W = (P_t (U_F − F_r); U_T − T_r), gives "
             "along n through the arm's inertia (L = J M⁻¹ Jᵀ, c = (n; 0)); only while n · "
             "F_r ≥ |F_p| / 2")});
    return v;
  }();
  return *b;
}

}  // namespace

LawFactory JointPdLawFactory() {
  return {"joint_pd", "joint PD to a fixed target with gravity and Coriolis feed-forward",
          {"joint_pd"}, Declare(JointPdBindings()), [](const LawParams& p, double) {
            return std::make_unique<JointPdLaw>(JointPdGainsFrom(p));
          }};
}

LawFactory JointPidLawFactory() {
  return {"joint_pid",
          "digital PID joint regulators with inverse-dynamics feed-forward (TDigital PID-RP)",
          {"move", "hold"}, Declare(JointPidBindings()), [](const LawParams& p, double dt) {
            return std::make_unique<JointPidLaw>(PositionGainsFrom(p), dt);
          }};
}

LawFactory FtPidLawFactory() {
  return {"ft_pid", "the seed's force-torque control: 3-D PIDs through J^T (Digital PID-F, PID-T)",
          {"force_torque"}, Declare(FtPidBindings()), [](const LawParams& p, double dt) {
            return std::make_unique<ForceTorquePidLaw>(FtLawParamsFrom(p, dt));
          }};
}

JointPdGains JointPdGainsFrom(const LawParams& params) { return Bind(JointPdBindings(), params); }

PositionGains PositionGainsFrom(const LawParams& params) {
  return Bind(JointPidBindings(), params);
}

FtLawParams FtLawParamsFrom(const LawParams& params, double ts) {
  FtLawParams p = Bind(FtPidBindings(), params);
  p.gains.force.ts = ts;
  p.gains.torque.ts = ts;
  return p;
}

LawParams DefaultParams(const LawFactory& factory) {
  LawParams out;
  for (const LawParam& p : factory.params) {
    if (p.type == LawParam::Type::kJoints) {
      for (int i = 0; i < 6; ++i) out[JointParamName(p.name, i)] = p.def;
    } else {
      out[p.name] = p.def;
    }
  }
  return out;
}

const LawRegistry& TaskLaws() {
  static const auto* r = [] {
    auto* registry = new LawRegistry;
    registry->Add(JointPdLawFactory());
    registry->Add(JointPidLawFactory());
    registry->Add(FtPidLawFactory());
    return registry;
  }();
  return *r;
}

const std::string& BuiltInLawFor(const std::string& task) {
  for (const std::string& name : TaskLaws().Names()) {
    const LawFactory* f = TaskLaws().Find(name);
    for (const std::string& t : f->tasks) {
      if (t == task) return f->name;
    }
  }
  throw std::logic_error("no task law serves the task '" + task + "'");
}

}  // namespace ftlab
