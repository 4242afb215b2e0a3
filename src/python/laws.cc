// The Python module's control laws: LawInput and LawOutput for Python, and ftlab.register_law,
// which makes a Python object a law of the registry (a part of module.cc's _ftlab).
#include "python/module.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>
#include "commands/ik_command.h"
#include "commands/orient_command.h"
#include "common/interrupt.h"
#include "control/law_registry.h"
#include "ik/ik_json.h"
#include "ik/ik_solver.h"
#include "io/run_folder.h"
#include "model/arm_model.h"
#include "model/mujoco_errors.h"
#include "ops/registry.h"
#include "orientation/orientation_json.h"
#include "orientation/rotation.h"
#include "render/replay.h"
#include "scenario/law_library.h"
#include "scenario/run_plan.h"
#include "scenario/scenario.h"
#include "sim/batch.h"
#include "sim/runner.h"
#include "sim/timeseries_log.h"

namespace py = pybind11;

namespace ftlab {
namespace {

// --- Python control laws -------------------------------------------------------------------

// A Python object owned from C++ frames that may run without the GIL: copies share it, and the
// last one drops the reference under the GIL.
using PyRef = std::shared_ptr<py::object>;
PyRef Hold(py::object o) {
  return PyRef(new py::object(std::move(o)), [](py::object* p) {
    if (Py_IsInitialized()) {
      py::gil_scoped_acquire gil;
      delete p;
    }
  });
}

// A control law whose Reset and Update are a Python object's reset(inp) and update(inp).
// update returns an ftlab.LawOutput (joint_torque(...) or wrench(...)).
class PythonLaw : public ControlLaw {
 public:
  PythonLaw(std::string name, PyRef law) : name_(std::move(name)), law_(std::move(law)) {
    py::gil_scoped_acquire gil;
    update_ = Hold(law_->attr("update"));
    if (py::hasattr(*law_, "reset")) reset_ = Hold(law_->attr("reset"));
  }
  const std::string& name() const override { return name_; }
  // The law gets its own copy of each sample's input: what it keeps (self.prev = inp.q) stays
  // that sample's, and stays valid after the run.
  void Reset(const LawInput& in) override {
    if (!reset_) return;
    py::gil_scoped_acquire gil;
    Call(*reset_, in);
  }
  LawOutput Update(const LawInput& in) override {
    py::gil_scoped_acquire gil;
    py::object out = Call(*update_, in);
    if (out.is_none()) {
      throw InputError("law '" + name_ + "': update() returned None, expected ftlab.LawOutput "
                       "(ftlab.joint_torque(tau) or ftlab.wrench(F, T))");
    }
    try {
      return out.cast<LawOutput>();
    } catch (const py::cast_error&) {
      throw InputError("law '" + name_ + "': update() returned " +
                       std::string(py::str(py::type::of(out).attr("__name__"))) +
                       ", expected ftlab.LawOutput (ftlab.joint_torque(tau) or "
                       "ftlab.wrench(F, T))");
    }
  }

 private:
  // Ctrl-C inside the law is the user's interrupt (KeyboardInterrupt), not the law's failure.
  py::object Call(const py::object& f, const LawInput& in) {
    try {
      return f(py::cast(in, py::return_value_policy::copy));
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_KeyboardInterrupt)) throw Interrupted("interrupted in law '" + name_ + "'");
      throw;
    }
  }
  std::string name_;
  PyRef law_, update_, reset_;
};

