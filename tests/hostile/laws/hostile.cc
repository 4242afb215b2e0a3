// Laws that misbehave on purpose, for tests/hostile: each is the example admittance law until
// t >= `at` (s) in the variant `variant` == `bad_variant` (by default every variant), then does
// what its name says. Built as build/laws/libftlab_hostile.so; never shipped.
#include <Eigen/Geometry>
#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "control/law_registry.h"

namespace {

enum class Misdeed { kNone, kThrowInt, kThrowStd, kSegv, kBus, kAbort, kHang, kBadKind, kNaN };

class HostileLaw : public ftlab::ControlLaw {
 public:
  HostileLaw(std::string name, Misdeed m, const ftlab::LawParams& p)
      : name_(std::move(name)),
        misdeed_(m),
        at_(p.at("at")),
        armed_(p.at("bad_variant") < 0 || p.at("variant") == p.at("bad_variant")) {}
  const std::string& name() const override { return name_; }
  void Reset(const ftlab::LawInput&) override {}

  ftlab::LawOutput Update(const ftlab::LawInput& in) override {
    if (armed_ && in.t >= at_) Misbehave();
    const ftlab::Vec3 v = in.twist.head<3>(), w = in.twist.tail<3>();
    const ftlab::Vec3 v_r = in.in_contact ? ftlab::Vec3(0.0025 * (in.F_p - in.feedback.f)) : in.v_p;
    const ftlab::Vec3 U_F = (in.in_contact ? in.F_p : ftlab::Vec3::Zero()) + 200.0 * (v_r - v);
    const Eigen::AngleAxisd e_R(in.R_hold * in.R_BT.transpose());
    const ftlab::Vec3 U_T =
        (in.in_contact ? in.T_p : ftlab::Vec3::Zero()) - 5.0 * w + 500.0 * e_R.angle() * e_R.axis();
    ftlab::LawOutput out{ftlab::LawOutput::Kind::kTcpWrench, ftlab::Vec6::Zero()};
    out.value << U_F, U_T;
    if (armed_ && in.t >= at_ && misdeed_ == Misdeed::kBadKind) {
      out.kind = static_cast<ftlab::LawOutput::Kind>(7);
    }
    if (armed_ && in.t >= at_ && misdeed_ == Misdeed::kNaN) out.value[0] = std::nan("");
    return out;
  }

 private:
  void Misbehave() {
    switch (misdeed_) {
      case Misdeed::kThrowInt:
        throw 42;
      case Misdeed::kThrowStd:
        throw std::runtime_error("the law's own error");
      case Misdeed::kSegv: {
        volatile int* p = nullptr;
        *p = 1;
        break;
      }
      case Misdeed::kBus:
        std::raise(SIGBUS);
        break;
      case Misdeed::kAbort:
        std::abort();
      case Misdeed::kHang:
        for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      default:
        break;
    }
  }
  std::string name_;
  Misdeed misdeed_;
  double at_;
  bool armed_;
};

std::vector<ftlab::LawParam> Params() {
  return {{"at", "s", 0.1, 0.0, 100.0, "when it misbehaves"},
          {"variant", "", 0, 0, 1e6, "this variant's number (a sweep axis)"},
          {"bad_variant", "", -1, -1, 1e6, "the variant that misbehaves (-1: every one)"}};
}

}  // namespace

FTLAB_REGISTER_LAWS(registry) {
  const std::pair<const char*, Misdeed> laws[] = {{"well_behaved", Misdeed::kNone},
                                                  {"throw_int", Misdeed::kThrowInt},
                                                  {"throw_std", Misdeed::kThrowStd},
                                                  {"segv", Misdeed::kSegv},
                                                  {"bus", Misdeed::kBus},
                                                  {"abort", Misdeed::kAbort},
                                                  {"hang", Misdeed::kHang},
                                                  {"bad_kind", Misdeed::kBadKind},
                                                  {"nan", Misdeed::kNaN}};
  for (const auto& [name, m] : laws) {
    ftlab::LawFactory f;
    f.name = name;
    f.meaning = "misbehaves on purpose (tests/hostile)";
    f.tasks = {"force_torque"};
    f.params = Params();
    const std::string n = name;
    const Misdeed misdeed = m;
    f.make = [n, misdeed](const ftlab::LawParams& p, double) {
      return std::make_unique<HostileLaw>(n, misdeed, p);
    };
    registry->Add(std::move(f));
  }
  ftlab::LawFactory null_factory;
  null_factory.name = "null_factory";
  null_factory.tasks = {"force_torque"};
  null_factory.make = [](const ftlab::LawParams&, double) {
    return std::unique_ptr<ftlab::ControlLaw>();
  };
  registry->Add(std::move(null_factory));
  ftlab::LawFactory throwing_factory;
  throwing_factory.name = "throwing_factory";
  throwing_factory.tasks = {"force_torque"};
  throwing_factory.make = [](const ftlab::LawParams&,
                             double) -> std::unique_ptr<ftlab::ControlLaw> { throw 7; };
  registry->Add(std::move(throwing_factory));
  for (const auto& [name, param] : std::vector<std::pair<const char*, ftlab::LawParam>>{
           {"empty_range", {"k", "", 1.0, 5.0, 1.0, "min > max"}},
           {"nan_default", {"k", "", std::nan(""), 0.0, 1.0, "a NaN default"}},
           {"default_outside", {"k", "", 9.0, 0.0, 1.0, "default outside its range"}}}) {
    ftlab::LawFactory f;
    f.name = name;
    f.tasks = {"force_torque"};
    f.params = {param};
    f.make = [](const ftlab::LawParams& p, double) {
      return std::make_unique<HostileLaw>("bad", Misdeed::kNone, p);
    };
    registry->Add(std::move(f));
  }
}
