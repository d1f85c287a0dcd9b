# The metrics on hand-computed cases, the chi-square quantiles against
# tables, and tsp-report end to end on simulated runs (its PNGs decoded with
# zlib, which libpng-dev, a dependency of libopencv-dev, brings along).
find_package(ZLIB REQUIRED)
tsp_add_test(evaluation_test
  SOURCES chi_square_test.cpp association_test.cpp metrics_test.cpp report_tool_test.cpp
  LIBS tsp::evaluation GTest::gmock ZLIB::ZLIB)
add_dependencies(evaluation_test tsp-report tsp-filter tsp-simulate)
