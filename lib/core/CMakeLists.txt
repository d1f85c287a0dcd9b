add_library(tsp_core INTERFACE)
target_include_directories(tsp_core INTERFACE ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(tsp_core INTERFACE Eigen3::Eigen)
add_library(tsp::core ALIAS tsp_core)