// ftlab.register_law(name, make, tasks, params, meaning): make(params: dict, dt) -> a law.
void RegisterPythonLaw(const std::string& name, py::object make,
                       const std::vector<std::string>& tasks, const std::vector<LawParam>& params,
                       const std::string& meaning) {
  if (name.empty()) throw InputError("register_law: the name is empty");
  for (const std::string& t : tasks) {
    if (!ops::FindPhaseKind(t)) {
      std::string kinds;
      for (const std::string& k : ops::PhaseKindNames()) kinds += (kinds.empty() ? "" : ", ") + k;
      throw InputError("register_law: task '" + t + "' is none of " + kinds);
    }
  }
  if (!PyCallable_Check(make.ptr())) throw InputError("register_law: make is not callable");
  LawFactory f;
  f.name = name;
  f.meaning = meaning;
  f.tasks = tasks;
  f.params = params;
  PyRef maker = Hold(std::move(make));
  f.make = [name, maker](const LawParams& p, double dt) -> std::unique_ptr<ControlLaw> {
    py::gil_scoped_acquire gil;
    py::dict d;
    for (const auto& [k, v] : p) d[py::str(k)] = v;
    py::object law = (*maker)(d, dt);
    if (!py::hasattr(law, "update")) {
      throw InputError("law '" + name + "': make(params, dt) returned an object without update()");
    }
    return std::make_unique<PythonLaw>(name, Hold(std::move(law)));
  };
  RegisterHostLaw(std::move(f));
}

}  // namespace

// The control-law types and ftlab.register_law.
void BindLaws(py::module_& m) {
  py::class_<LawInput>(m, "LawInput", "What a control law reads at one controller sample "
                                      "(read-only; frames as in the C++ LawInput)")
      .def_readonly("k", &LawInput::k)
      .def_readonly("t", &LawInput::t)
      .def_readonly("dt", &LawInput::dt)
      .def_readonly("q", &LawInput::q)
      .def_readonly("qd", &LawInput::qd)
      .def_readonly("M", &LawInput::M)
      .def_readonly("bias", &LawInput::bias)
      .def_readonly("p_BT", &LawInput::p_BT)
      .def_readonly("R_BT", &LawInput::R_BT)
      .def_readonly("J", &LawInput::J)
      .def_readonly("twist", &LawInput::twist)
      .def_property_readonly("F_r", [](const LawInput& i) -> Vec3 { return i.feedback.f; })
      .def_property_readonly("T_r", [](const LawInput& i) -> Vec3 { return i.feedback.t; })
      .def_readonly("torque_limit", &LawInput::torque_limit)
      .def_readonly("q_p", &LawInput::q_p)
      .def_readonly("qd_p", &LawInput::qd_p)
      .def_readonly("qdd_p", &LawInput::qdd_p)
      .def_readonly("F_p", &LawInput::F_p)
      .def_readonly("T_p", &LawInput::T_p)
      .def_readonly("in_contact", &LawInput::in_contact)
      .def_readonly("v_p", &LawInput::v_p)
      .def_readonly("R_hold", &LawInput::R_hold)
      .def_readonly("regulate", &LawInput::regulate);

  py::class_<LawOutput>(m, "LawOutput", "A law's command: joint torques or a TCP wrench")
      .def_property_readonly("kind",
                             [](const LawOutput& o) {
                               return o.kind == LawOutput::Kind::kJointTorque ? "joint_torque"
                                                                              : "wrench";
                             })
      .def_readonly("value", &LawOutput::value);
  m.def(
      "joint_torque",
      [](const Vec6& tau) {
        LawOutput o;
        o.kind = LawOutput::Kind::kJointTorque;
        o.value = tau;
        return o;
      },
      py::arg("tau"), "A command of joint torques tau (N*m, 6)");
  m.def(
      "wrench",
      [](const Vec3& F, const Vec3& T) {
        LawOutput o;
        o.kind = LawOutput::Kind::kTcpWrench;
        o.value << F, T;
        return o;
      },
      py::arg("F"), py::arg("T"),
      "A command of a TCP wrench (U_F in N, U_T in N*m, base frame), mapped through J^T");

  py::class_<LawParam>(m, "LawParam")
      .def(py::init([](std::string name, double def, double min, double max, std::string unit,
                       std::string meaning) {
             return LawParam{std::move(name), std::move(unit), def, min, max, std::move(meaning)};
           }),
           py::arg("name"), py::arg("default"), py::arg("min") = 0.0, py::arg("max") = 1e300,
           py::arg("unit") = "", py::arg("meaning") = "")
      .def_readonly("name", &LawParam::name);
  m.def("register_law", &RegisterPythonLaw, py::arg("name"), py::arg("make"), py::arg("tasks"),
        py::arg("params"), py::arg("meaning") = "");

}

}  // namespace ftlab
