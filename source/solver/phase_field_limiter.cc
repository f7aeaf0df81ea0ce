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
    const auto                       cs  = prm.geometry.coordinate_system;
    const bool                       axi = cs == CoordinateSystem::axisymmetric;
    const QGauss<dim>                quadrature(fe.degree + 1);
    FEValues<dim>                    fev(mapping,
                      fe,
                      quadrature,
                      update_values | update_gradients |
                        update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Vector displacement(Layout::displacement);
    const FEValuesExtractors::Scalar phase(Layout::phase_field);
    std::vector<double>              phi(quadrature.size());
    std::vector<Tensor<1, dim>>      u(quadrature.size());
    std::vector<Tensor<2, dim>>      grad_u(quadrature.size());
    double                           volume = 0.;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && !Geometry::is_solid(cell))
        {
          fev.reinit(cell);
          fev[phase].get_function_values(state, phi);
          fev[displacement].get_function_values(state, u);
          fev[displacement].get_function_gradients(state, grad_u);
          for (unsigned int k = 0; k < quadrature.size(); ++k)
            {
              const Point<dim> &X = fev.quadrature_point(k);
              const double      J =
                FluidKernels::jacobian(SolidKernels::deformation_gradient(
                  SolidKernels::lifted_gradient(grad_u[k], u[k][0], X[0], cs)));
              volume +=
                phi[k] * fev.JxW(k) * J * (axi ? 2. * numbers::PI * X[0] : 1.);
            }
        }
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
