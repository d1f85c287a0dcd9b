# One folder per tool; each main() parses options, calls the library, writes
# results, and that is all. common/ holds the option table the tools share.
add_subdirectory(common)
add_subdirectory(tsp-filter)
add_subdirectory(tsp-simulate)
add_subdirectory(tsp-tune)
add_subdirectory(tsp-report)
add_subdirectory(tsp-ingest)

# `cmake --install`: the tools, a manual page each made from its --help by
# help2man (Debian's help2man; the pages are skipped, with a message, where
# it is missing), and bash completion under each tool's name, where
# bash-completion looks for it on demand.
include(GNUInstallDirs)
set(TSP_TOOLS tsp-filter tsp-tune tsp-report tsp-ingest tsp-simulate)
set(TSP_TOOL_NAMES
    "the filtered track and predicted path from position logs"
    "the filter's noise and fit spans tuned from position logs"
    "tables, plots and a page evaluating tsp-filter runs"
    "detections, a position log and an overlay from a flight video"
    "synthetic position logs and videos of a target's flight")
install(TARGETS ${TSP_TOOLS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(tool IN LISTS TSP_TOOLS)
  install(FILES ${PROJECT_SOURCE_DIR}/scripts/completion/tsp
          DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME ${tool})
endforeach()
find_program(HELP2MAN help2man)
if(HELP2MAN)
  set(pages)
  foreach(tool name IN ZIP_LISTS TSP_TOOLS TSP_TOOL_NAMES)
    set(page ${PROJECT_BINARY_DIR}/man/${tool}.1)
    add_custom_command(
      OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
      COMMAND ${HELP2MAN} --no-info --no-discard-stderr --version-string=${PROJECT_VERSION}
              "--name=${name}" --output=${page} $<TARGET_FILE:${tool}>
      DEPENDS ${tool}
      COMMENT "Manual page ${tool}.1 from ${tool} --help"
      VERBATIM)
    list(APPEND pages ${page})
  endforeach()
  add_custom_target(man ALL DEPENDS ${pages})
  install(FILES ${pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no manual pages (scripts/setup installs it)")
endif()
