// tests/support/browser.cpp: the headless-Chromium driver the viewer's tests use, and its
// decoders. The pages are files in a fresh temp folder; the only network address a page names
// is 127.0.0.1:9 (discard), which refuses the connection. Without Chromium the tests that need
// it are skipped, or fail with CI=true; the decoder tests and the fake-browser tests always run.
#include "tests/support/browser.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/temp_dir.hpp"

namespace automode::testing {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Not;
using Pixel = std::array<std::uint8_t, 4>;

// Sets an environment variable for one scope, then puts back what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::optional<std::string>& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      ::setenv(name, value->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// A file:// URL for `html` written as `name` in `dir`.
std::string write_page(const TempDir& dir, const std::string& name, const std::string& html) {
  std::ofstream(dir.file(name), std::ios::binary) << html;
  return "file://" + dir.file(name);
}

void write_script(const std::string& path, const std::string& body) {
  std::ofstream(path, std::ios::binary) << "#!/bin/sh\n" << body << "\n";
  ::chmod(path.c_str(), 0755);
}

// The PNG libpng writes for `rgba` (width x height, 8-bit RGBA), or gray 8-bit when `gray`.
std::string encode_png(int width, int height, const std::vector<std::uint8_t>& pixels, bool gray) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = gray ? PNG_FORMAT_GRAY : PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (png_image_write_to_memory(&image, nullptr, &size, 0, pixels.data(), 0, nullptr) == 0)
    throw std::runtime_error(std::string("png size: ") + image.message);
  std::string out(size, '\0');
  if (png_image_write_to_memory(&image, out.data(), &size, 0, pixels.data(), 0, nullptr) == 0)
    throw std::runtime_error(std::string("png write: ") + image.message);
  out.resize(size);
  return out;
}

// Standard base64 with padding, written here independently of the decoder under test.
std::string base64_encode(const std::string& bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t group = 0;
    for (std::size_t k = 0; k < 3; ++k)
      group = (group << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(group >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

bool any_contains(const std::vector<std::string>& lines, const std::string& part) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& line) { return line.find(part) != std::string::npos; });
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += "  " + line + "\n";
  return out;
}

TEST(Browser, Base64DecodesTheRfc4648Vectors) {
  EXPECT_EQ(base64_decode(""), "");
  EXPECT_EQ(base64_decode("Zg=="), "f");
  EXPECT_EQ(base64_decode("Zm8="), "fo");
  EXPECT_EQ(base64_decode("Zm9v"), "foo");
  EXPECT_EQ(base64_decode("Zm9vYg=="), "foob");
  EXPECT_EQ(base64_decode("Zm9vYmE="), "fooba");
  EXPECT_EQ(base64_decode("Zm9vYmFy"), "foobar");
  // Padding is optional; line breaks (as in MIME) are skipped.
  EXPECT_EQ(base64_decode("Zm9vYg"), "foob");
  EXPECT_EQ(base64_decode("Zm9v\r\nYmFy\n"), "foobar");
  EXPECT_EQ(base64_decode("AP8+/w=="), std::string("\x00\xff\x3e\xff", 4));
}

TEST(Browser, Base64RoundTripsEveryByte) {
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes.push_back(static_cast<char>(i));
  for (std::size_t length : {0u, 1u, 2u, 3u, 4u, 5u, 255u, 256u}) {
    const std::string part = bytes.substr(0, length);
    EXPECT_EQ(base64_decode(base64_encode(part)), part) << "length " << length;
  }
}

TEST(Browser, Base64RejectsBadText) {
  EXPECT_THROW(base64_decode("Zm9v!"), std::runtime_error);
  EXPECT_THROW(base64_decode("Zm9vY"), std::runtime_error);     // one digit left over
  EXPECT_THROW(base64_decode("Zg==Zg=="), std::runtime_error);  // data after padding
  EXPECT_THROW(base64_decode("Zg==="), std::runtime_error);
  EXPECT_THROW(base64_decode("Zm8=="), std::runtime_error);
}

TEST(Browser, DecodesPngsThatLibpngWrote) {
  // 3 x 2 RGBA, every pixel different, one half transparent.
  const std::vector<std::uint8_t> rgba = {255, 0,  0,  255, 0,   255, 0,   255, 0, 0, 255, 255,
                                          10,  20, 30, 128, 255, 255, 255, 0,   1, 2, 3,   4};
  const Image image = decode_png(encode_png(3, 2, rgba, false));
  EXPECT_EQ(image.width, 3);
  EXPECT_EQ(image.height, 2);
  EXPECT_EQ(image.rgba, rgba);
  EXPECT_EQ(image.at(0, 0), (Pixel{255, 0, 0, 255}));
  EXPECT_EQ(image.at(2, 0), (Pixel{0, 0, 255, 255}));
  EXPECT_EQ(image.at(0, 1), (Pixel{10, 20, 30, 128}));
  EXPECT_EQ(image.at(2, 1), (Pixel{1, 2, 3, 4}));
  EXPECT_THROW(image.at(3, 0), std::out_of_range);
  EXPECT_THROW(image.at(0, 2), std::out_of_range);
  EXPECT_THROW(image.at(-1, 0), std::out_of_range);

  // Gray becomes opaque RGBA with equal channels.
  const Image gray = decode_png(encode_png(2, 1, {0, 200}, true));
  ASSERT_EQ(gray.width, 2);
  ASSERT_EQ(gray.height, 1);
  EXPECT_EQ(gray.at(0, 0), (Pixel{0, 0, 0, 255}));
  EXPECT_EQ(gray.at(1, 0), (Pixel{200, 200, 200, 255}));
}

