# One GoogleTest executable per module (tests/<module>/*.cpp), linked to that module only.
include(GoogleTest)
set(SOFTDRONE_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(SOFTDRONE_SOURCE_DIR ${PROJECT_SOURCE_DIR})
# Test folders whose code needs more than the module of the same name.
set(test_link_mesh softdrone_mesher)
set(test_link_mold softdrone_moldmaker)
set(test_link_fem softdrone_scene)  # the Design 2 scene files of the P2 and low-rank tests
file(GLOB module_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${module_dirs})
  get_filename_component(module ${dir} NAME)
  file(GLOB test_sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(IS_DIRECTORY ${dir} AND test_sources AND TARGET softdrone_${module})
    add_executable(test_${module} ${test_sources})
    target_link_libraries(test_${module} PRIVATE softdrone_${module} ${test_link_${module}} GTest::gtest_main
                                                 softdrone_warnings softdrone_sanitize)
    target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(test_${module} PRIVATE
      SOFTDRONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      SOFTDRONE_CLI="$<TARGET_FILE:softdrone_cli>")
    add_dependencies(test_${module} softdrone_cli)
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# scripts/bench_table.py (BENCHMARKS.md from Google Benchmark JSON) on a committed sample.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME bench_table COMMAND ${Python3_EXECUTABLE}
                                    ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_table_test.py
                                    ${PROJECT_SOURCE_DIR})
endif()
