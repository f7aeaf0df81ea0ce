#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <deal.II/differentiation/ad.h>

#include <impinge/core/sacado_sfad.h>
#include <impinge/geometry/mesh.h>
#include <impinge/physics/solid_kernels.h>
#include <impinge/solver/block_preconditioner.h>
#include <impinge/solver/simulator.h>

#include <cmath>

namespace impinge
{
  using namespace dealii;

  namespace
  {
    /** Dynamically sized forward AD number, for elements other than the
     * defaults. */
    using ADNumber = Differentiation::AD::NumberTraits<
      double,
      Differentiation::AD::NumberTypes::sacado_dfad>::ad_type;

    /** Data of one step that the pointwise residual needs. */
    struct StepContext
    {
      CoordinateSystem coordinates;
      TimeScheme       scheme;
      bool             quasi_static;
      double           theta; ///< weight of the new time level
      double           dt;
      double           rho, lambda, mu, c_p, c_s;
      Tensor<1, dim>   gravity;
      double           trivial_row_scale; ///< p, phi rows in the solid
    };

    /** Weight of a quadrature point: 2 pi r in axisymmetric. */
    inline double
    geometric_weight(const Point<dim> &x, const CoordinateSystem c)
    {
      return c == CoordinateSystem::axisymmetric ? 2. * numbers::PI * x[0] : 1.;
    }

    /** The fields at one quadrature point, from local DoF values. */
    template <typename Number>
    struct PointFields
    {
      Tensor<1, dim, Number> v, u;
      Tensor<2, dim, Number> grad_u;
      Number                 p = 0., phi = 0.;
    };

    template <typename Number>
    PointFields<Number>
    evaluate(const FEValuesBase<dim>         &fev,
             const std::vector<unsigned int> &component,
             const std::vector<Number>       &x,
             const unsigned int               q)
    {
      PointFields<Number> f;
      for (unsigned int j = 0; j < x.size(); ++j)
        {
          const unsigned int c = component[j];
          const double       N = fev.shape_value(j, q);
          if (c < Layout::displacement)
            f.v[c - Layout::velocity] += x[j] * N;
          else if (c < Layout::pressure)
            {
              f.u[c - Layout::displacement] += x[j] * N;
              const Tensor<1, dim> &G = fev.shape_grad(j, q);
              for (unsigned int k = 0; k < dim; ++k)
                f.grad_u[c - Layout::displacement][k] += x[j] * G[k];
            }
          else if (c == Layout::pressure)
            f.p += x[j] * N;
          else
            f.phi += x[j] * N;
        }
      return f;
    }

    /**
     * Residual of a solid cell (doc/formulation.md, eqs. (S4)-(S6)):
     * momentum rows tested with the velocity shape functions, kinematic rows
     * tested with the displacement shape functions, and the trivially
     * extended pressure and phase field.
     */
    template <typename Number>
    void
    solid_cell_residual(const FEValues<dim>               &fev,
                        const std::vector<unsigned int>   &component,
                        const std::vector<Number>         &x,
                        const std::vector<double>         &x_old,
                        const std::vector<Tensor<1, dim>> &body_force,
                        const StepContext                 &ctx,
                        std::vector<Number>               &R)
    {
      using namespace SolidKernels;
      const bool   axi   = ctx.coordinates == CoordinateSystem::axisymmetric;
      const double theta = ctx.theta;
      for (auto &r : R)
        r = 0.;

      for (unsigned int q = 0; q < fev.n_quadrature_points; ++q)
        {
          const Point<dim> &X = fev.quadrature_point(q);
          const double      r = X[0];
          const double w = fev.JxW(q) * geometric_weight(X, ctx.coordinates);

          const PointFields<Number> now = evaluate(fev, component, x, q);
          const PointFields<double> was = evaluate(fev, component, x_old, q);

          const Tensor<2, 3, Number> F = deformation_gradient(
            lifted_gradient(now.grad_u, now.u[0], r, ctx.coordinates));
          const Tensor<2, 3, double> F_old_d = deformation_gradient(
            lifted_gradient(was.grad_u, was.u[0], r, ctx.coordinates));

          Tensor<2, 3, Number> P;
          if (ctx.quasi_static)
            P = svk_first_piola(F, ctx.lambda, ctx.mu);
          else if (ctx.scheme == TimeScheme::energy_conserving)
            P = svk_energy_conserving_stress(Tensor<2, 3, Number>(F_old_d),
                                             F,
                                             ctx.lambda,
                                             ctx.mu);
          else
            P = theta * svk_first_piola(F, ctx.lambda, ctx.mu) +
                Tensor<2, 3, Number>(
                  (1. - theta) * svk_first_piola(F_old_d, ctx.lambda, ctx.mu));

          Tensor<1, dim, Number> v_eff;
          for (unsigned int d = 0; d < dim; ++d)
            v_eff[d] = theta * now.v[d] + (1. - theta) * was.v[d];
          const Tensor<1, dim> b = ctx.rho * ctx.gravity + body_force[q];

          for (unsigned int i = 0; i < x.size(); ++i)
            {
              const unsigned int    c = component[i];
              const double          N = fev.shape_value(i, q);
              const Tensor<1, dim> &G = fev.shape_grad(i, q);
              if (c < Layout::displacement)
                {
                  const unsigned int d = c - Layout::velocity;
                  Number             m = P[d][0] * G[0] + P[d][1] * G[1];
                  if (axi && d == 0)
                    m += P[2][2] * (N / r);
                  if (!ctx.quasi_static)
                    m += ctx.rho * (now.v[d] - was.v[d]) / ctx.dt * N;
                  m -= b[d] * N;
                  R[i] += w * m;
                }
              else if (c < Layout::pressure)
                {
                  const unsigned int d = c - Layout::displacement;
                  R[i] += w * ctx.rho *
                          ((now.u[d] - was.u[d]) / ctx.dt - v_eff[d]) * N;
                }
              else if (c == Layout::pressure)
                R[i] += w * ctx.trivial_row_scale * now.p * N;
              else
                R[i] += w * ctx.trivial_row_scale * now.phi * N;
            }
        }
    }

