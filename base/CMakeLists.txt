# Utilities every library may share (docs: base/files.hpp, base/numbers.hpp); depends on nothing of ours.
add_library(automode_base files.cpp numbers.cpp parallel.cpp)
target_link_libraries(automode_base PUBLIC fmt::fmt Threads::Threads)
target_include_directories(automode_base PUBLIC ${AUTOMODE_SOURCE_DIR})
# base::data_dir() falls back to the source tree (docs/mpi.md, "Installing").
target_compile_definitions(automode_base PRIVATE AUTOMODE_SOURCE_DIR="${AUTOMODE_SOURCE_DIR}")
