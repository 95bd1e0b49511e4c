// The commit automode was built from, embedded at build time (runner/version_stamp.cmake).
#pragma once

#include <string>

namespace automode::runner {

// The 40-hex git commit of the source tree the binary was built from, followed by "-dirty"
// when the folders it is built from had uncommitted changes or untracked files at build time;
// "unknown" for a source tree without git (a tarball). `automode --version` prints it
// (docs/paper-protocol.md, Fingerprint).
const char* build_commit();

// "automode VERSION (commit COMMIT)\n", what `automode --version` and `automode race -v` print.
std::string version_line();

}  // namespace automode::runner
