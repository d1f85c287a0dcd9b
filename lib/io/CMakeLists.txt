add_library(tsp_io csv_reader.cpp csv_writer.cpp config_reader.cpp atomic_output.cpp
                   position_log_reader.cpp log_formats.cpp read_file.cpp number_list.cpp
                   ulog.cpp geodetic.cpp)
target_link_libraries(tsp_io PUBLIC tsp::core PRIVATE tsp_warnings PkgConfig::GeographicLib)
add_library(tsp::io ALIAS tsp_io)
