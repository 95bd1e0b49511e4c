// runner/log.hpp: the level names and what each level lets through.
#include "runner/log.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tests/support/temp_dir.hpp"

namespace automode::runner {
namespace {

TEST(Log, LevelNamesReadBack) {
  for (const char* name : {"error", "warn", "info", "debug", "trace"})
    EXPECT_STREQ(log_level_name(parse_log_level(name, "--log-level")), name);
  EXPECT_EQ(parse_log_level("warn", "x"), spdlog::level::warn);
}

TEST(Log, UnknownLevelsAreRefusedByName) {
  for (const char* bad : {"", "Info", "warning", "off", "critical", "2", " info"}) {
    try {
      parse_log_level(bad, "--log-level");
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const std::exception& e) {
      EXPECT_EQ(std::string(e.what()), "--log-level: unknown log level \"" + std::string(bad) +
                                           "\" (error, warn, info, debug or trace)");
    }
  }
}

TEST(Log, EachLevelShowsItselfAndWhatIsAboveIt) {
  const spdlog::level::level_enum before = log_level();
  set_log_level(spdlog::level::warn);
  EXPECT_TRUE(log_enabled(spdlog::level::err));
  EXPECT_TRUE(log_enabled(spdlog::level::warn));
  EXPECT_FALSE(log_enabled(spdlog::level::info));
  set_log_level(spdlog::level::trace);
  EXPECT_TRUE(log_enabled(spdlog::level::debug));
  EXPECT_TRUE(log_enabled(spdlog::level::trace));
  set_log_level(spdlog::level::err);
  EXPECT_TRUE(log_enabled(spdlog::level::err));
  EXPECT_FALSE(log_enabled(spdlog::level::warn));
  set_log_level(before);
}

// What `f` writes on stderr (file descriptor 2, where Console writes).
std::string stderr_of(const std::function<void()>& f) {
  const testing::TempDir dir("log");
  const std::string path = dir.file("stderr");
  std::fflush(stderr);
  const int file = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  const int saved = ::dup(STDERR_FILENO);
  if (file < 0 || saved < 0 || ::dup2(file, STDERR_FILENO) < 0) {
    ADD_FAILURE() << "cannot redirect stderr";
    return "";
  }
  f();
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  ::close(file);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Each message as worded, braces included (never a format string), one line each; the level
// hides what is below it.
TEST(Log, MessagesArePrintedAsWordedAtTheirLevel) {
  const spdlog::level::level_enum before = log_level();
  set_log_level(spdlog::level::info);
  EXPECT_EQ(stderr_of([] {
              log_info("path a{}b {:>3}");
              log_warn("two\n");
              log_debug("hidden");
              log_error("last");
            }),
            "path a{}b {:>3}\ntwo\nlast\n");
  set_log_level(spdlog::level::trace);
  EXPECT_EQ(stderr_of([] {
              log_debug("d");
              log_trace("t");
            }),
            "d\nt\n");
  set_log_level(before);
}

}  // namespace
}  // namespace automode::runner
