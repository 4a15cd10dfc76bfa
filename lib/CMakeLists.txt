# One static library per module (lib/softdrone/<module>/*.cpp), bundled into softdrone::softdrone.
# Headers are included as "softdrone/<module>/<file>.hpp" in the source tree and installed alike.
# A module links only the modules below it in the data flow (docs/architecture.md), so a test
# of one module builds only what it needs (CGAL stays inside mesh and mold).
# Files named cgal_*.cpp in mesh/ and mold/ form their own targets (mesher, moldmaker) so that
# modules which only need the plain TetMesh/TriMesh structs (mesh_data/) never compile CGAL; the
# scene layer (scene/) meshes designs for the FEM, which itself links no mesher.
function(softdrone_module name)
  cmake_parse_arguments(ARG "" "DIR;GLOB" "DEPS;LIBS;EXCLUDE" ${ARGN})
  if(NOT ARG_DIR)
    set(ARG_DIR ${name})
  endif()
  if(NOT ARG_GLOB)
    set(ARG_GLOB "*.cpp")
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/softdrone/${ARG_DIR}/${ARG_GLOB})
  foreach(pattern ${ARG_EXCLUDE})
    list(FILTER sources EXCLUDE REGEX "${pattern}")
  endforeach()
  if(sources)
    add_library(softdrone_${name} STATIC ${sources})
    set(scope PUBLIC)
  else()
    add_library(softdrone_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(softdrone_${name} ${scope} $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                        $<INSTALL_INTERFACE:include>)
  target_link_libraries(softdrone_${name} ${scope} ${ARG_DEPS} ${ARG_LIBS})
  if(sources)
    target_link_libraries(softdrone_${name} PRIVATE $<BUILD_INTERFACE:softdrone_warnings>
                                                    $<BUILD_INTERFACE:softdrone_sanitize>)
    target_compile_definitions(softdrone_${name} PUBLIC SOFTDRONE_VERSION="${PROJECT_VERSION}")
  endif()
  set_target_properties(softdrone_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(softdrone::${name} ALIAS softdrone_${name})
  set_property(GLOBAL APPEND PROPERTY SOFTDRONE_MODULES softdrone_${name})
endfunction()

softdrone_module(io LIBS Eigen3::Eigen nlohmann_json::nlohmann_json hdf5::hdf5 OpenMP::OpenMP_CXX
                          GnuplotIostream::GnuplotIostream)
softdrone_module(mesh_data DEPS softdrone_io)
softdrone_module(geometry DEPS softdrone_io softdrone_mesh_data)
softdrone_module(mesh DEPS softdrone_geometry softdrone_mesh_data EXCLUDE "/cgal_[^/]*$")
softdrone_module(mesher DIR mesh GLOB "cgal_*.cpp" DEPS softdrone_mesh LIBS CGAL::CGAL)
softdrone_module(fem DEPS softdrone_mesh LIBS SuiteSparse::CHOLMOD)
softdrone_module(scene DEPS softdrone_fem softdrone_mesher)
softdrone_module(optim DEPS softdrone_io LIBS PkgConfig::IPOPT NLopt::nlopt)
softdrone_module(metrics DEPS softdrone_geometry softdrone_scene softdrone_mesher softdrone_rom)
softdrone_module(ik DEPS softdrone_fem softdrone_rom softdrone_optim softdrone_trajectory)
softdrone_module(rom DEPS softdrone_fem)
softdrone_module(dynamics DEPS softdrone_fem softdrone_rom)
softdrone_module(trajectory DEPS softdrone_io)
softdrone_module(control DEPS softdrone_trajectory softdrone_scene softdrone_rom)
softdrone_module(mold DEPS softdrone_mesh EXCLUDE "/cgal_[^/]*$")
softdrone_module(moldmaker DIR mold GLOB "cgal_*.cpp" DEPS softdrone_mold LIBS CGAL::CGAL)
# GCC 12 reports -Wnull-dereference false positives deep inside CGAL's corefinement, without a
# source location (so no pragma can silence them); source options come after the target's.
file(GLOB mold_cgal_sources ${CMAKE_CURRENT_SOURCE_DIR}/softdrone/mold/cgal_*.cpp)
if(mold_cgal_sources AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${mold_cgal_sources} PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
softdrone_module(grasp DEPS softdrone_dynamics softdrone_control softdrone_scene)
softdrone_module(study DEPS softdrone_metrics softdrone_optim softdrone_ik softdrone_control
                             softdrone_mesher softdrone_grasp)

get_property(modules GLOBAL PROPERTY SOFTDRONE_MODULES)
add_library(softdrone INTERFACE)
target_link_libraries(softdrone INTERFACE ${modules})
set_target_properties(softdrone PROPERTIES EXPORT_NAME softdrone)
add_library(softdrone::softdrone ALIAS softdrone)
