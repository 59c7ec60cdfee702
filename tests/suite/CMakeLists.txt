# suite/: the suite file, the generator, `rcmik suite` with --jobs, and the
# MPI check (mpirun -np 2 against --jobs 1, tools/check_suite_mpi.sh).
# tests/suite/ci_suite.yaml runs ipopt (the thread-unsafe backend the runner
# must serialise), so these tests need it.
if(NOT RCMIK_WITH_IPOPT)
  message(STATUS "rcmik: suite tests off (they run ipopt; RCMIK_WITH_IPOPT=OFF)")
  return()
endif()
rcmik_add_test(suite_test SOURCES suite_test.cc LIBS rcmik_suite rcmik_cli)
target_compile_definitions(suite_test PRIVATE RCMIK_CLI="$<TARGET_FILE:rcmik_app>"
                                              RCMIK_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests")
add_dependencies(suite_test rcmik_app)

if(RCMIK_WITH_MPI)
  find_program(RCMIK_MPIRUN NAMES mpirun mpiexec)
  if(RCMIK_MPIRUN)
    add_test(NAME suite_mpi_check
             COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_suite_mpi.sh $<TARGET_FILE:rcmik_app>
                     ${CMAKE_CURRENT_SOURCE_DIR}/ci_suite.yaml ${CMAKE_CURRENT_BINARY_DIR}/mpi_check)
    set_tests_properties(suite_mpi_check PROPERTIES TIMEOUT 300)
  endif()
endif()
