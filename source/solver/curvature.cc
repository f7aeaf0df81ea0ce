#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <impinge/geometry/mesh.h>
#include <impinge/physics/fluid_kernels.h>
#include <impinge/physics/solid_kernels.h>
#include <impinge/solver/simulator.h>

#include <array>

namespace impinge
{
  using namespace dealii;

  void
  Simulator::compute_curvature()
  {
    TimerOutput::Scope timer_scope(timer, "curvature");
    const auto         cs  = prm.geometry.coordinate_system;
    const bool         axi = cs == CoordinateSystem::axisymmetric;
    const unsigned int b   = Layout::phase_field_block;
    // |grad d| = 1 in the band: the normal fades where d is flat.
    const double delta = 1e-3;

    const QGauss<dim>         quadrature(fe.degree + 1);
    FEValues<dim>             fev(mapping,
                      fe,
                      quadrature,
                      update_values | update_gradients |
                        update_quadrature_points | update_JxW_values);
    const unsigned int        n = fe.n_dofs_per_cell();
    std::vector<unsigned int> phi_local;
    for (unsigned int i = 0; i < n; ++i)
      if (fe.system_to_component_index(i).first == Layout::phase_field)
        phi_local.push_back(i);

    const FEValuesExtractors::Vector displacement(Layout::displacement);
    const FEValuesExtractors::Scalar phase(Layout::phase_field);
    std::vector<Tensor<1, dim>>      u(quadrature.size()), grad_phi(u.size());
    std::vector<Tensor<2, dim>>      grad_u(u.size());
    std::vector<types::global_dof_index> local_dofs(n);
    std::vector<double>                  distance(n);

    // Geometry of u_n at every fluid quadrature point: F^{-1}, J JxW and
    // the spatial radius, the same in both passes.
    struct PointGeometry
    {
      Tensor<2, 3> Finv;
      double       weight, radius;
    };
    std::vector<PointGeometry> geometry(quadrature.size());
    const auto                 evaluate_geometry = [&]() {
      fev[displacement].get_function_values(old, u);
      fev[displacement].get_function_gradients(old, grad_u);
      for (unsigned int q = 0; q < quadrature.size(); ++q)
        {
          const Point<dim>  &X = fev.quadrature_point(q);
          const Tensor<2, 3> F = SolidKernels::deformation_gradient(
            SolidKernels::lifted_gradient(grad_u[q], u[q][0], X[0], cs));
          geometry[q].Finv = FluidKernels::inverse_deformation_gradient(F);
          // The planar measure also in axisymmetric: weighting with r
          // would bias the recovered normal next to the axis (by 7/6 at
          // the first node off it), where n_r / r needs it most.
          geometry[q].weight = fev.JxW(q) * FluidKernels::jacobian(F);
          geometry[q].radius = X[0] + u[q][0];
        }
    };

    // Pass 1: lumped projection of grad_x d, and the lumped mass.
    BlockVector                  mass(owned_partitioning, mpi_communicator);
    std::array<BlockVector, dim> gradient;
    for (auto &g : gradient)
      g.reinit(owned_partitioning, mpi_communicator);
    Vector<double>                  cell_mass(n);
    std::array<Vector<double>, dim> cell_gradient;
    for (auto &g : cell_gradient)
      g.reinit(n);
    // Walls of the fluid (no-slip and slip boundaries and the faces it
    // shares with the solid): where the interface meets them, the 90 degree
    // contact angle of the phase field, grad phi . nu = 0, makes the normal
    // tangent to them; only there (0.01 < phi < 0.99 at the node), because
    // the tail of a drop that does not touch a wall has its normal across
    // the wall. On the axis symmetry gives n_r = 0 everywhere. The sum of
    // nu (x) nu over the faces at each node (xx, xy, yy), summed over the
    // ranks, gives the directions to remove, two at a corner.
    std::array<BlockVector, 3> wall;
    for (auto &w : wall)
      w.reinit(owned_partitioning, mpi_communicator);
    std::array<Vector<double>, 3> cell_wall;
    for (auto &w : cell_wall)
      w.reinit(n);
    const auto  &bc             = prm.boundary_conditions;
    const double axis_tolerance = 1e-10 * coarse_cell_edge;
    // 0: not a wall, 1: wall, 2: axis.
    const auto wall_kind = [&](const auto &cell, const unsigned int f) {
      if (!cell->at_boundary(f))
        return Geometry::is_solid(cell->neighbor(f)) ? 1 : 0;
      const auto face = cell->face(f);
      if (axi && std::abs(face->vertex(0)[0]) < axis_tolerance &&
          std::abs(face->vertex(1)[0]) < axis_tolerance)
        return 2;
      return bc.fixed.count(face->boundary_id()) > 0 ||
                 bc.roller.count(face->boundary_id()) > 0 ?
               1 :
               0;
    };

    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && !Geometry::is_solid(cell))
        {
          cell->get_dof_indices(local_dofs);
          bool on_wall = false;
          for (auto &w : cell_wall)
            w = 0.;
          for (const auto f : cell->face_indices())
            if (const int kind = wall_kind(cell, f); kind > 0)
              {
                // Straight faces: nu from the edge (2-D).
                const Tensor<1, dim> t =
                  cell->face(f)->vertex(1) - cell->face(f)->vertex(0);
                const Tensor<1, dim> nu{{t[1] / t.norm(), -t[0] / t.norm()}};
                for (const auto i : phi_local)
                  if (fe.has_support_on_face(i, f) &&
                      (kind == 2 || (old(local_dofs[i]) > 0.01 &&
                                     old(local_dofs[i]) < 0.99)))
                    {
                      cell_wall[0][i] += nu[0] * nu[0];
                      cell_wall[1][i] += nu[0] * nu[1];
                      cell_wall[2][i] += nu[1] * nu[1];
                    }
                on_wall = true;
              }
          if (on_wall)
            for (unsigned int k = 0; k < 3; ++k)
              newton_constraints.distribute_local_to_global(cell_wall[k],
                                                            local_dofs,
                                                            wall[k]);
          fev.reinit(cell);
          evaluate_geometry();
          // The normal of phi is that of the signed distance of its
          // profile, d = epsilon ln(phi / (1 - phi)): d is smooth across
          // the band, so its nodal gradient is accurate where that of the
          // steep phi is not.
          for (const auto i : phi_local)
            distance[i] = FluidKernels::profile_distance(old(local_dofs[i]),
                                                         interface_thickness);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              grad_phi[q] = 0.;
              for (const auto i : phi_local)
                grad_phi[q] += distance[i] * fev.shape_grad(i, q);
            }
          cell_mass = 0.;
          for (auto &g : cell_gradient)
            g = 0.;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const Tensor<1, dim> g =
                FluidKernels::spatial_gradient(geometry[q].Finv, grad_phi[q]);
              for (const auto i : phi_local)
                {
                  const double wN = geometry[q].weight * fev.shape_value(i, q);
                  cell_mass[i] += wN;
                  for (unsigned int d = 0; d < dim; ++d)
                    cell_gradient[d][i] += wN * g[d];
                }
            }
          newton_constraints.distribute_local_to_global(cell_mass,
                                                        local_dofs,
                                                        mass);
          for (unsigned int d = 0; d < dim; ++d)
            newton_constraints.distribute_local_to_global(cell_gradient[d],
                                                          local_dofs,
                                                          gradient[d]);
        }
    mass.compress(VectorOperation::add);
    for (auto &g : gradient)
      g.compress(VectorOperation::add);
    for (auto &w : wall)
      w.compress(VectorOperation::add);

    // The nodal normal, ghosted.
    types::global_dof_index offset = 0;
    for (unsigned int k = 0; k < b; ++k)
      offset += owned_partitioning[k].size();
    // The wall-normal part goes before normalising: the recovery there is
    // one-sided, and the tangential part must stay a unit normal.
    for (const auto i : owned_partitioning[b])
      if (mass.block(b)(i) > 0.)
        {
          Tensor<1, dim> G;
          for (unsigned int d = 0; d < dim; ++d)
            G[d] = gradient[d].block(b)(i) / mass.block(b)(i);
          const double wxx = wall[0].block(b)(i), wxy = wall[1].block(b)(i),
                       wyy = wall[2].block(b)(i);
          if (wxx + wyy > 0.)
            G = FluidKernels::tangential_part(G, wxx, wxy, wyy);
          const Tensor<1, dim> normal = FluidKernels::nodal_normal(G, delta);
          for (unsigned int d = 0; d < dim; ++d)
            gradient[d].block(b)(i) = normal[d];
        }
    auto &normal = interface_normal;
    for (unsigned int d = 0; d < dim; ++d)
      {
        gradient[d].compress(VectorOperation::insert);
        newton_constraints.distribute(gradient[d]);
        normal[d] = gradient[d];
      }

    // Pass 2: lumped projection of kappa = -div_x n_h.
    BlockVector    projected(owned_partitioning, mpi_communicator);
    Vector<double> cell_kappa(n);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && !Geometry::is_solid(cell))
        {
          cell->get_dof_indices(local_dofs);
          fev.reinit(cell);
          evaluate_geometry();
          cell_kappa = 0.;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              Tensor<2, dim> grad_X_n;
              double         n_r = 0.;
              for (const auto i : phi_local)
                {
                  const Tensor<1, dim> &G = fev.shape_grad(i, q);
                  for (unsigned int d = 0; d < dim; ++d)
                    {
                      const double nodal = normal[d](local_dofs[i]);
                      grad_X_n[d] += nodal * G;
                    }
                  const double nodal_r = normal[0](local_dofs[i]);
                  n_r += nodal_r * fev.shape_value(i, q);
                }
              Tensor<2, dim> grad_x_n;
              for (unsigned int d = 0; d < dim; ++d)
                for (unsigned int k = 0; k < dim; ++k)
                  for (unsigned int m = 0; m < dim; ++m)
                    grad_x_n[d][k] += grad_X_n[d][m] * geometry[q].Finv[m][k];
              const double kappa = FluidKernels::interface_curvature(
                grad_x_n, n_r, geometry[q].radius, cs);
              for (const auto i : phi_local)
                cell_kappa[i] +=
                  geometry[q].weight * fev.shape_value(i, q) * kappa;
            }
          newton_constraints.distribute_local_to_global(cell_kappa,
                                                        local_dofs,
                                                        projected);
        }
    projected.compress(VectorOperation::add);
    for (const auto i : owned_partitioning[b])
      if (mass.block(b)(i) > 0.)
        projected.block(b)(i) /= mass.block(b)(i);
    projected.compress(VectorOperation::insert);
    newton_constraints.distribute(projected);
    curvature = projected;
  }
} // namespace impinge
