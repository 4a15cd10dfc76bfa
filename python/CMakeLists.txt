# The `softdrone` Python module: pybind11 bindings over softdrone::softdrone (one file per area
# under src/), built into <build>/python/ beside its stubs, so PYTHONPATH=<build>/python works.
file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(softdrone_python MODULE NO_EXTRAS ${binding_sources})
set(SOFTDRONE_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set_target_properties(softdrone_python PROPERTIES OUTPUT_NAME softdrone
                                                  LIBRARY_OUTPUT_DIRECTORY ${SOFTDRONE_PYTHON_DIR})
target_link_libraries(softdrone_python PRIVATE softdrone::softdrone Python3::NumPy softdrone_warnings)
target_include_directories(softdrone_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/softdrone.pyi ${SOFTDRONE_PYTHON_DIR}/softdrone.pyi COPYONLY)

# cmake --install: the module and its stubs into <prefix>/lib/python3.X/dist-packages (Debian's
# layout: on the path of /usr/bin/python3 for the default prefix /usr/local; override with
# -DSOFTDRONE_PYTHON_INSTALL_DIR=...).
set(SOFTDRONE_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where cmake --install puts the softdrone Python module")
install(TARGETS softdrone_python LIBRARY DESTINATION ${SOFTDRONE_PYTHON_INSTALL_DIR})
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/softdrone.pyi DESTINATION ${SOFTDRONE_PYTHON_INSTALL_DIR})

if(SOFTDRONE_BUILD_TESTS)
  enable_testing()  # this folder is added before the top level's tests/
  add_subdirectory(tests)
endif()
