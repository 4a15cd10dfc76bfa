# The MPI study runner (-DSOFTDRONE_WITH_MPI=ON): one small executable linking the static
# libraries of the normal build (never a second build of the library), and a ctest that runs a
# study on two ranks and checks the merged table equals a single run's.
if(SOFTDRONE_WITH_MPI AND MPI_CXX_FOUND)
  add_executable(softdrone_mpi_study ${PROJECT_SOURCE_DIR}/lib/softdrone/study/mpi/mpi_study_main.cpp)
  # MPI first: Ipopt's sequential MUMPS pulls in libmpiseq, whose stub MPI_Init would otherwise
  # win the dynamic symbol lookup and leave the real MPI uninitialised.
  target_link_libraries(softdrone_mpi_study PRIVATE MPI::MPI_CXX softdrone_study softdrone_runtime
                                                    softdrone_warnings)
  set_target_properties(softdrone_mpi_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  if(SOFTDRONE_BUILD_TESTS)
    add_test(NAME study.MpiRanksMergedEqualOneRun
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/study/mpi_study_test.sh ${MPIEXEC_EXECUTABLE}
                     $<TARGET_FILE:softdrone_mpi_study> $<TARGET_FILE:softdrone_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(study.MpiRanksMergedEqualOneRun PROPERTIES TIMEOUT 300)
    if(SOFTDRONE_SANITIZE)
      # OpenMPI's dlopen'd plugins and ompi_op_base_op_select leak by design at MPI_Finalize
      # (~120 kB per rank, no softdrone frame): leak checking stays on for every other test.
      set_tests_properties(study.MpiRanksMergedEqualOneRun PROPERTIES
                           ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    endif()
  endif()
endif()
