# libragmop: physics, models, trajectory engine, optimizer, case I/O. No DDS.
file(GLOB_RECURSE RAGMOP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# The case schema is compiled into the library so that validation never depends on
# where the program is run from.
set(RAGMOP_SCHEMA_JSON ${PROJECT_SOURCE_DIR}/configs/schema/case.schema.json)
set(RAGMOP_SCHEMA_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/case_schema_text.cpp)
add_custom_command(
  OUTPUT ${RAGMOP_SCHEMA_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${RAGMOP_SCHEMA_JSON} -DOUTPUT=${RAGMOP_SCHEMA_CPP}
          -DSYMBOL=case_schema_text -P ${PROJECT_SOURCE_DIR}/common/embed_text.cmake
  DEPENDS ${RAGMOP_SCHEMA_JSON} ${PROJECT_SOURCE_DIR}/common/embed_text.cmake
  COMMENT "Embedding case.schema.json")
# The trade-study schema (issue 6), embedded the same way.
set(RAGMOP_STUDY_SCHEMA_JSON ${PROJECT_SOURCE_DIR}/configs/schema/study.schema.json)
set(RAGMOP_STUDY_SCHEMA_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/study_schema_text.cpp)
add_custom_command(
  OUTPUT ${RAGMOP_STUDY_SCHEMA_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${RAGMOP_STUDY_SCHEMA_JSON} -DOUTPUT=${RAGMOP_STUDY_SCHEMA_CPP}
          -DSYMBOL=study_schema_text -P ${PROJECT_SOURCE_DIR}/common/embed_text.cmake
  DEPENDS ${RAGMOP_STUDY_SCHEMA_JSON} ${PROJECT_SOURCE_DIR}/common/embed_text.cmake
  COMMENT "Embedding study.schema.json")

add_library(ragmop_core STATIC ${RAGMOP_CORE_SOURCES} ${RAGMOP_SCHEMA_CPP} ${RAGMOP_STUDY_SCHEMA_CPP})
target_include_directories(ragmop_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ragmop_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared valijson)
