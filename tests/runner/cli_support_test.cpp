// write_file_atomically (runner/cli_support.cpp) through the binary: `automode grammar
// --output`, `automode run --trace` and `automode evostick grammar --output` write through
// symbolic links, straight to the process's stdout, devices and fifos, and refuse directories,
// with one line naming the path (issue 17, class 6: as root, the old writer renamed a regular
// file over /dev/stdout). Nothing under /dev is ever given to the binary, so that a binary with
// the old writer cannot damage the machine: stdout is reached through a link of our own to
// /proc/self/fd/1 (which is what /dev/stdout is), devices are our own nodes (mknod).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/scenes.hpp"

namespace automode::testing {
namespace {

namespace fs = std::filesystem;

mode_t mode_of(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 ? st.st_mode : 0;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

int line_count(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

class CliOutputs : public ::testing::Test {
 public:
  void SetUp() override {
    dir_ = make_temp_dir("outputs");
    ASSERT_FALSE(dir_.empty());
    grammar_ = run_cli({"grammar"}).out;
    ASSERT_GT(grammar_.size(), 100u);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& name) const { return dir_ + "/" + name; }
  // A link of our own to this process's stdout, as /dev/stdout is.
  std::string stdout_link() const {
    const std::string link = at("stdout");
    if (!fs::is_symlink(link)) fs::create_symlink("/proc/self/fd/1", link);
    return link;
  }
  std::string dir_, grammar_;
};

TEST_F(CliOutputs, GrammarOutputGoesThroughLinksAndDevicesNeverOverThem) {
  struct Case {
    const char* name;
    std::function<std::string(CliOutputs&)> set_up;  // the --output path
    std::string error;                               // "" = status 0
    std::function<void(CliOutputs&, const CliResult&)> check;
  };
  const Case cases[] = {
      {"symbolic link: the target is written, the link stays",
       [](CliOutputs& t) {
         write_file(t.at("target.txt"), "old");
         fs::create_symlink("target.txt", t.at("link.txt"));
         return t.at("link.txt");
       },
       "",
       [](CliOutputs& t, const CliResult&) {
         EXPECT_TRUE(fs::is_symlink(t.at("link.txt")));
         EXPECT_EQ(read_all(t.at("target.txt")), t.grammar_);
       }},
      {"a link to stdout (as /dev/stdout): printed", [](CliOutputs& t) { return t.stdout_link(); },
       "",
       [](CliOutputs& t, const CliResult& r) {
         EXPECT_EQ(r.out, t.grammar_);
         EXPECT_TRUE(fs::is_symlink(t.at("stdout")));
       }},
      {"a link to a link to stdout",
       [](CliOutputs& t) {
         fs::create_symlink(t.stdout_link(), t.at("outer"));
         return t.at("outer");
       },
       "",
       [](CliOutputs& t, const CliResult& r) {
         EXPECT_EQ(r.out, t.grammar_);
         EXPECT_TRUE(fs::is_symlink(t.at("outer")));
       }},
      {"a character device of our own (as /dev/null): written to, still a device",
       [](CliOutputs& t) {
         return ::mknod(t.at("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0 ? t.at("null")
                                                                                  : std::string();
       },
       "", [](CliOutputs& t, const CliResult&) { EXPECT_TRUE(S_ISCHR(mode_of(t.at("null")))); }},
      {"a full device of our own (as /dev/full): the write error, still a device",
       [](CliOutputs& t) {
         return ::mknod(t.at("full").c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0 ? t.at("full")
                                                                                  : std::string();
       },
       ": cannot write (No space left on device)",
       [](CliOutputs& t, const CliResult&) { EXPECT_TRUE(S_ISCHR(mode_of(t.at("full")))); }},
      {"a directory: refused", [](CliOutputs& t) { return t.dir_; }, ": is a directory, not a file",
       [](CliOutputs&, const CliResult&) {}},
      {"a missing folder: named", [](CliOutputs& t) { return t.at("no/such/vanilla.txt"); },
       ": cannot write: the folder ", [](CliOutputs&, const CliResult&) {}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string path = c.set_up(*this);
    if (path.empty()) continue;  // no mknod here (not root)
    const CliResult r = run_cli({"grammar", "--output", path});
    if (c.error.empty()) {
      EXPECT_EQ(r.status, 0) << r.err;
      EXPECT_EQ(r.err, "");
    } else {
      EXPECT_EQ(r.status, 1);
      EXPECT_EQ(line_count(r.err), 1) << r.err;
      EXPECT_NE(r.err.find(path + c.error), std::string::npos) << r.err;
    }
    c.check(*this, r);
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST_F(CliOutputs, GrammarOutputToAFifoReachesItsReader) {
  ASSERT_EQ(::mkfifo(at("fifo").c_str(), 0600), 0);
  const int reader = ::open(at("fifo").c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  const CliResult r =
      run_cli({"grammar", "--states", "1", "--transitions", "1", "--output", at("fifo")});
  EXPECT_EQ(r.status, 0) << r.err;
  std::string got(1 << 16, '\0');
  const ssize_t n = ::read(reader, got.data(), got.size());
  ::close(reader);
  got.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  EXPECT_EQ(got, run_cli({"grammar", "--states", "1", "--transitions", "1"}).out);
  EXPECT_TRUE(S_ISFIFO(mode_of(at("fifo"))));
}

TEST_F(CliOutputs, TraceToStdoutIsPrintedBeforeTheScore) {
  const CliResult r =
      run_cli({"run", "--quiet", "--mission", mission_path("aggregation"), "--seed", "1", "--trace",
               stdout_link(), "--fsm-config", "--nstates", "1", "--s0", "0", "--rwm0", "50"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("step,robot,x,y,theta\n", 0), 0u);
  EXPECT_EQ(line_count(r.out), 1 + 2501 * 20 + 1);  // the trace, then the score
  EXPECT_TRUE(fs::is_symlink(stdout_link()));
}

TEST_F(CliOutputs, EvostickGrammarOutputFollowsTheSameRules) {
  write_file(at("target.txt"), "old");
  fs::create_symlink("target.txt", at("link.txt"));
  const CliResult linked = run_cli({"evostick", "grammar", "--output", at("link.txt")});
  EXPECT_EQ(linked.status, 0) << linked.err;
  EXPECT_TRUE(fs::is_symlink(at("link.txt")));
  EXPECT_EQ(read_all(at("target.txt")), run_cli({"evostick", "grammar"}).out);
  const CliResult printed = run_cli({"evostick", "grammar", "--output", stdout_link()});
  EXPECT_EQ(printed.out, run_cli({"evostick", "grammar"}).out);
  EXPECT_TRUE(is_one_line_error(run_cli({"evostick", "grammar", "--output", dir_}),
                                dir_ + ": is a directory, not a file"));
}

}  // namespace
}  // namespace automode::testing
