add_library(automode_evostick
  evolution.cpp
  genome.cpp
  irace_parameters.cpp
  perceptron.cpp
)
target_link_libraries(automode_evostick PUBLIC automode_sim Threads::Threads PRIVATE automode_base fmt::fmt)
