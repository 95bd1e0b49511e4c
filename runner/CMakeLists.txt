add_library(automode_runner_lib evaluate.cpp numbers.cpp)
target_link_libraries(automode_runner_lib PUBLIC automode_grammar PRIVATE fmt::fmt)

add_executable(automode main.cpp race_command.cpp builtin_evaluator.cpp)
target_link_libraries(automode PRIVATE automode_runner_lib automode_grammar automode_race
                      nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)
target_compile_definitions(automode PRIVATE AUTOMODE_VERSION="${PROJECT_VERSION}"
                           AUTOMODE_SOURCE_DIR="${AUTOMODE_SOURCE_DIR}")
