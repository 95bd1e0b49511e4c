#pragma once
// Reading and writing whole files safely, shared by every library (sim's TOML files, race's
// journals, the runner's outputs). Nothing here throws: each library turns a problem into its
// own one-line error (automode::Error, race::RaceError) naming the path.
//
// Reading: only a regular file, of at most a stated number of bytes. A device (/dev/zero,
// /dev/full, /dev/urandom), a pipe or a socket is refused without being read, so it can never be
// read until memory runs out; a directory is named as such.
//
// Writing (docs/outputs.md): a file is replaced atomically (a temporary file in the same folder,
// then a rename), so no half-written file is ever left; the temporary file is removed on any
// error. A symbolic link is written through: its target is replaced, the link stays. A
// descriptor of this process (/dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N) gets the
// bytes written to it at its current position, as a shell redirection would; a character
// device or a fifo is written directly (there is no file to replace); a block device, a
// directory or a socket is refused.
#include <cstddef>
#include <string>
#include <string_view>

namespace automode::base {

// What a path names, following symbolic links.
enum class FileKind {
  kMissing,
  kRegular,
  kDirectory,
  kCharacterDevice,
  kBlockDevice,
  kFifo,
  kSocket,
  kOther,
};
FileKind file_kind(const std::string& path);
// "nothing", "a regular file", "a directory", "a character device", "a block device",
// "a fifo", "a socket", "a special file".
const char* file_kind_name(FileKind kind);

struct FileText {
  enum class Problem {
    kNone,
    kMissing,     // no such file (or a folder on the way is missing)
    kDirectory,   // a directory
    kNotRegular,  // a device, fifo or socket: `detail` says which ("a character device")
    kTooLarge,    // more than max_bytes
    kUnreadable,  // cannot be opened or read: `detail` is the system's reason
  };
  Problem problem = Problem::kNone;
  std::string text;    // the whole file when problem == kNone
  std::string detail;  // see Problem
};
// Reads the regular file `path` whole when it holds at most `max_bytes` bytes.
FileText read_regular_file(const std::string& path, std::size_t max_bytes);

// The one-line error for `file`'s problem, `what` naming the kind of file ("trace", "parameter
// file"): "PATH: is a directory, not a trace", "PATH: larger than 256 MiB, the most a trace
// may be", ...; "" when there is none.
std::string file_problem(const std::string& path, const FileText& file, std::string_view what,
                         std::size_t max_bytes);

// Writes `content` to `path` under the rules above. Returns "" on success, otherwise the
// problem, worded to follow "PATH: " ("is a directory", "cannot write (No space left on
// device)", "cannot write: the folder /x does not exist", ...).
[[nodiscard]] std::string write_file_atomically(const std::string& path, std::string_view content);

// Whether write_file_atomically(path, ...) could succeed, checked up front (a long job checks
// its output before it starts): "" or the problem as above. A file to replace is probed by
// creating and removing a temporary file next to it; a device, fifo or descriptor is not
// opened.
[[nodiscard]] std::string check_writable(const std::string& path);

// Opens `path` to stream an output into, line by line (a log): a descriptor of this process is
// duplicated (the lines land after what was already printed there), a character device or a
// fifo is opened for writing, a regular file is created or emptied (through symbolic links;
// with `append`, created or appended to); a directory, a block device or a socket is refused.
// Returns the open descriptor (the caller closes it), or -1 with `problem` set as above.
int open_output_stream(const std::string& path, std::string& problem, bool append = false);

// Whether `a` and `b` name the same file, so that writing one would destroy the other (an
// output given twice, or an output over an input): where write_file_atomically would write
// each is one regular file, the same inode when both are there (through symbolic and hard
// links, and a descriptor of this process by the file it is open on: `--log /dev/stdout >
// g.txt` and `--out g.txt`), else the same absolute path once links are resolved ("g.txt" and
// "./d/../g.txt", a dangling link and its target). Two descriptors are written in place, one
// after the other, so they never clash (/dev/stdout and /dev/stderr may both go to one file);
// a device or fifo names no file; an empty path names nothing.
bool same_file(const std::string& a, const std::string& b);

// Whether write_file_atomically(path, ...) would replace a regular file (or create one) there,
// rather than write to a descriptor, device or fifo in place.
bool is_replaced_file(const std::string& path);

// The folder of automode's data (sim/models, irace_scenarios, grammar/vanilla.txt,
// evostick/evostick.txt; docs/mpi.md, "Installing"): $AUTOMODE_DATA_DIR when set; else
// PREFIX/share/automode when the running binary is PREFIX/bin/automode of a `cmake --install`;
// else the source tree it was built from.
std::string data_dir();

}  // namespace automode::base
