// The plotting scripts (scripts/plot_run.py, plot_study.py) run on a result folder with a
// Python that has matplotlib (Debian's /usr/bin/python3 first).
#pragma once

#include <string>

namespace ftlab {

/// Runs scripts/SCRIPT (or the script $ENV_OVERRIDE names) on `dir`; 0 if it succeeded, else 2
/// with one line on stderr saying why. An interrupt stops it within 20 ms (Interrupted).
int RunPlotScript(const char* script_name, const char* env_override, const std::string& dir);

}  // namespace ftlab
