// Loading a users' law library (a shared library exporting FTLAB_REGISTER_LAWS) for a scenario.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/law_registry.h"

namespace ftlab {

/// A law found in a loaded library. The library stays loaded for the life of the process (laws
/// it made may outlive any scenario), so nothing here unloads it.
struct UserLaw {
  std::string library;  ///< the file it came from
  std::shared_ptr<const LawRegistry> registry;
  const LawFactory* factory = nullptr;  ///< in *registry
};

/// Where `library` is: a path (absolute, or relative to `scenario_dir`), or a bare name
/// ("ftlab_admittance") searched as lib<name>.so in $FTLAB_LAW_PATH (':'-separated folders), the
/// folders of AddLawSearchDir, and then in the folder `laws/` beside the running executable. ""
/// if not found.
std::string FindLawLibrary(const std::string& library, const std::string& scenario_dir);

/// Loads `path` and finds law `name` in it. Returns an empty `factory` with *error set (one line:
/// what is wrong and what was expected) if the file cannot be loaded, exports no
/// ftlab_register_laws, was built for another kLawApiVersion, or has no law of that name.
UserLaw LoadUserLaw(const std::string& path, const std::string& name, std::string* error);

/// Adds a folder searched for bare library names after $FTLAB_LAW_PATH (the Python module
/// adds its build's laws/ folder). Thread-safe.
void AddLawSearchDir(const std::string& dir);

/// Laws registered in this process by the program that embeds ftlab (the Python module's
/// ftlab.register_law): a phase's `law: {name, params}` without `library` names one of them.
/// Registering a name again replaces it (for the runs loaded afterwards). Thread-safe.
void RegisterHostLaw(LawFactory factory);
/// The names of ftlab's own factory laws serving `task` ("compliance" for "force_torque"):
/// a phase names one as `law: NAME` or `law: {name: NAME, params: {...}}`.
std::vector<std::string> BuiltInFactoryLaws(const std::string& task);
std::string BuiltInNames();  ///< all of them, quoted, comma-separated

/// ftlab's factory law `name`, else the host law `name` (`library` is ""); an empty `factory`
/// with *error set (naming the built-in and the registered laws) if there is none.
UserLaw FindHostLaw(const std::string& name, std::string* error);

}  // namespace ftlab
