#include "runner/version.hpp"

#include <fmt/format.h>

namespace automode::runner {

std::string version_line() {
  return fmt::format("automode " AUTOMODE_VERSION " (commit {})\n", build_commit());
}

}  // namespace automode::runner
