add_subdirectory(version)
add_subdirectory(transport)
add_subdirectory(dispersion_wire)
add_subdirectory(worker)
add_subdirectory(coordinator)
add_subdirectory(cli)
# `ragmop submit/watch/workers/cases` (services/cli/cmd_service.cpp) talk DDS.
target_link_libraries(ragmop PRIVATE ragmop_transport)
