add_executable(tsp-tune main.cpp options.cpp)
target_link_libraries(tsp-tune PRIVATE tsp_cli tsp::tuning tsp::io nlohmann_json::nlohmann_json
                                       tsp_warnings)
