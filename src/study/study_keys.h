// The declared sections and keys of a study file (scenario/key_spec.h).
#pragma once

#include "scenario/key_spec.h"

namespace ftlab {

/// Every section of a study file; the study reader reads through it.
const DocumentSchema& StudySchema();

}  // namespace ftlab
