# One ctest per pytest file (python.<name>), run by the module's interpreter against the module
# in <build>/python, with the CLI to compare against and a headless matplotlib; each test file
# gets a pytest base temp of its own, so that they run in parallel under ctest -j.
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${python_tests})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${SOFTDRONE_PYTHON_DIR}
                   SOFTDRONE_CLI=$<TARGET_FILE:softdrone_cli> SOFTDRONE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1
                   ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp_${name} ${test_file})
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 300)
endforeach()

# cmake --install places the module where the README says, and it imports from there.
if(NOT SOFTDRONE_SANITIZE)
  add_test(NAME python.installed_module
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                   ${Python3_EXECUTABLE})
  set_tests_properties(python.installed_module PROPERTIES TIMEOUT 300)
endif()
