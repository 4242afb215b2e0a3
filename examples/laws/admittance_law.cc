// An example users' control law, built outside src/ against ftlab's law interface only
// (control/control_law.h, control/law_registry.h): admittance (damping) force control.
//
// The force error commands a TCP velocity, v_r = K_a (e + K_i * integral of e), e = F_p - F_r (the
// admittance, with an optional integral against constant disturbances), and a Cartesian damper
// tracks it on top of the force feed-forward:
//   U_F = F_p + D (v_r - v)                 in contact
//   U_F = D (v_p - v)                       before the touch (the task's approach velocity)
//   U_T = T_p - D_r w + K_o log(R_hold R^T) (orientation held where the contact leaves it free)
// At rest v = 0, so the contact sees F = U_F = F_p + D K_a (F_p - F), i.e. F = F_p: no integral is
// needed for a still contact, and D K_a is the loop's dimensionless proportional gain.
#include <Eigen/Geometry>

#include "control/law_registry.h"

namespace {

class AdmittanceLaw : public ftlab::ControlLaw {
 public:
  explicit AdmittanceLaw(const ftlab::LawParams& p)
      : admittance_(p.at("admittance")),
        damping_(p.at("damping")),
        rotational_damping_(p.at("rotational_damping")),
        orientation_stiffness_(p.at("orientation_stiffness")),
        integral_(p.at("integral")) {}

  const std::string& name() const override {
    static const std::string kName = "admittance";
    return kName;
  }
  void Reset(const ftlab::LawInput&) override { e_int_.setZero(); }

  ftlab::LawOutput Update(const ftlab::LawInput& in) override {
    const ftlab::Vec3 v = in.twist.head<3>(), w = in.twist.tail<3>();
    const ftlab::Vec3 e = in.F_p - in.feedback.f;
    if (in.in_contact && in.regulate) e_int_ += in.dt * e;  // the task says when to integrate
    const ftlab::Vec3 v_r =
        in.in_contact ? ftlab::Vec3(admittance_ * (e + integral_ * e_int_)) : in.v_p;
    const ftlab::Vec3 U_F = (in.in_contact ? in.F_p : ftlab::Vec3::Zero()) + damping_ * (v_r - v);
    const Eigen::AngleAxisd e_R(in.R_hold * in.R_BT.transpose());
    const ftlab::Vec3 U_T = (in.in_contact ? in.T_p : ftlab::Vec3::Zero()) -
                            rotational_damping_ * w +
                            orientation_stiffness_ * e_R.angle() * e_R.axis();
    ftlab::LawOutput out{ftlab::LawOutput::Kind::kTcpWrench, ftlab::Vec6::Zero()};
    out.value << U_F, U_T;
    return out;
  }

 private:
  double admittance_, damping_, rotational_damping_, orientation_stiffness_, integral_;
  ftlab::Vec3 e_int_ = ftlab::Vec3::Zero();  // N*s
};

}  // namespace

FTLAB_REGISTER_LAWS(registry) {
  ftlab::LawFactory f;
  f.name = "admittance";
  f.meaning = "admittance (damping) force control: v_r = K_a (F_p - F_r), U_F = F_p + D (v_r - v)";
  f.tasks = {"force_torque"};
  f.params = {
      {"admittance", "m/(s*N)", 0.005, 0.0, 1.0, "K_a: TCP velocity per newton of force error"},
      {"damping", "N*s/m", 200.0, 0.0, 1e5, "D: Cartesian damping that tracks v_r"},
      {"rotational_damping", "N*m*s/rad", 5.0, 0.0, 1e4, "D_r"},
      {"orientation_stiffness", "N*m/rad", 500.0, 0.0, 1e5, "K_o: holds the start orientation"},
      {"integral", "1/s", 0.0, 0.0, 1e4, "K_i: integral of the force error (0 = none)"},
  };
  f.make = [](const ftlab::LawParams& p, double) { return std::make_unique<AdmittanceLaw>(p); };
  registry->Add(std::move(f));
}
