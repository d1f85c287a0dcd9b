# Q, R and the fit's spans from the logs (tsp-tune): the only target with Ceres.
find_package(Threads REQUIRED)
add_library(tsp_tuning replay.cpp tuner.cpp tune_report.cpp)
target_link_libraries(tsp_tuning PUBLIC tsp::filter tsp::prediction
                           PRIVATE tsp::pipeline Ceres::ceres Threads::Threads tsp_warnings)
add_library(tsp::tuning ALIAS tsp_tuning)
