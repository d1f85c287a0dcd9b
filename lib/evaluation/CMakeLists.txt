# Evaluation (tsp-report): time association against truth, error statistics,
# prediction errors per horizon, chi-square consistency tests; pure functions
# returning result structs, plus the reading of tsp-filter's output folders.
add_library(tsp_evaluation chi_square.cpp association.cpp metrics.cpp run_files.cpp report.cpp)
target_link_libraries(tsp_evaluation PUBLIC tsp::core PRIVATE tsp::io tsp_warnings)
add_library(tsp::evaluation ALIAS tsp_evaluation)
