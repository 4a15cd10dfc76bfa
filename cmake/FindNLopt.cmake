# Prefer NLopt's own CMake config; fall back to the header and library.
find_package(NLopt CONFIG QUIET)
if(NOT TARGET NLopt::nlopt)
  find_path(NLOPT_INCLUDE_DIR nlopt.hpp)
  find_library(NLOPT_LIBRARY nlopt)
  include(FindPackageHandleStandardArgs)
  find_package_handle_standard_args(NLopt DEFAULT_MSG NLOPT_INCLUDE_DIR NLOPT_LIBRARY)
  add_library(NLopt::nlopt INTERFACE IMPORTED)
  set_target_properties(NLopt::nlopt PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${NLOPT_INCLUDE_DIR}"
                                                 INTERFACE_LINK_LIBRARIES "${NLOPT_LIBRARY}")
endif()
set(NLopt_FOUND TRUE)
