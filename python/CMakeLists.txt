# The Python module `ragmop` (pybind11): a package folder build/python/ragmop holding the
# pure-Python layer (python/ragmop/*.py, copied) and the compiled core _core.*.so, so that
# `PYTHONPATH=build/python python3 -c 'import ragmop'` works straight after the build.
set(RAGMOP_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/ragmop)

pybind11_add_module(ragmop_python MODULE
  src/module.cpp
  src/bind_client.cpp)
set_target_properties(ragmop_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${RAGMOP_PYTHON_DIR})
target_link_libraries(ragmop_python PRIVATE ragmop_core ragmop_cli_lib)

file(GLOB RAGMOP_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ragmop/*.py)
set(RAGMOP_PYTHON_COPIES "")
foreach(source ${RAGMOP_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${RAGMOP_PYTHON_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${RAGMOP_PYTHON_DIR}/${name}
    DEPENDS ${source})
  list(APPEND RAGMOP_PYTHON_COPIES ${RAGMOP_PYTHON_DIR}/${name})
endforeach()
add_custom_target(ragmop_python_files ALL DEPENDS ${RAGMOP_PYTHON_COPIES})
add_dependencies(ragmop_python ragmop_python_files)
