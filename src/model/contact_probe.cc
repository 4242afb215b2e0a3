#include "model/contact_probe.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>

#include "model/arm_model.h"
#include "model/mujoco_errors.h"

namespace ftlab {
namespace {

constexpr double kSettle = 0.2;  // s under the normal force alone before any push

// The probe's model and data, with the contact force on the tip from the contact list.
class Probe {
 public:
  explicit Probe(const ContactSettings& c) : c_(c) {
    InstallMujocoHandlers();
    const std::string xml = ContactProbeMjcf(c);
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    if (mj_makeEmptyFileVFS(vfs.get(), "probe.xml", static_cast<int>(xml.size())) != 0) {
      throw std::runtime_error("contact probe: cannot make its model file");
    }
    const int f = mj_findFileVFS(vfs.get(), "probe.xml");
    std::memcpy(vfs->filedata[f], xml.data(), xml.size());
    char error[1000] = "";
    m_.reset(mj_loadXML("probe.xml", vfs.get(), error, sizeof(error)));
    mj_deleteVFS(vfs.get());
    if (!m_) throw std::runtime_error(std::string("contact probe: ") + error);
    d_.reset(mj_makeData(m_.get()));
    tip_ = mj_name2id(m_.get(), mjOBJ_GEOM, "tip");
    body_ = mj_name2id(m_.get(), mjOBJ_BODY, "tip");
    // Start resting on the face: the normal force settles the penetration.
    mj_forward(m_.get(), d_.get());
  }

  double t() const { return d_->time; }
  // The tip's position and velocity along the push (x), in the world.
  double x() const { return d_->xpos[3 * body_]; }
  double xd() const {
    mjtNum v[6];
    mj_objectVelocity(m_.get(), d_.get(), mjOBJ_BODY, body_, v, 0);
    return v[3];
  }
  bool finite() const { return finite_; }

  // One physics step with the normal force and a tangential force `ft` along x.
  void Step(double ft) {
    mju_zero(d_->xfrc_applied, 6 * m_->nbody);
    d_->xfrc_applied[6 * body_ + 0] = ft;
    d_->xfrc_applied[6 * body_ + 2] = -c_.normal_force;
    if (!GuardedMjCall(mj_step, m_.get(), d_.get()).empty()) finite_ = false;
    for (int i = 0; i < m_->nv; ++i) finite_ = finite_ && std::isfinite(d_->qvel[i]);
  }

  // The contact force on the tip in the world: normal (z) and tangential (along x and y).
  void ContactForce(double* fn, double* ft) const {
    double f[3] = {0, 0, 0};
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& con = d_->contact[i];
      if (con.geom1 != tip_ && con.geom2 != tip_) continue;
      mjtNum local[6], world[3];
      mj_contactForce(m_.get(), d_.get(), i, local);
      // The frame's rows are the normal and the two tangents; the force acts on geom2 from geom1.
      mju_mulMatTVec(world, con.frame, local, 3, 3);
      const double sign = con.geom2 == tip_ ? 1.0 : -1.0;
      for (int k = 0; k < 3; ++k) f[k] += sign * world[k];
    }
    *fn = std::abs(f[2]);
    *ft = std::hypot(f[0], f[1]);
  }

 private:
  ContactSettings c_;
  MjModelPtr m_;
  MjDataPtr d_;
  int tip_ = -1, body_ = -1;
  bool finite_ = true;
};

void Settle(Probe& p) {
  while (p.t() < kSettle - 1e-12) p.Step(0.0);
}

}  // namespace

std::string ContactSettings::Describe() const {
  char buf[360];
  std::snprintf(buf, sizeof(buf),
                "mu %.2f dt %.2g ms solref %.3g %.3g solimp %.3g %.3g %.3g impratio %.3g %s "
                "condim %d noslip %d %s coupling %.3g kg",
                mu, timestep * 1e3, time_constant, damping_ratio, solimp[0], solimp[1], solimp[2],
                impratio, cone.c_str(), condim, noslip_iterations, integrator.c_str(), coupling);
  return buf;
}

