# libFuzzer targets, one per parser (docs/fuzzing.md). Configured only with AUTOMODE_FUZZ=ON
# (clang), where every library already carries -fsanitize=fuzzer-no-link,address,undefined;
# these link libFuzzer's main. scripts/fuzz builds and runs them.
set(AUTOMODE_FUZZ_TARGETS)

function(automode_fuzz name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS})
  target_include_directories(${name}_fuzz PRIVATE ${AUTOMODE_SOURCE_DIR})
  target_compile_definitions(${name}_fuzz PRIVATE AUTOMODE_SOURCE_DIR="${AUTOMODE_SOURCE_DIR}")
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  set(AUTOMODE_FUZZ_TARGETS ${AUTOMODE_FUZZ_TARGETS} ${name}_fuzz PARENT_SCOPE)
endfunction()

automode_fuzz(pfsm LIBS automode_grammar)
automode_fuzz(mission LIBS automode_sim)
automode_fuzz(model LIBS automode_sim)
automode_fuzz(genome LIBS automode_evostick)
automode_fuzz(parameters LIBS automode_race)
automode_fuzz(scenario LIBS automode_race)
automode_fuzz(forbidden LIBS automode_race)
automode_fuzz(configurations LIBS automode_race)
automode_fuzz(expression LIBS automode_race)
automode_fuzz(journal LIBS automode_race)
automode_fuzz(runner_output LIBS automode_race)
automode_fuzz(rdata LIBS automode_race)

# `cmake --build <dir> --target fuzz` builds every target and nothing else.
add_custom_target(fuzz DEPENDS ${AUTOMODE_FUZZ_TARGETS})
