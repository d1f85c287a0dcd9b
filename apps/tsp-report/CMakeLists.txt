# The plot script runs under Debian's Python, where python3-matplotlib is
# installed (a pyenv or venv python3 on PATH may not see it); the build tree
# is the installed tree, so the script's source path is compiled in.
set(TSP_PLOT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with matplotlib, for tsp-report's plots")
add_executable(tsp-report main.cpp options.cpp)
target_link_libraries(tsp-report PRIVATE tsp_cli tsp::evaluation tsp::run tsp::io
                                         nlohmann_json::nlohmann_json tsp_warnings)
target_compile_definitions(tsp-report PRIVATE
  TSP_PLOT_PYTHON="${TSP_PLOT_PYTHON}"
  TSP_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot-report")
