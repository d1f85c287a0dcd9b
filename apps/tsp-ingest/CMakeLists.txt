add_executable(tsp-ingest main.cpp options.cpp)
target_link_libraries(tsp-ingest PRIVATE tsp_cli tsp::vision tsp::overlay tsp::run tsp::io CLI11::CLI11
                                         tsp_warnings)
