# What the tools share on the command line: the filter's settings as flags
# (from the library's settings table), --config read with tsp's config
# grammar, the command line as one line (and number_list.hpp, which
# forwards to lib/io's parser), and a tool's batch over many inputs
# (batch.hpp: folders expanded, -j threads, progress, the summary table).
add_library(tsp_cli filter_options.cpp config_format.cpp command_line.cpp batch.cpp)
find_package(Threads REQUIRED)
target_include_directories(tsp_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tsp_cli PUBLIC tsp::filter tsp::io tsp::run CLI11::CLI11 Threads::Threads
                               PRIVATE tsp_warnings)
