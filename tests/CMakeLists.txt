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
# An N-rank test takes N of ctest's -j slots: Open MPI's ranks poll while
# they wait, so two MPI runs on the same two cores slow each other down far
# more than they share them: the rising bubble takes 627 s with the two
# cores to itself and took 1060-1220 s beside the other tests; the whole
# suite went from 1593 s to 1218 s.
file(GLOB _mpi_outputs ${CMAKE_CURRENT_SOURCE_DIR}/*.mpirun=*.output)
foreach(_file ${_mpi_outputs})
  get_filename_component(_output ${_file} NAME)
  string(REGEX REPLACE "\\.mpirun=([0-9]+)\\.output$" "" _name ${_output})
  string(REGEX REPLACE "^.*\\.mpirun=([0-9]+)\\.output$" "\\1" _ranks ${_output})
  set_tests_properties(tests/${_name}.mpirun=${_ranks}.release PROPERTIES
    PROCESSORS ${_ranks})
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

# The rising bubble runs Hysing's case to t = 3 (600 steps on 2 ranks):
# longer than the harness's default limit.
if(TEST tests/rising_bubble.mpirun=2.release)
  set_tests_properties(tests/rising_bubble.mpirun=2.release PROPERTIES
    TIMEOUT 2400)
endif()

# The .cc tests reuse the library's precompiled header (../CMakeLists.txt):
# they all include the simulator's header through tests.h, and compile in
# 8 s each instead of 25 s. The guard file the harness adds to each test is
# empty: loading the header would only cost time there.
if(IMPINGE_PRECOMPILED_HEADERS)
  file(GLOB _cc_tests ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  foreach(_file ${_cc_tests})
    get_filename_component(_name ${_file} NAME_WE)
    if(TARGET tests.${_name}.release)
      target_precompile_headers(tests.${_name}.release
        REUSE_FROM impinge_lib)
      set_source_files_properties(
        ${CMAKE_CURRENT_BINARY_DIR}/${_name}.release/interrupt_guard.cc
        PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
    endif()
  endforeach()
endif()
