add_library(automode_fsm
  conditions.cpp
  dot.cpp
  exploration.cpp
  machine.cpp
  registry.cpp
  stop.cpp
  vector_behaviours.cpp
)
target_link_libraries(automode_fsm PUBLIC automode_sim PRIVATE fmt::fmt)
