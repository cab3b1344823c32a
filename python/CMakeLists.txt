# The Python module `balsim` (pybind11; docs/python.md). Built when pybind11 (Debian pybind11-dev)
# and Python 3 with its development files (python3-dev) are found; its tests run Debian's
# /usr/bin/python3 with pytest (python3-pytest) and NumPy (python3-numpy).
#   build/python/balsim.cpython-311-x86_64-linux-gnu.so   (PYTHONPATH=build/python)
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, whose numpy and matplotlib the tests use
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "balsim: Python module not built (needs pybind11-dev and python3-dev)")
  return()
endif()
message(STATUS "balsim: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION})")

pybind11_add_module(balsim_python MODULE NO_EXTRAS balsim_module.cpp)  # NO_EXTRAS: no LTO (CI build time)
set_target_properties(balsim_python PROPERTIES OUTPUT_NAME balsim)
target_link_libraries(balsim_python PRIVATE balsim_core)
install(TARGETS balsim_python LIBRARY DESTINATION lib/python3/dist-packages COMPONENT python)

execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
if(_no_pytest)
  message(STATUS "balsim: Python tests not registered (needs python3-pytest and python3-numpy)")
  return()
endif()
add_test(NAME python_module
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_module PROPERTIES LABELS python TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:balsim_python>;BALSIM_BINARY=$<TARGET_FILE:balsim>;BALSIM_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
