#include "scenario/law_library.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

#include "control/compliance_law.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

// Each host law in a registry of its own, so a UserLaw's factory pointer stays valid whatever
// is registered later.
std::mutex host_mu;
std::map<std::string, std::shared_ptr<const LawRegistry>>& HostLaws() {
  static auto* laws = new std::map<std::string, std::shared_ptr<const LawRegistry>>;
  return *laws;  // never destroyed: laws may be looked up until the process ends
}

std::vector<std::string>& SearchDirs() {
  static auto* dirs = new std::vector<std::string>;
  return *dirs;
}

std::string ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

// ftlab's own laws behind a factory (typed `law.params`): the baseline.
const std::shared_ptr<const LawRegistry>& BuiltInLaws() {
  static const auto* laws = [] {
    auto r = std::make_shared<LawRegistry>();
    r->Add(ComplianceLawFactory());
    return new std::shared_ptr<const LawRegistry>(std::move(r));
  }();
  return *laws;
}

}  // namespace

std::string FindLawLibrary(const std::string& library, const std::string& scenario_dir) {
  if (library.find('/') != std::string::npos) {
    fs::path p(library);
    if (p.is_relative()) p = fs::path(scenario_dir) / p;
    return fs::is_regular_file(p) ? p.lexically_normal().string() : std::string();
  }
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("FTLAB_LAW_PATH")) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':');) {
      if (!d.empty()) dirs.push_back(d);
    }
  }
  {
    std::lock_guard<std::mutex> lock(host_mu);
    dirs.insert(dirs.end(), SearchDirs().begin(), SearchDirs().end());
  }
  const std::string exe_dir = ExecutableDir();
  if (!exe_dir.empty()) dirs.push_back(exe_dir + "/laws");
  for (const std::string& d : dirs) {
    const fs::path p = fs::path(d) / ("lib" + library + ".so");
    if (fs::is_regular_file(p)) return p.string();
  }
  return "";
}

UserLaw LoadUserLaw(const std::string& path, const std::string& name, std::string* error) {
  UserLaw out;
  out.library = path;
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    *error = "cannot load law library '" + path + "': " + dlerror();
    return out;
  }
  using Version = int (*)();
  using Register = void (*)(LawRegistry*);
  const auto version = reinterpret_cast<Version>(dlsym(handle, "ftlab_law_api_version"));
  const auto reg = reinterpret_cast<Register>(dlsym(handle, "ftlab_register_laws"));
  if (!version || !reg) {
    *error = "'" + path + "' is no ftlab law library (it exports no ftlab_register_laws; expected "
             "a library defining FTLAB_REGISTER_LAWS from control/law_registry.h)";
    return out;
  }
  if (version() != kLawApiVersion) {
    *error = "'" + path + "' was built for law API version " + std::to_string(version()) +
             ", expected " + std::to_string(kLawApiVersion) + " (rebuild it against this ftlab)";
    return out;
  }
  auto registry = std::make_shared<LawRegistry>();
  reg(registry.get());
  out.factory = registry->Find(name);
  out.registry = registry;
  if (!out.factory) {
    std::string names;
    for (const std::string& n : registry->Names()) names += (names.empty() ? "'" : ", '") + n + "'";
    *error = "'" + path + "' has no law '" + name + "' (it has " +
             (names.empty() ? std::string("none") : names) + ")";
  }
  return out;
}

std::string BuiltInNames() {
  std::string names;
  for (const std::string& n : BuiltInLaws()->Names()) names += (names.empty() ? "'" : ", '") + n + "'";
  return names;
}

std::vector<std::string> BuiltInFactoryLaws(const std::string& task) {
  std::vector<std::string> out;
  for (const std::string& n : BuiltInLaws()->Names()) {
    const auto& tasks = BuiltInLaws()->Find(n)->tasks;
    if (std::find(tasks.begin(), tasks.end(), task) != tasks.end()) out.push_back(n);
  }
  return out;
}

void AddLawSearchDir(const std::string& dir) {
  std::lock_guard<std::mutex> lock(host_mu);
  SearchDirs().push_back(dir);
}

void RegisterHostLaw(LawFactory factory) {
  auto registry = std::make_shared<LawRegistry>();
  const std::string name = factory.name;
  registry->Add(std::move(factory));
  std::lock_guard<std::mutex> lock(host_mu);
  HostLaws()[name] = std::move(registry);
}

UserLaw FindHostLaw(const std::string& name, std::string* error) {
  UserLaw out;
  if (const LawFactory* f = BuiltInLaws()->Find(name)) {
    out.registry = BuiltInLaws();
    out.factory = f;
    return out;
  }
  std::lock_guard<std::mutex> lock(host_mu);
  const auto it = HostLaws().find(name);
  if (it != HostLaws().end()) {
    out.registry = it->second;
    out.factory = it->second->Find(name);
    return out;
  }
  std::string names;
  for (const auto& [n, r] : HostLaws()) names += (names.empty() ? "'" : ", '") + n + "'";
  *error = "law '" + name + "' is neither built in nor registered by this program (built in: " +
           BuiltInNames() + "; registered: " + (names.empty() ? std::string("none") : names) +
           "); a law from a shared library needs `library:`";
  return out;
}

}  // namespace ftlab
