#pragma once
// Runs the built `automode` binary and captures its exit status, stdout and stderr.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tests/support/temp_dir.hpp"

namespace automode::testing {

struct CliResult {
  int status = -1;
  std::string out, err;
};

// A fresh folder of its own under $TMPDIR (or /tmp), named after `stem`; empty on failure.
inline std::string make_temp_dir(const std::string& stem) {
  const char* base = std::getenv("TMPDIR");
  std::string path = std::string(base != nullptr && *base != 0 ? base : "/tmp") + "/automode-" +
                     stem + "-XXXXXX";
  return mkdtemp(path.data()) != nullptr ? path : std::string();
}

// An error as every command must give one: exit status 1, nothing on stdout, and exactly one
// line on stderr, which holds `needle` (what is wrong). EXPECT_TRUE(is_one_line_error(r, "..."));
inline ::testing::AssertionResult is_one_line_error(const CliResult& r, const std::string& needle) {
  std::size_t lines = 0;
  for (char c : r.err) lines += c == '\n';
  if (r.status != 1)
    return ::testing::AssertionFailure() << "exit status " << r.status << ", stderr: " << r.err;
  if (!r.out.empty()) return ::testing::AssertionFailure() << "stdout is not empty: " << r.out;
  if (lines != 1 || r.err.back() != '\n')
    return ::testing::AssertionFailure() << "stderr is not one line: " << r.err;
  if (r.err.find(needle) == std::string::npos)
    return ::testing::AssertionFailure() << "\"" << needle << "\" not in stderr: " << r.err;
  return ::testing::AssertionSuccess();
}

inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Whether the file at `path` starts with the PNG signature.
inline bool is_png(const std::string& path) {
  return read_all(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0;
}

// Where and how run_program starts the child.
struct RunOptions {
  std::string cwd;                                        // empty: the test's cwd
  std::vector<std::pair<std::string, std::string>> env;   // extra environment variables
  bool merge_stderr = false;                              // stderr into out, like irace's logs
};

// A fresh folder inside the running test's own (test_dir()) for one command to run in.
inline std::string fresh_cwd() {
  std::string path = test_dir().path() + "/cwd-XXXXXX";
  if (mkdtemp(path.data()) == nullptr) throw std::runtime_error("mkdtemp " + path);
  return path;
}

// Whether `args` run a race of AUTOMODE_BINARY's, which writes irace.Rdata in its execDir
// ("./" by default, as irace's): such a race runs in a fresh folder of its own (fresh_cwd())
// unless told where, so that no two tests share that file; its inputs are absolute paths.
inline bool is_race(const std::string& program, const std::vector<std::string>& args) {
  return program == AUTOMODE_BINARY && !args.empty() && args[0] == "race";
}

// In a forked child: replaces it with `program` and `args` (no shell), or exits with 127.
[[noreturn]] inline void exec_program(const std::string& program,
                                      const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string bin = program;
  argv.push_back(bin.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(bin.c_str(), argv.data());
  _exit(127);
}

// Runs `program` with `args` (no shell: arguments pass through unchanged).
inline CliResult run_program(const std::string& program, const std::vector<std::string>& args,
                             const RunOptions& given = {}) {
  RunOptions options = given;
  if (options.cwd.empty() && is_race(program, args)) options.cwd = fresh_cwd();
  // The child's stdout and stderr go to files in a folder of this call's own.
  const TempDir files("cli");
  const std::string out_path = files.file("out"), err_path = files.file("err");
  std::fflush(nullptr);  // else the child's freopen writes out what this process buffered
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen(out_path.c_str(), "w", stdout)) _exit(127);
    if (options.merge_stderr) {
      if (dup2(fileno(stdout), fileno(stderr)) < 0) _exit(127);
    } else if (!std::freopen(err_path.c_str(), "w", stderr)) {
      _exit(127);
    }
    if (!options.cwd.empty() && chdir(options.cwd.c_str()) != 0) _exit(127);
    // The developer's log level would change what the tests read on stderr.
    unsetenv("AUTOMODE_LOG_LEVEL");
    for (const auto& [name, value] : options.env) setenv(name.c_str(), value.c_str(), 1);
    exec_program(program, args);
  }
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  CliResult r;
  r.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  r.out = read_all(out_path);
  if (!options.merge_stderr) r.err = read_all(err_path);
  return r;
}

// Runs AUTOMODE_BINARY with `args` (a race in a fresh folder: is_race()).
inline CliResult run_cli(const std::vector<std::string>& args) {
  return run_program(AUTOMODE_BINARY, args);
}

// Starts `program` with `args` in the background, stdout to /dev/null, stderr to `err_path`,
// with `env` added to the environment (a race in a fresh folder: is_race()); the child is killed
// if the test process dies. Returns its pid (-1 if it could not be started).
inline pid_t start_program(const std::string& program, const std::vector<std::string>& args,
                           const std::string& err_path,
                           const std::vector<std::pair<std::string, std::string>>& env = {}) {
  // Everything the child needs is built before fork(): after it, only async-signal-safe calls.
  std::string bin = program;
  std::vector<std::string> copy = args;
  std::vector<char*> argv{bin.data()};
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> entries;
  for (const auto& [name, value] : env) entries.push_back(name + "=" + value);
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    bool replaced = false;
    for (const auto& [name, value] : env) replaced = replaced || entry.rfind(name + "=", 0) == 0;
    if (!replaced && entry.rfind("AUTOMODE_LOG_LEVEL=", 0) != 0) entries.push_back(entry);
  }
  std::vector<char*> envp;
  for (auto& e : entries) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string cwd = is_race(program, args) ? fresh_cwd() : std::string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(127);
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(127);
    const int out = open("/dev/null", O_WRONLY);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0 || dup2(out, 1) < 0 || dup2(err, 2) < 0) _exit(127);
    execve(bin.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  return pid;
}

