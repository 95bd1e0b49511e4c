#include "base/files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <system_error>

#include "base/numbers.hpp"

namespace automode::base {
namespace {

namespace fs = std::filesystem;

FileKind kind_of(mode_t mode) {
  if (S_ISREG(mode)) return FileKind::kRegular;
  if (S_ISDIR(mode)) return FileKind::kDirectory;
  if (S_ISCHR(mode)) return FileKind::kCharacterDevice;
  if (S_ISBLK(mode)) return FileKind::kBlockDevice;
  if (S_ISFIFO(mode)) return FileKind::kFifo;
  if (S_ISSOCK(mode)) return FileKind::kSocket;
  return FileKind::kOther;
}

std::string system_reason(int error) { return std::strerror(error); }

// Writes all of `data` to `fd`, retrying short writes and EINTR; false (errno set) on error.
bool write_all(int fd, std::string_view data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// Where write_file_atomically puts the bytes.
struct Destination {
  enum class Kind { kFile, kDescriptor, kSpecial, kRefused };
  Kind kind = Kind::kRefused;
  std::string path;     // kFile: the file to replace (links resolved); kSpecial: the node
  int descriptor = -1;  // kDescriptor
  bool exists = false;  // kFile: a file is there now
  mode_t mode = 0;      // kFile that exists: its permissions, kept
  std::string problem;  // kRefused
};

Destination refused(std::string problem) {
  Destination d;
  d.problem = std::move(problem);
  return d;
}

// N when `path` names descriptor N of this process: /proc/self/fd/N (or /proc/<pid>/fd/N,
// /dev/fd/N). Opening such a path would start a new file description at offset 0 and
// overwrite what the process already wrote there; writing to the descriptor itself appends.
std::optional<int> own_descriptor(const fs::path& path) {
  const std::string name = path.filename().string();
  if (name.empty() || name.size() > 9 || name.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  std::error_code ec;
  const fs::path folder = fs::canonical(path.has_parent_path() ? path.parent_path() : ".", ec);
  if (ec || folder != fs::path("/proc") / std::to_string(::getpid()) / "fd") return std::nullopt;
  return std::stoi(name);
}

// Follows symbolic links one at a time (a relative target is relative to the link's folder)
// and decides how the bytes get there.
Destination destination(const std::string& given) {
  if (given.empty()) return refused("empty path");
  fs::path path = given;
  for (int hop = 0; hop < 40; ++hop) {
    if (const auto fd = own_descriptor(path)) {
      if (::fcntl(*fd, F_GETFD) < 0)
        return refused("names descriptor " + std::to_string(*fd) + ", which is not open");
      Destination d;
      d.kind = Destination::Kind::kDescriptor;
      d.path = path.string();
      d.descriptor = *fd;
      return d;
    }
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) {
      if (errno != ENOENT) return refused("cannot write (" + system_reason(errno) + ")");
      const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
      std::error_code ec;
      if (!fs::is_directory(folder, ec))
        return refused("cannot write: the folder " + folder.string() + " does not exist");
      Destination d;
      d.kind = Destination::Kind::kFile;
      d.path = path.string();
      return d;
    }
    if (S_ISLNK(st.st_mode)) {
      std::error_code ec;
      const fs::path target = fs::read_symlink(path, ec);
      if (ec) return refused("cannot read the symbolic link (" + ec.message() + ")");
      path = target.is_absolute() || !path.has_parent_path() ? target : path.parent_path() / target;
      continue;
    }
    switch (kind_of(st.st_mode)) {
      case FileKind::kRegular: {
        Destination d;
        d.kind = Destination::Kind::kFile;
        d.path = path.string();
        d.exists = true;
        d.mode = st.st_mode & 07777;
        return d;
      }
      case FileKind::kDirectory:
        return refused("is a directory, not a file");
      case FileKind::kCharacterDevice:
      case FileKind::kFifo: {
        Destination d;
        d.kind = Destination::Kind::kSpecial;
        d.path = path.string();
        return d;
      }
      case FileKind::kBlockDevice:
        return refused("is a block device: refusing to write over it");
      case FileKind::kSocket:
        return refused("is a socket, not a file");
      default:
        return refused("is a special file, not a regular file");
    }
  }
  return refused("cannot write: too many levels of symbolic links");
}

// A name of its own next to `path`, so concurrent writers never share a temporary file.
std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// Creates a temporary file next to `d.path`; -1 (errno set) on failure.
int create_temporary(const Destination& d, std::string& name) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    name = temporary_name(d.path);
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  return -1;
}

std::string write_replacing(const Destination& d, std::string_view content) {
  std::string temporary;
  const int fd = create_temporary(d, temporary);
  if (fd < 0) return "cannot write (" + system_reason(errno) + ")";
  bool ok = write_all(fd, content);
  int error = errno;
  // The replacement keeps the permissions of the file it replaces.
  if (ok && d.exists && ::fchmod(fd, d.mode) != 0) {
    ok = false;
    error = errno;
  }
  if (::close(fd) != 0 && ok) {
    ok = false;
    error = errno;
  }
  if (ok && ::rename(temporary.c_str(), d.path.c_str()) != 0) {
    ok = false;
    error = errno;
  }
  if (ok) return "";
  ::unlink(temporary.c_str());
  return "cannot write (" + system_reason(error) + ")";
}

}  // namespace

FileKind file_kind(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return FileKind::kMissing;
  return kind_of(st.st_mode);
}

const char* file_kind_name(FileKind kind) {
  switch (kind) {
    case FileKind::kMissing:
      return "nothing";
    case FileKind::kRegular:
      return "a regular file";
    case FileKind::kDirectory:
      return "a directory";
    case FileKind::kCharacterDevice:
      return "a character device";
    case FileKind::kBlockDevice:
      return "a block device";
    case FileKind::kFifo:
      return "a fifo";
    case FileKind::kSocket:
      return "a socket";
    case FileKind::kOther:
      break;
  }
  return "a special file";
}

std::string file_problem(const std::string& path, const FileText& file, std::string_view what,
                         std::size_t max_bytes) {
  using Problem = FileText::Problem;
  // The path as given, its control characters escaped: the message stays one line.
  const std::string shown = one_line(path);
  switch (file.problem) {
    case Problem::kNone:
      return "";
    case Problem::kMissing:
      return fmt::format("{}: cannot open the {} (no such file)", shown, what);
    case Problem::kDirectory:
      return fmt::format("{}: is a directory, not a {}", shown, what);
    case Problem::kNotRegular:
      return fmt::format("{}: not a regular file ({}), not a {}", shown, file.detail, what);
    case Problem::kTooLarge:
      return fmt::format("{}: larger than {} MiB, the most a {} may be", shown, max_bytes >> 20,
                         what);
    case Problem::kUnreadable:
      break;
  }
  return fmt::format("{}: cannot read the {} ({})", shown, what, file.detail);
}

FileText read_regular_file(const std::string& path, std::size_t max_bytes) {
  FileText r;
  const auto fail = [&](FileText::Problem problem, std::string detail) {
    r.problem = problem;
    r.detail = std::move(detail);
    r.text.clear();
    return r;
  };
  // The kind first, without opening: opening a device or a fifo can block or have effects.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int error = errno;
    return fail(error == ENOENT || error == ENOTDIR ? FileText::Problem::kMissing
                                                    : FileText::Problem::kUnreadable,
                system_reason(error));
  }
  if (S_ISDIR(st.st_mode)) return fail(FileText::Problem::kDirectory, "");
  if (!S_ISREG(st.st_mode))
    return fail(FileText::Problem::kNotRegular, file_kind_name(kind_of(st.st_mode)));
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    return fail(FileText::Problem::kTooLarge, "");
  // O_NONBLOCK: should the path have been swapped for a fifo since, open does not block.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) return fail(FileText::Problem::kUnreadable, system_reason(errno));
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return fail(FileText::Problem::kNotRegular, file_kind_name(kind_of(st.st_mode)));
  }
  // Up to one byte past the cap shows a file that grew beyond it (or one whose size the
  // system does not report, as in /proc).
  const std::size_t limit = max_bytes + 1;
  std::size_t size = 0;
  r.text.resize(std::min<std::size_t>(static_cast<std::size_t>(st.st_size), max_bytes) + 1);
  while (size < limit) {
    if (size == r.text.size()) r.text.resize(std::min(limit, r.text.size() * 2));
    const ssize_t n = ::read(fd, r.text.data() + size, r.text.size() - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      return fail(FileText::Problem::kUnreadable, system_reason(error));
    }
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (size > max_bytes) return fail(FileText::Problem::kTooLarge, "");
  r.text.resize(size);
  return r;
}

