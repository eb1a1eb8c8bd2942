find_package(SQLite3 REQUIRED)
file(GLOB RAGMOP_COORDINATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ragmop_coordinator_lib STATIC ${RAGMOP_COORDINATOR_SOURCES})
target_include_directories(ragmop_coordinator_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ragmop_coordinator_lib PUBLIC ragmop_core ragmop_transport PRIVATE SQLite::SQLite3 PkgConfig::CPPHTTPLIB)  # live_view.cpp

add_executable(ragmop-coordinator main.cpp)
target_link_libraries(ragmop-coordinator PRIVATE ragmop_coordinator_lib CLI11::CLI11)
