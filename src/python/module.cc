// The Python binding `ftlab._ftlab` (pybind11): a thin front end over the library, like the CLI.
// The package python/ftlab/__init__.py wraps it into the documented API (docs/guide/python.md).
// The GIL is released around every simulation loop; a Python control law takes it for each of
// its calls only, so runs on several threads (ftlab.sweep) share the cores.
#include "python/module.h"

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

#include "commands/render_command.h"
#include "commands/sweep_command.h"
#include "common/interrupt.h"
#include "common/version.h"
#include "control/law_registry.h"
#include "ik/ik_json.h"
#include "ik/ik_solver.h"
#include "io/run_folder.h"
#include "model/arm_model.h"
#include "model/mujoco_errors.h"
#include "orientation/orientation_json.h"
#include "orientation/rotation.h"
#include "render/replay.h"
#include "scenario/law_library.h"
#include "scenario/run_plan.h"
#include "scenario/scenario.h"
#include "sim/batch.h"
#include "sim/isolation.h"
#include "sim/runner.h"
#include "sim/timeseries_log.h"

namespace py = pybind11;

namespace ftlab {

py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(ToPython(e));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = ToPython(v);
      return std::move(d);
    }
    default: return py::none();
  }
}

namespace {

// A loaded, planned scenario (shared by a session and its result).
struct Loaded {
  explicit Loaded(Scenario s) : scenario(std::move(s)), plan(PlanScenario(scenario)) {}
  Scenario scenario;
  RunPlan plan;
};

std::shared_ptr<Loaded> Load(const std::string& path, const std::vector<std::string>& sets) {
  return std::make_shared<Loaded>(LoadScenario(path, sets));
}

// A finished run as Python sees it.
struct PyResult {
  RunResult r;
  std::string scenario_name, scenario_file, resolved_yaml;
  std::shared_ptr<TimeseriesTable> table;

  // The run folder as `ftlab run --out dir` writes it, published the same way (lock, staging,
  // manifest).
  void Save(const std::string& dir) const {
    if (r.metrics_document.empty()) {
      throw InputError("run '" + scenario_name + "' has no results to save (" +
                       RunStatusName(r.status) + ": " + r.diagnostic + ")");
    }
    RunFolderTransaction folder(dir, "python save " + scenario_file);
    WriteTimeseriesCsv(folder.staging() + "/timeseries.csv", *table);
    WriteFileAtomic(folder.staging() + "/scenario.yaml", resolved_yaml);
    WriteFileAtomic(folder.staging() + "/metrics.json", r.metrics_document);
    folder.Publish(RunManifestInfo(scenario_name, scenario_file, r, folder.staging()));
  }
};

// The last controller sample (Session.state()).
class LastSample : public SampleObserver {
 public:
  void OnSample(const Sample& s) override { last = s; }
  Sample last;
};

// A run stepped from Python.
class PySession {
 public:
  PySession(const std::string& path, const std::vector<std::string>& sets, const std::string& out)
      : PySession(Load(path, sets), out) {}
  PySession(std::shared_ptr<Loaded> loaded, const std::string& out)
      : loaded_(std::move(loaded)), table_(std::make_shared<TimeseriesTable>()) {
    RunOptions o;
    o.write_outputs = !out.empty();
    o.out_dir = out;
    o.table = table_.get();
    run_ = std::make_unique<ScenarioRun>(loaded_->scenario, loaded_->plan, o);
  }

