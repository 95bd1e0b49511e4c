#pragma once
// Helpers shared by the libFuzzer targets (docs/fuzzing.md): a per-process scratch folder for
// parsers that read only from a path, and a check that turns a broken invariant into a crash
// libFuzzer reports (abort() with the reason on stderr).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <fcntl.h>
#include <unistd.h>

namespace automode::fuzz {

// The fuzzer's bytes as text (any bytes, NULs included).
inline std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A folder made once per process with mkdtemp, removed by nobody: libFuzzer runs one process
// per target and the folder holds a handful of small files.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") +
                          "/automode-fuzz-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) {
      std::perror("automode fuzz: mkdtemp");
      std::abort();
    }
    return pattern;
  }();
  return dir;
}

// Writes `bytes` to `path` (truncating); aborts when it cannot, which is the harness's fault.
inline void write_file(const std::string& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    std::perror(path.c_str());
    std::abort();
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) {
      std::perror(path.c_str());
      std::abort();
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

// An invariant of a parser that does not hold: a bug, reported as a crash.
[[noreturn]] inline void broken(const char* target, const std::string& what) {
  std::fprintf(stderr, "automode fuzz %s: %s\n", target, what.c_str());
  std::abort();
}

inline void require(bool ok, const char* target, const std::string& what) {
  if (!ok) broken(target, what);
}

}  // namespace automode::fuzz