TEST(Browser, DecodePngRejectsBadData) {
  EXPECT_THROW(decode_png(""), std::runtime_error);
  EXPECT_THROW(decode_png("this is not a PNG file at all"), std::runtime_error);
  const std::string png = encode_png(2, 1, {0, 200}, true);
  EXPECT_THROW(decode_png(std::string_view(png).substr(0, png.size() / 2)), std::runtime_error);
  std::string flipped = png;
  flipped[1] = 'Q';  // the signature
  EXPECT_THROW(decode_png(flipped), std::runtime_error);
}

TEST(Browser, FindChromiumPrefersTheEnvironment) {
  {
    ScopedEnv chosen("AUTOMODE_CHROMIUM", "/opt/elsewhere/chrome");
    EXPECT_EQ(find_chromium(), "/opt/elsewhere/chrome");
  }
  const TempDir dir("browser");
  write_script(dir.file("chromium"), "exit 0");
  ScopedEnv unset("AUTOMODE_CHROMIUM", std::nullopt);
  ScopedEnv path("PATH", "/nonexistent:" + dir.path());
  const std::string expected =
      ::access("/usr/bin/chromium", X_OK) == 0 ? "/usr/bin/chromium" : dir.file("chromium");
  EXPECT_EQ(find_chromium(), expected);
}

TEST(Browser, ABrowserThatExitsAtOnceThrowsWithItsStatusAndLog) {
  const TempDir dir("browser");
  write_script(dir.file("fake-chromium"), "echo 'fake chromium: no display' >&2\nexit 3");
  ScopedEnv tmpdir("TMPDIR", dir.path());  // where the Browser makes its profile folder
  try {
    Browser browser(dir.file("fake-chromium"), 100, 100, std::chrono::seconds(10));
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("closed the DevTools pipe"));
    EXPECT_THAT(e.what(), HasSubstr("status 3"));
    EXPECT_THAT(e.what(), HasSubstr("fake chromium: no display"));
  }
  // The profile folder is gone with the failed browser.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(Browser, ABrowserThatNeverAnswersTimesOut) {
  const TempDir dir("browser");
  write_script(dir.file("hung-chromium"), "exec sleep 60");
  const auto start = std::chrono::steady_clock::now();
  try {
    Browser browser(dir.file("hung-chromium"), 100, 100, std::chrono::milliseconds(500));
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no word from chromium within 500 ms"));
    EXPECT_THAT(e.what(), HasSubstr("Target.createTarget"));
  }
  // Neither the wait nor the clean-up (it kills the hung process) outlasts the timeout by much.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

TEST(Browser, AMissingBinaryCannotRun) {
  try {
    Browser browser("/nonexistent/chromium", 100, 100);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot run /nonexistent/chromium"));
  }
}

TEST(Browser, ScreenshotShowsTheDivsWhereTheyAre) {
  AUTOMODE_REQUIRE_CHROMIUM(chromium);
  const TempDir dir("browser");
  const std::string url = write_page(dir, "page.html", R"html(<!doctype html>
<html><body style="margin:0; background:#ffffff">
<div style="position:absolute; left:20px; top:10px; width:30px; height:40px;
            background:rgb(255,0,0)"></div>
<div style="position:absolute; left:100px; top:60px; width:10px; height:10px;
            background:rgb(0,0,255)"></div>
</body></html>)html");
  Browser browser(chromium, 160, 100);
  browser.navigate(url);
  const Image shot = decode_png(browser.screenshot_png());
  ASSERT_EQ(shot.width, 160);
  ASSERT_EQ(shot.height, 100);
  const Pixel red{255, 0, 0, 255}, blue{0, 0, 255, 255}, white{255, 255, 255, 255};
  // The red div covers x in [20, 50), y in [10, 50): its corners, its middle, and just outside.
  EXPECT_EQ(shot.at(20, 10), red);
  EXPECT_EQ(shot.at(49, 49), red);
  EXPECT_EQ(shot.at(35, 30), red);
  EXPECT_EQ(shot.at(19, 30), white);
  EXPECT_EQ(shot.at(50, 30), white);
  EXPECT_EQ(shot.at(35, 9), white);
  EXPECT_EQ(shot.at(35, 50), white);
  EXPECT_EQ(shot.at(105, 65), blue);
  EXPECT_EQ(shot.at(99, 65), white);
  EXPECT_EQ(shot.at(0, 0), white);
  EXPECT_EQ(shot.at(159, 99), white);
  EXPECT_THAT(browser.console_messages(), ::testing::IsEmpty())
      << joined(browser.console_messages());
}

