#include "scenario/law_library.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace ftlab {
namespace {

namespace fs = std::filesystem;

std::string ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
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

}  // namespace ftlab
