# The plot script runs under Debian's Python, where python3-matplotlib is
# installed (a pyenv or venv python3 on PATH may not see it). From the build
# tree the script's source path is compiled in; installed, it is found in
# share/tsp beside the tool.
set(TSP_PLOT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with matplotlib, for tsp-report's plots")
add_executable(tsp-report main.cpp options.cpp)
target_link_libraries(tsp-report PRIVATE tsp_cli tsp::evaluation tsp::run tsp::io
                                         nlohmann_json::nlohmann_json tsp_warnings)

# Chart.js (Debian's libjs-chart.js) for report.html's interactive plots:
# copied next to the tool at build time and inlined into the page by
# scripts/plot-report, so the page is one file that opens offline. Without
# it the page has the PNGs only (and says so).
include(GNUInstallDirs)
# Installed, the tool finds both under PREFIX/share/tsp (main.cpp).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot-report DESTINATION ${CMAKE_INSTALL_DATADIR}/tsp)
find_file(TSP_CHART_JS_SOURCE chart.min.js PATHS /usr/share/javascript/chart.js NO_DEFAULT_PATH
          DOC "Chart.js 3 (UMD build), for tsp-report's interactive page")
set(tsp_chart_js "")
if(TSP_CHART_JS_SOURCE)
  set(tsp_chart_js ${CMAKE_CURRENT_BINARY_DIR}/chart.min.js)
  add_custom_command(OUTPUT ${tsp_chart_js}
                     COMMAND ${CMAKE_COMMAND} -E copy ${TSP_CHART_JS_SOURCE} ${tsp_chart_js}
                     DEPENDS ${TSP_CHART_JS_SOURCE}
                     COMMENT "Chart.js for report.html, from ${TSP_CHART_JS_SOURCE}")
  add_custom_target(tsp_report_chart_js DEPENDS ${tsp_chart_js})
  add_dependencies(tsp-report tsp_report_chart_js)
  install(FILES ${tsp_chart_js} DESTINATION ${CMAKE_INSTALL_DATADIR}/tsp)
else()
  message(STATUS "libjs-chart.js not found: report.html has static plots only "
                 "(scripts/setup installs it)")
endif()
target_compile_definitions(tsp-report PRIVATE
  TSP_PLOT_PYTHON="${TSP_PLOT_PYTHON}"
  TSP_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot-report"
  TSP_CHART_JS="${tsp_chart_js}"
  TSP_INSTALLED_DATA_DIR="${CMAKE_INSTALL_DATADIR}/tsp")
