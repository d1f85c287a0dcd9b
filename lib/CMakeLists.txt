# One target per concern, each linked only to what it uses. The data flow
# reads one way: io -> filter (models) -> prediction -> files; the overlay
# (vision and a run folder) is downstream of both.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(models)
add_subdirectory(filter)
add_subdirectory(prediction)
add_subdirectory(simulate)
add_subdirectory(pipeline)
add_subdirectory(run)
add_subdirectory(tuning)
add_subdirectory(evaluation)
add_subdirectory(vision)
add_subdirectory(overlay)
