file(GLOB RAGMOP_WORKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ragmop_worker_lib STATIC ${RAGMOP_WORKER_SOURCES})
target_include_directories(ragmop_worker_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ragmop_worker_lib PUBLIC ragmop_core ragmop_transport ragmop_dispersion_wire)

add_executable(ragmop-worker main.cpp)
target_link_libraries(ragmop-worker PRIVATE ragmop_worker_lib ragmop_version CLI11::CLI11)
