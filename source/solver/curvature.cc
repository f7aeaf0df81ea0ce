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

    const bool        extend = prm.fluid.curvature_tail_threshold > 0.;
    const BlockVector tail_distance =
      extend ? interface_distance() : BlockVector();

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
    // A contact angle other than 90 degrees turns the normal at the
    // contact line towards the wall (FluidKernels::wetting_gradient), which
    // needs the side of the wall: the sum of the outward unit normals of
    // the wall faces (not the axis) at each node.
    const double cot_theta = prm.fluid.contact_angle_cotangent();
    std::array<BlockVector, dim>    wall_side;
    std::array<Vector<double>, dim> cell_wall_side;
    if (cot_theta != 0.)
      for (unsigned int d = 0; d < dim; ++d)
        {
          wall_side[d].reinit(owned_partitioning, mpi_communicator);
          cell_wall_side[d].reinit(n);
        }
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
          for (auto &w : cell_wall_side)
            w = 0.;
          for (const auto f : cell->face_indices())
            if (const int kind = wall_kind(cell, f); kind > 0)
              {
                // Straight faces: nu from the edge (2-D), turned outward.
                const Tensor<1, dim> t =
                  cell->face(f)->vertex(1) - cell->face(f)->vertex(0);
                Tensor<1, dim> nu{{t[1] / t.norm(), -t[0] / t.norm()}};
                if (nu * (cell->face(f)->center() - cell->center()) < 0.)
                  nu = -nu;
                for (const auto i : phi_local)
                  if (fe.has_support_on_face(i, f) &&
                      (kind == 2 || (old(local_dofs[i]) > 0.01 &&
                                     old(local_dofs[i]) < 0.99)))
                    {
                      cell_wall[0][i] += nu[0] * nu[0];
                      cell_wall[1][i] += nu[0] * nu[1];
                      cell_wall[2][i] += nu[1] * nu[1];
                      if (cot_theta != 0. && kind == 1)
                        for (unsigned int d = 0; d < dim; ++d)
                          cell_wall_side[d][i] += nu[d];
                    }
                on_wall = true;
              }
          if (on_wall)
            {
              for (unsigned int k = 0; k < 3; ++k)
                newton_constraints.distribute_local_to_global(cell_wall[k],
                                                              local_dofs,
                                                              wall[k]);
              if (cot_theta != 0.)
                for (unsigned int d = 0; d < dim; ++d)
                  newton_constraints.distribute_local_to_global(
                    cell_wall_side[d], local_dofs, wall_side[d]);
            }
          fev.reinit(cell);
          evaluate_geometry();
          // The normal of phi is that of the signed distance of its
          // profile, d = epsilon ln(phi / (1 - phi)): d is smooth across
          // the band, so its nodal gradient is accurate where that of the
          // steep phi is not.
          for (const auto i : phi_local)
            distance[i] = extend ?
                            tail_distance(local_dofs[i]) :
                            FluidKernels::profile_distance(old(local_dofs[i]),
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
    if (cot_theta != 0.)
      for (auto &w : wall_side)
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
            {
              G = FluidKernels::tangential_part(G, wxx, wxy, wyy);
              // On one wall (not the axis, where the side is zero).
              if (cot_theta != 0.)
                {
                  Tensor<1, dim> nu;
                  for (unsigned int d = 0; d < dim; ++d)
                    nu[d] = wall_side[d].block(b)(i);
                  if (nu.norm() > 0.5)
                    G = FluidKernels::wetting_gradient(G,
                                                       nu / nu.norm(),
                                                       cot_theta);
                }
            }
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


  Simulator::BlockVector
  Simulator::interface_distance() const
  {
    const auto         cs  = prm.geometry.coordinate_system;
    const double       tau = prm.fluid.curvature_tail_threshold;
    const double       eps = interface_thickness;
    const unsigned int b   = Layout::phase_field_block;
    // The bound of the profile distance (phi clipped at 1e-6): beyond it a
    // node takes the bound and passes nothing on.
    const double bound = FluidKernels::profile_distance(1. - 1e-6, eps);

    // The nodes of the phase field in a cell, and their reference points.
    const unsigned int base =
      fe.component_to_base_index(Layout::phase_field).first;
    const Quadrature<dim> nodes(
      fe.base_element(base).get_unit_support_points());
    FEValues<dim>             fev(mapping,
                      fe,
                      nodes,
                      update_values | update_gradients |
                        update_quadrature_points);
    const unsigned int        n = fe.n_dofs_per_cell();
    std::vector<unsigned int> phi_local, node_of;
    for (unsigned int i = 0; i < n; ++i)
      if (fe.system_to_component_index(i).first == Layout::phase_field)
        {
          phi_local.push_back(i);
          node_of.push_back(fe.system_to_base_index(i).second);
        }
    const FEValuesExtractors::Vector     displacement(Layout::displacement);
    std::vector<Tensor<1, dim>>          u(nodes.size());
    std::vector<Tensor<2, dim>>          grad_u(nodes.size());
    std::vector<Tensor<1, dim>>          x(nodes.size());
    std::vector<Tensor<2, 3>>            Finv(nodes.size());
    std::vector<types::global_dof_index> local_dofs(n);
    // The nodes' spatial positions x (the layer sweeps) or the inverse
    // deformation gradient there (the band's normal), of u_n.
    const auto evaluate_nodes = [&](const auto &cell, const bool inverse) {
      fev.reinit(cell);
      fev[displacement].get_function_values(old, u);
      if (inverse)
        fev[displacement].get_function_gradients(old, grad_u);
      for (unsigned int k = 0; k < nodes.size(); ++k)
        {
          const Point<dim> &X = fev.quadrature_point(k);
          if (!inverse)
            x[k] = X + u[k];
          else
            Finv[k] = FluidKernels::inverse_deformation_gradient(
              SolidKernels::deformation_gradient(
                SolidKernels::lifted_gradient(grad_u[k], u[k][0], X[0], cs)));
        }
    };

    // d at the nodes; done: 1 once d is final; weight: how strongly a
    // node passes its d on (0: not at all), with its unit normal G.
    BlockVector                  d(owned_partitioning, mpi_communicator);
    BlockVector                  done(d), weight(d);
    std::array<BlockVector, dim> G;
    for (auto &g : G)
      g.reinit(d);
    for (const auto i : owned_partitioning[b])
      {
        const double phi = old.block(b)(i);
        d.block(b)(i)    = FluidKernels::profile_distance(phi, eps);
        // The band keeps the profile distance; it passes it on with the
        // weight of its cells below.
        done.block(b)(i)   = FluidKernels::tail_weight(phi, tau / 10.) == 1.;
        weight.block(b)(i) = FluidKernels::tail_weight(phi, tau);
      }
    BlockVector d_ghosted(owned_partitioning,
                          relevant_partitioning,
                          mpi_communicator);
    BlockVector done_ghosted(d_ghosted), weight_ghosted(d_ghosted);
    std::array<BlockVector, dim> G_ghosted;
    for (auto &g : G_ghosted)
      g.reinit(d_ghosted);
    const auto update_ghosts = [&]() {
      d.compress(VectorOperation::insert);
      done.compress(VectorOperation::insert);
      weight.compress(VectorOperation::insert);
      d_ghosted      = d;
      done_ghosted   = done;
      weight_ghosted = weight;
      for (unsigned int c = 0; c < dim; ++c)
        {
          G[c].compress(VectorOperation::insert);
          G_ghosted[c] = G[c];
        }
    };
    update_ghosts();
    const BlockVector &dg = d_ghosted, &doneg = done_ghosted,
                      &wg                  = weight_ghosted;
    const std::array<BlockVector, dim> &Gg = G_ghosted;

    // Sums over the cells at each node, added across the ranks.
    AffineConstraints<double> no_constraints;
    no_constraints.close();
    BlockVector                     count(owned_partitioning, mpi_communicator);
    BlockVector                     sum(count), sum_weight(count);
    std::array<BlockVector, dim>    sum_G;
    Vector<double>                  cell_count(n), cell_sum(n), cell_weight(n);
    std::array<Vector<double>, dim> cell_G;
    for (auto &g : sum_G)
      g.reinit(count);
    for (auto &g : cell_G)
      g.reinit(n);
    const auto clear_sums = [&](const bool cells_only) {
      if (!cells_only)
        {
          count      = 0.;
          sum        = 0.;
          sum_weight = 0.;
          for (auto &g : sum_G)
            g = 0.;
        }
      cell_count  = 0.;
      cell_sum    = 0.;
      cell_weight = 0.;
      for (auto &g : cell_G)
        g = 0.;
    };
    const auto add_cell_sums = [&]() {
      no_constraints.distribute_local_to_global(cell_count, local_dofs, count);
      no_constraints.distribute_local_to_global(cell_sum, local_dofs, sum);
      no_constraints.distribute_local_to_global(cell_weight,
                                                local_dofs,
                                                sum_weight);
      for (unsigned int c = 0; c < dim; ++c)
        no_constraints.distribute_local_to_global(cell_G[c],
                                                  local_dofs,
                                                  sum_G[c]);
    };
    const auto compress_sums = [&]() {
      count.compress(VectorOperation::add);
      sum.compress(VectorOperation::add);
      sum_weight.compress(VectorOperation::add);
      for (auto &g : sum_G)
        g.compress(VectorOperation::add);
    };

    // The band's normal: the spatial gradient of d at the nodes of each
    // cell, weighted with the smallest weight of the cell's nodes, so that
    // a cell enters as its last node comes into the band, without a jump.
    clear_sums(false);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && !Geometry::is_solid(cell))
        {
          cell->get_dof_indices(local_dofs);
          double w = 1.;
          for (const auto i : phi_local)
            w = std::min(w, static_cast<double>(wg(local_dofs[i])));
          if (w == 0.)
            continue;
          evaluate_nodes(cell, true);
          clear_sums(true);
          for (unsigned int a = 0; a < phi_local.size(); ++a)
            {
              const unsigned int k = node_of[a];
              Tensor<1, dim>     grad_d;
              for (const auto j : phi_local)
                grad_d += dg(local_dofs[j]) * fev.shape_grad(j, k);
              const Tensor<1, dim> g =
                FluidKernels::spatial_gradient(Finv[k], grad_d);
              cell_weight[phi_local[a]] = w;
              for (unsigned int c = 0; c < dim; ++c)
                cell_G[c][phi_local[a]] = w * g[c];
            }
          add_cell_sums();
        }
    compress_sums();
    for (const auto i : owned_partitioning[b])
      {
        Tensor<1, dim> g;
        for (unsigned int c = 0; c < dim; ++c)
          g[c] = sum_G[c].block(b)(i);
        const double w = sum_weight.block(b)(i);
        weight.block(b)(i) =
          g.norm() > 0. ? std::min(static_cast<double>(weight.block(b)(i)), w) :
                          0.;
        for (unsigned int c = 0; c < dim; ++c)
          G[c].block(b)(i) = g.norm() > 0. ? g[c] / g.norm() : 0.;
      }
    update_ghosts();

    // Layer by layer into the tails: a node that is not done takes the
    // weighted mean of the distances extrapolated from the nodes of its
    // cells that pass theirs on, blended with its own profile distance by
    // tail_weight(phi, tau / 10) (1 at phi (1 - phi) >= tau, 0 below tau /
    // 10), and passes the result on with the mean weight and normal of its
    // sources.
    for (unsigned int layer = 0; layer < 100; ++layer)
      {
        clear_sums(false);
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned() && !Geometry::is_solid(cell))
            {
              cell->get_dof_indices(local_dofs);
              bool open = false, source = false;
              for (const auto i : phi_local)
                {
                  open   = open || doneg(local_dofs[i]) == 0.;
                  source = source || wg(local_dofs[i]) > 0.;
                }
              if (!open || !source)
                continue;
              evaluate_nodes(cell, false);
              clear_sums(true);
              for (unsigned int a = 0; a < phi_local.size(); ++a)
                if (doneg(local_dofs[phi_local[a]]) == 0.)
                  for (unsigned int s = 0; s < phi_local.size(); ++s)
                    {
                      const auto   j = local_dofs[phi_local[s]];
                      const double w = wg(j);
                      if (w == 0.)
                        continue;
                      Tensor<1, dim> g;
                      for (unsigned int c = 0; c < dim; ++c)
                        g[c] = Gg[c](j);
                      cell_count[phi_local[a]] += 1.;
                      cell_weight[phi_local[a]] += w;
                      cell_sum[phi_local[a]] +=
                        w * FluidKernels::extrapolated_distance(dg(j),
                                                                g,
                                                                x[node_of[a]],
                                                                x[node_of[s]]);
                      for (unsigned int c = 0; c < dim; ++c)
                        cell_G[c][phi_local[a]] += w * g[c];
                    }
              add_cell_sums();
            }
        compress_sums();
        unsigned int reached = 0;
        for (const auto i : owned_partitioning[b])
          if (sum_weight.block(b)(i) > 0. && done.block(b)(i) == 0.)
            {
              ++reached;
              const double phi   = old.block(b)(i);
              const double blend = FluidKernels::tail_weight(phi, tau / 10.);
              const double value =
                blend * d.block(b)(i) +
                (1. - blend) * sum.block(b)(i) / sum_weight.block(b)(i);
              d.block(b)(i)    = std::min(std::max(value, -bound), bound);
              done.block(b)(i) = 1.;
              Tensor<1, dim> g;
              for (unsigned int c = 0; c < dim; ++c)
                g[c] = sum_G[c].block(b)(i);
              const bool passes = std::abs(value) < bound && g.norm() > 0.;
              weight.block(b)(i) =
                passes ? sum_weight.block(b)(i) / count.block(b)(i) : 0.;
              for (unsigned int c = 0; c < dim; ++c)
                G[c].block(b)(i) = passes ? g[c] / g.norm() : 0.;
            }
        update_ghosts();
        if (Utilities::MPI::sum(reached, mpi_communicator) == 0)
          break;
      }

    // Hanging nodes take the values of their parents.
    newton_constraints.distribute(d);
    d_ghosted = d;
    return d_ghosted;
  }
} // namespace impinge
