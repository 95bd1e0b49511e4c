#pragma once
// A fresh folder per test: made with mkdtemp, so no two tests (nor two runs of the suite at
// once, nor two ctest jobs) share a path, and removed with all it holds at the end of its scope.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>

namespace automode::testing {

class TempDir {
 public:
  // Makes $TMPDIR/automode-<stem>-XXXXXX (/tmp without $TMPDIR); throws std::runtime_error
  // naming the template and the reason when mkdtemp fails, so the test fails with it.
  explicit TempDir(const std::string& stem = "test") {
    const char* base = std::getenv("TMPDIR");
    std::string path = std::string(base != nullptr && *base != 0 ? base : "/tmp") +
                       "/automode-" + stem + "-XXXXXX";
    if (::mkdtemp(path.data()) == nullptr)
      throw std::runtime_error("mkdtemp " + path + ": " + std::strerror(errno));
    path_ = path;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // `name` inside the folder (not created).
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

namespace detail {

// Owns the folder of the running test; gtest calls OnTestEnd after the fixture's TearDown.
class TestDirs : public ::testing::EmptyTestEventListener {
 public:
  void OnTestEnd(const ::testing::TestInfo&) override {
    std::lock_guard<std::mutex> lock(mutex);
    dir.reset();
  }
  std::mutex mutex;
  std::unique_ptr<TempDir> dir;
};

}  // namespace detail

// The running test's own folder: made (mkdtemp, named after the test) on the first call in a
// test, the same folder for later calls in that test, removed with all it holds when the test
// ends, whether it passed or failed. Thread-safe.
inline const TempDir& test_dir() {
  static detail::TestDirs* const dirs = [] {
    auto* owned = new detail::TestDirs;  // gtest's listener list owns it
    ::testing::UnitTest::GetInstance()->listeners().Append(owned);
    return owned;
  }();
  std::lock_guard<std::mutex> lock(dirs->mutex);
  if (dirs->dir == nullptr) {
    std::string stem = "test";
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) {
      stem = std::string(info->test_suite_name()) + "-" + info->name();
      for (char& ch : stem)
        if (std::isalnum(static_cast<unsigned char>(ch)) == 0 && ch != '-') ch = '_';
    }
    dirs->dir = std::make_unique<TempDir>(stem);
  }
  return *dirs->dir;
}

}  // namespace automode::testing
