// <Mesh refinement/Solid cell weight> makes p4est balance weighted cells:
// with a solid cell weighing a quarter of a fluid cell, the ranks' shares
// of the cell count must part from an equal split while the weighted sums
// are balanced, and the answer must not depend on the partition. The
// coupled drop on the soft substrate (tests.h), adapted every step with
// one layer of cells around the interface band, is run with both weights;
// the point values, the liquid volume and the solid's kinetic energy must
// agree to 1e-8 of their scale.

#include <deal.II/base/mpi.h>

#include <impinge/core/types.h>
#include <impinge/geometry/mesh.h>
#include <impinge/solver/simulator.h>

#include <sstream>
#include <string>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::check;

namespace
{
  /** A run's statistics and point values, and over the ranks the largest
   * share of the cells and of the weights. */
  struct Result
  {
    RunStatistics       stats;
    std::vector<double> points;
    double              cell_share = 0., weight_share = 0.;
  };

  Result
  run(const double solid_weight)
  {
    std::ostringstream rest;
    rest << "subsection Mesh refinement\n  set Refinement interval = 1\n"
         << "  set Interface layers = 1\n"
         << "  set Solid cell weight = " << solid_weight << "\nend\n"
         << "subsection Linear solver\n  set Method = direct\nend\n"
         << "subsection Output\n  set Directory = weight_" << solid_weight
         << "\n  set Progress = false\n"
         << "  set Points = 0.1, 0; 0.2, 0.3; 0.05, 0.45; 0.3, 0.1; "
            "0.6, 0.6; 0.4, -0.1; 0.15, -0.35; 0.8, -0.45\nend\n";
    return impinge_tests::run_drop_on_soft_substrate(
      rest.str(), [solid_weight](const Simulator &sim) {
        double cells = 0., weights = 0.;
        for (const auto &cell : sim.dof_handler().active_cell_iterators())
          if (cell->is_locally_owned())
            {
              cells += 1.;
              weights += Geometry::is_solid(cell) ? solid_weight : 1.;
            }
        const double all_cells   = Utilities::MPI::sum(cells, MPI_COMM_WORLD);
        const double all_weights = Utilities::MPI::sum(weights, MPI_COMM_WORLD);
        return Result{sim.statistics(),
                      sim.point_values(),
                      Utilities::MPI::max(cells / all_cells, MPI_COMM_WORLD),
                      Utilities::MPI::max(weights / all_weights,
                                          MPI_COMM_WORLD)};
      });
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  const double even = 1. / Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);

  const Result a = run(1.), b = run(0.25);
  // Equal cell counts within a few cells without weights; with them the
  // rank with the solid takes more cells, and the weighted sums are the
  // balanced ones.
  out << "cells balanced without weights: "
      << check(a.cell_share <= even + 0.05) << std::endl;
  out << "weights balanced with them: " << check(b.weight_share <= even + 0.05)
      << std::endl;
  out << "cell counts part with them: " << check(b.cell_share >= even + 0.05)
      << std::endl;

  const auto d = impinge_tests::largest_difference(b.points, a.points);
  out << "point values agree: " << check(d.within(1e-8)) << std::endl;
  // Against the unweighted run, to 1e-8 of its value.
  const auto same = [&](const double weighted, const double counted) {
    return impinge_tests::check(
      impinge_tests::agree(weighted, counted, counted, 1e-8));
  };
  out << "liquid volume agrees: "
      << same(b.stats.last.liquid_volume, a.stats.last.liquid_volume)
      << std::endl;
  out << "solid kinetic energy agrees: "
      << same(b.stats.last.kinetic_energy, a.stats.last.kinetic_energy)
      << std::endl;
  out << "same steps: " << check(a.stats.steps == b.stats.steps) << std::endl;
}
