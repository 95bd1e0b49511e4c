add_library(automode_grammar codec.cpp irace_parameters.cpp)
target_link_libraries(automode_grammar PUBLIC automode_fsm PRIVATE automode_base fmt::fmt)
