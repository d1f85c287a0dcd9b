add_executable(tsp-filter main.cpp)
target_link_libraries(tsp-filter PRIVATE tsp_cli tsp::pipeline tsp::io nlohmann_json::nlohmann_json
                                         tsp_warnings)
