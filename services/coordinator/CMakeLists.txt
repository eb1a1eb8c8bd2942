find_package(SQLite3 REQUIRED)

# The live view's style and script (assets/), embedded byte for byte.
set(RAGMOP_LIVE_VIEW_ASSETS_CPP "")
foreach(asset live_view.css live_view.js)
  string(REPLACE "." "_" symbol ${asset})
  set(input ${CMAKE_CURRENT_SOURCE_DIR}/assets/${asset})
  set(output ${CMAKE_CURRENT_BINARY_DIR}/generated/${symbol}.cpp)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DSYMBOL=${symbol}
            -P ${PROJECT_SOURCE_DIR}/common/embed_text.cmake
    DEPENDS ${input} ${PROJECT_SOURCE_DIR}/common/embed_text.cmake
    COMMENT "Embedding ${asset}")
  list(APPEND RAGMOP_LIVE_VIEW_ASSETS_CPP ${output})
endforeach()

add_library(ragmop_coordinator_lib STATIC
  src/broker.cpp
  src/coordinator.cpp
  src/dds_evaluator.cpp
  src/live_view.cpp
  src/referee.cpp
  src/store.cpp
  src/store_check.cpp
  src/task_runner.cpp
  ${RAGMOP_LIVE_VIEW_ASSETS_CPP})
target_include_directories(ragmop_coordinator_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ragmop_coordinator_lib PUBLIC ragmop_core ragmop_transport PRIVATE SQLite::SQLite3 PkgConfig::CPPHTTPLIB)  # live_view.cpp

add_executable(ragmop-coordinator main.cpp)
target_link_libraries(ragmop-coordinator PRIVATE ragmop_coordinator_lib CLI11::CLI11)
