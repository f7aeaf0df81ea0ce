// The wall traction history of one-way coupling (TabulatedTraction): a
// file with two records, their points in any order, is interpolated
// linearly in x within a record and linearly in time between records,
// zero outside a record's x range, the first record before it and the last
// held after it; malformed files are input errors naming the entry.

#include <deal.II/base/mpi.h>

#include <impinge/solver/functions.h>

#include <cmath>
#include <fstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(6);
  {
    std::ofstream f("wall_traction.csv");
    // t = 1: t_y = -x; t = 3: t_y = -3x and t_x = 1 on [0, 2].
    f << "time,x,traction_x,traction_y\n"
      << "1,2,0,-2\n1,0,0,0\n1,1,0,-1\n"
      << "3,0,1,0\n3,2,1,-6\n";
  }
  TabulatedTraction t("wall_traction.csv", "Boundary conditions/Traction file");
  out << "records: " << t.n_records() << std::endl;
  const auto at = [&](const double time, const double x, const unsigned c) {
    t.set_time(time);
    return t.value(Point<dim>(x, 0.), c);
  };
  // Between the records at t = 2: t_y = -(x + 3x)/2 = -2x, t_x = 1/2.
  out << "t = 2, x = 0.5: " << at(2., 0.5, 0) << ' ' << at(2., 0.5, 1)
      << " (expected 0.5 -1)" << std::endl;
  out << "t = 1, x = 1.5: " << at(1., 1.5, 1) << " (expected -1.5)"
      << std::endl;
  out << "t = 0, x = 1: " << at(0., 1., 1) << " (expected -1, first record)"
      << std::endl;
  out << "t = 5, x = 1: " << at(5., 1., 1) << " (expected -3, last record)"
      << std::endl;
  out << "t = 2, x = 2.5: " << at(2., 2.5, 1) << " (expected 0, outside)"
      << std::endl;

  for (const char *bad : {"time,x,traction_x,traction_y\n1,0,0\n",
                          "time,x,traction_x,traction_y\n2,0,0,0\n1,0,0,0\n",
                          "time,x,traction_x,traction_y\n"})
    {
      {
        std::ofstream f("bad.csv");
        f << bad;
      }
      try
        {
          TabulatedTraction b("bad.csv", "Boundary conditions/Traction file");
          out << "malformed file accepted: NO" << std::endl;
        }
      catch (ExcInvalidInput &e)
        {
          const std::string what = e.what();
          out << "malformed file rejected, naming the entry: "
              << (what.find("<Boundary conditions/Traction file>") !=
                      std::string::npos ?
                    "yes" :
                    "NO")
              << std::endl;
        }
    }
}