std::string write_file_atomically(const std::string& path, std::string_view content) {
  const Destination d = destination(path);
  switch (d.kind) {
    case Destination::Kind::kRefused:
      return d.problem;
    case Destination::Kind::kDescriptor:
      // What the process already printed through stdio goes first.
      std::fflush(nullptr);
      if (!write_all(d.descriptor, content)) return "cannot write (" + system_reason(errno) + ")";
      return "";
    case Destination::Kind::kSpecial: {
      const int fd = ::open(d.path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
      if (fd < 0) return "cannot write (" + system_reason(errno) + ")";
      const bool ok = write_all(fd, content);
      const int error = errno;
      ::close(fd);
      return ok ? "" : "cannot write (" + system_reason(error) + ")";
    }
    case Destination::Kind::kFile:
      return write_replacing(d, content);
  }
  return "cannot write";
}

int open_output_stream(const std::string& path, std::string& problem, bool append) {
  const Destination d = destination(path);
  int fd = -1;
  switch (d.kind) {
    case Destination::Kind::kRefused:
      problem = d.problem;
      return -1;
    case Destination::Kind::kDescriptor:
      fd = ::fcntl(d.descriptor, F_DUPFD_CLOEXEC, 0);
      break;
    case Destination::Kind::kSpecial:
      fd = ::open(d.path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
      break;
    case Destination::Kind::kFile:
      fd = ::open(d.path.c_str(),
                  O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC) | O_CLOEXEC | O_NOCTTY, 0666);
      break;
  }
  if (fd < 0) problem = "cannot write (" + system_reason(errno) + ")";
  return fd;
}

std::string check_writable(const std::string& path) {
  const Destination d = destination(path);
  if (d.kind == Destination::Kind::kRefused) return d.problem;
  if (d.kind != Destination::Kind::kFile) return "";
  std::string temporary;
  const int fd = create_temporary(d, temporary);
  if (fd < 0) return "cannot write (" + system_reason(errno) + ")";
  ::close(fd);
  ::unlink(temporary.c_str());
  return "";
}

namespace {

// What writing `path` touches, for same_file: the regular file it replaces (`replaced`) or the
// one a descriptor of this process writes in place; nothing for a device, fifo or refused path.
struct Written {
  bool replaced = false;
  bool there = false;  // an existing file: dev and ino say which
  dev_t dev = 0;
  ino_t ino = 0;
  std::string path;  // a file not yet there
};

Written written(const std::string& given) {
  Written w;
  const Destination d = destination(given);
  struct stat st {};
  if (d.kind == Destination::Kind::kDescriptor) {
    if (::fstat(d.descriptor, &st) == 0 && S_ISREG(st.st_mode)) {
      w.there = true;
      w.dev = st.st_dev;
      w.ino = st.st_ino;
    }
    return w;
  }
  if (d.kind != Destination::Kind::kFile) return w;
  w.replaced = true;
  if (d.exists && ::stat(d.path.c_str(), &st) == 0) {
    w.there = true;
    w.dev = st.st_dev;
    w.ino = st.st_ino;
    return w;
  }
  std::error_code error;
  const fs::path absolute = fs::absolute(d.path, error);
  if (error) return {};  // no current folder to resolve it against
  w.path = fs::weakly_canonical(absolute, error).string();
  if (error) return {};
  return w;
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
  const Written wa = written(a);
  const Written wb = written(b);
  // Two descriptors write in place, one after the other: stdout and stderr may share a file.
  if (!wa.replaced && !wb.replaced) return false;
  if (wa.there && wb.there) return wa.dev == wb.dev && wa.ino == wb.ino;
  return !wa.there && !wb.there && !wa.path.empty() && wa.path == wb.path;
}

bool is_replaced_file(const std::string& path) {
  return destination(path).kind == Destination::Kind::kFile;
}

std::string data_dir() {
  if (const char* dir = std::getenv("AUTOMODE_DATA_DIR"); dir != nullptr && *dir != 0) return dir;
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "automode";
    if (std::filesystem::is_regular_file(installed / "sim" / "models" / "reference.toml", error))
      return installed.string();
  }
  return AUTOMODE_SOURCE_DIR;
}

}  // namespace automode::base
