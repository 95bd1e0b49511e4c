// Robot model files (docs/model.md) through sim::load_model, inherit included. The bytes go
// to model.toml in a per-process scratch folder that also holds reference.toml (a copy of
// sim/models/reference.toml), so `inherit = "reference.toml"` lays the input over the
// reference model as the pseudo-reality models do. A model that loads must have the
// positive counts and finite numbers the simulator divides by. automode::Error is the
// expected rejection.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/error.hpp"
#include "sim/model.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

const std::string& model_path() {
  static const std::string path = [] {
    std::ifstream in(automode::sim::reference_model_path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in || text.str().empty()) {
      automode::fuzz::broken("model", "cannot read " + automode::sim::reference_model_path());
    }
    automode::fuzz::write_file(automode::fuzz::scratch_dir() + "/reference.toml", text.str());
    return automode::fuzz::scratch_dir() + "/model.toml";
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  const std::string& path = model_path();
  fuzz::write_file(path, fuzz::text_of(data, size));
  sim::Model m;
  try {
    m = sim::load_model(path);
  } catch (const Error&) {
    return 0;
  }
  fuzz::require(std::isfinite(m.control_step) && m.control_step > 0.0, "model",
                "control_step not > 0");
  fuzz::require(m.planar_substeps >= 1 && m.planar_iterations >= 1 && m.bullet_substeps >= 1,
                "model", "a substep or iteration count not >= 1");
  fuzz::require(std::isfinite(m.radius) && m.radius > 0.0, "model", "radius not > 0");
  fuzz::require(std::isfinite(m.max_wheel_speed) && m.max_wheel_speed > 0.0, "model",
                "max_wheel_speed not > 0");
  fuzz::require(m.rab_loss >= 0.0 && m.rab_loss <= 1.0, "model", "rab loss not in [0, 1]");
  fuzz::require(m.dao_ground_window >= 1 && m.dao_message_steps >= 0, "model",
                "a data-layer count out of range");
  for (const sim::Vec2& d : m.prox_ray_dirs) {
    fuzz::require(d.allFinite(), "model", "a non-finite proximity ray direction");
  }
  return 0;
}