    /** Boundary residual: applied tractions and absorbing dashpots. */
    template <typename Number>
    void
    solid_face_residual(const FEFaceValues<dim>           &fev,
                        const std::vector<unsigned int>   &component,
                        const std::vector<Number>         &x,
                        const std::vector<double>         &x_old,
                        const std::vector<Tensor<1, dim>> &traction,
                        const bool                         absorbing,
                        const StepContext                 &ctx,
                        std::vector<Number>               &R)
    {
      for (unsigned int q = 0; q < fev.n_quadrature_points; ++q)
        {
          const double w =
            fev.JxW(q) *
            geometric_weight(fev.quadrature_point(q), ctx.coordinates);
          Tensor<1, dim, Number> t;
          if (absorbing)
            {
              const PointFields<Number> now = evaluate(fev, component, x, q);
              const PointFields<double> was =
                evaluate(fev, component, x_old, q);
              Tensor<1, dim, Number> v_eff;
              for (unsigned int d = 0; d < dim; ++d)
                v_eff[d] = ctx.theta * now.v[d] + (1. - ctx.theta) * was.v[d];
              t = SolidKernels::dashpot_traction(
                v_eff, fev.normal_vector(q), ctx.rho, ctx.c_p, ctx.c_s);
            }
          else
            for (unsigned int d = 0; d < dim; ++d)
              t[d] = traction[q][d];

          for (unsigned int i = 0; i < x.size(); ++i)
            if (component[i] < Layout::displacement)
              R[i] -=
                w * t[component[i] - Layout::velocity] * fev.shape_value(i, q);
        }
    }

    /** The boundary faces of a cell that carry a traction or a dashpot, as
     * (face index, absorbing). */
    template <typename CellIterator>
    std::vector<std::pair<unsigned int, bool>>
    loaded_faces(const CellIterator                   &cell,
                 const Parameters::BoundaryConditions &bc)
    {
      std::vector<std::pair<unsigned int, bool>> faces;
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          {
            const auto id = cell->face(f)->boundary_id();
            if (bc.absorbing.count(id))
              faces.emplace_back(f, true);
            else if (bc.traction.count(id))
              faces.emplace_back(f, false);
          }
      return faces;
    }

    StepContext
    make_context(const Parameters::All &prm, const double dt)
    {
      StepContext c;
      c.coordinates       = prm.geometry.coordinate_system;
      c.scheme            = prm.time_stepping.scheme;
      c.quasi_static      = prm.time_stepping.quasi_static;
      c.theta             = c.quasi_static ? 1. :
                            c.scheme == TimeScheme::energy_conserving ?
                                             0.5 :
                                             prm.time_stepping.theta;
      c.dt                = dt;
      c.rho               = prm.solid.density;
      c.lambda            = prm.solid.lambda();
      c.mu                = prm.solid.mu();
      c.c_p               = prm.solid.p_wave_speed();
      c.c_s               = prm.solid.s_wave_speed();
      c.gravity           = prm.physics.gravity;
      c.trivial_row_scale = prm.solid.density / dt;
      return c;
    }

