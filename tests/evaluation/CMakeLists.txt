# The metrics on hand-computed cases, the chi-square quantiles against
# tables, the time association, the interception point against hand-worked
# geometry, evaluate_run on hand-made runs; tsp-report end to end is in
# tests/apps.
tsp_add_test(evaluation_test
  SOURCES chi_square_test.cpp association_test.cpp metrics_test.cpp interception_test.cpp
          report_test.cpp
  LIBS tsp::evaluation GTest::gmock)
