# The Python module's tests (pytest) and the example notebooks (nbclient), CTest label
# `python`: one test per file, against this build's build/python and bin/.
set(RAGMOP_PYTHON_TEST_ENV
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "RAGMOP_BIN_DIR=${PROJECT_BINARY_DIR}/bin"
  "RAGMOP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "MPLBACKEND=Agg")
file(GLOB RAGMOP_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${RAGMOP_PYTHON_TESTS})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${RAGMOP_PYTHON_TEST_ENV}" TIMEOUT 900 LABELS python)
endforeach()
if(TEST python.test_client)
  # Real coordinator and worker processes over loopback DDS, as the service tests.
  set_tests_properties(python.test_client PROPERTIES LABELS "python;service")
endif()

# The notebooks of examples/, executed top to bottom (a failing cell fails the test).
file(GLOB RAGMOP_NOTEBOOKS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.ipynb)
foreach(notebook ${RAGMOP_NOTEBOOKS})
  get_filename_component(name ${notebook} NAME_WE)
  add_test(NAME python.notebook.${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_notebook.py ${notebook}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/examples)
  set_tests_properties(python.notebook.${name} PROPERTIES ENVIRONMENT "${RAGMOP_PYTHON_TEST_ENV}" TIMEOUT 900
    LABELS python)
endforeach()
