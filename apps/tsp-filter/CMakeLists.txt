add_executable(tsp-filter main.cpp filter_batch.cpp)
target_link_libraries(tsp-filter PRIVATE tsp_cli tsp::run tsp::io nlohmann_json::nlohmann_json
                                         tsp_warnings)
