find_package(GTest REQUIRED)
find_package(PNG REQUIRED)
include(GoogleTest)

# ctest labels and timeouts. Every test is labelled with its executable and with exactly one of
#   fast  (TIMEOUT AUTOMODE_FAST_TIMEOUT s): everything else;
#   slow  (TIMEOUT AUTOMODE_SLOW_TIMEOUT s): the tests that take more than about 20 s here;
# and also `r` when it needs R (Rscript, R irace), `script` when it tests a script alone (below).
# ctest -L takes a regular expression, so: `ctest -L fast`, `ctest -L slow`, `ctest -L '^r$'`,
# `ctest -LE '^r$'` (not `-L r`: that also matches runner_tests, race_tests, ...). The patterns
# below are regular expressions on the ctest names: gtest's Suite.Test, value-parameterized
# tests as Prefix/Suite.Test/Value.
set(AUTOMODE_SLOW_TESTS
    "^(EvostickCliSlow|ReproducePaperSlow|Regression|RIrace|Browser|ViewerBrowser|DesignScript)\\.|Fidelity|^RaceCli\\.SlowBash")
set(AUTOMODE_R_TESTS "^(RIrace|PaperAnalysis|ReproducePaperSlow|PlotRace)\\.")
# `script`: tests of the scripts alone (reproduce-paper with the fake automode of
# tests/support/fake_automode.hpp, analyze-paper, plot-race, the Slurm array, the version stamp)
# that run no code of this build. The sanitizer builds leave them out (scripts/test): their
# instrumented copy would run the same bash and R.
set(AUTOMODE_SCRIPT_TESTS
    "^(ReproducePaperAssess|PaperAnalysisAssess|PaperAnalysis|PlotRace|SlurmPaperArray)\\.|^ReproducePaper\\.(ListAndShardsPartitionThePlan|ShardRunsOnlyItsDesigns|FailedAssessmentFailsTheDesign)$|^AutomodeVersion\\.StampFollowsTheCommitAndTheDirtyState$")
# The sanitizer builds raise the fast timeout (scripts/test: a run is 3-10 times slower there).
set(AUTOMODE_FAST_TIMEOUT 120 CACHE STRING "Timeout in seconds of each test labelled fast")
set(AUTOMODE_SLOW_TIMEOUT 1800 CACHE STRING "Timeout in seconds of each test labelled slow")
option(AUTOMODE_TESTS_O1 "Compile the test files at -O1 in optimised builds" ON)

# One test executable per library; test files mirror the sources (sim/x.cpp <-> tests/sim/x_test.cpp).
function(automode_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock Threads::Threads)
  target_include_directories(${name} PRIVATE ${AUTOMODE_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE AUTOMODE_SOURCE_DIR="${AUTOMODE_SOURCE_DIR}")
  # The test files themselves at -O1 (the libraries they test keep the build type's level): what
  # runs long in a test runs in the libraries, and -O3 spent 40 % more time compiling the
  # tests' gtest-heavy code, most of every build (docs/testing.md, "Build time").
  if(AUTOMODE_TESTS_O1)
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O1>)
    # GCC 12 at -O1 finds std::string's inlined copies out of bounds (false positives, GCC bugs
    # 105651 and 105329, that -O3 does not reach): these two warnings are off for the tests only.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${name} PRIVATE
                             $<$<CONFIG:Release,RelWithDebInfo>:-Wno-array-bounds -Wno-stringop-overflow>)
    endif()
  endif()
  # Every test file includes gtest and the standard headers below: parsed once per executable.
  target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <string> <vector> <map> <filesystem>
                            <functional>)
  if(TARGET automode)
    target_compile_definitions(${name} PRIVATE AUTOMODE_BINARY="$<TARGET_FILE:automode>")
  endif()
  # A short timeout by default; tests/labels.cmake then sets every test's labels and timeout.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${name} TIMEOUT ${AUTOMODE_FAST_TIMEOUT})
  set_property(GLOBAL APPEND PROPERTY AUTOMODE_TEST_EXECUTABLES ${name})
endfunction()

