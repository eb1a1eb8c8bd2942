file(GLOB RAGMOP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ragmop ${RAGMOP_CLI_SOURCES})
target_link_libraries(ragmop PRIVATE ragmop_core ragmop_version CLI11::CLI11)
