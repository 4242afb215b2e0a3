// The declared sections and keys of a study file (schema/key_spec.h).
#pragma once

#include "schema/key_spec.h"

namespace ftlab {

/// Every section of a study file; the study reader reads through it.
const DocumentSchema& StudySchema();

}  // namespace ftlab
