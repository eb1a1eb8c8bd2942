# services/dispersion_wire: an open-loop dispersion sample's outcome (common/dispersions)
# as the SampleResult message (transport) and as the blob the coordinator's store keeps.
# Shared by ragmop-worker (which flies the samples) and ragmop-coordinator.
add_library(ragmop_dispersion_wire STATIC src/sample_wire.cpp)
target_include_directories(ragmop_dispersion_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ragmop_dispersion_wire PUBLIC ragmop_core ragmop_transport)
