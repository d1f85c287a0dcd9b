add_library(tsp_simulate scenario.cpp)
target_link_libraries(tsp_simulate PUBLIC tsp::core PRIVATE tsp::io tsp_warnings)
add_library(tsp::simulate ALIAS tsp_simulate)