// start_program() of AUTOMODE_BINARY.
inline pid_t start_cli(const std::vector<std::string>& args, const std::string& err_path,
                       const std::vector<std::pair<std::string, std::string>>& env = {}) {
  return start_program(AUTOMODE_BINARY, args, err_path, env);
}

// Polls `ready()` every 10 ms while the child `pid` runs. Returns true once it holds (the
// child still running); false when the child exited first (then *wstatus is its status) or,
// only as a guard against a hang, when `guard` passed without it (the child is then killed
// and *wstatus says so). How fast the child is never changes the result.
template <typename Ready>
bool wait_while_running(pid_t pid, Ready ready, int* wstatus,
                        std::chrono::seconds guard = std::chrono::seconds(600)) {
  const auto give_up = std::chrono::steady_clock::now() + guard;
  while (!ready()) {
    if (waitpid(pid, wstatus, WNOHANG) == pid) return false;
    if (std::chrono::steady_clock::now() > give_up) {
      ::kill(pid, SIGKILL);
      waitpid(pid, wstatus, 0);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// Splits a PFSM string into tokens.
inline std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// The PFSM on the first line after "# Best configurations as commandlines" (the
// configuration ID removed); empty when there is none.
inline std::vector<std::string> best_pfsm(const std::string& out) {
  const std::size_t header = out.find("# Best configurations as commandlines");
  if (header == std::string::npos) return {};
  std::istringstream lines(out.substr(header));
  std::string line;
  std::getline(lines, line);
  if (!std::getline(lines, line)) return {};
  std::vector<std::string> tokens = words(line);
  if (!tokens.empty()) tokens.erase(tokens.begin());
  return tokens;
}

inline bool env_is(const char* name, const char* value) {
  const char* v = std::getenv(name);
  return v != nullptr && std::string(v) == value;
}

}  // namespace automode::testing

// For a test that needs an optional tool (R, irace) at `path`: if it is missing the test
// fails (always with CI=true); AUTOMODE_SKIP_R=1 skips it explicitly, saying so.
#define AUTOMODE_REQUIRE_TOOL(path, what)                                                   \
  do {                                                                                      \
    if (access((path), X_OK) != 0) {                                                        \
      if (::automode::testing::env_is("CI", "true"))                                        \
        FAIL() << what << " not found at " << (path)                                        \
               << " (CI=true): install it with scripts/setup --with-r";                    \
      if (::automode::testing::env_is("AUTOMODE_SKIP_R", "1"))                              \
        GTEST_SKIP() << "AUTOMODE_SKIP_R=1: " << what << " not run";                        \
      FAIL() << what << " not found at " << (path)                                          \
             << ": install it with scripts/setup --with-r, or set AUTOMODE_SKIP_R=1 to skip"; \
    }                                                                                       \
  } while (false)
