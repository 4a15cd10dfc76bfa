# One GoogleTest executable per module (tests/<module>/*.cpp), linked to that module only.
include(GoogleTest)
set(SOFTDRONE_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(SOFTDRONE_SOURCE_DIR ${PROJECT_SOURCE_DIR})
# Test folders whose code needs more than the module of the same name.
set(test_link_mesh softdrone_mesher)
set(test_link_mold softdrone_moldmaker)
set(test_link_fem softdrone_scene)
set(test_link_rom softdrone_scene softdrone_ik)  # finger ROMs of a meshed Design 2 scene, the IK model
set(test_link_control softdrone_scene)  # the Design 2 scenes of the reduced-model loads
set(test_link_dynamics softdrone_scene)  # the Design 2 finger of the ringing test
set(test_link_runtime softdrone_fem)  # tools/runtime's test uses the FEM's serial scope  # the Design 2 scene files of the P2 and low-rank tests
# Per-test time limits (s); the sanitizers slow the FEM several times over.
if(SOFTDRONE_SANITIZE)
  set(test_timeout 3000)
  set(runtime_test_timeout 300)
else()
  set(test_timeout 600)
  set(runtime_test_timeout 60)
endif()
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
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${test_timeout})
  endif()
endforeach()

# The runtime switched off: the same tests, with the library's plain behaviour expected.
if(TARGET test_runtime)
  gtest_discover_tests(test_runtime TEST_PREFIX plain. DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT SOFTDRONE_PLAIN_RUNTIME=1 TIMEOUT ${runtime_test_timeout})
endif()

# scripts/bench_table.py (BENCHMARKS.md from Google Benchmark JSON) on a committed sample.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME bench_table COMMAND ${Python3_EXECUTABLE}
                                    ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_table_test.py
                                    ${PROJECT_SOURCE_DIR})
endif()

# An installed tree used by a project of its own (find_package(softdrone), softdrone::softdrone).
# Not with the sanitizers: their instrumented archives need the sanitizer runtime at link time.
if(NOT SOFTDRONE_SANITIZE)
  add_test(NAME consumer.FindPackageBuildAndRun
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(consumer.FindPackageBuildAndRun PROPERTIES TIMEOUT 600)
endif()
