add_library(automode_sim
  bullet_physics.cpp
  arena.cpp
  ground.cpp
  light.cpp
  mission.cpp
  model.cpp
  neighbours.cpp
  objective.cpp
  perturbation.cpp
  placement.cpp
  planar_physics.cpp
  proximity.cpp
  range_and_bearing.cpp
  robot_data.cpp
  rng.cpp
  toml_reader.cpp
  world.cpp
)
target_include_directories(automode_sim PUBLIC ${AUTOMODE_SOURCE_DIR})
target_link_libraries(automode_sim PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus PRIVATE automode_base PkgConfig::BULLET)
