// A genome file is read only from a regular file of at most kMaxGenomeBytes
// (docs/inputs.md), and its numbers follow our grammar (docs/numbers.md).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "evostick/genome.hpp"
#include "sim/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::evostick {
namespace {

std::string message_of_file(const std::string& path) {
  try {
    read_genome(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(GenomeFile, OnlyARegularFileOfBoundedSizeTable) {
  const std::string dir = testing::test_dir().path();
  const std::string fifo = dir + "/fifo", folder = dir + "/folder", big = dir + "/big.txt";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_directory(folder);
  std::ofstream(big).put('0');
  std::filesystem::resize_file(big, kMaxGenomeBytes + 1);  // sparse: refused by its size
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/dev/zero", "/dev/zero: not a regular file (a character device), not a genome file"},
      {"/dev/urandom", "/dev/urandom: not a regular file (a character device), not a genome file"},
      {folder, folder + ": is a directory, not a genome file"},
      {fifo, fifo + ": not a regular file (a fifo), not a genome file"},
      {big, big + ": larger than 4 MiB, the most a genome file may be"},
      {dir + "/missing.txt", dir + "/missing.txt: cannot read genome file (no such file)"},
  };
  for (const auto& [path, expected] : cases) EXPECT_EQ(message_of_file(path), expected);
  EXPECT_EQ(kMaxGenomeBytes, std::size_t{4} << 20);
}

std::string message_of_weight(const std::string& text) {
  try {
    parse_weight(text, "--w0");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(GenomeFile, WeightsFollowOurGrammarTable) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0.5", ""},
      {"-5", ""},
      {"1e-04", ""},
      {"-0", ""},
      {".5", "--w0: \".5\" is not a number"},
      {"1.", "--w0: \"1.\" is not a number"},
      {"+1", "--w0: \"+1\" is not a number"},
      {"01", "--w0: \"01\" is not a number"},
      {"0x1", "--w0: \"0x1\" is not a number"},
      {"Inf", "--w0: \"Inf\" is not a number"},
      {"", "--w0: \"\" is not a number"},
      {"5.5", "--w0: 5.5 out of range [-5, 5]"},
      {"1e309", "--w0: 1e309 out of range [-5, 5]"},
  };
  for (const auto& [text, expected] : cases) EXPECT_EQ(message_of_weight(text), expected) << text;
}

}  // namespace
}  // namespace automode::evostick
