// <Fluid/Mesh motion region>: with harmonic mesh motion the fluid mesh
// moves only inside a box that holds the fluid-solid interface; outside it
// the fluid displacement is held at zero and those cells are linearised
// without displacement columns. The coupled drop on the soft substrate
// (tests.h: substrate surface y = 0, the drop's bottom at y = 0.05 and
// falling) is run with the box y <= 0.2 and with the whole fluid moving.
// Checked: u is zero at the four fluid points above the box and not zero
// there without it; the cells above it were linearised in the other fields
// only, none without the box; the Jacobian's pattern holds the momentum
// rows' displacement columns only where the mesh moves (under half as
// many entries as the v-v block with the box, about as many without: the
// box holds 0.2 of the fluid's height); and the flow is the same ALE
// solution on another mesh motion: the liquid volume, the solid's kinetic
// energy and the substrate's displacement agree with the whole-fluid run
// to 1e-3 of their scale, v and p at the nine points to 5e-2 (the largest
// difference is 2 % of the pressure scale: the substrate sinks 7 mm, 12 %
// of the finest cell, and the two mesh motions spread that over heights
// of 0.2 and 1, two discretisations that differ at that order).

#include <deal.II/base/mpi.h>

#include <impinge/core/types.h>
#include <impinge/solver/simulator.h>

#include <cmath>
#include <string>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::check;

namespace
{
  struct Run
  {
    impinge_tests::DropRun drop;
    unsigned long          fixed_mesh_linearizations;
    // Stored entries of the Jacobian's v-u and v-v blocks at the end.
    std::size_t momentum_displacement_entries;
    std::size_t momentum_velocity_entries;
  };

  Run
  run(const bool region)
  {
    const std::string rest =
      std::string(region ? "subsection Fluid\n"
                           "  set Mesh motion region = 0, -0.5, 1, 0.2\n"
                           "end\n" :
                           "") +
      impinge_tests::drop_output_with_points(region ? "region" : "everywhere");
    return impinge_tests::run_drop_on_soft_substrate(
      rest, [](const Simulator &sim) {
        const auto &J = sim.jacobian();
        return Run{{sim.statistics(), sim.point_values(), sim.time()},
                   sim.n_fixed_mesh_linearizations(),
                   J.block(Layout::velocity_block, Layout::displacement_block)
                     .n_nonzero_elements(),
                   J.block(Layout::velocity_block, Layout::velocity_block)
                     .n_nonzero_elements()};
      });
  }

  /** Largest |u| over the points @p which, (u_x, u_y, v_x, v_y, p) per
   * point in @p values. */
  double
  largest_displacement(const std::vector<double>       &values,
                       const std::vector<unsigned int> &which)
  {
    double m = 0.;
    for (const unsigned int k : which)
      m = std::max(m, std::hypot(values[5 * k], values[5 * k + 1]));
    return m;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(3);

  const Run   a = run(true), b = run(false);
  const auto &pa = a.drop.points, &pb = b.drop.points;

  // The fluid points above the box, and all nine for the scale of u.
  const std::vector<unsigned int> above   = {1, 2, 4, 5};
  const std::vector<unsigned int> all     = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  const double                    u_scale = largest_displacement(pb, all);
  out << "displacement scale " << u_scale << " m\n"
      << "u zero at the fluid points above the box: "
      << check(largest_displacement(pa, above) <= 1e-12 * u_scale) << '\n'
      << "and not zero there without it: "
      << check(largest_displacement(pb, above) > 1e-3 * u_scale) << '\n'
      << "cells linearised without displacement columns, none without the "
         "box: "
      << check(a.fixed_mesh_linearizations > 0 &&
               b.fixed_mesh_linearizations == 0)
      << '\n'
      << "v-u entries under half the v-v entries with the box, over 99 % "
         "without it: "
      << check(2 * a.momentum_displacement_entries <
                 a.momentum_velocity_entries &&
               100 * b.momentum_displacement_entries >
                 99 * b.momentum_velocity_entries)
      << '\n';

  // v and p (and u in the solid) of the two runs.
  std::vector<double> flow_a, flow_b, solid_a, solid_b;
  for (unsigned int k = 0; k < 9; ++k)
    {
      for (unsigned int c = 2; c < 5; ++c)
        {
          flow_a.push_back(pa[5 * k + c]);
          flow_b.push_back(pb[5 * k + c]);
        }
      if (k >= 6)
        for (unsigned int c = 0; c < 2; ++c)
          {
            solid_a.push_back(pa[5 * k + c]);
            solid_b.push_back(pb[5 * k + c]);
          }
    }
  const auto  flow  = impinge_tests::largest_difference(flow_a, flow_b);
  const auto  solid = impinge_tests::largest_difference(solid_a, solid_b);
  const auto &la = a.drop.stats.last, &lb = b.drop.stats.last;
  out << "both runs: " << a.drop.stats.steps << " and " << b.drop.stats.steps
      << " steps to t = " << a.drop.time << " and " << b.drop.time << " s\n"
      << "v, p at the nine points agree to 5e-2 of their scale: "
      << check(flow.within(5e-2)) << '\n'
      << "substrate displacement at three points agrees to 1e-3: "
      << check(solid.within(1e-3)) << '\n'
      << "liquid volume agrees to 1e-3: "
      << check(impinge_tests::agree(
           la.liquid_volume, lb.liquid_volume, lb.liquid_volume, 1e-3))
      << '\n'
      << "solid kinetic energy agrees to 1e-3: "
      << check(impinge_tests::agree(
           la.kinetic_energy, lb.kinetic_energy, lb.kinetic_energy, 1e-3))
      << '\n';
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "box: " << a.fixed_mesh_linearizations
              << " fixed-mesh linearisations; v-u/v-v entries "
              << a.momentum_displacement_entries << '/'
              << a.momentum_velocity_entries << " (box), "
              << b.momentum_displacement_entries << '/'
              << b.momentum_velocity_entries << "; flow difference "
              << flow.largest << " of " << flow.scale << ", substrate "
              << solid.largest << " of " << solid.scale << "; kinetic energy "
              << la.kinetic_energy << " and " << lb.kinetic_energy << std::endl;
}
