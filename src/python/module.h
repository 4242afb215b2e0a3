// The parts of the Python module _ftlab (internal to src/python/).
#pragma once

#include <pybind11/pybind11.h>

namespace ftlab {

/// LawInput, LawOutput, LawParam and register_law (laws.cc).
void BindLaws(pybind11::module_& m);

}  // namespace ftlab
