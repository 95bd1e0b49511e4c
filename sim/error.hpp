#pragma once
// The one exception type of automode: a message meant for the user, printed as one line
// by the command-line tool. Thrown at the edges (files, strings, command line), never in
// the per-step loop.
#include <stdexcept>
#include <string>

namespace automode {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace automode