TEST(Browser, EvaluateReturnsNumbersStringsAndObjects) {
  AUTOMODE_REQUIRE_CHROMIUM(chromium);
  const TempDir dir("browser");
  const std::string url =
      write_page(dir, "page.html", "<!doctype html><title>automode viewer</title><p>hi</p>");
  Browser browser(chromium, 200, 100);
  browser.navigate(url);
  EXPECT_EQ(browser.evaluate("1 + 2"), 3);
  EXPECT_EQ(browser.evaluate("0.25"), 0.25);
  EXPECT_EQ(browser.evaluate("'auto' + 'mode'"), "automode");
  EXPECT_EQ(browser.evaluate("document.title"), "automode viewer");
  EXPECT_EQ(browser.evaluate("({a: 1, b: [true, null, 'x'], c: {d: 2.5}})"),
            nlohmann::json::parse(R"({"a": 1, "b": [true, null, "x"], "c": {"d": 2.5}})"));
  EXPECT_EQ(browser.evaluate("[window.innerWidth, window.innerHeight, devicePixelRatio]"),
            nlohmann::json::parse("[200, 100, 1]"));
  EXPECT_EQ(browser.evaluate("new Promise(r => setTimeout(() => r(42), 10))"), 42);
  EXPECT_TRUE(browser.evaluate("undefined").is_null());
  EXPECT_EQ(browser.evaluate("NaN"), "NaN");
  try {
    browser.evaluate("throw new Error('boom')");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("Error: boom"));
  }
  EXPECT_THROW(browser.evaluate("Promise.reject(new Error('nope'))"), std::runtime_error);
  EXPECT_THROW(browser.evaluate("this is not javascript"), std::runtime_error);
  // Still usable after the exceptions.
  EXPECT_EQ(browser.evaluate("document.querySelector('p').textContent"), "hi");
}

TEST(Browser, ConsoleMessagesHoldErrorsWarningsAndExceptions) {
  AUTOMODE_REQUIRE_CHROMIUM(chromium);
  const TempDir dir("browser");
  const std::string url = write_page(dir, "page.html", R"html(<!doctype html><script>
console.log('quiet');
console.info('also quiet');
console.warn('careful', 7);
console.error('x');
setTimeout(() => { throw new Error('later'); }, 50);
throw new Error('boom');
</script>)html");
  Browser browser(chromium, 200, 100);
  browser.navigate(url);
  // The exception thrown by the timer arrives while evaluate waits for its answer.
  browser.evaluate("new Promise(r => setTimeout(r, 300))");
  const std::vector<std::string> messages = browser.console_messages();
  EXPECT_THAT(messages, Contains("console.error: x")) << joined(messages);
  EXPECT_THAT(messages, Contains("console.warning: careful 7")) << joined(messages);
  EXPECT_TRUE(any_contains(messages, "exception: Uncaught Error: boom")) << joined(messages);
  EXPECT_TRUE(any_contains(messages, "exception: Uncaught Error: later")) << joined(messages);
  EXPECT_TRUE(any_contains(messages, "page.html:7:")) << joined(messages);
  EXPECT_FALSE(any_contains(messages, "quiet")) << joined(messages);
}

TEST(Browser, RequestsListTheUrlsThePageAskedFor) {
  AUTOMODE_REQUIRE_CHROMIUM(chromium);
  const TempDir dir("browser");
  const std::string url =
      write_page(dir, "page.html", "<!doctype html><img src='http://127.0.0.1:9/x.png'>");
  Browser browser(chromium, 200, 100);
  browser.navigate(url);
  const std::vector<std::string> requests = browser.requests();
  EXPECT_THAT(requests, Contains(url)) << joined(requests);
  EXPECT_THAT(requests, Contains("http://127.0.0.1:9/x.png")) << joined(requests);
  EXPECT_THAT(requests, Not(Contains("about:blank"))) << joined(requests);
}

TEST(Browser, NavigateToAMissingFileThrows) {
  AUTOMODE_REQUIRE_CHROMIUM(chromium);
  const TempDir dir("browser");
  Browser browser(chromium, 200, 100);
  try {
    browser.navigate("file://" + dir.file("missing.html"));
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ERR_FILE_NOT_FOUND"));
  }
}

TEST(Browser, TheDestructorRemovesTheProfileFolder) {
  AUTOMODE_REQUIRE_CHROMIUM(chromium);
  const TempDir dir("browser");
  ScopedEnv tmpdir("TMPDIR", dir.path());
  auto profiles = [&dir] {
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
      count += entry.path().filename().string().rfind("automode-chromium-", 0) == 0 ? 1 : 0;
    return count;
  };
  {
    Browser browser(chromium, 200, 100);
    EXPECT_EQ(profiles(), 1);
  }
  EXPECT_EQ(profiles(), 0);
}

}  // namespace
}  // namespace automode::testing
