// A law library whose registration throws (an int, not a std::exception), for tests/hostile.
#include "control/law_registry.h"

FTLAB_REGISTER_LAWS(registry) {
  (void)registry;
  throw 3;
}
