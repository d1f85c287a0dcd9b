include(GoogleTest)

# Real flight data recorded by others lives beside the checkout, not in it;
# tests that need it skip when the folder is absent.
set(TSP_REAL_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/real")

# tsp_add_test(NAME SOURCES ... LIBS ...): one GoogleTest program per module.
function(tsp_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main tsp_warnings)
  target_compile_definitions(${name} PRIVATE
    TSP_REAL_DATA_DIR="${TSP_REAL_DATA_DIR}"
    TSP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TSP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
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
