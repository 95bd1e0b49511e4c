// base/files.cpp: reading only bounded regular files, and writing outputs without ever
// replacing a symbolic link, a device or a descriptor with a regular file (issue 17, classes 3
// and 6). Devices are our own nodes in a temporary folder (mknod, as root), never /dev's: the
// old writer would have renamed a regular file over them.
#include "base/files.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace automode::base {
namespace {

namespace fs = std::filesystem;

class Files : public ::testing::Test {
 public:
  void SetUp() override {
    char tmpl[] = "/tmp/automode-files-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& name) const { return (dir_ / name).string(); }
  // A character device of our own (major, minor as /dev's: 1 3 null, 1 7 full); false when
  // the system does not let us make one.
  bool device(const std::string& name, unsigned minor) const {
    return ::mknod(at(name).c_str(), S_IFCHR | 0666, makedev(1, minor)) == 0;
  }
  // The entries of the folder (to see that no temporary file is left).
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST_F(Files, ReadsOnlyBoundedRegularFiles) {
  write(at("small.txt"), "0123456789");
  write(at("big.txt"), std::string(17, 'x'));
  fs::create_symlink("small.txt", at("link.txt"));
  ASSERT_EQ(::mkfifo(at("fifo").c_str(), 0600), 0);
  using P = FileText::Problem;
  const struct {
    std::string path;
    P problem;
    std::string detail;
  } cases[] = {
      {at("small.txt"), P::kNone, ""},
      {at("link.txt"), P::kNone, ""},
      {at("missing.txt"), P::kMissing, "No such file or directory"},
      {at("small.txt/inside"), P::kMissing, "Not a directory"},
      {dir_.string(), P::kDirectory, ""},
      {"/dev/zero", P::kNotRegular, "a character device"},
      {at("fifo"), P::kNotRegular, "a fifo"},  // never opened: that would block
      {at("big.txt"), P::kTooLarge, ""},
  };
  for (const auto& c : cases) {
    const FileText f = read_regular_file(c.path, 16);
    EXPECT_EQ(f.problem, c.problem) << c.path;
    EXPECT_EQ(f.detail, c.detail) << c.path;
    EXPECT_EQ(f.text, c.problem == P::kNone ? "0123456789" : "") << c.path;
  }
  // A file whose size the system does not report (procfs says 0) is read to its end.
  const FileText status = read_regular_file("/proc/self/status", 1 << 20);
  EXPECT_EQ(status.problem, P::kNone);
  EXPECT_NE(status.text.find("Pid:"), std::string::npos);
  EXPECT_EQ(read_regular_file("/proc/self/status", 10).problem, P::kTooLarge);
}

TEST_F(Files, KindsAreNamed) {
  EXPECT_EQ(file_kind(at("missing")), FileKind::kMissing);
  EXPECT_EQ(file_kind(dir_.string()), FileKind::kDirectory);
  EXPECT_EQ(file_kind("/dev/null"), FileKind::kCharacterDevice);
  EXPECT_STREQ(file_kind_name(FileKind::kFifo), "a fifo");
  EXPECT_STREQ(file_kind_name(FileKind::kDirectory), "a directory");
}

// One destination of write_file_atomically: set up, the expected problem ("" = written), and
// what must hold afterwards.
struct WriteCase {
  const char* name;
  std::function<std::string(Files&)> set_up;  // returns the path to write
  std::string problem;
  std::function<void(Files&)> check;
};

TEST_F(Files, WritesThroughLinksAndToDevicesButNeverOverThem) {
  const std::string content = "step,robot,x,y,theta\n0,0,0.1,0.2,0.3\n";
  const auto is_link = [](const std::string& p) { return fs::is_symlink(p); };
  const auto mode_of = [](const std::string& p) {
    struct stat st {};
    return ::lstat(p.c_str(), &st) == 0 ? st.st_mode : 0;
  };
  const WriteCase cases[] = {
      {"new file", [](Files& f) { return f.at("out.csv"); }, "",
       [&](Files& f) { EXPECT_EQ(read(f.at("out.csv")), content); }},
      {"replaced file keeps its permissions",
       [](Files& f) {
         write(f.at("out.csv"), "old");
         fs::permissions(f.at("out.csv"), fs::perms::owner_read | fs::perms::owner_write);
         return f.at("out.csv");
       },
       "",
       [&](Files& f) {
         EXPECT_EQ(read(f.at("out.csv")), content);
         EXPECT_EQ(mode_of(f.at("out.csv")) & 0777, 0600u);
       }},
      {"symbolic link: the target is replaced, the link stays",
       [](Files& f) {
         write(f.at("target.csv"), "old");
         fs::create_symlink(f.at("target.csv"), f.at("link.csv"));
         return f.at("link.csv");
       },
       "",
       [&](Files& f) {
         EXPECT_TRUE(is_link(f.at("link.csv")));
         EXPECT_EQ(read(f.at("target.csv")), content);
       }},
      {"chain of relative links into another folder",
       [](Files& f) {
         fs::create_directory(f.at("sub"));
         write(f.at("sub/target.csv"), "old");
         fs::create_symlink("target.csv", f.at("sub/inner.csv"));
         fs::create_symlink("sub/inner.csv", f.at("outer.csv"));
         return f.at("outer.csv");
       },
       "",
       [&](Files& f) {
         EXPECT_TRUE(is_link(f.at("outer.csv")));
         EXPECT_TRUE(is_link(f.at("sub/inner.csv")));
         EXPECT_EQ(read(f.at("sub/target.csv")), content);
       }},
      {"dangling link: its target is created",
       [](Files& f) {
         fs::create_symlink("made.csv", f.at("link.csv"));
         return f.at("link.csv");
       },
       "",
       [&](Files& f) {
         EXPECT_TRUE(is_link(f.at("link.csv")));
         EXPECT_EQ(read(f.at("made.csv")), content);
       }},
      {"character device: written directly, still a device",
       [](Files& f) { return f.device("null", 3) ? f.at("null") : std::string("/dev/null"); }, "",
       [&](Files& f) {
         if (fs::exists(f.at("null"))) {
           EXPECT_TRUE(S_ISCHR(mode_of(f.at("null"))));
         }
       }},
      {"full device: the write error, the device untouched",
       [](Files& f) { return f.device("full", 7) ? f.at("full") : std::string("/dev/full"); },
       "cannot write (No space left on device)",
       [&](Files& f) {
         if (fs::exists(f.at("full"))) {
           EXPECT_TRUE(S_ISCHR(mode_of(f.at("full"))));
         }
       }},
      {"block device: refused",
       [](Files& f) {
         return ::mknod(f.at("disk").c_str(), S_IFBLK | 0600, makedev(7, 200)) == 0 ? f.at("disk")
                                                                                    : std::string();
       },
       "is a block device: refusing to write over it",
       [&](Files& f) { EXPECT_TRUE(S_ISBLK(mode_of(f.at("disk")))); }},
      {"directory: refused", [](Files& f) { return f.dir_.string(); }, "is a directory, not a file",
       [](Files&) {}},
      {"missing folder: named", [](Files& f) { return f.at("no/such/out.csv"); },
       "cannot write: the folder ", [](Files&) {}},
      {"empty path", [](Files&) { return std::string(); }, "empty path", [](Files&) {}},
  };
  for (const WriteCase& c : cases) {
    SCOPED_TRACE(c.name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string path = c.set_up(*this);
    if (path.empty()) continue;  // no block device here (not root)
    const std::string problem = write_file_atomically(path, content);
    if (c.problem.empty()) {
      EXPECT_EQ(problem, "");
    } else {
      EXPECT_EQ(problem.rfind(c.problem, 0), 0u) << problem;
    }
    c.check(*this);
    for (const auto& name : entries()) EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
    // Checked up front, only a device's own write error cannot show.
    const bool writable_up_front =
        c.problem.empty() || c.problem.rfind("cannot write (No space", 0) == 0;
    EXPECT_EQ(check_writable(path).empty(), writable_up_front) << check_writable(path);
  }
}

TEST_F(Files, WritesToAFifoAndToDescriptorsOfThisProcess) {
  // A fifo with a reader: the bytes go through it, the fifo stays.
  ASSERT_EQ(::mkfifo(at("fifo").c_str(), 0600), 0);
  const int reader = ::open(at("fifo").c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  EXPECT_EQ(write_file_atomically(at("fifo"), "through the fifo\n"), "");
  char buffer[64] = {};
  EXPECT_EQ(::read(reader, buffer, sizeof buffer), 17);
  EXPECT_STREQ(buffer, "through the fifo\n");
  ::close(reader);
  struct stat st {};
  ASSERT_EQ(::lstat(at("fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));

  // A descriptor (what /dev/stdout is): the bytes land at its position, after what was
  // already written through it, in the same file; the path is not replaced.
  for (const std::string prefix : {"/proc/self/fd/", "/dev/fd/"}) {
    const std::string file = at("stdout.txt");
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::write(fd, "printed\n", 8), 8);
    EXPECT_EQ(write_file_atomically(prefix + std::to_string(fd), "the trace\n"), "") << prefix;
    ASSERT_EQ(::write(fd, "more\n", 5), 5);
    ::close(fd);
    EXPECT_EQ(read(file), "printed\nthe trace\nmore\n") << prefix;
    // And through a link to it, as /dev/stdout -> /proc/self/fd/1.
    const int again = ::open(file.c_str(), O_WRONLY | O_APPEND);
    fs::remove(at("out-link"));
    fs::create_symlink(prefix + std::to_string(again), at("out-link"));
    EXPECT_EQ(write_file_atomically(at("out-link"), "linked\n"), "");
    ::close(again);
    EXPECT_EQ(read(file), "printed\nthe trace\nmore\nlinked\n") << prefix;
    EXPECT_TRUE(fs::is_symlink(at("out-link")));
  }
  EXPECT_NE(write_file_atomically("/proc/self/fd/987654", "x").find("not open"), std::string::npos);
}

TEST_F(Files, AFailedWriteLeavesNoTemporaryFile) {
  write(at("out.csv"), "old");
  // In a child limited to 10-byte files: the write fails with EFBIG half-way.
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const struct rlimit limit { 10, 10 };
    ::setrlimit(RLIMIT_FSIZE, &limit);
    const std::string problem = write_file_atomically(at("out.csv"), std::string(100, 'x'));
    ::_exit(problem == "cannot write (File too large)" ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(read(at("out.csv")), "old");  // the old file untouched
  EXPECT_EQ(entries(), std::vector<std::string>{"out.csv"});
}

TEST_F(Files, OutputStreamsFollowTheSameRules) {
  std::string problem;
  int fd = open_output_stream(at("log.jsonl"), problem);
  ASSERT_GE(fd, 0) << problem;
  ASSERT_EQ(::write(fd, "a\n", 2), 2);
  ::close(fd);
  EXPECT_EQ(read(at("log.jsonl")), "a\n");
  fs::create_symlink("log.jsonl", at("link.jsonl"));
  fd = open_output_stream(at("link.jsonl"), problem);
  ASSERT_GE(fd, 0) << problem;
  ASSERT_EQ(::write(fd, "b\n", 2), 2);
  ::close(fd);
  EXPECT_EQ(read(at("log.jsonl")), "b\n");  // emptied: a new log
  EXPECT_TRUE(fs::is_symlink(at("link.jsonl")));
  EXPECT_EQ(open_output_stream(dir_.string(), problem), -1);
  EXPECT_EQ(problem, "is a directory, not a file");
  EXPECT_EQ(open_output_stream(at("no/log.jsonl"), problem), -1);
  EXPECT_EQ(problem, "cannot write: the folder " + at("no") + " does not exist");
}

TEST_F(Files, SameFileSeesThroughLinksAndSpellings) {
  write(at("a.txt"), "a");
  write(at("b.txt"), "b");
  fs::create_directory(at("d"));
  fs::create_symlink(at("a.txt"), at("link"));
  fs::create_hard_link(at("a.txt"), at("hard"));
  EXPECT_TRUE(same_file(at("a.txt"), at("a.txt")));
  EXPECT_TRUE(same_file(at("a.txt"), at("d/../a.txt")));
  EXPECT_TRUE(same_file(at("a.txt"), at("link")));
  EXPECT_TRUE(same_file(at("hard"), at("a.txt")));
  EXPECT_FALSE(same_file(at("a.txt"), at("b.txt")));
  // Neither there yet: the same spelled two ways, or through a linked folder.
  fs::create_directory_symlink(at("d"), at("e"));
  EXPECT_TRUE(same_file(at("new.txt"), at("d/../new.txt")));
  EXPECT_TRUE(same_file(at("d/new.txt"), at("e/new.txt")));
  EXPECT_FALSE(same_file(at("new.txt"), at("d/new.txt")));
  // One there and one not: two files.
  EXPECT_FALSE(same_file(at("a.txt"), at("d/a.txt")));
  // A relative path against the absolute one.
  const fs::path here = fs::current_path();
  fs::current_path(dir_);
  EXPECT_TRUE(same_file("a.txt", at("a.txt")));
  EXPECT_TRUE(same_file("new.txt", at("new.txt")));
  fs::current_path(here);
  // A dangling link is written through to its target.
  fs::create_symlink(at("target.txt"), at("dangling"));
  EXPECT_TRUE(same_file(at("dangling"), at("target.txt")));
  // Empty paths name nothing; devices and directories are never one file written twice; two
  // descriptors write in place, even on one regular file, but a descriptor on a file that an
  // output replaces (or that an input reads) is that file.
  EXPECT_FALSE(same_file("", ""));
  EXPECT_FALSE(same_file("/dev/null", "/dev/null"));
  EXPECT_FALSE(same_file(at("d"), at("d")));
  const int fd = ::open(at("a.txt").c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(fd, 0);
  const std::string by_fd = "/proc/self/fd/" + std::to_string(fd);
  EXPECT_TRUE(same_file(by_fd, at("a.txt")));
  EXPECT_TRUE(same_file(at("hard"), by_fd));
  EXPECT_FALSE(same_file(by_fd, by_fd));
  EXPECT_FALSE(same_file(by_fd, at("b.txt")));
  EXPECT_TRUE(is_replaced_file(at("a.txt")));
  EXPECT_TRUE(is_replaced_file(at("new.txt")));
  EXPECT_FALSE(is_replaced_file(by_fd));
  EXPECT_FALSE(is_replaced_file("/dev/null"));
  ::close(fd);
}

}  // namespace
}  // namespace automode::base
