# The Python module wheelset (docs/python.md): the extension wheelset._core (pybind11, from Debian's pybind11-dev)
# and the package around it, laid out in the build tree as python/wheelset/, so that PYTHONPATH=build/<preset>/python
# imports it (scripts/main puts that folder on /usr/bin/python3's path), and installed by `cmake --install`.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's interpreter, whose numpy and matplotlib the study uses
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

pybind11_add_module(wheelset_python MODULE module.cpp)
set_target_properties(wheelset_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/wheelset")
target_link_libraries(wheelset_python PRIVATE wheelset::wheelset wheelset_warnings)
configure_file(wheelset/__init__.py "${CMAKE_CURRENT_BINARY_DIR}/wheelset/__init__.py" COPYONLY)

set(WHEELSET_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE PATH "where `cmake --install` puts the Python package wheelset (relative: under the prefix)")
install(TARGETS wheelset_python LIBRARY DESTINATION "${WHEELSET_PYTHON_INSTALL_DIR}/wheelset")
install(FILES wheelset/__init__.py DESTINATION "${WHEELSET_PYTHON_INSTALL_DIR}/wheelset")
