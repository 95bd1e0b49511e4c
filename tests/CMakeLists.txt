find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per library; test files mirror the sources (sim/x.cpp <-> tests/sim/x_test.cpp).
function(automode_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock Threads::Threads)
  target_include_directories(${name} PRIVATE ${AUTOMODE_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE AUTOMODE_SOURCE_DIR="${AUTOMODE_SOURCE_DIR}")
  if(TARGET automode)
    target_compile_definitions(${name} PRIVATE AUTOMODE_BINARY="$<TARGET_FILE:automode>")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

file(GLOB SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*_test.cpp)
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
if(RUNNER_TESTS AND TARGET automode)
  automode_test(runner_tests SOURCES ${RUNNER_TESTS} LIBS automode_runner_lib)
  add_dependencies(runner_tests automode)
endif()

file(GLOB RACE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/race/*_test.cpp)
if(RACE_TESTS AND TARGET automode_race)
  automode_test(race_tests SOURCES ${RACE_TESTS} LIBS automode_race)
endif()

file(GLOB EVOSTICK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/evostick/*_test.cpp)
if(EVOSTICK_TESTS AND TARGET automode_evostick)
  automode_test(evostick_tests SOURCES ${EVOSTICK_TESTS} LIBS automode_evostick automode_race)
endif()
