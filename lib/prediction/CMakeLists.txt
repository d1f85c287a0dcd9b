# Predictors of the target's path (README, "Prediction"): the paper's
# rotation propagated (a template over the scalar, for tsp-tune's Jets),
# constant velocity and constant turn fits, the lap predictor, and the
# forecaster that calibrates them and chooses among them.
add_library(tsp_prediction prediction.cpp local_predictors.cpp lap_predictor.cpp ledger.cpp forecaster.cpp)
target_link_libraries(tsp_prediction PUBLIC tsp::core tsp::models tsp::filter PRIVATE tsp_warnings)
add_library(tsp::prediction ALIAS tsp_prediction)
