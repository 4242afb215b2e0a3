#include "scenario/law_library.h"

#include <dlfcn.h>
#include <elf.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

#include "common/errors.h"
#include "control/compliance_law.h"
#include "io/input_file.h"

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

namespace {

// "" if `path` is a whole ELF shared object of this machine's class: its header, and every
// segment the loader maps lies inside the file (a truncated library would be mapped past its
// end and crash the process with SIGBUS at the first touch), else what is wrong.
std::string CheckElf(const std::string& path) {
  std::string bytes;
  try {
    bytes = ReadInputFile(path, 1024 * kMiB, "law library");
  } catch (const std::exception& e) {
    return e.what();
  }
  if (bytes.size() < sizeof(Elf64_Ehdr) || std::memcmp(bytes.data(), ELFMAG, SELFMAG) != 0) {
    return "'" + path + "' is no ELF shared library";
  }
  Elf64_Ehdr eh;
  std::memcpy(&eh, bytes.data(), sizeof(eh));
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_type != ET_DYN) {
    return "'" + path + "' is no 64-bit ELF shared library (type " + std::to_string(eh.e_type) + ")";
  }
  const uint64_t size = bytes.size();
  if (eh.e_phentsize != sizeof(Elf64_Phdr) || eh.e_phoff > size ||
      eh.e_phnum * uint64_t{sizeof(Elf64_Phdr)} > size - eh.e_phoff) {
    return "'" + path + "' is truncated or damaged (its program headers lie outside the file)";
  }
  for (int i = 0; i < eh.e_phnum; ++i) {
    Elf64_Phdr ph;
    std::memcpy(&ph, bytes.data() + eh.e_phoff + i * sizeof(Elf64_Phdr), sizeof(ph));
    if ((ph.p_type == PT_LOAD || ph.p_type == PT_DYNAMIC) &&
        (ph.p_offset > size || ph.p_filesz > size - ph.p_offset)) {
      return "'" + path + "' is truncated (" + std::to_string(size) + " bytes; a segment ends at " +
             std::to_string(ph.p_offset + ph.p_filesz) + "): rebuild it";
    }
  }
  return "";
}

// The law's declared parameters are well formed: one line naming the first bad one.
std::string CheckParams(const std::string& path, const LawFactory& f) {
  for (const LawParam& p : f.params) {
    const std::string where = "'" + path + "': law '" + f.name + "', parameter '" + p.name + "': ";
    if (p.name.empty()) return where + "has no name";
    if (p.name.find_first_of(".[]") != std::string::npos) {
      return where + "a name with '.', '[' or ']' (expected a plain key of law.params)";
    }
    if (p.type == LawParam::Type::kFlag && p.def != 0.0 && p.def != 1.0) {
      return where + "a flag's default " + std::to_string(p.def) + " is neither 0 nor 1";
    }
    if (std::isnan(p.min) || std::isnan(p.max) || p.min > p.max) {
      return where + "range [" + std::to_string(p.min) + ", " + std::to_string(p.max) +
             "] is empty (expected min <= max)";
    }
    if (!std::isfinite(p.def) || p.def < p.min || p.def > p.max) {
      return where + "default " + std::to_string(p.def) + " is not a finite number in [" +
             std::to_string(p.min) + ", " + std::to_string(p.max) + "]";
    }
  }
  return "";
}

}  // namespace

UserLaw LoadUserLaw(const std::string& path, const std::string& name, std::string* error) {
  UserLaw out;
  out.library = path;
  if (const std::string bad = CheckElf(path); !bad.empty()) {
    *error = "cannot load law library: " + bad;
    return out;
  }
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
  try {
    reg(registry.get());
  } catch (const std::exception& e) {
    *error = "'" + path + "': registering its laws threw: " + e.what();
    return out;
  } catch (...) {
    *error = "'" + path + "': registering its laws threw an exception that is no std::exception";
    return out;
  }
  out.factory = registry->Find(name);
  out.registry = registry;
  if (!out.factory) {
    std::string names;
    for (const std::string& n : registry->Names()) names += (names.empty() ? "'" : ", '") + n + "'";
    *error = "'" + path + "' has no law '" + name + "' (it has " +
             (names.empty() ? std::string("none") : names) + ")";
    return out;
  }
  if (const std::string bad = CheckParams(path, *out.factory); !bad.empty()) {
    *error = bad;
    out.factory = nullptr;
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
  if (BuiltInLaws()->Find(factory.name)) {
    throw InputError("register_law('" + factory.name + "'): the name of a built-in law (" +
                     BuiltInNames() + "); choose another name");
  }
  if (const std::string bad = CheckParams("register_law", factory); !bad.empty()) throw InputError(bad);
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
