// ftlab's version, from one place: the CMake project's VERSION (the CLI's --version, every run's
// manifest, Python's ftlab.__version__).
#pragma once

namespace ftlab {

/// "0.1.0".
const char* Version();

}  // namespace ftlab
