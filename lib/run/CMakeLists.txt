# The run folder of tsp-filter as one module: each file's writer beside its
# reader (track.csv, predictions.csv, summary.json, config.toml), for the
# filter that writes them and the tools downstream that read them.
add_library(tsp_run track_csv.cpp predictions_csv.cpp run_table.cpp config_toml.cpp
                    run_folder.cpp run_writer.cpp smoothed_csv.cpp)
find_package(Threads REQUIRED)
target_link_libraries(tsp_run PUBLIC tsp::core tsp::io tsp::filter tsp::pipeline Threads::Threads
                              PRIVATE nlohmann_json::nlohmann_json tsp_warnings)
add_library(tsp::run ALIAS tsp_run)
