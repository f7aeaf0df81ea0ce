#ifndef impinge_tests_tests_h
#define impinge_tests_tests_h

// Helpers of the .cc tests: the file "output" that the deal.II harness
// compares, written by rank 0 only.

#include <deal.II/base/mpi.h>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>

namespace impinge_tests
{
  inline std::ostream &
  output()
  {
    static std::unique_ptr<std::ostream> stream;
    if (!stream)
      {
        if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
          stream = std::make_unique<std::ofstream>("output");
        else
          stream = std::make_unique<std::ofstream>("/dev/null");
      }
    return *stream;
  }
} // namespace impinge_tests

#endif
