# One folder per tool; each main() parses options, calls the library, writes
# results, and that is all. common/ holds the option table the tools share.
add_subdirectory(common)
add_subdirectory(tsp-filter)
add_subdirectory(tsp-simulate)
add_subdirectory(tsp-tune)
add_subdirectory(tsp-report)
add_subdirectory(tsp-ingest)
