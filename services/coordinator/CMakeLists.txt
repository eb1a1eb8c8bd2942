find_package(SQLite3 REQUIRED)

# The live view's style and script (assets/), embedded byte for byte (ragmop_embed:
# common/CMakeLists.txt).
ragmop_embed(${CMAKE_CURRENT_SOURCE_DIR}/assets/live_view.css live_view_css RAGMOP_LIVE_VIEW_CSS_CPP)
ragmop_embed(${CMAKE_CURRENT_SOURCE_DIR}/assets/live_view.js live_view_js RAGMOP_LIVE_VIEW_JS_CPP)

add_library(ragmop_coordinator_lib STATIC
  src/broker.cpp
  src/broker_dispatch.cpp
  src/broker_results.cpp
  src/broker_timeouts.cpp
  src/broker_workers.cpp
  src/case_job.cpp
  src/control.cpp
  src/coordinator.cpp
  src/dds_evaluator.cpp
  src/dispersion_job.cpp
  src/dispersion_view.cpp
  src/intake.cpp
  src/live_view.cpp
  src/messages.cpp
  src/referee.cpp
  src/result_files.cpp
  src/resumer.cpp
  src/run_state.cpp
  src/status_publisher.cpp
  src/store.cpp
  src/store_check.cpp
  src/study_job.cpp
  src/task_runner.cpp
  ${RAGMOP_LIVE_VIEW_CSS_CPP} ${RAGMOP_LIVE_VIEW_JS_CPP})
target_include_directories(ragmop_coordinator_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ragmop_coordinator_lib PUBLIC ragmop_core ragmop_transport ragmop_dispersion_wire PRIVATE SQLite::SQLite3 PkgConfig::CPPHTTPLIB)  # live_view.cpp

add_executable(ragmop-coordinator main.cpp)
target_link_libraries(ragmop-coordinator PRIVATE ragmop_coordinator_lib ragmop_version CLI11::CLI11)
