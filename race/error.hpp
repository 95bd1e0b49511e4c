#pragma once
// The user-facing exception of race/: a message meant for the user, printed as one line by
// the command-line tool (which catches std::runtime_error). race/ knows nothing of sim/, so it
// has its own type rather than automode::Error.
#include <stdexcept>
#include <string>

namespace automode::race {

class RaceError : public std::runtime_error {
 public:
  explicit RaceError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace automode::race
