# services/transport: the only code that includes dds.h. Types from idl/ragmop.idl
# (idlc), the embedded loopback configuration, RAII entities, typed readers/writers.
find_package(CycloneDDS REQUIRED)

idlc_generate(TARGET ragmop_idl FILES ${PROJECT_SOURCE_DIR}/idl/ragmop.idl)

set(RAGMOP_DDS_XML ${PROJECT_SOURCE_DIR}/configs/dds/loopback.xml)
set(RAGMOP_DDS_XML_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/dds_loopback_xml.cpp)
add_custom_command(
  OUTPUT ${RAGMOP_DDS_XML_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${RAGMOP_DDS_XML} -DOUTPUT=${RAGMOP_DDS_XML_CPP}
          -DSYMBOL=dds_loopback_xml -P ${PROJECT_SOURCE_DIR}/common/embed_text.cmake
  DEPENDS ${RAGMOP_DDS_XML} ${PROJECT_SOURCE_DIR}/common/embed_text.cmake
  COMMENT "Embedding configs/dds/loopback.xml")

file(GLOB RAGMOP_TRANSPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ragmop_transport STATIC ${RAGMOP_TRANSPORT_SOURCES} ${RAGMOP_DDS_XML_CPP})
target_include_directories(ragmop_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ragmop_transport PRIVATE ragmop_idl CycloneDDS::ddsc PUBLIC Threads::Threads)

# The secure profile (--secure DIR) loads Cyclone's DDS Security plugins. Debian ships
# them in libddsc0debian (a dependency of cyclonedds-dev) under
# /usr/lib/<arch>/libddsc0debian/, off the loader's path, so the folder is compiled in.
find_library(RAGMOP_DDS_SECURITY_AUTH NAMES dds_security_auth PATH_SUFFIXES libddsc0debian)
set(RAGMOP_DDS_SECURITY_PLUGIN_DIR "")
if(RAGMOP_DDS_SECURITY_AUTH)
  get_filename_component(RAGMOP_DDS_SECURITY_PLUGIN_DIR ${RAGMOP_DDS_SECURITY_AUTH} DIRECTORY)
else()
  message(WARNING "Cyclone DDS Security plugins (libdds_security_auth.so) not found: --secure will refuse to start")
endif()
target_compile_definitions(ragmop_transport PRIVATE RAGMOP_DDS_SECURITY_PLUGIN_DIR="${RAGMOP_DDS_SECURITY_PLUGIN_DIR}")
