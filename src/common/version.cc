#include "common/version.h"

namespace ftlab {

const char* Version() { return FTLAB_VERSION; }

}  // namespace ftlab
