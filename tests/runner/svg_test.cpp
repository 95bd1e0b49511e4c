// runner/svg and `automode dot --svg`: for random PFSMs the drawing is valid XML (libxml2)
// with one node per state, carrying our label and the behaviour's colour, and one edge per
// transition carrying its condition's label; a missing Graphviz is a one-line error.
#include "runner/svg.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/xpath.h>
#include <libxml/xpathInternals.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "fsm/dot.hpp"
#include "fsm/registry.hpp"
#include "grammar/codec.hpp"
#include "sim/rng.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/random_pfsm.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::runner {
namespace {

using testing::is_one_line_error;
using testing::read_all;
using testing::run_cli;
using testing::run_program;

// Graphviz is needed here; scripts/setup installs it.
bool have_dot() { return std::system("command -v dot > /dev/null 2>&1") == 0; }

#define REQUIRE_DOT()                                                                \
  do {                                                                               \
    if (!have_dot()) {                                                               \
      const char* ci = std::getenv("CI");                                            \
      if (ci != nullptr && std::string(ci) == "true")                                \
        FAIL() << "Graphviz's dot is missing (scripts/setup installs graphviz)";     \
      GTEST_SKIP() << "Graphviz's dot is missing (scripts/setup installs graphviz)"; \
    }                                                                                \
  } while (0)

// A parsed SVG queried with XPath in the SVG namespace.
class Svg {
 public:
  explicit Svg(const std::string& text)
      : doc_(xmlReadMemory(text.data(), static_cast<int>(text.size()), "pfsm.svg", nullptr,
                           XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING),
             xmlFreeDoc) {
    if (doc_ != nullptr) {
      context_.reset(xmlXPathNewContext(doc_.get()));
      xmlXPathRegisterNs(context_.get(), BAD_CAST "s", BAD_CAST "http://www.w3.org/2000/svg");
    }
  }
  bool valid() const { return doc_ != nullptr; }

  // The text content of every node `xpath` selects.
  std::vector<std::string> texts(const std::string& xpath) const {
    std::vector<std::string> out;
    std::unique_ptr<xmlXPathObject, decltype(&xmlXPathFreeObject)> result(
        xmlXPathEvalExpression(BAD_CAST xpath.c_str(), context_.get()), xmlXPathFreeObject);
    if (result == nullptr || result->nodesetval == nullptr) return out;
    for (int k = 0; k < result->nodesetval->nodeNr; ++k) {
      xmlChar* content = xmlNodeGetContent(result->nodesetval->nodeTab[k]);
      out.emplace_back(content != nullptr ? reinterpret_cast<const char*>(content) : "");
      xmlFree(content);
    }
    return out;
  }

 private:
  struct FreeContext {
    void operator()(xmlXPathContext* c) const { xmlXPathFreeContext(c); }
  };
  std::unique_ptr<xmlDoc, decltype(&xmlFreeDoc)> doc_;
  std::unique_ptr<xmlXPathContext, FreeContext> context_;
};

// The label lines as Graphviz writes them: one <text> per line.
std::vector<std::string> lines(const std::string& label) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t end; (end = label.find('\n', start)) != std::string::npos; start = end + 1)
    out.push_back(label.substr(start, end - start));
  out.push_back(label.substr(start));
  return out;
}