  // n physics steps (fewer if the run ends); true while the run goes on.
  bool Step(long n) {
    if (done_) return false;
    bool more = true;
    // Without the GIL, in chunks: between them Python's signal handlers run (Ctrl-C raises
    // KeyboardInterrupt here, leaving the session where it stopped).
    constexpr long kChunk = 4096;
    for (long done = 0; done < n && more;) {
      const long chunk = std::min(kChunk, n - done);
      {
        py::gil_scoped_release release;
        for (long i = 0; i < chunk && more; ++i) more = run_->Step();
      }
      done += chunk;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    if (!more) done_ = true;
    return more;
  }

  py::dict State() const {
    const RunSession& s = run_->session();
    const Sample& x = s.last_sample();
    py::dict d;
    d["t"] = s.data()->time;  // s, physics time
    d["t_sample"] = x.t;       // s, time of the last controller sample
    d["steps"] = s.steps();
    d["k"] = x.k;
    d["phase"] = x.phase;
    d["phase_name"] =
        x.phase >= 0 ? loaded_->scenario.phases[x.phase].name : std::string();
    d["status"] = s.status() == RunStatus::kRunning ? "running"
                  : s.status() == RunStatus::kDone  ? "done"
                  : s.status() == RunStatus::kDiverged ? "diverged"
                                                       : "interrupted";
    d["q"] = Vec6(x.q);
    d["qd"] = Vec6(x.qd);
    d["tcp_position"] = Vec3(x.p_BT);
    d["tcp_R"] = Mat3(x.R_BT);
    d["F_sensor"] = Vec3(x.sensor.f);
    d["T_sensor"] = Vec3(x.sensor.t);
    d["F_true"] = Vec3(x.truth.f);
    d["T_true"] = Vec3(x.truth.t);
    d["F_p"] = Vec3(x.F_p);
    d["T_p"] = Vec3(x.T_p);
    d["tau_cmd"] = Vec6(x.tau_cmd);
    d["touched"] = x.touched;
    return d;
  }

  PyResult Finish() {
    if (finished_) throw InputError("session already finished");
    finished_ = true;
    PyResult p;
    p.r = run_->Finish();
    p.scenario_name = loaded_->scenario.name;
    p.scenario_file = loaded_->scenario.file;
    p.resolved_yaml = ResolvedYaml(loaded_->scenario);
    p.table = table_;
    return p;
  }

  double duration() const { return loaded_->scenario.duration; }
  long scheduled_steps() const { return run_->session().scheduled_steps(); }

 private:
  std::shared_ptr<Loaded> loaded_;
  std::shared_ptr<TimeseriesTable> table_;
  std::unique_ptr<ScenarioRun> run_;
  bool done_ = false, finished_ = false;
};

// A run whose law comes from a library runs in a child process, as the CLI runs it: a crash in
// the law (SIGSEGV, SIGBUS, abort) is that run's "diverged" result with one line, not the end of
// this Python process. The child sends its result (JSON) and its time series (raw doubles).
PyResult RunIsolatedPy(const std::shared_ptr<Loaded>& loaded, const std::string& out,
                       const std::string& library) {
  const ChildProcess child = ForkChild("cannot isolate the run", [&](int fd) {
    nlohmann::json head;
    std::shared_ptr<TimeseriesTable> table;
    try {
      PySession s(loaded, out);
      s.Step(std::numeric_limits<long>::max());
      const PyResult p = s.Finish();
      head = RunResultJson(p.r.ExitCode(), p.r.diagnostic, p.r);
      head["out_dir"] = p.r.out_dir;
      nlohmann::json cols = nlohmann::json::array();
      for (const Column& c : p.table->columns) cols.push_back({c.name, c.unit});
      head["columns"] = cols;
      head["values"] = p.table->values.size();
      table = p.table;
    } catch (const Interrupted& e) {
      head = {{"error", "interrupted"}, {"message", e.what()}};
    } catch (const InputError& e) {
      head = {{"error", "input"}, {"message", e.what()}};
    } catch (const std::exception& e) {
      head = {{"error", "internal"}, {"message", e.what()}};
    } catch (...) {
      head = {{"error", "internal"}, {"message", "an exception that is no std::exception"}};
    }
    const std::string h = head.dump();
    const uint64_t n = h.size();
    WriteAllTo(fd, reinterpret_cast<const char*>(&n), sizeof(n));
    WriteAllTo(fd, h.data(), h.size());
    if (table) {
      WriteAllTo(fd, reinterpret_cast<const char*>(table->values.data()),
                 table->values.size() * sizeof(double));
    }
    return 0;
  });
  const pid_t pid = child.pid;
  bool interrupted = false;
  const std::string bytes = ReadFromChild(child.fd, [&] {
    interrupted = PyErr_CheckSignals() != 0;  // Ctrl-C: the child goes, KeyboardInterrupt is raised
    return !interrupted;
  });
  close(child.fd);
  if (interrupted) {
    kill(pid, SIGKILL);
    WaitChild(pid);
    throw py::error_already_set();
  }
  const int status = WaitChild(pid);
  PyResult p;
  p.scenario_name = loaded->scenario.name;
  p.scenario_file = loaded->scenario.file;
  p.resolved_yaml = ResolvedYaml(loaded->scenario);
  p.table = std::make_shared<TimeseriesTable>();
  uint64_t n = 0;
  if (bytes.size() >= sizeof(n)) std::memcpy(&n, bytes.data(), sizeof(n));
  if (bytes.size() < sizeof(n) || bytes.size() < sizeof(n) + n) {
    // No whole result: the law crashed the run's process.
    p.r.status = RunResult::Status::kDiverged;
    p.r.diagnostic = WIFSIGNALED(status)
                         ? ChildSignalled(status, library) + "; nothing published"
                         : "the run's process ended (exit " + std::to_string(WEXITSTATUS(status)) +
                               ") without a result, with law library '" + library + "' loaded";
    return p;
  }
  const nlohmann::json head = nlohmann::json::parse(bytes.substr(sizeof(n), n));
  if (head.contains("error")) {
    const std::string kind = head["error"], message = head["message"];
    if (kind == "interrupted") throw Interrupted(message);
    if (kind == "input") throw InputError(message);
    throw std::runtime_error(message);
  }
  std::string message;
  RunResultFromJson(head, &p.r, &message);
  p.r.out_dir = head.at("out_dir").get<std::string>();
  for (const auto& c : head.at("columns")) p.table->columns.push_back({c.at(0), c.at(1)});
  const size_t values = head.at("values").get<size_t>();
  if (bytes.size() != sizeof(n) + n + values * sizeof(double)) {
    throw std::runtime_error("the run's process sent a partial time series");
  }
  p.table->values.resize(values);
  std::memcpy(p.table->values.data(), bytes.data() + sizeof(n) + n, values * sizeof(double));
  return p;
}

PyResult RunOne(const std::string& path, const std::vector<std::string>& sets,
                const std::string& out) {
  auto loaded = Load(path, sets);
  if (const std::string library = LawLibraryOf(loaded->scenario); !library.empty()) {
    return RunIsolatedPy(loaded, out, library);
  }
  PySession s(loaded, out);
  s.Step(std::numeric_limits<long>::max());
  return s.Finish();
}

// The result's time series: column -> numpy array (a copy), and column -> unit.
py::dict TimeseriesColumns(const PyResult& p) {
  py::dict d;
  const TimeseriesTable& t = *p.table;
  const size_t n = t.columns.size(), rows = p.r.metrics_document.empty() ? 0 : t.rows();
  for (size_t c = 0; c < n; ++c) {
    py::array_t<double> a(static_cast<py::ssize_t>(rows));
    auto v = a.mutable_unchecked<1>();
    for (size_t i = 0; i < rows; ++i) v(static_cast<py::ssize_t>(i)) = t.values[i * n + c];
    d[py::str(t.columns[c].name)] = a;
  }
  return d;
}

py::dict TimeseriesUnits(const PyResult& p) {
  py::dict d;
  for (const Column& c : p.table->columns) d[py::str(c.name)] = c.unit;
  return d;
}

// --- CLI mirrors ---------------------------------------------------------------------------

py::dict Render(const std::string& run_dir, const std::string& camera, double fps, double slowmo,
                int width, int height, bool msaa, bool frames, const std::string& out) {
  RenderCommandOptions o;
  o.run_dir = run_dir;
  o.overrides.camera = camera;
  o.overrides.fps = fps;
  o.overrides.slow_motion = slowmo;
  o.overrides.width = width;
  o.overrides.height = height;
  o.overrides.no_msaa = !msaa;
  o.frames = frames;
  o.out = out;
  RenderCommandResult r;
  {
    py::gil_scoped_release release;
    r = RunRenderCommand(o);  // as ftlab render: the same checks, lock, manifest
  }
  py::dict d;
  d["frames"] = r.stats.frames;
  d["path"] = r.written;
  d["render_s"] = r.stats.render_s;
  d["total_s"] = r.stats.total_s;
  return d;
}

// ftlab.sweep's options: the axes as given ({key: [values]}), one shard of N (1/1: all).
SweepCommandOptions SweepOptions(
    const std::string& path,
    const std::vector<std::pair<std::string, std::vector<std::string>>>& vary,
    const std::vector<std::string>& sets, int jobs, int shard_k, int shard_n) {
  SweepCommandOptions o;
  o.scenario = path;
  for (const auto& [key, values] : vary) o.axes.push_back(MakeSweepAxis(key, values));
  o.sets = sets;
  o.jobs = jobs;
  if (shard_k != 1 || shard_n != 1) o.shard = Shard{shard_k, shard_n};
  o.write_outputs = false;
  return o;
}

py::dict SweepDict(const SweepCommandResult& r) {
  py::list out;
  for (const SweepRow& row : r.rows) {
    py::dict d;
    d["index"] = row.index;
    py::dict values;
    for (size_t a = 0; a < r.axes.size(); ++a) values[py::str(r.axes[a].key)] = row.values[a];
    d["values"] = values;
    d["exit_code"] = row.exit_code;
    d["message"] = row.message;
    d["metrics"] = ToPython(row.metrics);
    out.append(d);
  }
  py::dict d;
  d["rows"] = out;
  d["csv"] = r.Csv();
  return d;
}

SweepCommandResult RunSweepReleased(const SweepCommandOptions& o) {
  py::gil_scoped_release release;
  return RunSweepCommand(o);
}

// One shard of a sweep into DIR/part-K-of-N.json (a process of ftlab.sweep's process pool):
// as `ftlab sweep --shard K/N --out DIR`.
void SweepPart(const std::string& path,
               const std::vector<std::pair<std::string, std::vector<std::string>>>& vary,
               const std::vector<std::string>& sets, int shard_k, int shard_n,
               const std::string& dir) {
  SweepCommandOptions o = SweepOptions(path, vary, sets, 1, shard_k, shard_n);
  o.shard = Shard{shard_k, shard_n};
  o.out_dir = dir;
  o.write_outputs = true;
  RunSweepReleased(o);
}

py::dict SweepMerge(const std::string& dir) {
  SweepCommandOptions o;
  o.merge_dir = dir;
  o.write_outputs = false;
  return SweepDict(RunSweepCommand(o));
}

py::dict Sweep(const std::string& path, const std::vector<std::pair<std::string, std::vector<std::string>>>& vary,
               const std::vector<std::string>& sets, int jobs, int shard_k, int shard_n) {
  return SweepDict(RunSweepReleased(SweepOptions(path, vary, sets, jobs, shard_k, shard_n)));
}

// A run's result and the step-wise session.
void BindRuns(py::module_& m) {
  py::class_<PyResult>(m, "Result")
      .def_property_readonly("status", [](const PyResult& p) { return RunStatusName(p.r.status); })
      .def_property_readonly("exit_code", [](const PyResult& p) { return p.r.ExitCode(); })
      .def_property_readonly("diagnostic", [](const PyResult& p) { return p.r.diagnostic; })
      .def_property_readonly("metrics", [](const PyResult& p) { return ToPython(p.r.metrics); })
      .def_property_readonly("failures", [](const PyResult& p) { return p.r.failures; })
      .def_property_readonly("checks",
                             [](const PyResult& p) {
                               py::list l;
                               for (const CheckResult& c : p.r.checks) {
                                 py::dict d;
                                 d["metric"] = c.bound.metric;
                                 d["value"] = c.value ? py::object(py::float_(*c.value)) : py::none();
                                 d["min"] = c.bound.min ? py::object(py::float_(*c.bound.min)) : py::none();
                                 d["max"] = c.bound.max ? py::object(py::float_(*c.bound.max)) : py::none();
                                 d["pass"] = c.pass;
                                 l.append(d);
                               }
                               return l;
                             })
      .def_property_readonly("timeseries_columns", &TimeseriesColumns)
      .def_property_readonly("timeseries_units", &TimeseriesUnits)
      .def_property_readonly("metrics_json", [](const PyResult& p) { return p.r.metrics_document; })
      .def_property_readonly("scenario_yaml", [](const PyResult& p) { return p.resolved_yaml; })
      .def_property_readonly("out_dir", [](const PyResult& p) { return p.r.out_dir; })
      .def_property_readonly("steps", [](const PyResult& p) { return p.r.steps; })
      .def_property_readonly("sim_time_s", [](const PyResult& p) { return p.r.sim_time_s; })
      .def_property_readonly("wall_time_s", [](const PyResult& p) { return p.r.wall_time_s; })
      .def_property_readonly("loop_time_s", [](const PyResult& p) { return p.r.loop_time_s; })
      .def("save", &PyResult::Save, py::arg("dir"));

  py::class_<PySession>(m, "Session")
      .def(py::init<const std::string&, const std::vector<std::string>&, const std::string&>(),
           py::arg("path"), py::arg("sets"), py::arg("out"))
      .def("step", &PySession::Step, py::arg("n") = 1)
      .def("state", &PySession::State)
      .def("finish", &PySession::Finish)
      .def_property_readonly("duration", &PySession::duration)
      .def_property_readonly("scheduled_steps", &PySession::scheduled_steps);

}

// The mirrors of the CLI's commands.
void BindCommands(py::module_& m) {
  m.def("run", &RunOne, py::arg("path"), py::arg("sets"), py::arg("out"));
  m.def("sweep", &Sweep, py::arg("path"), py::arg("vary"), py::arg("sets"), py::arg("jobs"),
        py::arg("shard_k"), py::arg("shard_n"));
  m.def("sweep_part", &SweepPart, py::arg("path"), py::arg("vary"), py::arg("sets"),
        py::arg("shard_k"), py::arg("shard_n"), py::arg("dir"));
  m.def("sweep_merge", &SweepMerge, py::arg("dir"));
  // A forked sweep worker ends with its parent, however the parent ends (SIGKILL included).
  m.def("die_with_parent", [] {
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0) throw InputError("prctl(PR_SET_PDEATHSIG) failed");
  });
  m.def("validate", [](const std::string& path, const std::vector<std::string>& sets) {
    LoadScenario(path, sets);
  });
  m.def("render", &Render, py::arg("run_dir"), py::arg("camera"), py::arg("fps"),
        py::arg("slowmo"), py::arg("width"), py::arg("height"), py::arg("msaa"),
        py::arg("frames"), py::arg("out"));
}

}  // namespace
}  // namespace ftlab

PYBIND11_MODULE(_ftlab, m) {
  using namespace ftlab;
  m.doc() = "ftlab: robot force-torque testbed on MuJoCo (the C++ core; use the ftlab package)";
  InstallMujocoHandlers();  // (Python keeps its own signal handlers)
#ifdef FTLAB_BUILD_LAW_DIR
  AddLawSearchDir(FTLAB_BUILD_LAW_DIR);  // the example law of this build (bare library names)
#endif

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });

  BindLaws(m);
  BindRuns(m);
  BindCommands(m);
  BindCommandLayer(m);
  m.attr("law_api_version") = kLawApiVersion;
  m.attr("__version__") = Version();
}
