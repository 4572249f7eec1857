# The Python module, built into build/python/aspomdp/ (PYTHONPATH=build/python /usr/bin/python3).
# Debian's interpreter is the one with pandas and matplotlib, so it is preferred to whatever
# `python3` comes first on the PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "aspomdp: no Python module (needs pybind11-dev and python3-dev; scripts/setup installs them)")
  return()
endif()
set(ASPOMDP_PYTHON_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
pybind11_add_module(aspomdp_python module.cpp)
set_target_properties(aspomdp_python PROPERTIES
  OUTPUT_NAME _aspomdp
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/aspomdp)
target_link_libraries(aspomdp_python PRIVATE aspomdp::experiments aspomdp_warnings)
add_custom_command(TARGET aspomdp_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/aspomdp/__init__.py
          ${CMAKE_BINARY_DIR}/python/aspomdp/__init__.py
  COMMENT "Copying the aspomdp Python package")
# `cmake --install`: the package as P/lib/python3/dist-packages/aspomdp (Debian's layout for
# modules outside the interpreter's version: PYTHONPATH=P/lib/python3/dist-packages).
set(ASPOMDP_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "where cmake --install puts the Python package, relative to the prefix")
install(TARGETS aspomdp_python LIBRARY DESTINATION ${ASPOMDP_PYTHON_INSTALL_DIR}/aspomdp)
install(FILES aspomdp/__init__.py DESTINATION ${ASPOMDP_PYTHON_INSTALL_DIR}/aspomdp)
