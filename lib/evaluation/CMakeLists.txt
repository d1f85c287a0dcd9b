# Evaluation (tsp-report): time association against truth, error statistics,
# prediction errors per horizon and the coverage of their covariances,
# chi-square consistency tests, the interception point; pure functions
# returning result structs, report.json, and the plots drawn by
# scripts/plot-report. Reads tsp-filter's run folders with lib/run.
add_library(tsp_evaluation chi_square.cpp association.cpp metrics.cpp interception.cpp
                           truth_file.cpp report.cpp report_interception.cpp run_input.cpp
                           report_json.cpp plots.cpp)
target_link_libraries(tsp_evaluation PUBLIC tsp::core tsp::run
                                     PRIVATE tsp::io nlohmann_json::nlohmann_json tsp_warnings)
add_library(tsp::evaluation ALIAS tsp_evaluation)
