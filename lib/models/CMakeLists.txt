# Motion models and the rotation fit: header templates over the scalar
# (double and ceres::Jet), with the double instantiation compiled once here.
add_library(tsp_models circle_fit.cpp)
target_link_libraries(tsp_models PUBLIC tsp::core PRIVATE tsp_warnings)
add_library(tsp::models ALIAS tsp_models)
