# The viewer page is compiled in (runner/viewer.hpp): regenerated when viewer.html changes.
set(AUTOMODE_VIEWER_CPP ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp)
add_custom_command(
  OUTPUT ${AUTOMODE_VIEWER_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html
          -DOUTPUT=${AUTOMODE_VIEWER_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/viewer/embed.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html ${CMAKE_CURRENT_SOURCE_DIR}/viewer/embed.cmake
  COMMENT "" VERBATIM)

add_library(automode_runner_lib console.cpp evaluate.cpp log.cpp numbers.cpp probes.cpp svg.cpp trace.cpp viewer.cpp
            ${AUTOMODE_VIEWER_CPP})
target_link_libraries(automode_runner_lib PUBLIC automode_grammar nlohmann_json::nlohmann_json spdlog::spdlog
                      PRIVATE automode_base fmt::fmt)
# EvoStick's end-to-end tests (tests/runner/evostick_cli_test.cpp) also simulate genomes in-process.
target_link_libraries(automode_runner_lib PUBLIC automode_evostick)

add_executable(automode main.cpp cli_support.cpp race_command.cpp race_init.cpp race_options.cpp race_setup.cpp
               race_report.cpp race_mpi.cpp irace_output.cpp ablation_command.cpp builtin_evaluator.cpp evostick_command.cpp stop_signals.cpp view_command.cpp
               version.cpp)
target_link_libraries(automode PRIVATE automode_runner_lib automode_grammar automode_race automode_evostick
                      automode_base
                      nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)
if(TARGET automode_race_mpi)
  target_link_libraries(automode PRIVATE automode_race_mpi)  # AUTOMODE_HAVE_MPI: runner/race_mpi.cpp
endif()
target_compile_definitions(automode PRIVATE AUTOMODE_VERSION="${PROJECT_VERSION}"
                           AUTOMODE_SOURCE_DIR="${AUTOMODE_SOURCE_DIR}")

# `automode --version` names the commit it was built from (runner/version.hpp). The stamp runs
# on every build, so a new commit needs no reconfigure; it rewrites version_commit.cpp only
# when the commit or the dirty state of the built folders changes (docs/paper-protocol.md).
set(AUTOMODE_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version_commit.cpp)
add_custom_target(automode_version_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${AUTOMODE_SOURCE_DIR} -DOUTPUT=${AUTOMODE_VERSION_CPP}
          "-DFOLDERS=base;sim;fsm;grammar;race;evostick;runner;CMakeLists.txt"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/version_stamp.cmake
  BYPRODUCTS ${AUTOMODE_VERSION_CPP}
  COMMENT "" VERBATIM)
target_sources(automode PRIVATE ${AUTOMODE_VERSION_CPP})
add_dependencies(automode automode_version_stamp)
