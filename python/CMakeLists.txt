# The Python module: build/python/bilateral_map/ is an importable package (PYTHONPATH=build/python).
# pybind11 from Debian's pybind11-dev; the interpreter is the one CMake finds, or -DPython_EXECUTABLE.
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(bilateral_map_python src/core.cpp)
target_link_libraries(bilateral_map_python PRIVATE bilateral_map::bilateral_map)
set(_bm_python_package "${CMAKE_CURRENT_BINARY_DIR}/bilateral_map")
set_target_properties(bilateral_map_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY "${_bm_python_package}")
foreach(file __init__.py _core.pyi py.typed)
  configure_file(bilateral_map/${file} "${_bm_python_package}/${file}" COPYONLY)
endforeach()

# The pytest suite against this build of the module (Debian: python3-pytest, python3-numpy).
if(BILATERAL_MAP_BUILD_TESTS)
  add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};BILATERAL_MAP_TOOLS=${PROJECT_BINARY_DIR}/tools")
endif()