std::string ContactProbeMjcf(const ContactSettings& c) {
  char contact[256];
  std::snprintf(contact, sizeof(contact),
                "condim=\"%d\" friction=\"%.17g 0.005 0.0001\" solref=\"%.17g %.17g\" "
                "solimp=\"%.17g %.17g %.17g\"",
                c.condim, c.mu, c.time_constant, c.damping_ratio, c.solimp[0], c.solimp[1],
                c.solimp[2]);
  // Joints a and b span the plane of the normal (z) and the push (x) at 45°, with the coupling
  // inertia on a; y is across.
  char xml[2048];
  std::snprintf(xml, sizeof(xml),
                "<mujoco model=\"contact_probe\">\n"
                "  <option timestep=\"%.17g\" integrator=\"%s\" solver=\"%s\" cone=\"%s\"\n"
                "          impratio=\"%.17g\" noslip_iterations=\"%d\" iterations=\"%d\"\n"
                "          tolerance=\"1e-10\" gravity=\"0 0 0\"/>\n"
                "  <worldbody>\n"
                "    <geom name=\"face\" type=\"box\" size=\"1 1 0.05\" pos=\"0 0 -0.05\" %s/>\n"
                "    <body name=\"tip\" pos=\"0 0 %.17g\">\n"
                "      <joint name=\"a\" type=\"slide\" axis=\"1 0 1\" armature=\"%.17g\"/>\n"
                "      <joint name=\"y\" type=\"slide\" axis=\"0 1 0\"/>\n"
                "      <joint name=\"b\" type=\"slide\" axis=\"-1 0 1\"/>\n"
                "      <geom name=\"tip\" type=\"sphere\" size=\"%.17g\" mass=\"%.17g\" %s/>\n"
                "    </body>\n"
                "  </worldbody>\n"
                "</mujoco>\n",
                c.timestep, c.integrator.c_str(), c.solver.c_str(), c.cone.c_str(), c.impratio,
                c.noslip_iterations, c.iterations, contact, c.tip_radius, c.coupling, c.tip_radius,
                c.tip_mass, contact);
  return xml;
}

StickResult ProbeStick(const ContactSettings& c, double load_ratio, double hold_s) {
  Probe p(c);
  Settle(p);
  const double ft = load_ratio * c.mu * c.normal_force, t0 = p.t(), ramp = 0.1;
  double x_mid = 0, t_mid = 0;
  bool mid = false;
  while (p.t() < t0 + ramp + hold_s - 1e-12 && p.finite()) {
    const double s = std::min(1.0, (p.t() - t0) / ramp);
    p.Step(s * ft);
    if (!mid && p.t() >= t0 + ramp + 0.5 * hold_s) {
      mid = true;
      x_mid = p.x();
      t_mid = p.t();
    }
  }
  StickResult r;
  r.load_ratio = load_ratio;
  r.creep_speed = p.finite() ? (p.x() - x_mid) / (p.t() - t_mid) : NAN;
  return r;
}

double ProbeBreakaway(const ContactSettings& c, double ramp_s) {
  Probe p(c);
  Settle(p);
  const double t0 = p.t(), rate = c.mu * c.normal_force / ramp_s;
  while (p.t() < t0 + 1.5 * ramp_s && p.finite()) {
    p.Step(rate * (p.t() - t0));
    if (p.xd() > 1e-3) {
      double fn, ft;
      p.ContactForce(&fn, &ft);
      return fn > 0 ? ft / fn : NAN;
    }
  }
  return NAN;  // never broke away
}

SlideResult ProbeSlide(const ContactSettings& c, double speed, double duration) {
  Probe p(c);
  Settle(p);
  // A stiff damped spring whose end moves at `speed`: 10 N of friction stretches it 0.5 mm.
  const double k = 20000.0, b = 2 * std::sqrt(k * c.tip_mass), t0 = p.t();
  const double x0 = p.x(), t_window = t0 + 0.5 * duration;
  double sum_fn = 0, sum_fn2 = 0, sum_ft = 0, fn_min = INFINITY, fn_max = 0, x_w = 0;
  long n = 0, open = 0;
  while (p.t() < t0 + duration - 1e-12 && p.finite()) {
    const double target = x0 + speed * (p.t() - t0);
    p.Step(k * (target - p.x()) + b * (speed - p.xd()));
    if (p.t() < t_window) {
      x_w = p.x();
      continue;
    }
    double fn, ft;
    p.ContactForce(&fn, &ft);
    sum_fn += fn;
    sum_fn2 += fn * fn;
    sum_ft += ft;
    fn_min = std::min(fn_min, fn);
    fn_max = std::max(fn_max, fn);
    open += fn <= 1e-9 * c.normal_force;
    ++n;
  }
  SlideResult r;
  r.speed = speed;
  r.finite = p.finite();
  if (n == 0 || !r.finite) return r;
  r.slip_speed = (p.x() - x_w) / (p.t() - t_window);
  r.fn_mean = sum_fn / n;
  r.friction_ratio = r.fn_mean > 0 ? sum_ft / sum_fn : NAN;
  r.fn_min = fn_min;
  r.fn_max = fn_max;
  r.fn_std = std::sqrt(std::max(0.0, sum_fn2 / n - r.fn_mean * r.fn_mean));
  r.open_fraction = static_cast<double>(open) / n;
  return r;
}

}  // namespace ftlab
