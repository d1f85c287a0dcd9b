# libFuzzer targets (README, "Fuzzing"; run them with scripts/fuzz): one per
# reader of untrusted text, over the libraries they need, everything built
# with clang under AddressSanitizer and UndefinedBehaviorSanitizer. Only
# with -DTSP_FUZZ=ON, which builds nothing else.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TSP_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

# Every object file instrumented for coverage and the sanitizers; undefined
# behaviour aborts, so libFuzzer counts it as a crash instead of a warning.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)

# The libraries, built only as far as a target links them.
add_subdirectory(${PROJECT_SOURCE_DIR}/lib ${PROJECT_BINARY_DIR}/lib EXCLUDE_FROM_ALL)

# tsp_add_fuzzer(NAME [LIBS ...] [SOURCES ...]): NAME.cpp, linked with
# libFuzzer's main. SOURCES: a library's readers compiled in alone, where
# the rest of the library (lib/vision's video stages, lib/run's writers and
# the filter under them) is not read by the target: a fuzz build in minutes
# rather than an hour on two shared cores.
function(tsp_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS;SOURCES" ${ARGN})
  list(TRANSFORM ARG_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/lib/)
  add_executable(${name} ${name}.cpp ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} tsp_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

tsp_add_fuzzer(fuzz_position_log LIBS tsp::io)
tsp_add_fuzzer(fuzz_ulog LIBS tsp::io)
tsp_add_fuzzer(fuzz_config LIBS tsp::io SOURCES run/config_toml.cpp filter/settings.cpp
                                                filter/gate.cpp)
set(tsp_fuzz_opencv opencv_core opencv_imgproc opencv_calib3d yaml-cpp tinyxml2::tinyxml2)
tsp_add_fuzzer(fuzz_calibration LIBS tsp::io ${tsp_fuzz_opencv} SOURCES vision/camera.cpp)
tsp_add_fuzzer(fuzz_pose_log LIBS tsp::io ${tsp_fuzz_opencv} SOURCES vision/pose_log.cpp
                                                                   vision/camera.cpp)
foreach(t fuzz_calibration fuzz_pose_log)
  target_include_directories(${t} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endforeach()
tsp_add_fuzzer(fuzz_run_folder LIBS tsp::evaluation tsp::run tsp::io)
