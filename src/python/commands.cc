// The command layer's functions (src/commands/) as the Python module's orient, ik and check:
// the CLI's options, checks and messages, no second implementation.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "commands/check_command.h"
#include "commands/ik_command.h"
#include "commands/orient_command.h"
#include "python/module.h"

namespace py = pybind11;

namespace ftlab {
namespace {

py::object Orient(const std::string& from, const std::vector<double>& values, bool degrees,
                  bool extrinsic, const std::string& to) {
  OrientCommandOptions o;
  o.from = from;
  o.values = values;
  o.degrees = degrees;
  o.extrinsic = extrinsic;
  o.to = to;
  return ToPython(RunOrientCommand(o));
}

py::object Ik(const std::string& model, const std::string& site, const std::vector<double>& pos,
              const std::string& form, const std::vector<double>& values, bool degrees,
              bool extrinsic, const std::vector<double>& seed, const std::string& mode,
              const std::string& residual, double budget_ms) {
  IkCommandOptions o;  // the CLI's options and checks (commands/ik_command.h)
  o.model = model;
  o.site = site;
  o.position = pos;
  o.form = form;
  o.values = values;
  o.degrees = degrees;
  o.extrinsic = extrinsic;
  o.seed = seed;
  o.mode = mode;
  o.residual = residual;
  o.budget_ms = budget_ms;
  IkCommandResult r;
  {
    py::gil_scoped_release release;
    r = RunIkCommand(o);
  }
  return ToPython(r.json);
}

// One scenario's outcome: its bounds, message and baseline.
nlohmann::json OutcomeJson(const CheckCommandResult& r, size_t i) {
  const CheckOutcome& o = r.outcomes[i];
  nlohmann::json checks = nlohmann::json::array();
  for (const CheckResult& c : o.checks) {
    checks.push_back({{"metric", c.bound.metric},
                      {"value", c.value ? nlohmann::json(*c.value) : nlohmann::json(nullptr)},
                      {"min", c.bound.min ? nlohmann::json(*c.bound.min) : nlohmann::json(nullptr)},
                      {"max", c.bound.max ? nlohmann::json(*c.bound.max) : nlohmann::json(nullptr)},
                      {"pass", c.pass}});
  }
  nlohmann::json diffs = nlohmann::json::array();
  for (const BaselineDiff& d : r.diffs[i]) {
    diffs.push_back({{"metric", d.metric}, {"baseline", d.baseline}, {"now", d.now}, {"change", d.change}});
  }
  return {{"file", o.file},         {"scenario", o.scenario},   {"exit_code", o.exit_code},
          {"message", o.message},   {"checks", checks},         {"baseline_note", r.notes[i]},
          {"baseline_diffs", diffs}};
}

py::object Check(const std::vector<std::string>& paths, const std::string& baseline, bool update,
                 const std::string& junit, const std::vector<std::string>& sets, int jobs) {
  CheckCommandOptions o;  // the CLI's options and checks (commands/check_command.h)
  o.paths = paths;
  o.baseline_dir = baseline;
  o.update_baseline = update;
  o.junit_path = junit;
  o.sets = sets;
  o.jobs = jobs;
  CheckCommandResult r;
  {
    py::gil_scoped_release release;
    r = RunCheckCommand(o, false);
    CompareCheckBaselines(o, &r);
    WriteCheckJunit(o, r);
  }
  nlohmann::json out = {{"exit_code", r.ExitCode()}, {"report", r.BriefReport()}};
  out["scenarios"] = nlohmann::json::array();
  for (size_t i = 0; i < r.outcomes.size(); ++i) out["scenarios"].push_back(OutcomeJson(r, i));
  return ToPython(out);
}

}  // namespace

void BindCommandLayer(py::module_& m) {
  m.def("orient", &Orient, py::arg("from_form"), py::arg("values"), py::arg("degrees"),
        py::arg("extrinsic"), py::arg("to"));
  m.def("ik", &Ik, py::arg("model"), py::arg("site"), py::arg("pos"), py::arg("form"),
        py::arg("values"), py::arg("degrees"), py::arg("extrinsic"), py::arg("seed"),
        py::arg("mode"), py::arg("residual"), py::arg("budget_ms"));
  m.def("check", &Check, py::arg("paths"), py::arg("baseline"), py::arg("update_baseline"),
        py::arg("junit"), py::arg("sets"), py::arg("jobs"));
}

}  // namespace ftlab
