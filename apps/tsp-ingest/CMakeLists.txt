add_executable(tsp-ingest main.cpp)
target_link_libraries(tsp-ingest PRIVATE tsp::vision tsp::overlay tsp::run tsp::io tsp_cli CLI11::CLI11
                                         nlohmann_json::nlohmann_json tsp_warnings)
