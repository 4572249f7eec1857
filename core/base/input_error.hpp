// Bad user input: the message names the file and the offending entry. The CLI maps it to
// exit status 2, every other exception to an internal error.
#pragma once

#include <stdexcept>

namespace aspomdp {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aspomdp
