add_executable(tsp-simulate main.cpp)
target_link_libraries(tsp-simulate PRIVATE tsp::simulate tsp::io tsp::vision tsp_cli CLI11::CLI11
                                           tsp_warnings)
