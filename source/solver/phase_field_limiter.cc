#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <impinge/geometry/mesh.h>
#include <impinge/physics/fluid_kernels.h>
#include <impinge/physics/solid_kernels.h>
#include <impinge/solver/simulator.h>

#include <algorithm>
#include <cmath>

namespace impinge
{
  using namespace dealii;

  double
  Simulator::phase_volume(const BlockVector &state) const
  {
    double volume = 0.;
    for_each_fluid_point(state,
                         [&](const double J, const double w, const double phi) {
                           volume += phi * J * w;
                         });
    return Utilities::MPI::sum(volume, mpi_communicator);
  }

  double
  Simulator::limit_phase_field()
  {
    // Nodal clipping is exact for the bounds: phi of degree 1 interpolates
    // its nodal values convexly, and hanging nodes take convex combinations
    // of their parents. The correction c phi (1 - phi) vanishes in the pure
    // phases and keeps phi in [0, 1] for |c| <= 1; c is fixed by the volume.
    const unsigned int      b      = Layout::phase_field_block;
    types::global_dof_index offset = 0;
    for (unsigned int k = 0; k < b; ++k)
      offset += owned_partitioning[k].size();

    BlockVector clipped(owned_partitioning, mpi_communicator);
    BlockVector band(owned_partitioning, mpi_communicator);
    clipped  = current;
    bool any = false;
    for (const auto i : owned_partitioning[b])
      {
        if (constraints.is_constrained(i + offset))
          continue;
        const double phi    = clipped.block(b)(i);
        const double c      = std::clamp(phi, 0., 1.);
        any                 = any || c != phi;
        clipped.block(b)(i) = c;
        band.block(b)(i)    = c * (1. - c);
      }
    if (Utilities::MPI::logical_or(any, mpi_communicator) == false)
      return 0.;
    clipped.compress(VectorOperation::insert);
    band.compress(VectorOperation::insert);
    constraints.distribute(clipped);
    // The band field carries no boundary values: zero on Dirichlet rows,
    // interpolated on hanging nodes.
    newton_constraints.distribute(band);

    BlockVector  ghosted(owned_partitioning,
                        relevant_partitioning,
                        mpi_communicator);
    const double volume_before  = phase_volume(current);
    ghosted                     = clipped;
    const double volume_clipped = phase_volume(ghosted);
    ghosted                     = band;
    const double volume_band    = phase_volume(ghosted);
    const double lost           = volume_before - volume_clipped;
    if (volume_band > 0.)
      {
        const double c = std::clamp(lost / volume_band, -1., 1.);
        clipped.block(b).add(c, band.block(b));
      }
    current = clipped;
    return volume_before > 0. ? std::abs(lost) / volume_before : 0.;
  }
} // namespace impinge
