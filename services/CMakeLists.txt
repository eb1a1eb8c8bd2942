add_subdirectory(version)
add_subdirectory(transport)
add_subdirectory(dispersion_wire)
add_subdirectory(worker)
add_subdirectory(coordinator)
add_subdirectory(cli)
# `ragmop submit/watch/workers/cases` (services/cli/cmd_service.cpp) talk DDS: ragmop_cli_lib
# links ragmop_transport (services/cli/CMakeLists.txt).
