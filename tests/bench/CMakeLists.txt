# Google Benchmark programs: throughput figures, not tests (not in ctest).
# Run them with scripts/bench, which also times tsp-filter end to end.

# The real trajectory BM_TrackerCore_UzhFpv tiles; it lives beside the
# checkout, and the benchmark is left out when the file is absent.
set(TSP_BENCH_UZH_FPV_CSV "${TSP_REAL_DATA_DIR}/uzh-fpv/indoor_forward_3.csv"
    CACHE FILEPATH "Real UZH-FPV trajectory (timestamp,tx,ty,tz,qx,qy,qz,qw) for bench_filter")

add_executable(bench_filter bench_filter.cpp)
target_link_libraries(bench_filter PRIVATE tsp::filter tsp::prediction tsp::pipeline tsp::run tsp::io
                                           tsp::simulate tsp::tuning benchmark::benchmark tsp_warnings)
target_compile_definitions(bench_filter PRIVATE TSP_BENCH_UZH_FPV_CSV="${TSP_BENCH_UZH_FPV_CSV}")

# The floors beside the tools' throughput in scripts/bench: a plain
# from_chars loop over a file and a write loop of its bytes.
add_executable(bench_floors bench_floors.cpp)
target_link_libraries(bench_floors PRIVATE tsp_warnings)
