include(GoogleTest)

# Real flight data recorded by others lives beside the checkout, not in it;
# tests that need it skip when the folder is absent.
set(TSP_REAL_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/real")

# tsp_add_test(NAME SOURCES ... LIBS ... [LABELS ...]): one GoogleTest program
# per module; LABELS let a run leave some out (scripts/sanitize: ctest -LE).
function(tsp_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main tsp_warnings)
  # No paths compiled in: tests/support/test_paths.hpp finds them at run time.
  if(ARG_LABELS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(models)
add_subdirectory(filter)
add_subdirectory(prediction)
add_subdirectory(pipeline)
add_subdirectory(run)
add_subdirectory(tuning)
add_subdirectory(evaluation)
add_subdirectory(vision)
add_subdirectory(overlay)
add_subdirectory(simulate)
add_subdirectory(apps)
if(TSP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
