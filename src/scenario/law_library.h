// Loading a users' law library (a shared library exporting FTLAB_REGISTER_LAWS) for a scenario.
#pragma once

#include <memory>
#include <string>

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
/// ("ftlab_admittance") searched as lib<name>.so in $FTLAB_LAW_PATH (':'-separated folders) and
/// then in the folder `laws/` beside the running executable. "" if not found.
std::string FindLawLibrary(const std::string& library, const std::string& scenario_dir);

/// Loads `path` and finds law `name` in it. Returns an empty `factory` with *error set (one line:
/// what is wrong and what was expected) if the file cannot be loaded, exports no
/// ftlab_register_laws, was built for another kLawApiVersion, or has no law of that name.
UserLaw LoadUserLaw(const std::string& path, const std::string& name, std::string* error);

}  // namespace ftlab
