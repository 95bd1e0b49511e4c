#include "runner/svg.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "base/files.hpp"
#include "sim/error.hpp"

extern char** environ;

namespace automode::runner {

namespace {

namespace fs = std::filesystem;

// A folder of its own for the files `dot` reads and writes, removed at the end.
class ScratchDir {
 public:
  ScratchDir() {
    std::error_code ec;
    const fs::path base = fs::temp_directory_path(ec);
    if (ec)
      throw Error(fmt::format("dot --svg: no temporary folder ({}; check TMPDIR)", ec.message()));
    std::string path = (base / "automode-dot-XXXXXX").string();
    if (::mkdtemp(path.data()) == nullptr)
      throw Error(
          fmt::format("dot --svg: cannot make a temporary folder ({})", std::strerror(errno)));
    path_ = path;
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string file(const char* name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

std::string read_small(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string dot_to_svg(const std::string& dot_text) {
  const ScratchDir dir;
  const std::string input = dir.file("pfsm.dot"), output = dir.file("pfsm.svg"),
                    errors = dir.file("errors.txt");
  {
    std::ofstream file(input, std::ios::binary);
    file << dot_text;
    if (!file.flush()) throw Error(fmt::format("dot --svg: cannot write {}", input));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  std::string program = "dot", format = "-Tsvg", flag = "-o", out = output, in = input;
  char* argv[] = {program.data(), format.data(), flag.data(), out.data(), in.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "dot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned == ENOENT) {
    throw Error(
        "dot --svg: Graphviz's dot is not installed (not on PATH); scripts/setup installs it "
        "(Debian package graphviz)");
  }
  if (spawned != 0)
    throw Error(fmt::format("dot --svg: cannot start Graphviz's dot ({})", std::strerror(spawned)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw Error(fmt::format("dot --svg: lost Graphviz's dot ({})", std::strerror(errno)));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string first = read_small(errors);
    first = first.substr(0, first.find('\n'));
    throw Error(
        fmt::format("dot --svg: Graphviz's dot failed{}{}", first.empty() ? "" : ": ", first));
  }
  return read_small(output);
}

}  // namespace automode::runner
