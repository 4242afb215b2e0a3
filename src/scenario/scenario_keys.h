// The declared sections and keys of a scenario file (key_spec.h).
#pragma once

#include "schema/key_spec.h"

namespace ftlab {

/// Every section of a scenario file; the scenario readers read through it.
const DocumentSchema& ScenarioSchema();

}  // namespace ftlab