TEST(Svg, FiftyRandomPfsmsDrawOneNodePerStateAndOneEdgePerTransition) {
  REQUIRE_DOT();
  sim::Rng rng(2026, 16);
  for (int k = 0; k < 50; ++k) {
    const fsm::Spec spec = testing::random_spec(rng);
    const std::string text = dot_to_svg(fsm::to_dot(spec));
    const Svg svg(text);
    ASSERT_TRUE(svg.valid()) << "PFSM " << k << ": not XML:\n" << text;
    const auto nodes = svg.texts("//s:g[@class='node']/s:title");
    ASSERT_EQ(nodes.size(), spec.states.size()) << "PFSM " << k;
    std::size_t transitions = 0;
    for (std::size_t i = 0; i < spec.states.size(); ++i) {
      const std::string node = fmt::format("//s:g[@class='node'][s:title='s{}']", i);
      ASSERT_EQ(svg.texts(node + "/s:title").size(), 1u) << "PFSM " << k << " state " << i;
      EXPECT_EQ(svg.texts(node + "/s:text"), lines(fsm::state_label(spec, static_cast<int>(i))))
          << "PFSM " << k << " state " << i;
      const std::string colour(
          fsm::behaviours()[static_cast<std::size_t>(spec.states[i].behaviour.id)].colour);
      // The outline and the (translucent) fill in the behaviour's colour.
      EXPECT_FALSE(svg.texts(node + "/s:ellipse[@stroke='" + colour + "']/@stroke").empty())
          << "PFSM " << k << " state " << i << ": no outline in " << colour << "\n"
          << text;
      EXPECT_FALSE(svg.texts(node + "/s:ellipse[@fill='" + colour + "']/@fill").empty())
          << "PFSM " << k << " state " << i << ": no fill in " << colour;
      transitions += spec.states[i].transitions.size();
    }
    const auto edges = svg.texts("//s:g[@class='edge']/s:title");
    ASSERT_EQ(edges.size(), transitions) << "PFSM " << k;
    // Each transition is one edge with its condition's label lines (Graphviz may lay the edges
    // out in another order, so as sorted lists of "from->to: line | line").
    std::vector<std::string> want, got;
    for (std::size_t i = 0; i < spec.states.size(); ++i) {
      for (const fsm::Transition& t : spec.states[i].transitions) {
        want.push_back(fmt::format("s{}->s{}: {}", i, t.target,
                                   fmt::join(lines(fsm::condition_label(t.condition)), " | ")));
      }
    }
    for (std::size_t e = 1; e <= edges.size(); ++e) {
      const std::string edge = fmt::format("(//s:g[@class='edge'])[{}]", e);
      got.push_back(fmt::format("{}: {}", svg.texts(edge + "/s:title").at(0),
                                fmt::join(svg.texts(edge + "/s:text"), " | ")));
    }
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want) << "PFSM " << k;
  }
}

TEST(Svg, DotSvgCommandWritesTheDrawing) {
  REQUIRE_DOT();
  const testing::TempDir dir("svg");
  const auto r = run_cli({"dot",
                          "--svg",
                          dir.file("p.svg"),
                          "--fsm-config",
                          "--nstates",
                          "2",
                          "--s0",
                          "4",
                          "--att0",
                          "3",
                          "--n0",
                          "1",
                          "--n0x0",
                          "0",
                          "--c0x0",
                          "0",
                          "--p0x0",
                          "1",
                          "--s1",
                          "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  const Svg svg(read_all(dir.file("p.svg")));
  ASSERT_TRUE(svg.valid());
  EXPECT_EQ(svg.texts("//s:g[@class='node']/s:title").size(), 2u);
  // The short form still prints DOT.
  const auto d = run_cli({"dot", "--nstates", "1", "--s0", "1"});
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_EQ(d.out.rfind("digraph pfsm", 0), 0u);
}

TEST(Svg, BadInvocationsAreOneLineErrors) {
  const testing::TempDir dir("svg-bad");
  EXPECT_TRUE(is_one_line_error(run_cli({"dot", "--svg", dir.file("p.svg"), "--nstates", "1"}),
                                "dot: missing --fsm-config"));
  EXPECT_TRUE(is_one_line_error(run_cli({"dot", "--svg", dir.file("p.svg"), "--fsm-config"}),
                                "dot: no PFSM after --fsm-config"));
  EXPECT_TRUE(is_one_line_error(
      run_cli({"dot", "--svg", dir.file("p.svg"), "--fsm-config", "--nstates", "7"}), "nstates"));
  // Without Graphviz on PATH: say so, and which package brings it.
  testing::RunOptions no_path;
  no_path.env = {{"PATH", dir.path()}};
  const auto r = run_program(
      AUTOMODE_BINARY,
      {"dot", "--svg", dir.file("p.svg"), "--fsm-config", "--nstates", "1", "--s0", "1"}, no_path);
  EXPECT_TRUE(is_one_line_error(r, "Graphviz's dot is not installed"));
  EXPECT_TRUE(is_one_line_error(r, "graphviz"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("p.svg")));
}

}  // namespace
}  // namespace automode::runner
