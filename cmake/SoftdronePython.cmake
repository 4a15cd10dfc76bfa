# The `softdrone` Python module (python/): built when pybind11 and numpy are found, for Debian's
# /usr/bin/python3 unless Python3_EXECUTABLE says otherwise (a pyenv python on PATH has no numpy).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the softdrone module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
# Not with the sanitizers by default: an instrumented module needs their runtime preloaded.
if(Python3_NumPy_FOUND AND pybind11_FOUND AND NOT SOFTDRONE_SANITIZE)
  set(softdrone_python_default ON)
else()
  set(softdrone_python_default OFF)
endif()
option(SOFTDRONE_BUILD_PYTHON "Build the softdrone Python module (needs pybind11 and numpy)"
       ${softdrone_python_default})
if(SOFTDRONE_BUILD_PYTHON)
  if(NOT (Python3_NumPy_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "SOFTDRONE_BUILD_PYTHON needs pybind11-dev and python3-numpy")
  endif()
  add_subdirectory(python)
endif()
