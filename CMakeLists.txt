cmake_minimum_required(VERSION 3.25)
project(automode VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AUTOMODE_WERROR "Treat warnings as errors" ON)
option(AUTOMODE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(AUTOMODE_TSAN "Build with -fsanitize=thread (the tests that use threads)" OFF)
option(AUTOMODE_BENCH "Build the benchmarks in bench/" ON)
option(AUTOMODE_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
option(AUTOMODE_MPI "Build the MPI evaluator (race/mpi_evaluator.hpp; needs MPI)" ON)

# Determinism (docs/determinism.md): no fused multiply-add contraction, no -march=native,
# no fast-math.
add_compile_options(-ffp-contract=off -Wall -Wextra -Wpedantic)
if(AUTOMODE_WERROR)
  add_compile_options(-Werror)
endif()
if(AUTOMODE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AUTOMODE_TSAN)
  if(AUTOMODE_SANITIZE)
    message(FATAL_ERROR "AUTOMODE_TSAN and AUTOMODE_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(AUTOMODE_FUZZ)
  # Every library gets libFuzzer's coverage instrumentation; tests/fuzz links the fuzzer's main.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AUTOMODE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Boost REQUIRED)
find_package(Threads REQUIRED)
# MPI (docs/mpi.md): optional; without it `--evaluator mpi` says this build has none. Under CI a
# missing MPI is an error unless the build switches it off, so no MPI test is skipped silently.
set(AUTOMODE_HAVE_MPI OFF)
if(AUTOMODE_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(AUTOMODE_HAVE_MPI ON)
  elseif("$ENV{CI}" STREQUAL "true")
    message(FATAL_ERROR "MPI not found (scripts/setup installs openmpi-bin libopenmpi-dev); "
                        "configure with -DAUTOMODE_MPI=OFF for a build without it")
  else()
    message(STATUS "MPI not found: building without the MPI evaluator")
  endif()
endif()

# Bullet's headers warn under -Wpedantic: include them as system headers.
get_target_property(_bullet_inc PkgConfig::BULLET INTERFACE_INCLUDE_DIRECTORIES)
set_target_properties(PkgConfig::BULLET PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "")
target_include_directories(PkgConfig::BULLET SYSTEM INTERFACE ${_bullet_inc})

set(AUTOMODE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# race/ and evostick/ join when their issues land.
foreach(dir base sim fsm grammar race evostick runner)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(AUTOMODE_TSAN)
  # ThreadSanitizer watches the code that shares memory between threads (base's parallel_for,
  # race's evaluators, EvoStick's generations, the runner). A simulation runs on one thread with
  # its own state, so sim/ is compiled without it: its accesses are invisible to
  # TSan (it cannot report a race in them) and runs are ~30x faster (docs/testing.md).
  foreach(lib automode_sim)
    if(TARGET ${lib})
      target_compile_options(${lib} PRIVATE -fno-sanitize=thread)
    endif()
  endforeach()
endif()

enable_testing()
add_subdirectory(tests)
if(AUTOMODE_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  add_subdirectory(tests/fuzz)
endif()
if(AUTOMODE_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# `cmake --install build --prefix PREFIX` (docs/mpi.md, "Installing"): the binary in PREFIX/bin
# and its data in PREFIX/share/automode, in the source tree's layout (the scenarios' relative
# paths hold), where base::data_dir() finds it: cluster nodes need no source tree.
include(GNUInstallDirs)
set(AUTOMODE_INSTALL_DATA ${CMAKE_INSTALL_DATADIR}/automode)
install(TARGETS automode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY sim/models DESTINATION ${AUTOMODE_INSTALL_DATA}/sim)
install(DIRECTORY irace_scenarios DESTINATION ${AUTOMODE_INSTALL_DATA} USE_SOURCE_PERMISSIONS)
install(FILES grammar/vanilla.txt DESTINATION ${AUTOMODE_INSTALL_DATA}/grammar)
install(FILES evostick/evostick.txt DESTINATION ${AUTOMODE_INSTALL_DATA}/evostick)
install(PROGRAMS scripts/reproduce-paper scripts/analyze-paper
        DESTINATION ${AUTOMODE_INSTALL_DATA}/scripts)
install(DIRECTORY scripts/slurm DESTINATION ${AUTOMODE_INSTALL_DATA}/scripts USE_SOURCE_PERMISSIONS)
