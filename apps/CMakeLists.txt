# One folder per tool; each main() parses options, calls the library, writes
# results, and that is all.
add_subdirectory(tsp-filter)
add_subdirectory(tsp-simulate)