    /** theta-weighted values of a time-dependent vector function. */
    void
    weighted_values(Function<dim>                 *f,
                    const std::vector<Point<dim>> &points,
                    const double                   t_old,
                    const double                   t_new,
                    const double                   theta,
                    std::vector<Tensor<1, dim>>   &values)
    {
      values.assign(points.size(), Tensor<1, dim>());
      if (f == nullptr)
        return;
      Vector<double> tmp(dim);
      for (const auto &[t, weight] :
           {std::make_pair(t_new, theta), std::make_pair(t_old, 1. - theta)})
        {
          if (weight == 0.)
            continue;
          f->set_time(t);
          for (unsigned int q = 0; q < points.size(); ++q)
            {
              f->vector_value(points[q], tmp);
              for (unsigned int d = 0; d < dim; ++d)
                values[q][d] += weight * tmp[d];
            }
        }
    }
  } // namespace


  double
  Simulator::assemble(const bool                       with_matrix,
                      const double                     dt,
                      const AffineConstraints<double> *matrix_constraints)
  {
    const AffineConstraints<double> &cm =
      matrix_constraints ? *matrix_constraints : newton_constraints;
    TimerOutput::Scope t(timer,
                         with_matrix ? "assembly (Jacobian)" :
                                       "assembly (residual)");
    const StepContext  ctx = make_context(prm, dt);
    const auto        &bc  = prm.boundary_conditions;

    if (with_matrix)
      system_matrix = 0.;
    system_rhs = 0.;

    const QGauss<dim>     quadrature(fe.degree + 1);
    const QGauss<dim - 1> face_quadrature(fe.degree + 1);
    FEValues<dim>         fev(mapping,
                      fe,
                      quadrature,
                      update_values | update_gradients |
                        update_quadrature_points | update_JxW_values);
    FEFaceValues<dim>     ffev(mapping,
                           fe,
                           face_quadrature,
                           update_values | update_gradients |
                             update_quadrature_points | update_JxW_values |
                             update_normal_vectors);

    const unsigned int        n = fe.n_dofs_per_cell();
    std::vector<unsigned int> component(n);
    for (unsigned int i = 0; i < n; ++i)
      component[i] = fe.system_to_component_index(i).first;

    std::vector<types::global_dof_index> local_dofs(n);
    std::vector<double>                  x(n), x_old(n);
    Vector<double>                       cell_rhs(n);
    FullMatrix<double>                   cell_matrix(n, n);
    std::vector<double>                  R(n);
    std::vector<Tensor<1, dim>>          body(quadrature.size());
    std::vector<Tensor<1, dim>>          face_traction(face_quadrature.size());

    for (const auto &cell : dofs.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fev.reinit(cell);
        cell->get_dof_indices(local_dofs);
        for (unsigned int i = 0; i < n; ++i)
          {
            x[i]     = current(local_dofs[i]);
            x_old[i] = old(local_dofs[i]);
          }
        weighted_values(body_force.get(),
                        fev.get_quadrature_points(),
                        current_time,
                        current_time + dt,
                        ctx.theta,
                        body);

        // Boundary faces of this cell that carry a Neumann-type condition.
        const auto faces = loaded_faces(cell, bc);

        // The residual of the cell and its boundary faces, for any number
        // type: double for residual-only passes, AD numbers for the Jacobian.
        const auto cell_residual = [&](const auto &xs, auto &Rs) {
          solid_cell_residual(fev, component, xs, x_old, body, ctx, Rs);
          for (const auto &[f, absorbing] : faces)
            {
              ffev.reinit(cell, f);
              if (!absorbing)
                weighted_values(traction.get(),
                                ffev.get_quadrature_points(),
                                current_time,
                                current_time + dt,
                                ctx.theta,
                                face_traction);
              solid_face_residual(
                ffev, component, xs, x_old, face_traction, absorbing, ctx, Rs);
            }
        };

        // With AD numbers of type AD the derivatives of the residual are
        // the exact cell Jacobian.
        const auto linearize = [&](auto ad_zero) {
          using AD = decltype(ad_zero);
          std::vector<AD> xa(n), Ra(n);
          for (unsigned int i = 0; i < n; ++i)
            xa[i] = AD(n, i, x[i]);
          cell_residual(xa, Ra);
          for (unsigned int i = 0; i < n; ++i)
            {
              cell_rhs[i] = -Ra[i].val();
              for (unsigned int j = 0; j < n; ++j)
                cell_matrix(i, j) = Ra[i].dx(j);
            }
        };

        if (with_matrix)
          {
            // Statically sized AD numbers for the default elements
            // (Q2/Q2/Q1/Q1: 44 DoFs per cell; all Q1: 24), dynamically
            // sized ones otherwise.
            if (n == 44)
              linearize(Sacado::Fad::SFad<double, 44>());
            else if (n == 24)
              linearize(Sacado::Fad::SFad<double, 24>());
            else
              linearize(ADNumber());
            cm.distribute_local_to_global(
              cell_matrix, cell_rhs, local_dofs, system_matrix, system_rhs);
          }
        else
          {
            cell_residual(x, R);
            for (unsigned int i = 0; i < n; ++i)
              cell_rhs[i] = -R[i];
            newton_constraints.distribute_local_to_global(cell_rhs,
                                                          local_dofs,
                                                          system_rhs);
          }
      }

    if (with_matrix)
      system_matrix.compress(VectorOperation::add);
    system_rhs.compress(VectorOperation::add);
    return system_rhs.l2_norm();
  }


