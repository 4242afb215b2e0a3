// MuJoCo's Coulomb friction on the minimal model (model/contact_probe.h: a 10 mm tip pressed on a
// face with 20 N, no arm), per contact setting: the creep at 0.9 mu F_n, the break-away ratio, and
// while sliding at 0.5-10 cm/s the friction ratio F_t/F_n against mu, the normal force's spread
// and the share of steps without contact. Every force is the contact list's.
//   ftlab_bench_friction [--mu MU]... [--mass KG] [--coupling KG]
//   (default mu 0.2, 0.5, 1.0; a 0.5 kg tip; no coupling: see ContactSettings::coupling)
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "model/contact_probe.h"

namespace {

struct Variant {
  std::string name;
  ftlab::ContactSettings c;
};

std::vector<Variant> Variants(double mu, double mass, double coupling) {
  ftlab::ContactSettings ftlab_contact;  // the shipped arm's: solref 0.005 1, solimp 0.95 0.99
  ftlab_contact.mu = mu;
  ftlab_contact.tip_mass = mass;
  ftlab_contact.coupling = coupling;
  std::vector<Variant> v;
  auto add = [&](const std::string& name, auto change) {
    ftlab::ContactSettings c = ftlab_contact;
    change(c);
    v.push_back({name, c});
  };
  add("ftlab, impratio 0.01", [](auto& c) { c.impratio = 0.01; });
  add("ftlab, impratio 0.01, noslip 10",
      [](auto& c) { c.impratio = 0.01, c.noslip_iterations = 10; });
  add("ftlab, impratio 0.01, noslip 10, solimp 0.5 0.99 0.002", [](auto& c) {
    c.impratio = 0.01, c.noslip_iterations = 10, c.solimp = {0.5, 0.99, 0.002};
  });
  add("ftlab, impratio 0.01, noslip 10, condim 6",
      [](auto& c) { c.impratio = 0.01, c.noslip_iterations = 10, c.condim = 6; });
  add("ftlab, impratio 1", [](auto&) {});
  add("ftlab, impratio 10", [](auto& c) { c.impratio = 10; });
  add("ftlab, impratio 10, noslip 10", [](auto& c) { c.impratio = 10, c.noslip_iterations = 10; });
  add("ftlab, impratio 10, pyramidal", [](auto& c) { c.impratio = 10, c.cone = "pyramidal"; });
  add("ftlab, impratio 10, condim 6", [](auto& c) { c.impratio = 10, c.condim = 6; });
  add("ftlab, impratio 10, RK4", [](auto& c) { c.impratio = 10, c.integrator = "RK4"; });
  add("ftlab, impratio 10, dt 1 ms", [](auto& c) { c.impratio = 10, c.timestep = 1e-3; });
  add("ftlab, impratio 10, dt 0.25 ms", [](auto& c) { c.impratio = 10, c.timestep = 2.5e-4; });
  add("solref 0.01, impratio 10", [](auto& c) { c.impratio = 10, c.time_constant = 0.01; });
  add("solref 0.02, impratio 10", [](auto& c) { c.impratio = 10, c.time_constant = 0.02; });
  add("MuJoCo default contact, impratio 1", [](auto& c) {
    c.time_constant = 0.02, c.solimp = {0.9, 0.95, 0.001};
  });
  add("MuJoCo default contact, impratio 10", [](auto& c) {
    c.impratio = 10, c.time_constant = 0.02, c.solimp = {0.9, 0.95, 0.001};
  });
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> mus;
  double mass = 0.5, coupling = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mu" && i + 1 < argc) {
      mus.push_back(std::atof(argv[++i]));
    } else if (a == "--mass" && i + 1 < argc) {
      mass = std::atof(argv[++i]);
    } else if (a == "--coupling" && i + 1 < argc) {
      coupling = std::atof(argv[++i]);
    } else {
      std::printf("Usage: ftlab_bench_friction [--mu MU]... [--mass KG] [--coupling KG]\n");
      return a == "-h" || a == "--help" ? 0 : 2;
    }
  }
  if (mus.empty()) mus = {0.2, 0.5, 1.0};
  const std::vector<double> speeds = {0.005, 0.02, 0.05, 0.10};
  std::printf("%-38s %5s %10s %8s | %6s %9s %8s %8s %8s %6s\n", "contact", "mu", "creep mm/s",
              "break", "v cm/s", "Ft/Fn/mu", "Fn min", "Fn max", "Fn std", "open%");
  for (double mu : mus) {
    for (const Variant& v : Variants(mu, mass, coupling)) {
      const ftlab::StickResult stick = ftlab::ProbeStick(v.c, 0.9);
      const double brk = ftlab::ProbeBreakaway(v.c);
      for (size_t i = 0; i < speeds.size(); ++i) {
        const ftlab::SlideResult s = ftlab::ProbeSlide(v.c, speeds[i]);
        if (i == 0) {
          std::printf("%-38s %5.2f %10.4f %8.3f | ", v.name.c_str(), mu, stick.creep_speed * 1e3,
                      brk / mu);
        } else {
          std::printf("%-38s %5s %10s %8s | ", "", "", "", "");
        }
        std::printf("%6.1f %9.4f %8.2f %8.2f %8.3f %6.1f%s\n", s.speed * 100, s.friction_ratio / mu,
                    s.fn_min, s.fn_max, s.fn_std, 100 * s.open_fraction,
                    s.finite ? "" : " (diverged)");
      }
    }
  }
  std::printf(
      "tip %.3g kg (coupling %.3g kg) on 20 N; creep: mean speed at F_t = 0.9 mu F_n; break: "
      "F_t / (mu F_n) when the tip first exceeds 1 mm/s under a ramp of mu F_n per 2 s\n",
      mass, coupling);
  return 0;
}