file(GLOB BASE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/base/*_test.cpp)
automode_test(base_tests SOURCES ${BASE_TESTS} LIBS automode_base)

file(GLOB SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*_test.cpp)
if(AUTOMODE_TSAN)
  # The TSan build runs only the tests that use threads (scripts/test, docs/testing.md), so it
  # compiles only the files that hold them: sim/'s determinism tests and the runner's races and
  # evolutions. base/, race/ and evostick/ keep every file.
  list(FILTER SIM_TESTS INCLUDE REGEX "/determinism_test\\.cpp$")
endif()
automode_test(sim_tests SOURCES ${SIM_TESTS} LIBS automode_sim)

file(GLOB FSM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fsm/*_test.cpp)
if(FSM_TESTS AND TARGET automode_fsm)
  automode_test(fsm_tests SOURCES ${FSM_TESTS} LIBS automode_fsm)
endif()

file(GLOB GRAMMAR_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/grammar/*_test.cpp)
if(GRAMMAR_TESTS AND TARGET automode_grammar)
  automode_test(grammar_tests SOURCES ${GRAMMAR_TESTS} LIBS automode_grammar)
endif()

file(GLOB RUNNER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runner/*_test.cpp)
if(AUTOMODE_TSAN)
  list(FILTER RUNNER_TESTS INCLUDE REGEX
       "/(race_cli|race_command|race_mpi|evostick_cli|irace_scenarios)_test\\.cpp$")
elseif(AUTOMODE_SANITIZE OR AUTOMODE_FUZZ)
  # The sanitizer build runs the `fast` tests except the `script` ones (scripts/test): these
  # files hold none (headless Chromium, R irace, regression and fidelity scores, the design
  # script, plot-race), so it does not compile them.
  list(FILTER RUNNER_TESTS EXCLUDE REGEX
       "/(browser|viewer_browser|design_script|fidelity|plot_race|r_irace|regression)_test\\.cpp$")
endif()
set(RUNNER_SUPPORT)
if(RUNNER_TESTS MATCHES "browser_test\\.cpp")  # browser_test.cpp, viewer_browser_test.cpp
  set(RUNNER_SUPPORT ${AUTOMODE_SOURCE_DIR}/tests/support/browser.cpp)
endif()
if(RUNNER_TESTS AND TARGET automode)
  automode_test(runner_tests
                SOURCES ${RUNNER_TESTS} ${RUNNER_SUPPORT}
                LIBS automode_runner_lib nlohmann_json::nlohmann_json PNG::PNG)
  add_dependencies(runner_tests automode)
  # tests/runner/install_test.cpp installs this build into a temporary prefix.
  target_compile_definitions(runner_tests PRIVATE AUTOMODE_CMAKE="${CMAKE_COMMAND}"
                             AUTOMODE_BUILD_DIR="${CMAKE_BINARY_DIR}")
  if(AUTOMODE_HAVE_MPI)
    # tests/runner/race_mpi_test.cpp runs `automode race` under this mpirun.
    target_compile_definitions(runner_tests PRIVATE AUTOMODE_TEST_HAVE_MPI=1
                               AUTOMODE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()

# tests/runner/svg_test.cpp reads the SVG drawings with libxml2 (Debian libxml2-dev).
find_package(LibXml2 REQUIRED)
if(TARGET runner_tests)
  target_link_libraries(runner_tests PRIVATE LibXml2::LibXml2)
endif()

file(GLOB RACE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/race/*_test.cpp)
if(RACE_TESTS AND TARGET automode_race)
  automode_test(race_tests SOURCES ${RACE_TESTS} LIBS automode_race)
endif()

file(GLOB EVOSTICK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/evostick/*_test.cpp)
if(EVOSTICK_TESTS AND TARGET automode_evostick)
  automode_test(evostick_tests SOURCES ${EVOSTICK_TESTS} LIBS automode_evostick automode_race)
endif()

# After the discovered tests (TEST_INCLUDE_FILES run in order): their labels and timeouts.
get_property(AUTOMODE_TEST_EXECUTABLES GLOBAL PROPERTY AUTOMODE_TEST_EXECUTABLES)
configure_file(labels.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/labels.cmake @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/labels.cmake)
