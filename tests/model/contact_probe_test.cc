// MuJoCo 2.2.2's Coulomb friction on the minimal model (no arm), judged against Coulomb's law
// itself: a tip that sticks below mu F_n and slides at mu F_n with the normal force it is pressed
// with. The testbed's contact for sliding (impratio 0.01 with noslip) passes; the settings that do
// not are kept as tests too, so a MuJoCo that changes either shows here.
#include "model/contact_probe.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ftlab {
namespace {

// The shipped arm's contact (solref 0.005 1, solimp 0.95 0.99 0.001) with a weak main-solve
// friction made Coulomb by MuJoCo's noslip post-solve.
ContactSettings Sliding(double mu) {
  ContactSettings c;
  c.mu = mu;
  c.impratio = 0.01;
  c.noslip_iterations = 10;
  return c;
}

TEST(ContactProbe, AtRestTheContactCarriesThePressingForceAndNoFriction) {
  const SlideResult s = ProbeSlide(Sliding(0.5), 0.0, 0.5);  // dragged at 0: Newton's third law
  EXPECT_NEAR(s.fn_mean, 20.0, 1e-6);
  EXPECT_NEAR(s.fn_min, 20.0, 1e-6);
  EXPECT_LT(s.friction_ratio, 1e-6);
  EXPECT_EQ(s.open_fraction, 0.0);
}

TEST(ContactProbe, WithNoslipItSticksBelowMuAndSlidesAtMuWithASteadyNormalForce) {
  for (double mu : {0.2, 0.5, 1.0}) {
    const ContactSettings c = Sliding(mu);
    EXPECT_LT(std::abs(ProbeStick(c, 0.9).creep_speed), 1e-4) << mu;  // <= 0.1 mm/s at 0.9 mu
    EXPECT_NEAR(ProbeBreakaway(c) / mu, 1.0, 0.03) << mu;
    for (double v : {0.005, 0.02, 0.05, 0.10}) {
      const SlideResult s = ProbeSlide(c, v);
      ASSERT_TRUE(s.finite);
      EXPECT_NEAR(s.friction_ratio / mu, 1.0, 0.03) << mu << " " << v;
      EXPECT_NEAR(s.slip_speed / v, 1.0, 0.03) << mu << " " << v;
      EXPECT_EQ(s.open_fraction, 0.0) << mu << " " << v;
      EXPECT_LT(s.fn_std, 0.01 * c.normal_force) << mu << " " << v;
    }
  }
}

// A heavier tip (an arm's effective mass at its tool) still slides cleanly up to P = mu m v /
// (F_n tau) of 0.5: 5 kg at 2 cm/s on 20 N, tau 5 ms.
TEST(ContactProbe, WithNoslipAHeavyTipSlidesWithoutOpening) {
  ContactSettings c = Sliding(0.5);
  c.tip_mass = 5.0;
  const SlideResult s = ProbeSlide(c, 0.02);
  EXPECT_NEAR(s.friction_ratio / c.mu, 1.0, 0.03);
  EXPECT_EQ(s.open_fraction, 0.0);
  EXPECT_LT(s.fn_std, 0.01 * c.normal_force);
}

// What the other settings do (MuJoCo 2.2.2): impratio 0.01 alone keeps the friction viscous, far
// below mu; a stiff friction (impratio 10) slides at mu but makes the normal force chatter and the
// contact open once mu m v / (F_n tau) passes a few hundredths.
TEST(ContactProbe, WithoutNoslipTheFrictionIsViscousOrTheContactChatters) {
  ContactSettings viscous = Sliding(0.5);
  viscous.noslip_iterations = 0;
  EXPECT_LT(ProbeSlide(viscous, 0.02).friction_ratio, 0.25 * viscous.mu);
  EXPECT_GT(ProbeStick(viscous, 0.9).creep_speed, 0.05);  // creeps at > 5 cm/s: no stick
  ContactSettings stiff = Sliding(0.5);
  stiff.noslip_iterations = 0;
  stiff.impratio = 10;
  const SlideResult s = ProbeSlide(stiff, 0.05);  // P = 0.5 * 0.5 * 0.05 / (20 * 0.005) = 0.125
  EXPECT_NEAR(s.friction_ratio / stiff.mu, 1.0, 0.03);     // Coulomb on average ...
  EXPECT_GT(s.open_fraction, 0.05);                        // ... by bouncing
  EXPECT_EQ(ProbeSlide(stiff, 0.005).open_fraction, 0.0);  // P = 0.0125: steady
}

// With an inertia that couples the contact's normal and tangential directions (as an arm's does),
// the same setting no longer holds (MuJoCo 2.2.2): the tip creeps and breaks away far below mu,
// and the contact opens while it slides. The decoupled tip of the tests above is the best case.
TEST(ContactProbe, WithACoupledInertiaNoslipNeitherSticksNorSlidesCleanly) {
  ContactSettings c = Sliding(0.5);
  c.coupling = 5.0;
  EXPECT_GT(ProbeStick(c, 0.9).creep_speed, 5e-3);  // > 5 mm/s at 0.9 mu
  EXPECT_LT(ProbeBreakaway(c) / c.mu, 0.5);
  const SlideResult s = ProbeSlide(c, 0.02);
  EXPECT_GT(s.open_fraction, 0.05);
  c.coupling = 0.0;
  EXPECT_EQ(ProbeSlide(c, 0.02).open_fraction, 0.0);
}

// The same coupled tip on a contact whose impedance starts softer (solimp d0 0.5 at zero
// penetration, full from 2 mm: `environment.contact_solimp` [0.5, 0.99, 0.002]) is Coulomb
// again: no creep below mu F_n, break-away at mu F_n, sliding at mu F_n with the normal force it
// is pressed with and the contact never open, for mu 0.2-1.0 at 0.5-10 cm/s. The noslip
// correction's small normal motion no longer slams the contact (the arm's result: the friction
// note).
TEST(ContactProbe, WithASofterStartOfTheImpedanceACoupledTipIsCoulomb) {
  for (double mu : {0.2, 0.5, 1.0}) {
    ContactSettings c = Sliding(mu);
    c.coupling = 5.0;
    c.solimp = {0.5, 0.99, 0.002};
    EXPECT_LT(std::abs(ProbeStick(c, 0.9).creep_speed), 1e-4) << mu;
    EXPECT_NEAR(ProbeBreakaway(c) / mu, 1.0, 0.03) << mu;
    for (double v : {0.005, 0.02, 0.05, 0.10}) {
      const SlideResult s = ProbeSlide(c, v);
      ASSERT_TRUE(s.finite);
      EXPECT_NEAR(s.friction_ratio / mu, 1.0, 0.03) << mu << " " << v;
      EXPECT_EQ(s.open_fraction, 0.0) << mu << " " << v;
      EXPECT_LT(s.fn_std, 0.01 * c.normal_force) << mu << " " << v;
    }
  }
}

}  // namespace
}  // namespace ftlab