  void
  Simulator::integrate_boundary_power(const double dt,
                                      double      &external_power,
                                      double      &absorbed_power) const
  {
    const StepContext                ctx = make_context(prm, dt);
    const auto                      &bc  = prm.boundary_conditions;
    const QGauss<dim>                quadrature(fe.degree + 1);
    const QGauss<dim - 1>            face_quadrature(fe.degree + 1);
    FEValues<dim>                    fev(mapping,
                      fe,
                      quadrature,
                      update_values | update_quadrature_points |
                        update_JxW_values);
    FEFaceValues<dim>                ffev(mapping,
                           fe,
                           face_quadrature,
                           update_values | update_quadrature_points |
                             update_JxW_values | update_normal_vectors);
    const FEValuesExtractors::Vector velocity(Layout::velocity);
    std::vector<Tensor<1, dim>>      v_new(quadrature.size()),
      v_old(quadrature.size());
    std::vector<Tensor<1, dim>> body(quadrature.size());
    std::vector<Tensor<1, dim>> fv_new(face_quadrature.size()),
      fv_old(face_quadrature.size()), t(face_quadrature.size());

    double ext = 0., abs = 0.;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fev.reinit(cell);
          fev[velocity].get_function_values(current, v_new);
          fev[velocity].get_function_values(old, v_old);
          weighted_values(body_force.get(),
                          fev.get_quadrature_points(),
                          current_time,
                          current_time + dt,
                          ctx.theta,
                          body);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const Tensor<1, dim> v =
                ctx.theta * v_new[q] + (1. - ctx.theta) * v_old[q];
              ext += (ctx.rho * ctx.gravity + body[q]) * v * fev.JxW(q) *
                     geometric_weight(fev.quadrature_point(q), ctx.coordinates);
            }
          for (const auto &[f, absorbing] : loaded_faces(cell, bc))
            {
              ffev.reinit(cell, f);
              ffev[velocity].get_function_values(current, fv_new);
              ffev[velocity].get_function_values(old, fv_old);
              if (!absorbing)
                weighted_values(traction.get(),
                                ffev.get_quadrature_points(),
                                current_time,
                                current_time + dt,
                                ctx.theta,
                                t);
              for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                {
                  const Tensor<1, dim> v =
                    ctx.theta * fv_new[q] + (1. - ctx.theta) * fv_old[q];
                  const double w =
                    ffev.JxW(q) *
                    geometric_weight(ffev.quadrature_point(q), ctx.coordinates);
                  if (absorbing)
                    abs -= SolidKernels::dashpot_traction(v,
                                                          ffev.normal_vector(q),
                                                          ctx.rho,
                                                          ctx.c_p,
                                                          ctx.c_s) *
                           v * w;
                  else
                    ext += t[q] * v * w;
                }
            }
        }
    external_power = Utilities::MPI::sum(ext, mpi_communicator);
    absorbed_power = Utilities::MPI::sum(abs, mpi_communicator);
  }
} // namespace impinge
