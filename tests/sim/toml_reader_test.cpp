// parse_toml_file (sim/toml_reader.cpp): what it refuses to read, each with one line naming
// the path: a missing file, a directory, character devices that never end, a pipe, a file
// beyond the size cap; a symbolic link to a regular file is read through.
#include "sim/toml_reader.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim/error.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"

namespace automode::sim {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& path) {
  try {
    parse_toml_file(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

class TomlFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/automode-toml-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(TomlFiles, RefusesWhatIsNotABoundedRegularFile) {
  const std::string fifo = (dir_ / "fifo.toml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string big = (dir_ / "big.toml").string();
  {
    std::ofstream out(big);
    const std::string line = "# " + std::string(1000, 'x') + "\n";
    for (std::size_t n = 0; n <= kMaxTomlBytes / line.size(); ++n) out << line;
  }
  const struct {
    std::string path, expected;
  } cases[] = {
      {(dir_ / "missing.toml").string(), "cannot open file (no such file)"},
      {dir_.string(), "is a directory"},
      {"/dev/zero", "not a regular file"},
      {"/dev/urandom", "not a regular file"},
      {fifo, "not a regular file"},
      {big, "larger than 4 MiB"},
  };
  for (const auto& c : cases) {
    const std::string message = error_of(c.path);
    EXPECT_EQ(message.rfind(c.path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.path << ": " << message;
  }
  // The same through the mission and model loaders.
  EXPECT_THROW(load_mission("/dev/zero"), Error);
  EXPECT_THROW(load_model(dir_.string()), Error);
}

TEST_F(TomlFiles, ReadsThroughASymbolicLink) {
  const std::string target = (dir_ / "real.toml").string();
  std::ofstream(target) << "a = 1\n";
  const std::string link = (dir_ / "link.toml").string();
  fs::create_symlink(target, link);
  EXPECT_EQ(parse_toml_file(link)["a"].value<long long>(), 1);
}

}  // namespace
}  // namespace automode::sim
