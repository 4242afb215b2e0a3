// A users' law that commands a constant TCP wrench (zero: ftlab adds the gravity and Coriolis
// torques, so the arm holds still). The C++ side of bench/python_law_bench.py: the same law
// in Python measures the binding's own cost per call.
#include "control/law_registry.h"

namespace {

class ConstantLaw : public ftlab::ControlLaw {
 public:
  const std::string& name() const override {
    static const std::string kName = "constant";
    return kName;
  }
  void Reset(const ftlab::LawInput&) override {}
  ftlab::LawOutput Update(const ftlab::LawInput&) override { return out_; }

 private:
  ftlab::LawOutput out_{ftlab::LawOutput::Kind::kTcpWrench, ftlab::Vec6::Zero()};
};

}  // namespace

FTLAB_REGISTER_LAWS(registry) {
  ftlab::LawFactory f;
  f.name = "constant";
  f.meaning = "a constant zero TCP wrench (benchmark)";
  f.tasks = {"force_torque", "move", "hold", "joint_pd"};
  f.make = [](const ftlab::LawParams&, double) { return std::make_unique<ConstantLaw>(); };
  registry->Add(std::move(f));
}
