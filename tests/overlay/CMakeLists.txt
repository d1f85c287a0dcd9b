tsp_add_test(overlay_test
  SOURCES overlay_test.cpp
  LIBS tsp::overlay)
