add_executable(tsp-filter main.cpp)
target_link_libraries(tsp-filter PRIVATE tsp_cli tsp::run tsp::io tsp_warnings)
