# The test suite, run by the deal.II harness: every tests/NAME.output (or
# NAME.mpirun=N.output) with a NAME.cc, NAME.prm or NAME.prm.in is a test.
# .cc tests are small programs linked against the library; .prm tests run
# the impinge executable; the file "output" they write is compared with
# numdiff against the expected output.
set(TEST_LIBRARIES impinge_lib)
set(TEST_TARGET impinge)
deal_ii_pickup_tests()

# The variants of a .cc test (NAME.output, NAME.mpirun=N.output) share one
# executable; the harness builds it from within each test, so two variants
# started together by ctest -j would link it twice at once. Let the MPI
# variants wait for the serial one.
file(GLOB _mpi_outputs ${CMAKE_CURRENT_SOURCE_DIR}/*.mpirun=*.output)
foreach(_file ${_mpi_outputs})
  get_filename_component(_output ${_file} NAME)
  string(REGEX REPLACE "\\.mpirun=([0-9]+)\\.output$" "" _name ${_output})
  string(REGEX REPLACE "^.*\\.mpirun=([0-9]+)\\.output$" "\\1" _ranks ${_output})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.cc AND
     EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.output)
    set_tests_properties(tests/${_name}.mpirun=${_ranks}.release PROPERTIES
      DEPENDS tests/${_name}.release)
  endif()
endforeach()

# Malformed input: each file in bad_input/ must make impinge stop with exit
# code 1, a message naming the entry and the file, and no output folder.
file(GLOB _bad_inputs ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/*.prm)
foreach(_file ${_bad_inputs})
  get_filename_component(_name ${_file} NAME_WE)
  add_test(NAME bad_input/${_name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/check.sh
            $<TARGET_FILE:impinge> ${_file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# The rising bubble runs Hysing's case to t = 3 (600 steps on 2 ranks, 17-20
# minutes when it shares the two cores with the rest of the suite): longer
# than the harness's default limit, and the test that sets the suite's wall
# time, so it should start first and the short tests run beside it. ctest -j
# starts the tests that others depend on before the rest, whatever their
# COST; a test that depends on the bubble (a two-second input check) puts it
# among them, and its COST puts it first there, also on a clean clone that
# has no cost data yet.
if(TEST tests/rising_bubble.mpirun=2.release)
  set_tests_properties(tests/rising_bubble.mpirun=2.release PROPERTIES
    TIMEOUT 2400 COST 100000)
  if(TEST bad_input/unknown_entry)
    set_tests_properties(bad_input/unknown_entry PROPERTIES
      DEPENDS tests/rising_bubble.mpirun=2.release)
  endif()
endif()
