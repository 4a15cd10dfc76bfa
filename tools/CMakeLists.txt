# The softdrone program: main.cpp plus one file per subcommand, each registering itself.
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(softdrone_cli ${tool_sources})
set_target_properties(softdrone_cli PROPERTIES OUTPUT_NAME softdrone
                                               RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(softdrone_cli PRIVATE softdrone::softdrone CLI11::CLI11 softdrone_warnings
                                            softdrone_sanitize)
