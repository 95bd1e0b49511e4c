add_library(automode_race
  budget.cpp
  statistics.cpp
  expression.cpp
  parameters.cpp
  scenario.cpp
)
target_include_directories(automode_race PUBLIC ${AUTOMODE_SOURCE_DIR})
target_link_libraries(automode_race PUBLIC fmt::fmt Boost::boost)
