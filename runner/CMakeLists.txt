add_library(automode_runner_lib evaluate.cpp numbers.cpp probes.cpp)
target_link_libraries(automode_runner_lib PUBLIC automode_grammar PRIVATE fmt::fmt)
# EvoStick's end-to-end tests (tests/runner/evostick_cli_test.cpp) also simulate genomes in-process.
target_link_libraries(automode_runner_lib PUBLIC automode_evostick)

add_executable(automode main.cpp cli_support.cpp race_command.cpp builtin_evaluator.cpp
               evostick_command.cpp stop_signals.cpp)
target_link_libraries(automode PRIVATE automode_runner_lib automode_grammar automode_race automode_evostick
                      nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)
target_compile_definitions(automode PRIVATE AUTOMODE_VERSION="${PROJECT_VERSION}"
                           AUTOMODE_SOURCE_DIR="${AUTOMODE_SOURCE_DIR}")
