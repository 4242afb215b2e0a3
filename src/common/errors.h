// One error model for bad input: every error a user can fix (a file, a key, a value, a model, an
// output folder) derives from InputError and maps to exit code 2; anything else is a defect.
#pragma once

#include <stdexcept>
#include <string>

namespace ftlab {

/// Bad input a user can fix. The message is one line naming the file, the key, the value and
/// what was expected. Subclasses say which kind of input it was; callers catch this base.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ftlab
