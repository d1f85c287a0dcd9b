add_executable(tsp-simulate main.cpp options.cpp)
target_link_libraries(tsp-simulate PRIVATE tsp::simulate tsp::simulate_video tsp::io tsp_cli
                                           CLI11::CLI11 tsp_warnings)
