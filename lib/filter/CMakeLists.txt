add_library(tsp_filter settings.cpp track_status.cpp tracker.cpp model_bank.cpp
            measurement_noise.cpp process_noise.cpp gate.cpp)
target_link_libraries(tsp_filter PUBLIC tsp::core tsp::models PRIVATE tsp_warnings)
add_library(tsp::filter ALIAS tsp_filter)
# The RTS smoother's backward pass (smoother.hpp).
target_sources(tsp_filter PRIVATE smoother.cpp)
