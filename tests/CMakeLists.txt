# The test suite, run by the deal.II harness: every tests/NAME.output (or
# NAME.mpirun=N.output) with a NAME.cc, NAME.prm or NAME.prm.in is a test.
# .cc tests are small programs linked against the library; .prm tests run
# the impinge executable; the file "output" they write is compared with
# numdiff against the expected output.
set(TEST_LIBRARIES impinge_lib)
set(TEST_TARGET impinge)
deal_ii_pickup_tests()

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
