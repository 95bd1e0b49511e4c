// The viewer page of `automode view` in a real browser (headless Chromium over the DevTools
// pipe, tests/support/browser.hpp): it loads with no console message and requests nothing
// but itself; `#step=N` opens step N, whose counter reads N; and a screenshot shows each
// robot's behaviour colour at the pixel the page's world-to-pixel transform gives for its
// position in the trace (docs/trace.md, "The viewer").
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "fsm/registry.hpp"
#include "grammar/codec.hpp"
#include "runner/trace.hpp"
#include "tests/support/browser.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::runner {
namespace {

using testing::Browser;
using testing::read_all;
using testing::run_cli;

// PA1: attraction (green) until the black floor, then stop (vermillion).
const char* const kPfsm = testing::kPa1;

std::array<int, 3> rgb(std::string_view colour) {
  const auto hex = [&](std::size_t at) {
    return std::stoi(std::string(colour.substr(at, 2)), nullptr, 16);
  };
  return {hex(1), hex(3), hex(5)};
}

// Whether pixel (x, y) of `image` is `colour` (within 2 per channel: the page draws flat
// colours, the screenshot encodes them losslessly).
::testing::AssertionResult has_colour(const testing::Image& image, double x, double y,
                                      std::string_view colour) {
  const auto px = image.at(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
  const std::array<int, 3> want = rgb(colour);
  for (int c = 0; c < 3; ++c) {
    if (std::abs(px[static_cast<std::size_t>(c)] - want[static_cast<std::size_t>(c)]) > 2)
      return ::testing::AssertionFailure()
             << fmt::format("pixel ({:.1f}, {:.1f}) is rgb({}, {}, {}), not {}", x, y, px[0], px[1],
                            px[2], colour);
  }
  return ::testing::AssertionSuccess();
}

struct Page {
  std::string html, url;
  DecodedTrace trace;
};

// A page made by `automode view` from a trace of `automode run` (the README's route).
Page make_page(const testing::TempDir& dir, std::uint32_t seed) {
  std::vector<std::string> args = {"run",
                                   "--mission",
                                   testing::mission_path("aggregation"),
                                   "--seed",
                                   std::to_string(seed),
                                   "--trace",
                                   dir.file("run.json"),
                                   "--fsm-config"};
  for (const std::string& w : grammar::split(kPfsm)) args.push_back(w);
  const auto r = run_cli(args);
  EXPECT_EQ(r.status, 0) << r.err;
  const auto v = run_cli({"view", dir.file("run.json"), "-o", dir.file("run.html")});
  EXPECT_EQ(v.status, 0) << v.err;
  Page p;
  p.html = dir.file("run.html");
  p.url = "file://" + p.html;
  p.trace = decode_trace(parse_trace(read_all(dir.file("run.json")), "run.json"));
  return p;
}

// Waits until the page says it has drawn (the load event fired already).
void wait_ready(Browser& browser) {
  const auto ready = browser.evaluate(
      "new Promise(done => { const t0 = Date.now(); (function poll() {"
      "  if (window.automodeViewer && window.automodeViewer.ready) return done(true);"
      "  if (Date.now() - t0 > 10000) return done(false); setTimeout(poll, 20); })(); })");
  ASSERT_EQ(ready, true) << "the viewer never set automodeViewer.ready";
}

// Checks, at the page's current step `step`, the counter and the colour at robots' centres.
void expect_step_drawn(Browser& browser, const Page& page, int step, int robots_to_check) {
  EXPECT_EQ(browser.evaluate("automodeViewer.step()"), step);
  const std::string counter =
      browser.evaluate("document.getElementById('step-counter').textContent");
  EXPECT_EQ(counter, fmt::format("step {} / {}", step, page.trace.steps));
  const testing::Image shot = testing::decode_png(browser.screenshot_png());
  const auto& states = page.trace.states[static_cast<std::size_t>(step)];
  const auto& poses = page.trace.poses[static_cast<std::size_t>(step)];
  // Robots of both states when there are some: the check sees two colours.
  std::vector<std::size_t> chosen;
  std::set<int> seen;
  for (std::size_t i = 0; i < poses.size() && static_cast<int>(chosen.size()) < robots_to_check;
       ++i) {
    if (seen.insert(states[i]).second || seen.size() == 2) chosen.push_back(i);
  }
  ASSERT_EQ(static_cast<int>(chosen.size()), robots_to_check);
  for (std::size_t i : chosen) {
    const auto at = browser.evaluate(
        fmt::format("automodeViewer.worldToPixel({:.17g}, {:.17g})", poses[i].x, poses[i].y));
    // The viewer decodes the same pose.
    const auto pose = browser.evaluate(fmt::format("automodeViewer.robot({}, {})", step, i));
    EXPECT_NEAR(pose["x"].get<double>(), poses[i].x, 1e-9);
    EXPECT_NEAR(pose["y"].get<double>(), poses[i].y, 1e-9);
    // PA1's state 0 is attraction, state 1 stop.
    const int behaviour = states[i] == 0 ? 4 : 1;
    const std::string_view colour = fsm::behaviours()[behaviour].colour;
    EXPECT_TRUE(has_colour(shot, at["x"].get<double>(), at["y"].get<double>(), colour))
        << "robot " << i << " in state " << states[i] << " at step " << step;
  }
}

TEST(ViewerBrowser, LoadsCleanlyAndDrawsTheRobotsOfTheRequestedStep) {
  AUTOMODE_REQUIRE_CHROMIUM(chromium);
  const testing::TempDir dir("viewer");
  const Page page = make_page(dir, 6);
  // A step where both states are present (the run starts all in attraction).
  int step = -1;
  for (int t = page.trace.steps / 2; t <= page.trace.steps && step < 0; ++t) {
    const std::set<int> s(page.trace.states[static_cast<std::size_t>(t)].begin(),
                          page.trace.states[static_cast<std::size_t>(t)].end());
    if (s.size() == 2) step = t;
  }
  ASSERT_GE(step, 0) << "no step with robots in both states";

  Browser browser(chromium, 1280, 800);
  browser.navigate(fmt::format("{}#step={}", page.url, step));
  ASSERT_NO_FATAL_FAILURE(wait_ready(browser));
  expect_step_drawn(browser, page, step, 2);

  // Moving the hash moves the page; setStep draws at once.
  const int later = page.trace.steps;
  browser.evaluate(fmt::format("location.hash = '#step={}'", later));
  browser.evaluate(
      "new Promise(done => { const t0 = Date.now(); (function poll() {"
      "  if (automodeViewer.step() === " +
      std::to_string(later) +
      " || Date.now() - t0 > 5000)"
      "    return done(); setTimeout(poll, 20); })(); })");
  expect_step_drawn(browser, page, later, 2);
  browser.evaluate("automodeViewer.setStep(0)");
  expect_step_drawn(browser, page, 0, 1);  // everyone in state 0 at the placement

  // Let timers and late events arrive, then: no console message, and no request but the page.
  browser.evaluate("new Promise(r => setTimeout(r, 300))");
  EXPECT_TRUE(browser.console_messages().empty())
      << ::testing::PrintToString(browser.console_messages());
  for (const std::string& url : browser.requests())
    EXPECT_EQ(url.substr(0, url.find('#')), page.url) << "the page requested " << url;
  EXPECT_FALSE(browser.requests().empty());
}

TEST(ViewerBrowser, AnEvostickPageColoursEveryRobotGrey) {
  AUTOMODE_REQUIRE_CHROMIUM(chromium);
  const testing::TempDir dir("viewer-genome");
  ASSERT_EQ(
      run_cli({"evostick", "random-genome", "--seed", "2", "--out", dir.file("g.txt")}).status, 0);
  const auto v = run_cli({"view", "--mission", testing::mission_path("aggregation"), "--seed", "3",
                          "--genome", dir.file("g.txt"), "-o", dir.file("g.html")});
  ASSERT_EQ(v.status, 0) << v.err;
  Browser browser(chromium, 1280, 800);
  browser.navigate("file://" + dir.file("g.html") + "#step=100");
  ASSERT_NO_FATAL_FAILURE(wait_ready(browser));
  EXPECT_EQ(browser.evaluate("automodeViewer.step()"), 100);
  const testing::Image shot = testing::decode_png(browser.screenshot_png());
  for (int i : {0, 7}) {
    const auto pose = browser.evaluate(fmt::format("automodeViewer.robot(100, {})", i));
    const auto at = browser.evaluate(fmt::format("automodeViewer.worldToPixel({:.17g}, {:.17g})",
                                                 pose["x"].get<double>(), pose["y"].get<double>()));
    EXPECT_TRUE(
        has_colour(shot, at["x"].get<double>(), at["y"].get<double>(), fsm::kNoBehaviourColour))
        << "robot " << i;
  }
  EXPECT_TRUE(browser.console_messages().empty())
      << ::testing::PrintToString(browser.console_messages());
}

}  // namespace
}  // namespace automode::runner
