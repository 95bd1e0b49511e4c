// Broken mission and model files (docs/missions.md, docs/model.md): each is an Error whose message
// names the file, the key and the problem. Each case edits one line of a repository file
// and writes the result to a temporary directory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "sim/error.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/world.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::sim {
namespace {

namespace fs = std::filesystem;

enum class Load {
  kMission,  // load_mission
  kModel,    // load_model
  kWorld,    // load_mission, then World construction (placement)
};

struct Case {
  const char* name;
  Load load;
  const char* base;  // repository file the case starts from ("" for a missing file)
  const char* find;  // text of the base that is replaced (its first occurrence)
  const char* replace;
  const char* key;      // expected in the message, after the file name ("" to skip)
  const char* problem;  // expected in the message, after the key
  bool syntax = false;  // a TOML syntax error: the message names the file and the line
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name << " (" << (*c.base == 0 ? "a missing file" : c.base) << ")";
}

constexpr const char* kAggregation = "irace_scenarios/missions/aggregation.toml";
constexpr const char* kForaging = "irace_scenarios/missions/foraging.toml";
constexpr const char* kModel = "sim/models/reference.toml";

const Case kCases[] = {
    // Missions.
    {"UnknownKey", Load::kMission, kAggregation, "sides = 12", "sides = 12\nsdies = 12",
     "arena.sdies", "unknown key"},
    {"UnknownTopLevelKey", Load::kMission, kAggregation, "name = \"aggregation\"",
     "weather = \"sunny\"\nname = \"aggregation\"", "weather", "unknown key"},
    {"WrongType", Load::kMission, kAggregation, "side = 0.66", "side = \"0.66\"", "arena.side",
     "must be a number"},
    {"NegativeRadius", Load::kMission, kAggregation, "radius = 0.3", "radius = -0.3",
     "floor.patches[0].radius", "must be > 0"},
    // 1000 robots would cover 86 % of the placeable area, beyond random packing's 55 %
    // (500 robots, 43 %, do fit).
    {"RobotsCannotFit", Load::kWorld, kAggregation, "count = 20", "count = 1000",
     "robots.placement", "cannot place robot"},
    {"MissingFile", Load::kMission, "", "", "", "", "cannot open file"},
    // Nonsense that validates as numbers (issue 17, class 2).
    {"PlacementDiscBeyondTheArena", Load::kMission, kAggregation, "radius = 1.2,", "radius = 1.5,",
     "robots.placement.radius", "must be at most the arena's apothem"},
    {"NanPolygonPoint", Load::kMission, kAggregation, "shape = \"circle\"",
     "shape = \"polygon\"\npoints = [[0.0, 0.0], [nan, 0.1], [0.1, 0.1]]",
     "floor.patches[0].points", "every coordinate must be a finite number"},
    {"InfinitePolygonPoint", Load::kMission, kAggregation, "shape = \"circle\"",
     "shape = \"polygon\"\npoints = [[0.0, 0.0], [0.2, -inf], [0.1, 0.1]]",
     "floor.patches[0].points", "every coordinate must be a finite number"},
    {"PatchOutsideTheArena", Load::kMission, kAggregation, "centre = [0.55, 0.0]\nradius",
     "centre = [3.0, 3.0]\nradius", "floor.patches[0].shape", "lies wholly outside the arena"},
    {"SpotOutsideTheArena", Load::kMission, kAggregation, "{ centre = [0.55, 0.0], radius = 0.3 }",
     "{ centre = [5.0, 0.0], radius = 0.3 }", "objective.spots[0].centre",
     "the spot lies wholly outside the arena"},
    {"SourceOutsideTheArena", Load::kMission, kForaging, "{ centre = [0.75, 0.0], radius = 0.15 }",
     "{ centre = [0.75, 3.0], radius = 0.15 }", "objective.sources[0].centre",
     "the source lies wholly outside the arena"},
    {"NestOutsideTheArena", Load::kMission, kForaging, "nest = { point = [0.0, -0.6]",
     "nest = { point = [0.0, -2.0]", "objective.nest.point",
     "the nest lies wholly outside the arena"},
    {"AbsurdLightIntensity", Load::kMission, kForaging, "intensity = 5.0", "intensity = 1e300",
     "lights[0].intensity", "must be at most 1000"},
    {"InvalidUtf8Name", Load::kMission, kAggregation, "name = \"aggregation\"",
     "name = \"agg\xff\xfe\"", "", "", true},
    // Lengths and coordinates beyond 10^4 m (a mission fuzzer's finding: side = 1e308 made the
    // apothem infinite).
    {"SideOfInfiniteApothem", Load::kMission, kAggregation, "side = 0.66", "side = 1e308",
     "arena.side", "must be at most 10^4 m"},
    {"ApothemBeyondTheLengthLimit", Load::kMission, kAggregation, "sides = 12\nside = 0.66",
     "sides = 1000\nside = 100.0", "arena.side",
     "makes the arena's apothem 15915.441949277521 m, more than 10^4 m"},
    {"WallThickerThanTheArena", Load::kMission, kAggregation, "wall_thickness = 0.01",
     "wall_thickness = 2.0", "arena.wall_thickness", "must be less than the arena's apothem"},
    {"FarObstacle", Load::kMission, kAggregation, "[[floor.patches]]",
     "[[obstacles]]\nfrom = [1e300, 0.0]\nto = [0.0, 0.5]\nthickness = 0.02\nheight = 0.05\n\n"
     "[[floor.patches]]",
     "obstacles[0].from", "every coordinate must be at most 10^4 m in magnitude"},
    {"FarLight", Load::kMission, kForaging, "position = [0.0, -1.25, 0.75]",
     "position = [0.0, -1.25, 2e4]", "lights[0].position",
     "every coordinate must be at most 10^4 m in magnitude"},
    {"HugeSpot", Load::kMission, kAggregation, "{ centre = [0.55, 0.0], radius = 0.3 }",
     "{ centre = [0.55, 0.0], radius = 1e5 }", "objective.spots[0].radius",
     "must be at most 10^4 m"},
    {"FarPolygonPoint", Load::kMission, kAggregation, "shape = \"circle\"",
     "shape = \"polygon\"\npoints = [[0.0, 0.0], [0.2, -3e4], [0.1, 0.1]]",
     "floor.patches[0].points", "every coordinate must be at most 10^4 m in magnitude"},
    // Counts that validate as numbers but overflow what uses them.
    {"TriesBeyondInt", Load::kMission, kAggregation, "tries = 1000", "tries = 3000000000",
     "robots.placement.tries", "must be an integer in [1, 1e9]"},
    {"DurationOfNoStep", Load::kWorld, kAggregation, "duration = 250.0", "duration = 0.04",
     "duration", "duration: 0.04 s at the model's control step of 0.1 s makes no control steps"},
    // Numbers in messages are the shortest that read back, never "%f" (300 digits of 1e300).
    {"DurationBeyondTheStepLimit", Load::kWorld, kAggregation, "duration = 250.0",
     "duration = 1e300", "duration",
     "duration: 1e+300 s at the model's control step of 0.1 s makes more than 10^8 control steps"},
    {"TinyNegativeRadius", Load::kMission, kAggregation, "{ centre = [0.55, 0.0], radius = 0.3 }",
     "{ centre = [0.55, 0.0], radius = -1e-9 }", "objective.spots[0].radius",
     "must be > 0, got -1e-09"},
    {"DurationBeyondInt", Load::kWorld, kAggregation, "duration = 250.0", "duration = 3e8",
     "duration", "more than 10^8 control steps"},
    {"ZeroTries", Load::kMission, kAggregation, "tries = 1000", "tries = 0",
     "robots.placement.tries", "must be an integer in [1, 1e9]"},
    {"BadObjectiveKind", Load::kMission, kAggregation, "kind = \"aggregation\"",
     "kind = \"dispersion\"", "objective.kind", "\"dispersion\""},
    {"BadColour", Load::kMission, kAggregation, "colour = \"black\"", "colour = \"purple\"",
     "floor.patches[0].colour", "\"purple\""},
    {"GreyLevelOutOfRange", Load::kMission, kAggregation, "colour = \"black\"", "colour = 1.5",
     "floor.patches[0].colour", "must be in [0, 1]"},
    {"MissionSyntaxError", Load::kMission, kAggregation, "sides = 12", "sides = = 12", "", "",
     true},
    {"MissingKey", Load::kMission, kAggregation, "duration = 250.0", "", "duration", "missing"},
    {"MissingTable", Load::kMission, kAggregation, "[arena]", "[arena_]", "arena", "missing"},
    {"RobotCountNotAnInteger", Load::kMission, kAggregation, "count = 20", "count = 20.5",
     "robots.count", "must be an integer"},
    {"NoRobots", Load::kMission, kAggregation, "count = 20", "count = 0", "robots.count",
     "[1, 100000]"},
    {"TwoSidedArena", Load::kMission, kAggregation, "sides = 12", "sides = 2", "arena.sides",
     "[3, 1000]"},
    {"BadPatchShape", Load::kMission, kAggregation, "shape = \"circle\"", "shape = \"square\"",
     "floor.patches[0].shape", "\"square\""},
    {"PolygonOfTwoPoints", Load::kMission, kAggregation,
     "shape = \"circle\"\ncentre = [0.55, 0.0]\nradius = 0.3",
     "shape = \"polygon\"\npoints = [[0.0, 0.0], [1.0, 0.0]]", "floor.patches[0].points",
     "at least 3 points"},
    {"BadPlacementShape", Load::kMission, kAggregation, "shape = \"disc\"", "shape = \"ring\"",
     "robots.placement.shape", "\"ring\""},
    {"AggregationWithoutSpots", Load::kMission, kAggregation,
     "spots = [ { centre = [0.55, 0.0], radius = 0.3 }, { centre = [-0.55, 0.0], radius = 0.3 } ]",
     "", "objective.spots", "at least one spot"},
    {"ZeroNestNormal", Load::kMission, kForaging, "normal = [0.0, -1.0] }", "normal = [0.0, 0.0] }",
     "objective.nest.normal", "non-zero"},
    {"LightPositionOfTwoNumbers", Load::kMission, kForaging, "position = [0.0, -1.25, 0.75]",
     "position = [0.0, -1.25]", "lights[0].position", "array of 3 numbers"},
    {"NegativeIntensity", Load::kMission, kForaging, "intensity = 5.0", "intensity = -5.0",
     "lights[0].intensity", "must be >= 0"},
    // Models.
    {"BadPhysicsEngine", Load::kModel, kModel, "physics = \"planar\"", "physics = \"ode\"",
     "physics", "\"ode\""},
    {"NegativeBodyRadius", Load::kModel, kModel, "radius = 0.035", "radius = -0.035", "body.radius",
     "must be > 0"},
    {"UnknownModelKey", Load::kModel, kModel, "mass = 0.4", "mass = 0.4\ncolour = \"red\"",
     "body.colour", "unknown key"},
    {"SevenRayAngles", Load::kModel, kModel, "ray_angles_deg = [11.25, ", "ray_angles_deg = [",
     "proximity.ray_angles_deg", "array of 8 numbers"},
    {"LossAboveOne", Load::kModel, kModel, "loss = 0.85", "loss = 1.5", "range_and_bearing.loss",
     "must be in [0, 1]"},
    {"ZeroSubsteps", Load::kModel, kModel, "substeps = 10 ", "substeps = 0 ", "planar.substeps",
     "[1, 1000]"},
    {"RingInsideTheBody", Load::kModel, kModel, "ring_radius = 0.036", "ring_radius = 0.03",
     "proximity.ring_radius", "body.radius"},
    {"WindowNotAnInteger", Load::kModel, kModel, "ground_window = 5", "ground_window = 5.5",
     "reference_model.ground_window", "must be an integer"},
    {"ModelWrongType", Load::kModel, kModel, "control_step = 0.1", "control_step = [0.1]",
     "control_step", "must be a number"},
    {"ModelSyntaxError", Load::kModel, kModel, "[body]", "[body", "", "", true},
    // Pseudo-reality keys (docs/pseudo-reality.md).
    {"GainRangeReversed", Load::kModel, kModel, "wheel_gain_left = [1.0, 1.0]",
     "wheel_gain_left = [1.1, 0.9]", "perturbation.wheel_gain_left", "lo <= hi"},
    {"GainOfOneNumber", Load::kModel, kModel, "proximity_gain = [1.0, 1.0]",
     "proximity_gain = [1.0]", "perturbation.proximity_gain", "array of 2 numbers"},
    {"OffsetBeyondOne", Load::kModel, kModel, "ground_offset = [0.0, 0.0]",
     "ground_offset = [0.0, 1.5]", "perturbation.ground_offset", "must lie within"},
    {"UnknownPerturbationKey", Load::kModel, kModel, "rab_loss_offset = [0.0, 0.0]",
     "rab_loss_offset = [0.0, 0.0]\nwheel_gain = [1.0, 1.0]", "perturbation.wheel_gain",
     "unknown key"},
    {"BadDistortionShape", Load::kModel, kModel, "wheel_distortion = { shape = \"none\"",
     "wheel_distortion = { shape = \"wavy\"", "perturbation.wheel_distortion.shape", "\"wavy\""},
    {"BadDistortionFactor", Load::kModel, kModel,
     "rab_range_distortion = { shape = \"none\", alpha = 0.0, factor = \"fixed\"",
     "rab_range_distortion = { shape = \"none\", alpha = 0.0, factor = \"shared\"",
     "perturbation.rab_range_distortion.factor", "\"shared\""},
    {"DistortionAlphaAboveOne", Load::kModel, kModel,
     "proximity_distortion = { shape = \"none\", alpha = 0.0",
     "proximity_distortion = { shape = \"convex\", alpha = 1.5",
     "perturbation.proximity_distortion.alpha", "must be in [0, 1]"},
    {"MissingPerturbationKey", Load::kModel, kModel, "light_gain = [1.0, 1.0]\n", "",
     "perturbation.light_gain", "missing"},
    {"NegativeMotorLag", Load::kModel, kModel, "motor_lag = 0.0", "motor_lag = -0.1",
     "wheels.motor_lag", "must be >= 0"},
    {"RobotFrictionWord", Load::kModel, kModel, "robot_friction = \"product\"",
     "robot_friction = \"sum\"", "bullet.robot_friction", "\"product\" or a number"},
    {"LossByDistanceBackwards", Load::kModel, kModel, "loss_by_distance = []",
     "loss_by_distance = [[0.5, 0.9], [0.1, 0.8]]", "range_and_bearing.loss_by_distance",
     "distances must increase"},
    {"LossByDistanceOfSingles", Load::kModel, kModel, "loss_by_distance = []",
     "loss_by_distance = [0.8, 0.9]", "range_and_bearing.loss_by_distance", "arrays of 2 numbers"},
    {"ZeroBearingNoiseLimit", Load::kModel, kModel, "bearing_noise_limit_deg = 180.0",
     "bearing_noise_limit_deg = 0.0", "range_and_bearing.bearing_noise_limit_deg", "must be > 0"},
    {"RangeNoiseNotABoolean", Load::kModel, kModel, "enabled = false", "enabled = 0",
     "range_and_bearing.empirical_range_noise.enabled", "true or false"},
    {"InheritNotAString", Load::kModel, kModel, "control_step = 0.1",
     "inherit = 1\ncontrol_step = 0.1", "inherit", "must be a string"},
    {"InheritMissingFile", Load::kModel, kModel, "control_step = 0.1",
     "inherit = \"no-such-model.toml\"\ncontrol_step = 0.1", "inherit",
     "no-such-model.toml\" (no such file)"},
    {"InheritADirectory", Load::kModel, kModel, "control_step = 0.1",
     "inherit = \"/tmp\"\ncontrol_step = 0.1", "inherit",
     "the path \"/tmp\" is a directory, not a TOML file"},
    {"InheritADevice", Load::kModel, kModel, "control_step = 0.1",
     "inherit = \"/dev/zero\"\ncontrol_step = 0.1", "inherit",
     "the path \"/dev/zero\" is not a regular file (a character device), not a TOML file"},
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

class BadInput : public ::testing::TestWithParam<Case> {
 protected:
  // Writes the broken file; returns its path and the 1-based line of the edit.
  std::pair<std::string, int> write_case(const Case& c) {
    const std::string path = dir_.file(std::string(c.name) + ".toml");
    if (std::string(c.base).empty()) return {path, 0};  // never written: a missing file
    std::string text = read_text(testing::source_path(c.base));
    const auto at = text.find(c.find);
    EXPECT_NE(at, std::string::npos) << "\"" << c.find << "\" is no longer in " << c.base;
    if (at == std::string::npos) return {path, 0};
    text.replace(at, std::string(c.find).size(), c.replace);
    std::ofstream(path, std::ios::binary) << text;
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    return {path, line};
  }
  testing::TempDir dir_{"bad-input"};
};

// The message of the Error the case throws ("" if none).
std::string error_of(const Case& c, const std::string& path) {
  try {
    switch (c.load) {
      case Load::kMission:
        load_mission(path);
        break;
      case Load::kModel:
        load_model(path);
        break;
      case Load::kWorld: {
        const Mission m = load_mission(path);
        const Model model = reference_model();
        World w(m, model, 1);
        break;
      }
    }
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST_P(BadInput, ErrorNamesFileKeyAndProblem) {
  const Case c = GetParam();
  const auto [path, line] = write_case(c);
  if (HasFailure()) return;
  const std::string message = error_of(c, path);
  ASSERT_FALSE(message.empty()) << c.name << ": no Error thrown";
  // The message starts with the file name.
  EXPECT_EQ(message.rfind(path, 0), 0u) << message;
  if (c.syntax) {
    EXPECT_EQ(message.rfind(path + ":" + std::to_string(line) + ":", 0), 0u)
        << "expected line " << line << ": " << message;
    return;
  }
  const auto key_at = message.find(std::string(": ") + c.key, path.size());
  EXPECT_NE(key_at, std::string::npos) << "key \"" << c.key << "\" not in: " << message;
  const auto problem_at = message.find(c.problem, key_at == std::string::npos ? 0 : key_at);
  EXPECT_NE(problem_at, std::string::npos) << "problem \"" << c.problem << "\" not in: " << message;
}

INSTANTIATE_TEST_SUITE_P(Files, BadInput, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.name);
                         });

// The unedited files load, so every failure above comes from its edit.
TEST(GoodInput, RepositoryFilesLoad) {
  for (const char* name : {"aggregation", "aggregation-paper", "foraging"}) {
    EXPECT_NO_THROW(load_mission(testing::mission_path(name))) << name;
  }
  EXPECT_NO_THROW(load_model(reference_model_path()));
  for (const char* name :
       {"pr1-noise", "pr2-distortions", "pr3-biases", "pr4-physics", "pr5-rab"}) {
    EXPECT_NO_THROW(load_model(
        testing::source_path(std::string("sim/models/pseudo-reality/") + name + ".toml")))
        << name;
  }
}

// The nest's normal is a direction of any finite, non-zero length: one whose length overflows
// a double (1e308 per component) or underflows its square (the smallest denormal) still
// gives the unit normal, not a zero or NaN vector.
TEST(GoodInput, NestNormalOfExtremeLengthIsItsDirection) {
  const testing::TempDir dir("nest-normal");
  const std::string text = read_text(testing::source_path(kForaging));
  const std::string find = "normal = [0.0, -1.0] }";
  ASSERT_NE(text.find(find), std::string::npos);
  const double half = std::sqrt(0.5);
  const struct {
    const char* normal;
    Vec2 unit;
  } cases[] = {{"[0.0, -1e308]", {0.0, -1.0}},
               {"[1e308, -1e308]", {half, -half}},
               {"[0.0, -5e-324]", {0.0, -1.0}},
               {"[-1e-320, -1e-320]", {-half, -half}},
               {"[0.0, -3.0]", {0.0, -1.0}}};
  for (const auto& c : cases) {
    std::string edited = text;
    edited.replace(edited.find(find), find.size(), std::string("normal = ") + c.normal + " }");
    const std::string path = dir.file("nest.toml");
    std::ofstream(path, std::ios::binary) << edited;
    const Mission m = load_mission(path);
    const auto* fo = std::get_if<ForagingObjective>(&m.objective);
    ASSERT_NE(fo, nullptr) << c.normal;
    EXPECT_NEAR(fo->nest.normal.x(), c.unit.x(), 1e-15) << c.normal;
    EXPECT_NEAR(fo->nest.normal.y(), c.unit.y(), 1e-15) << c.normal;
  }
}

}  // namespace
}  // namespace automode::sim
