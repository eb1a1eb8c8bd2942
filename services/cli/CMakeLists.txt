# The command line: main.cpp over ragmop_cli_lib, the commands themselves (also linked by
# the Python module, whose Client fetches a case's files as `ragmop fetch` does).
file(GLOB RAGMOP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM RAGMOP_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(ragmop_cli_lib STATIC ${RAGMOP_CLI_SOURCES})
target_include_directories(ragmop_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ragmop_cli_lib PUBLIC ragmop_core ragmop_version CLI11::CLI11 ragmop_transport)
add_executable(ragmop main.cpp)
target_link_libraries(ragmop PRIVATE ragmop_cli_lib)
