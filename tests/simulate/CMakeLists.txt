tsp_add_test(simulate_test
  SOURCES simulate_test.cpp
  LIBS tsp::simulate tsp::io)
# The end-to-end tests run the tool.
add_dependencies(simulate_test tsp-simulate)
