# The softdrone program: main.cpp plus one file per subcommand, each registering itself.
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(softdrone_cli ${tool_sources})
set_target_properties(softdrone_cli PROPERTIES OUTPUT_NAME softdrone
                                               RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(softdrone_cli PRIVATE softdrone::softdrone CLI11::CLI11 softdrone_warnings
                                            softdrone_sanitize)

# The executables' opt-in runtime tuning (runtime/README.md): OpenMP's inactive regions on the
# calling thread and SuiteSparse's large blocks on huge pages. Process-wide, so never part of
# the library: each program of this repository links it itself.
add_library(softdrone_runtime OBJECT runtime/openmp_inactive_regions.cpp
                                     runtime/cholmod_huge_pages.cpp runtime/runtime_switch.cpp)
target_link_libraries(softdrone_runtime PRIVATE SuiteSparse::CHOLMOD OpenMP::OpenMP_CXX
                                                ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:softdrone_warnings>
                                                $<BUILD_INTERFACE:softdrone_sanitize>)
set_target_properties(softdrone_runtime PROPERTIES EXPORT_NAME runtime)
add_library(softdrone::runtime ALIAS softdrone_runtime)
target_link_libraries(softdrone_cli PRIVATE softdrone_runtime)
