# End-to-end tests of the tools: each runs the built binary and checks its
# files and messages with code of its own (CSV split, RMSE, JSON).

# tsp-report's PNGs are decoded with zlib (libpng-dev, a dependency of
# libopencv-dev, brings it along).
find_package(ZLIB REQUIRED)
tsp_add_test(report_tool_test
  SOURCES tsp_report_test.cpp tsp_textfmt_test.cpp
  LIBS ZLIB::ZLIB)
add_dependencies(report_tool_test tsp-report tsp-filter tsp-simulate)

# The ROS 2 bag run writes its .db3 through sqlite3.
find_package(SQLite3 REQUIRED)
tsp_add_test(apps_test
  SOURCES tsp_filter_test.cpp tsp_simulate_test.cpp tsp_tune_test.cpp
          tsp_filter_rosbag2_test.cpp
  LIBS tsp::io nlohmann_json::nlohmann_json SQLite::SQLite3)
add_dependencies(apps_test tsp-filter tsp-simulate tsp-tune)

# tsp-filter on a ROS 1 bag written with rosbag::Bag: C++17 (ROS 1's headers).
tsp_add_test(rosbag1_tool_test
  SOURCES tsp_filter_rosbag1_test.cpp
  LIBS tsp::ros1)
set_target_properties(rosbag1_tool_test PROPERTIES CXX_STANDARD 17)
add_dependencies(rosbag1_tool_test tsp-filter)

# tsp-ingest end to end: videos rendered by tsp-simulate through the tool,
# the measurements through tsp-filter and tsp-report, the overlay of a run.
tsp_add_test(ingest_tool_test
  SOURCES tsp_ingest_test.cpp
  LIBS tsp::vision nlohmann_json::nlohmann_json)
add_dependencies(ingest_tool_test tsp-ingest tsp-simulate tsp-filter tsp-report)

# tsp-filter and tsp-report over many inputs: folders, -j, batch.csv, --json.
tsp_add_test(batch_tool_test
  SOURCES batch_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(batch_tool_test tsp-filter tsp-report)

# cmake --install: the tools, their manual pages and bash completion.
add_test(NAME InstallPutsToolsPagesAndCompletion
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})

# The hostile-input corpus (tests/hostile/*/cases.tsv): every tool on every
# case, its exit code, its one error line or its accepted result.
tsp_add_test(hostile_test
  SOURCES hostile_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(hostile_test tsp-filter tsp-tune tsp-report tsp-ingest tsp-simulate)

# Outputs that survive a kill: every tool SIGKILLed part way, its folder
# checked for the previous or the next output, never a mix.
tsp_add_test(kill_tool_test SOURCES kill_test.cpp LABELS kill)
add_dependencies(kill_tool_test tsp-filter tsp-tune tsp-report tsp-ingest tsp-simulate)

# Bounded memory: tsp-filter's peak resident memory on a million rows and
# with settings that resolve to huge counts, against the README's figure.
# Labelled rss: a sanitizer's shadow memory makes its figures meaningless.
tsp_add_test(memory_tool_test SOURCES memory_test.cpp LABELS rss)
add_dependencies(memory_tool_test tsp-filter tsp-simulate)

# report.html in headless Chromium (Debian's chromium; skipped without it):
# no script errors, every chart drawn, nothing past 1280 px, the verdict
# cards' numbers as summary.csv's; the page's offline and --no-js forms.
tsp_add_test(report_page_test
  SOURCES tsp_report_page_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(report_page_test tsp-report tsp-filter tsp-simulate)
