#pragma once
// Levels for what automode says on stderr (docs/outputs.md, "Log levels"). One spdlog logger,
// whose only sink prints through Console (runner/console.hpp), so that every message goes
// above a progress line on a terminal. The messages are whole lines, worded by the caller; the
// level decides only whether they are shown:
//   error  the one line a failing command ends with (always shown);
//   warn   "automode race: warning: ...", interruptions, retries and heartbeats;
//   info   plans, iteration summaries, the progress line (the default level);
//   debug  one line per experiment (race) or generation's fitnesses (evolution);
//   trace  the target-runner's command line for each call as well.
// The level comes from AUTOMODE_LOG_LEVEL, then from a command's --log-level.
#include <spdlog/common.h>

#include <exception>
#include <string>

namespace automode::runner {

// "error", "warn", "info", "debug" or "trace"; anything else throws Error naming `what`.
spdlog::level::level_enum parse_log_level(const std::string& text, const std::string& what);
const char* log_level_name(spdlog::level::level_enum level);

// Reads AUTOMODE_LOG_LEVEL (unset or empty: info); called by main before any command.
void init_log();
void set_log_level(spdlog::level::level_enum level);
spdlog::level::level_enum log_level();
bool log_enabled(spdlog::level::level_enum level);

// Whole lines (each ending in '\n'; one is added when missing).
void log_error(const std::string& text);
void log_warn(const std::string& text);
void log_info(const std::string& text);
void log_debug(const std::string& text);
void log_trace(const std::string& text);

// The error line a failing command ends with: "automode: <what>" for our own errors (bad input,
// a failed race), "automode: internal error: <what>" for any other exception. main() prints it;
// so does an MPI rank 0 that must print before it releases the workers (docs/mpi.md).
void log_failure(const std::exception& error);

}  // namespace automode::runner
