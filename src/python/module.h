// The parts of the Python module _ftlab (internal to src/python/).
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace ftlab {

/// LawInput, LawOutput, LawParam and register_law (laws.cc).
void BindLaws(pybind11::module_& m);

/// orient, ik and check: the command layer's functions (src/commands/), as the CLI calls them
/// (commands.cc).
void BindCommandLayer(pybind11::module_& m);

/// nlohmann::json -> Python (dict, list, float, int, bool, str, None) (module.cc).
pybind11::object ToPython(const nlohmann::json& j);

}  // namespace ftlab
