#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <deal.II/differentiation/ad.h>

#include <impinge/core/sacado_sfad.h>
#include <impinge/geometry/mesh.h>
#include <impinge/physics/fluid_kernels.h>
#include <impinge/physics/solid_kernels.h>
#include <impinge/solver/block_preconditioner.h>
#include <impinge/solver/simulator.h>

#include <algorithm>
#include <array>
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
      /** BDF2 with a history x_{n-1}: the time derivatives use the weights
       * ddt over x_{n+1}, x_n, x_{n-1} (FluidKernels::
       * time_derivative_weights); otherwise (y - y_n) / dt. */
      bool                  bdf2;
      std::array<double, 3> ddt;
      double                rho, lambda, mu, c_p, c_s;
      Tensor<1, dim>        gravity;
    };

    /** Data of one step that the fluid residual needs (doc/fluid.md). */
    struct FluidContext
    {
      double rho_l, rho_g, mu_l, mu_g;
      double sigma;          ///< surface tension [N/m]
      bool   semi_implicit;  ///< capillary stress of phi_n + dt L T_n
      bool   curvature;      ///< balanced force sigma kappa_h grad phi
      bool   density_scaled; ///< weight it with 2 rho / (rho_l + rho_g)
      double epsilon;        ///< interface thickness [m]
      double gamma;          ///< regularisation velocity [m/s]
      double delta;          ///< regularisation of |grad phi| [1/m]
      double pull_delta;     ///< regularisation of the contact-line pull [1/m]
      double pull_factor;    ///< sin theta: the normal part of the pull [-]
      bool   supg;
      double grad_div;   ///< [-]
      double backflow;   ///< [-]
      double p_open;     ///< [Pa]
      bool   do_nothing; ///< open faces hold -p n + mu (grad v) n
      double phi_inflow;
      bool   mesh_rows;  ///< assemble the harmonic mesh equation
      double mesh_scale; ///< rho_l h_f^2 / dt [kg/(m s)]
      double finest_h;   ///< h_f: finest cell edge [m]
      double mesh_chi;   ///< size exponent of the mesh stiffness [-]
      double mesh_beta;  ///< Jacobian exponent of the mesh stiffness [-]
      double mesh_gamma; ///< stretch exponent of the mesh stiffness [-]
      unsigned int velocity_degree;

      template <typename Number>
      Number
      clamp(const Number &phi) const
      {
        return phi < 0. ? Number(0.) : phi > 1. ? Number(1.) : phi;
      }
      template <typename Number>
      Number
      density(const Number &phi) const
      {
        return rho_g + (rho_l - rho_g) * clamp(phi);
      }
      template <typename Number>
      Number
      viscosity(const Number &phi) const
      {
        return mu_g + (mu_l - mu_g) * clamp(phi);
      }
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
      // Filled by evaluate_fluid() only.
      Tensor<2, dim, Number> grad_v;
      Tensor<1, dim, Number> grad_p, grad_phi;
      Tensor<3, dim, Number> hessian_v, hessian_u;
    };

    /** Values and displacement gradient at point @p q from the local DoF
     * values @p x. With statically sized AD numbers, @p x must be the
     * cell's independent variables (x[j] has the derivative e_j, as the
     * Jacobian seeds them): see add_independent(). */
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
            add_independent(f.v[c - Layout::velocity], x[j], j, N);
          else if (c < Layout::pressure)
            {
              add_independent(f.u[c - Layout::displacement], x[j], j, N);
              const Tensor<1, dim> &G = fev.shape_grad(j, q);
              for (unsigned int k = 0; k < dim; ++k)
                add_independent(f.grad_u[c - Layout::displacement][k],
                                x[j],
                                j,
                                G[k]);
            }
          else if (c == Layout::pressure)
            add_independent(f.p, x[j], j, N);
          else
            add_independent(f.phi, x[j], j, N);
        }
      return f;
    }

    /** All fields with gradients (and the Hessians of velocity and
     * displacement if @p hessians); the same condition on @p x as for
     * evaluate(). */
    template <typename Number>
    PointFields<Number>
    evaluate_fluid(const FEValuesBase<dim>         &fev,
                   const std::vector<unsigned int> &component,
                   const std::vector<Number>       &x,
                   const unsigned int               q,
                   const bool                       hessians)
    {
      PointFields<Number> f;
      for (unsigned int j = 0; j < x.size(); ++j)
        {
          const unsigned int    c = component[j];
          const double          N = fev.shape_value(j, q);
          const Tensor<1, dim> &G = fev.shape_grad(j, q);
          if (c < Layout::displacement)
            {
              const unsigned int d = c - Layout::velocity;
              add_independent(f.v[d], x[j], j, N);
              for (unsigned int k = 0; k < dim; ++k)
                add_independent(f.grad_v[d][k], x[j], j, G[k]);
              if (hessians)
                {
                  const Tensor<2, dim> &H = fev.shape_hessian(j, q);
                  for (unsigned int k = 0; k < dim; ++k)
                    for (unsigned int l = 0; l < dim; ++l)
                      add_independent(f.hessian_v[d][k][l], x[j], j, H[k][l]);
                }
            }
          else if (c < Layout::pressure)
            {
              const unsigned int d = c - Layout::displacement;
              add_independent(f.u[d], x[j], j, N);
              for (unsigned int k = 0; k < dim; ++k)
                add_independent(f.grad_u[d][k], x[j], j, G[k]);
              if (hessians)
                {
                  const Tensor<2, dim> &H = fev.shape_hessian(j, q);
                  for (unsigned int k = 0; k < dim; ++k)
                    for (unsigned int l = 0; l < dim; ++l)
                      add_independent(f.hessian_u[d][k][l], x[j], j, H[k][l]);
                }
            }
          else if (c == Layout::pressure)
            {
              add_independent(f.p, x[j], j, N);
              for (unsigned int k = 0; k < dim; ++k)
                add_independent(f.grad_p[k], x[j], j, G[k]);
            }
          else
            {
              add_independent(f.phi, x[j], j, N);
              for (unsigned int k = 0; k < dim; ++k)
                add_independent(f.grad_phi[k], x[j], j, G[k]);
            }
        }
      return f;
    }

    /** Geometry of the ALE map at one point: F, F^{-1}, J. */
    template <typename Number>
    struct ALEGeometry
    {
      Tensor<2, 3, Number> F, Finv;
      Number               J;
    };

    template <typename Number>
    ALEGeometry<Number>
    ale_geometry(const Tensor<2, dim, Number> &grad_u,
                 const Number                 &u_r,
                 const double                  r,
                 const CoordinateSystem        c)
    {
      ALEGeometry<Number> g;
      g.F = SolidKernels::deformation_gradient(
        SolidKernels::lifted_gradient(grad_u, u_r, r, c));
      g.Finv = FluidKernels::inverse_deformation_gradient(g.F);
      g.J    = FluidKernels::jacobian(g.F);
      return g;
    }

    /** dy/dt at t_{n+1}: BDF2 c_0 y + c_1 y_n + c_2 y_{n-1} with the
     * weights of the step, or backward Euler (y - y_n) / dt. */
    template <typename Number>
    Tensor<1, dim, Number>
    time_derivative(const Tensor<1, dim, Number> &y,
                    const Tensor<1, dim>         &y_old,
                    const Tensor<1, dim>         &y_older,
                    const StepContext            &ctx)
    {
      Tensor<1, dim, Number> dy;
      const auto            &c = ctx.ddt;
      for (unsigned int d = 0; d < dim; ++d)
        dy[d] = ctx.bdf2 ?
                  Number(c[0] * y[d] + c[1] * y_old[d] + c[2] * y_older[d]) :
                  Number((y[d] - y_old[d]) / ctx.dt);
      return dy;
    }

    /**
     * Residual of a fluid cell (doc/fluid.md, eqs. (F1)-(F6)): ALE momentum
     * on the reference configuration with SUPG and grad-div terms and the
     * capillary stress, continuity, the conservative phase field (geometry
     * at the midpoint of the step, which keeps it free of mesh-motion
     * errors), and the harmonic mesh equation if the mesh moves with it.
     */
    template <typename Number>
    void
    fluid_cell_residual(const FEValues<dim>               &fev,
                        const std::vector<unsigned int>   &component,
                        const std::vector<Number>         &x,
                        const std::vector<double>         &x_old,
                        const std::vector<double>         &x_older,
                        const std::vector<Tensor<1, dim>> &body_force,
                        const std::vector<double>         &kappa,
                        const std::vector<Tensor<1, dim>> &nodal_normal,
                        const StepContext                 &ctx,
                        const FluidContext                &fc,
                        const double                       cell_h,
                        std::vector<Number>               &R)
    {
      using namespace SolidKernels;
      using namespace FluidKernels;
      using std::sqrt;
      const auto   cs  = ctx.coordinates;
      const bool   axi = cs == CoordinateSystem::axisymmetric;
      const double dt  = ctx.dt;
      const double h   = cell_h / fc.velocity_degree;
      // Mesh stiffness scaled so that the finest cells match the inertia
      // rows rho h_f^2/dt of the solid and the fluid they meet: stiffer rows
      // would turn round-off of the interface displacement into residuals
      // that no relative tolerance can reach.
      const double size_ratio = fc.finest_h / cell_h;
      for (auto &r : R)
        r = 0.;

      for (unsigned int q = 0; q < fev.n_quadrature_points; ++q)
        {
          const Point<dim> &X = fev.quadrature_point(q);
          const double      r = X[0];
          const double      w = fev.JxW(q) * geometric_weight(X, cs);

          const PointFields<Number> now =
            evaluate_fluid(fev, component, x, q, fc.supg);
          const PointFields<double> was =
            evaluate_fluid(fev, component, x_old, q, false);
          const PointFields<double> older =
            ctx.bdf2 ? evaluate(fev, component, x_older, q) :
                       PointFields<double>();

          // Geometry at t_{n+1}, t_n and the midpoint.
          const ALEGeometry<Number> g =
            ale_geometry(now.grad_u, now.u[0], r, cs);
          const ALEGeometry<double> g_old =
            ale_geometry(was.grad_u, was.u[0], r, cs);
          Tensor<2, dim, Number> grad_u_mid;
          for (unsigned int i = 0; i < dim; ++i)
            for (unsigned int j = 0; j < dim; ++j)
              grad_u_mid[i][j] = 0.5 * (now.grad_u[i][j] + was.grad_u[i][j]);
          const ALEGeometry<Number> g_mid = ale_geometry(
            grad_u_mid, Number(0.5 * (now.u[0] + was.u[0])), r, cs);
          const Number mesh_k = fc.mesh_rows ? mesh_stiffness(fc.mesh_scale,
                                                              size_ratio,
                                                              fc.mesh_chi,
                                                              g.J,
                                                              fc.mesh_beta,
                                                              fc.mesh_gamma) :
                                               Number(0.);

          // dv/dt and the convective velocity a = v - w, w = du/dt, of the
          // momentum; the phase field keeps w = (u - u_n)/dt, with which its
          // midpoint geometry conserves volume on a moving mesh.
          const Tensor<1, dim, Number> dv_dt =
            time_derivative(now.v, was.v, older.v, ctx);
          Tensor<1, dim, Number> a =
            time_derivative(now.u, was.u, older.u, ctx);
          for (unsigned int d = 0; d < dim; ++d)
            a[d] = now.v[d] - a[d];
          Tensor<1, dim, Number> a_phi;
          for (unsigned int d = 0; d < dim; ++d)
            a_phi[d] = now.v[d] - (now.u[d] - was.u[d]) / dt;

          const Number               rho = fc.density(now.phi);
          const Number               mu  = fc.viscosity(now.phi);
          const Tensor<2, 3, Number> L =
            product(lifted_gradient(now.grad_v, now.v[0], r, cs), g.Finv);
          const Number                 div_v = L[0][0] + L[1][1] + L[2][2];
          const Tensor<1, dim, Number> grad_x_phi =
            spatial_gradient(g.Finv, now.grad_phi);
          Tensor<2, 3, Number> stress = newtonian_stress(L, now.p, mu);
          // Surface force: in the stress form all of it is in the stress;
          // in the curvature form the stress keeps only the surface
          // viscosity dt L T_n of the semi-implicit treatment.
          Tensor<1, dim, Number> surface_force;
          if (fc.semi_implicit)
            {
              // phi_n on the new geometry: the pressure gradient it must
              // balance is spatial at t_{n+1}.
              const Tensor<1, dim, Number> grad_x_phi_old =
                spatial_gradient(g.Finv, was.grad_phi);
              const Tensor<2, 3, Number> T_old =
                capillary_stress(grad_x_phi_old, fc.sigma, fc.delta, cs);
              stress += semi_implicit_capillary_stress(T_old, L, dt);
              if (fc.curvature)
                {
                  stress -= T_old;
                  surface_force =
                    curvature_force(kappa[q], grad_x_phi_old, fc.sigma);
                  if (fc.density_scaled)
                    surface_force *=
                      density_scaled_weight(was.phi, fc.rho_l, fc.rho_g);
                }
            }
          else if (fc.curvature)
            {
              surface_force = curvature_force(kappa[q], grad_x_phi, fc.sigma);
              if (fc.density_scaled)
                surface_force *=
                  density_scaled_weight(now.phi, fc.rho_l, fc.rho_g);
            }
          else
            stress += capillary_stress(grad_x_phi, fc.sigma, fc.delta, cs);

          // Strong momentum residual for SUPG. The viscous term is the
          // spatial vector Laplacian on the deformed mesh (with the hoop
          // terms at the current radius r_x = r / Finv_zz); the capillary
          // force is not part of it.
          Tensor<1, dim, Number> r_m;
          Number                 speed = 0.;
          Number                 tau   = 0.;
          if (fc.supg)
            {
              const Tensor<1, dim, Number> grad_x_p =
                spatial_gradient(g.Finv, now.grad_p);
              Tensor<1, dim, Number> grad_mu;
              if (now.phi > 0. && now.phi < 1.)
                for (unsigned int k = 0; k < dim; ++k)
                  grad_mu[k] = (fc.mu_l - fc.mu_g) * grad_x_phi[k];
              for (unsigned int d = 0; d < dim; ++d)
                {
                  Number                 conv = 0., strain = 0.;
                  Tensor<1, dim, Number> grad_x_v;
                  for (unsigned int k = 0; k < dim; ++k)
                    {
                      conv += L[d][k] * a[k];
                      strain += (L[d][k] + L[k][d]) * grad_mu[k];
                      grad_x_v[k] = L[d][k];
                    }
                  Number lap = spatial_laplacian(g.Finv,
                                                 now.hessian_v[d],
                                                 grad_x_v,
                                                 now.hessian_u);
                  if (axi)
                    {
                      const Number r_x = r / g.Finv[2][2];
                      lap += L[d][0] / r_x;
                      if (d == 0)
                        lap -= now.v[0] / (r_x * r_x);
                    }
                  r_m[d] = rho * (dv_dt[d] + conv) + grad_x_p[d] - mu * lap -
                           strain - rho * ctx.gravity[d] - body_force[q][d] -
                           surface_force[d];
                }
              speed = sqrt(a * a + 1e-30);
              tau   = supg_tau(rho, mu, speed, h, dt);
            }
          const Number gamma_gd =
            fc.grad_div * (mu + rho * sqrt(a * a + 1e-30) * h);

          // Phase field: midpoint geometry, normal from t_n.
          const Tensor<1, dim, Number> grad_m_phi =
            spatial_gradient(g_mid.Finv, now.grad_phi);
          Tensor<1, dim> n_old;
          {
            Tensor<1, dim> g0;
            for (unsigned int k = 0; k < dim; ++k)
              for (unsigned int m = 0; m < dim; ++m)
                g0[k] += g_old.Finv[m][k] * was.grad_phi[m];
            n_old = -g0 / std::sqrt(g0 * g0 + fc.delta * fc.delta);
          }
          // The recovered normal of the curvature form is smooth along the
          // interface, where the pointwise one of the steep phi_n has
          // grid-scale errors that the regularisation would imprint on the
          // shape. It fades in the tails of the profile as the pointwise one
          // does (recovered_normal_length).
          if (fc.curvature)
            n_old = -nodal_normal[q] *
                    recovered_normal_length(was.phi, fc.delta * fc.epsilon);
          const Tensor<1, dim, Number> flux = regularisation_flux(
            now.phi, grad_m_phi, n_old, fc.gamma, fc.epsilon);

          // Every row is R_i += A N_i + B . Grad N_i with coefficients of
          // the point, formed once here rather than once per row.
          // Momentum, with grad_x psi = Grad psi F^{-1}: the stress, the
          // grad-div term and the SUPG test function (a . grad_x psi)
          // contract with F^{-T} into B_d; the inertia, the body and surface
          // forces and the hoop terms (psi_r / r_x, 1 / r_x = Finv_zz / r)
          // go into A_d.
          const Number                            wJ       = w * g.J;
          const Number                            gd_div_v = gamma_gd * div_v;
          std::array<Number, dim>                 A_v;
          std::array<Tensor<1, dim, Number>, dim> B_v;
          for (unsigned int d = 0; d < dim; ++d)
            {
              Number conv = 0.;
              for (unsigned int k = 0; k < dim; ++k)
                conv += L[d][k] * a[k];
              Tensor<1, dim, Number> S;
              for (unsigned int k = 0; k < dim; ++k)
                S[k] = stress[d][k];
              S[d] += gd_div_v;
              if (fc.supg)
                {
                  const Number t_r = tau * rho * r_m[d];
                  for (unsigned int k = 0; k < dim; ++k)
                    S[k] += t_r * a[k];
                }
              Number A =
                rho * (dv_dt[d] + conv) -
                (rho * ctx.gravity[d] + body_force[q][d] + surface_force[d]);
              if (axi && d == 0)
                A += (stress[2][2] + gd_div_v) * g.Finv[2][2] / r;
              A_v[d] = wJ * A;
              for (unsigned int m = 0; m < dim; ++m)
                {
                  Number b = 0.;
                  for (unsigned int k = 0; k < dim; ++k)
                    b += g.Finv[m][k] * S[k];
                  B_v[d][m] = wJ * b;
                }
            }
          // Mesh equation: JxW k Grad u_d . Grad psi.
          std::array<Tensor<1, dim, Number>, dim> B_u;
          if (fc.mesh_rows)
            for (unsigned int d = 0; d < dim; ++d)
              for (unsigned int k = 0; k < dim; ++k)
                B_u[d][k] = fev.JxW(q) * mesh_k * now.grad_u[d][k];
          // Continuity.
          const Number A_p = -wJ * div_v;
          // Phase field on the midpoint geometry: the time derivative of
          // J phi, the convective and the regularisation flux through
          // grad_m psi = Grad psi F_mid^{-1}.
          const Number A_phi = w * (g.J * now.phi - g_old.J * was.phi) / dt;
          Tensor<1, dim, Number> B_phi;
          {
            Tensor<1, dim, Number> f_m;
            for (unsigned int k = 0; k < dim; ++k)
              f_m[k] = flux[k] - now.phi * a_phi[k];
            for (unsigned int m = 0; m < dim; ++m)
              {
                Number b = 0.;
                for (unsigned int k = 0; k < dim; ++k)
                  b += g_mid.Finv[m][k] * f_m[k];
                B_phi[m] = w * g_mid.J * b;
              }
          }

          for (unsigned int i = 0; i < x.size(); ++i)
            {
              const unsigned int    c = component[i];
              const double          N = fev.shape_value(i, q);
              const Tensor<1, dim> &G = fev.shape_grad(i, q);
              if (c < Layout::displacement)
                {
                  const unsigned int d = c - Layout::velocity;
                  R[i] += A_v[d] * N + B_v[d][0] * G[0] + B_v[d][1] * G[1];
                }
              else if (c < Layout::pressure)
                {
                  if (fc.mesh_rows)
                    {
                      const unsigned int d = c - Layout::displacement;
                      R[i] += B_u[d][0] * G[0] + B_u[d][1] * G[1];
                    }
                }
              else if (c == Layout::pressure)
                R[i] += A_p * N;
              else
                R[i] += A_phi * N + B_phi[0] * G[0] + B_phi[1] * G[1];
            }
        }
    }

    /** The fields, ALE geometry and the spatial area vector at a point of
     * a fluid cell's face: what every fluid face term starts from. */
    template <typename Number>
    struct FluidFacePoint
    {
      double                 w; ///< JxW, times 2 pi r in axisymmetric
      PointFields<Number>    now;
      PointFields<double>    was;
      ALEGeometry<Number>    g;
      Tensor<1, dim, Number> nds; ///< Nanson: n ds = J F^{-T} N dS
    };

    template <typename Number>
    FluidFacePoint<Number>
    fluid_face_point(const FEFaceValues<dim>         &fev,
                     const std::vector<unsigned int> &component,
                     const std::vector<Number>       &x,
                     const std::vector<double>       &x_old,
                     const unsigned int               q,
                     const CoordinateSystem           cs)
    {
      const Point<dim>      &X = fev.quadrature_point(q);
      FluidFacePoint<Number> fp;
      fp.w   = fev.JxW(q) * geometric_weight(X, cs);
      fp.now = evaluate_fluid(fev, component, x, q, false);
      fp.was = evaluate_fluid(fev, component, x_old, q, false);
      fp.g   = ale_geometry(fp.now.grad_u, fp.now.u[0], X[0], cs);
      fp.nds = FluidKernels::spatial_gradient(fp.g.Finv, fev.normal_vector(q));
      fp.nds *= fp.g.J;
      return fp;
    }

    /**
     * Boundary residual of a fluid cell: on open faces the traction
     * -p_open n and the backflow term -beta rho / 2 min(a.n, 0) v; on open
     * and prescribed-velocity faces the convective flux of phi (upwind:
     * phi leaves with the flow and enters as the inflow value).
     */
    template <typename Number>
    void
    fluid_face_residual(const FEFaceValues<dim>         &fev,
                        const std::vector<unsigned int> &component,
                        const std::vector<Number>       &x,
                        const std::vector<double>       &x_old,
                        const std::vector<double>       &x_older,
                        const bool                       open,
                        const StepContext               &ctx,
                        const FluidContext              &fc,
                        std::vector<Number>             &R)
    {
      using namespace FluidKernels;
      for (unsigned int q = 0; q < fev.n_quadrature_points; ++q)
        {
          const FluidFacePoint<Number> fp =
            fluid_face_point(fev, component, x, x_old, q, ctx.coordinates);
          const double                  w   = fp.w;
          const PointFields<Number>    &now = fp.now;
          const PointFields<double>    &was = fp.was;
          const Tensor<1, dim, Number> &nds = fp.nds;
          // Mesh velocity as in the cell: the momentum's (backflow) and the
          // phase field's (its flux).
          const PointFields<double> older =
            ctx.bdf2 ? evaluate(fev, component, x_older, q) :
                       PointFields<double>();
          Tensor<1, dim, Number> a =
            time_derivative(now.u, was.u, older.u, ctx);
          for (unsigned int d = 0; d < dim; ++d)
            a[d] = now.v[d] - a[d];
          Tensor<1, dim, Number> a_phi;
          for (unsigned int d = 0; d < dim; ++d)
            a_phi[d] = now.v[d] - (now.u[d] - was.u[d]) / ctx.dt;
          const Number flow   = a_phi * nds;
          const Number phi_b  = flow > 0. ? now.phi : Number(fc.phi_inflow);
          const Number rho    = fc.density(now.phi);
          const Number a_n    = a * nds;
          const Number inflow = a_n < 0. ? a_n : Number(0.);
          // Do-nothing: sigma n = -p_open n + mu (grad v)^T n, so the
          // transposed half of the viscous flux is removed on the face.
          Tensor<1, dim, Number> transposed_flux;
          if (open && fc.do_nothing)
            {
              const Tensor<2, 3, Number> L = product(
                SolidKernels::lifted_gradient(now.grad_v,
                                              now.v[0],
                                              fev.quadrature_point(q)[0],
                                              ctx.coordinates),
                fp.g.Finv);
              const Number mu = fc.viscosity(now.phi);
              for (unsigned int d = 0; d < dim; ++d)
                for (unsigned int j = 0; j < dim; ++j)
                  transposed_flux[d] += mu * L[j][d] * nds[j];
            }
          for (unsigned int i = 0; i < x.size(); ++i)
            {
              const unsigned int c = component[i];
              const double       N = fev.shape_value(i, q);
              if (c < Layout::displacement && open)
                {
                  const unsigned int d = c - Layout::velocity;
                  R[i] += w *
                          (fc.p_open * nds[d] - transposed_flux[d] -
                           0.5 * fc.backflow * rho * inflow * now.v[d]) *
                          N;
                }
              else if (c == Layout::phase_field)
                R[i] += w * phi_b * flow * N;
            }
        }
    }

    /**
     * Capillary traction on a face that a fluid cell shares with the solid,
     * for the curvature form: T n ds with the capillary stress T of the
     * phase field that the body force uses, under the contact-angle
     * condition (sigma |grad_t phi| n, see below). The curvature form is the
     * stress form integrated by parts, -div T = -sigma kappa grad phi in
     * the cells plus T n on the boundary; on walls the velocity is held and
     * the term does nothing, but on the fluid-solid interface it is the
     * pull of the contact line on the solid, which balances the Laplace
     * pressure on the wetted area.
     */
    template <typename Number>
    void
    capillary_face_residual(const FEFaceValues<dim>         &fev,
                            const std::vector<unsigned int> &component,
                            const std::vector<Number>       &x,
                            const std::vector<double>       &x_old,
                            const StepContext               &ctx,
                            const FluidContext              &fc,
                            std::vector<Number>             &R)
    {
      using namespace FluidKernels;
      using std::sqrt;
      for (unsigned int q = 0; q < fev.n_quadrature_points; ++q)
        {
          const FluidFacePoint<Number> fp =
            fluid_face_point(fev, component, x, x_old, q, ctx.coordinates);
          const Tensor<1, dim, Number> &nds = fp.nds;
          const double                  w   = fp.w;
          const Tensor<1, dim, Number>  grad_x_phi =
            fc.semi_implicit ? spatial_gradient(fp.g.Finv, fp.was.grad_phi) :
                                spatial_gradient(fp.g.Finv, fp.now.grad_phi);
          // The 90 degree contact angle makes grad phi tangent to the
          // substrate, and T n = sigma |grad phi| n: the pull of the
          // contact line, normal to the face. It is evaluated with the
          // tangential part g_t of the face gradient, whose normal part is
          // the one-sided difference of the adjacent cell, not the
          // contact-angle condition (with g itself, T n = sigma (|g| n -
          // g (g.n)/|g|) pulled 1.5 % less than sigma 2 pi R on the
          // sessile drop), and as |g_t|^2 / |g_t|_delta, without the
          // isotropic sigma delta I that the regularised |grad phi|_delta
          // leaves where phi is flat: divergence-free in the cells, where
          // the curvature form has no such term, it would load the whole
          // face with sigma delta (and |g_t|_delta - delta still with
          // sigma delta over the band, 1 % of the pull). Its own
          // regularisation is far smaller than delta (contact_line_pull).
          Tensor<1, dim, Number> n_hat = nds;
          n_hat /= sqrt(nds * nds);
          Tensor<1, dim, Number> g_t = grad_x_phi;
          const Number           g_n = grad_x_phi * n_hat;
          for (unsigned int k = 0; k < dim; ++k)
            g_t[k] -= g_n * n_hat[k];
          // With the contact angle theta the interface meets the face at
          // theta and |g_t| is |grad phi| sin theta, so that sigma |g_t|
          // integrates to sigma along the face whatever theta; the normal
          // part of the line force is sigma sin theta. Its tangential part,
          // sigma cos theta, is Young's balance with the solid's surface
          // energies, which the model does not carry: the solid takes the
          // normal part only.
          Number pull =
            fc.pull_factor * contact_line_pull(g_t, fc.sigma, fc.pull_delta);
          // The density-scaled force has the pull sigma w(phi) |grad_t phi|,
          // whose integral along the face is sigma again.
          if (fc.density_scaled)
            pull *=
              fc.semi_implicit ?
                Number(density_scaled_weight(fp.was.phi, fc.rho_l, fc.rho_g)) :
                density_scaled_weight(fp.now.phi, fc.rho_l, fc.rho_g);
          for (unsigned int i = 0; i < x.size(); ++i)
            if (component[i] < Layout::displacement)
              {
                const unsigned int d = component[i] - Layout::velocity;
                const Number       t = pull * nds[d];
                R[i] += w * t * fev.shape_value(i, q);
              }
        }
    }

    /**
     * Residual of a solid cell (doc/formulation.md, eqs. (S4)-(S6)):
     * momentum rows tested with the velocity shape functions, kinematic rows
     * tested with the displacement shape functions. The pressure and phase
     * field DoFs of solid cells that touch no fluid cell are constrained to
     * zero (Simulator::make_constraints()); those on the interface belong to
     * the fluid rows.
     */
    template <typename Number>
    void
    solid_cell_residual(const FEValues<dim>               &fev,
                        const std::vector<unsigned int>   &component,
                        const std::vector<Number>         &x,
                        const std::vector<double>         &x_old,
                        const std::vector<double>         &x_older,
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
          const PointFields<double> older =
            ctx.bdf2 ? evaluate(fev, component, x_older, q) :
                       PointFields<double>();
          const Tensor<1, dim, Number> dv_dt =
            time_derivative(now.v, was.v, older.v, ctx);
          const Tensor<1, dim, Number> du_dt =
            time_derivative(now.u, was.u, older.u, ctx);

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

          // Rows as R_i += A N_i + B . Grad N_i, coefficients formed once
          // per point: momentum A_d = w (rho dv_d/dt - b_d + P_zz / r for
          // d = r), B_d = w P_d; kinematic A_d = w rho (du_d/dt - v_d).
          std::array<Number, dim>                 A_v, A_u;
          std::array<Tensor<1, dim, Number>, dim> B_v;
          for (unsigned int d = 0; d < dim; ++d)
            {
              Number A = -b[d];
              if (!ctx.quasi_static)
                A += ctx.rho * dv_dt[d];
              if (axi && d == 0)
                A += P[2][2] / r;
              A_v[d] = w * A;
              for (unsigned int k = 0; k < dim; ++k)
                B_v[d][k] = w * P[d][k];
              A_u[d] = w * ctx.rho * (du_dt[d] - v_eff[d]);
            }

          for (unsigned int i = 0; i < x.size(); ++i)
            {
              const unsigned int    c = component[i];
              const double          N = fev.shape_value(i, q);
              const Tensor<1, dim> &G = fev.shape_grad(i, q);
              if (c < Layout::displacement)
                {
                  const unsigned int d = c - Layout::velocity;
                  R[i] += A_v[d] * N + B_v[d][0] * G[0] + B_v[d][1] * G[1];
                }
              else if (c < Layout::pressure)
                R[i] += A_u[c - Layout::displacement] * N;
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

    /** The boundary faces of a cell whose id is in @p first or @p second,
     * as (face index, id in @p first). */
    template <typename CellIterator>
    std::vector<std::pair<unsigned int, bool>>
    boundary_faces(const CellIterator                         &cell,
                   const std::set<dealii::types::boundary_id> &first,
                   const std::set<dealii::types::boundary_id> &second)
    {
      std::vector<std::pair<unsigned int, bool>> faces;
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          {
            const auto id = cell->face(f)->boundary_id();
            if (first.count(id))
              faces.emplace_back(f, true);
            else if (second.count(id))
              faces.emplace_back(f, false);
          }
      return faces;
    }

    /** The faces of a solid cell that carry a traction or a dashpot, as
     * (face index, absorbing). */
    template <typename CellIterator>
    std::vector<std::pair<unsigned int, bool>>
    loaded_faces(const CellIterator                   &cell,
                 const Parameters::BoundaryConditions &bc)
    {
      return boundary_faces(cell, bc.absorbing, bc.traction);
    }

    /** The faces of a fluid cell with fluid face terms, as (face index,
     * open): open boundaries and prescribed-velocity inflow. */
    template <typename CellIterator>
    std::vector<std::pair<unsigned int, bool>>
    fluid_faces(const CellIterator                   &cell,
                const Parameters::BoundaryConditions &bc)
    {
      return boundary_faces(cell, bc.open, bc.prescribed);
    }

    /**
     * Cell matrices of the Cahouet-Chabard Schur complement approximation
     * (doc/solver.md): the pressure mass weighted with 1/(mu + gamma_gd) and
     * the pressure Laplacian weighted with 1/rho, with a Nitsche-like
     * penalty on open faces where the pressure is given.
     */
    template <typename CellIterator>
    void
    schur_cell_matrices(const FEValues<dim>             &fev,
                        const std::vector<unsigned int> &p_local,
                        const std::vector<double>       &x,
                        const std::vector<unsigned int> &component,
                        const FluidContext              &fc,
                        const double                     cell_h,
                        const std::vector<std::pair<unsigned int, bool>> &faces,
                        const CellIterator                               &cell,
                        FEFaceValues<dim>                                &ffev,
                        const StepContext                                &ctx,
                        FullMatrix<double>                               &mass,
                        FullMatrix<double> &laplace)
    {
      const auto         cs = ctx.coordinates;
      const unsigned int np = p_local.size();
      const double       h  = cell_h / fc.velocity_degree;
      for (unsigned int q = 0; q < fev.n_quadrature_points; ++q)
        {
          const Point<dim>         &X = fev.quadrature_point(q);
          const PointFields<double> f =
            evaluate_fluid(fev, component, x, q, false);
          const ALEGeometry<double> g =
            ale_geometry(f.grad_u, f.u[0], X[0], cs);
          const double w      = fev.JxW(q) * geometric_weight(X, cs) * g.J;
          const double rho    = fc.density(f.phi);
          const double mu     = fc.viscosity(f.phi);
          const double nu_eff = mu + fc.grad_div * (mu + rho * f.v.norm() * h);
          for (unsigned int a = 0; a < np; ++a)
            {
              const Tensor<1, dim> ga =
                FluidKernels::spatial_gradient(g.Finv,
                                               fev.shape_grad(p_local[a], q));
              const double Na = fev.shape_value(p_local[a], q);
              for (unsigned int b = 0; b < np; ++b)
                {
                  const Tensor<1, dim> gb = FluidKernels::spatial_gradient(
                    g.Finv, fev.shape_grad(p_local[b], q));
                  mass(a, b) +=
                    w * Na * fev.shape_value(p_local[b], q) / nu_eff;
                  laplace(a, b) += w * (ga * gb) / rho;
                }
            }
        }
      for (const auto &[f, open] : faces)
        if (open)
          {
            ffev.reinit(cell, f);
            for (unsigned int q = 0; q < ffev.n_quadrature_points; ++q)
              {
                const PointFields<double> fq =
                  evaluate_fluid(ffev, component, x, q, false);
                const double w =
                  ffev.JxW(q) * geometric_weight(ffev.quadrature_point(q), cs);
                const double penalty = 10. / (fc.density(fq.phi) * cell_h);
                for (unsigned int a = 0; a < np; ++a)
                  for (unsigned int b = 0; b < np; ++b)
                    laplace(a, b) += w * penalty *
                                     ffev.shape_value(p_local[a], q) *
                                     ffev.shape_value(p_local[b], q);
              }
          }
    }

    /** The fluid data of a step; @p epsilon, @p gamma and @p coarse_h are
     * set by the simulator (interface thickness, mobility, coarse edge). */
    FluidContext
    make_fluid_context(const Parameters::All &prm,
                       const double           dt,
                       const double           epsilon,
                       const double           gamma,
                       const double           coarse_h)
    {
      const auto  &f = prm.fluid;
      FluidContext c;
      c.rho_l           = f.liquid_density;
      c.rho_g           = f.gas_density;
      c.mu_l            = f.liquid_viscosity;
      c.mu_g            = f.gas_viscosity;
      c.sigma           = f.surface_tension;
      c.semi_implicit   = f.semi_implicit_surface_tension;
      c.curvature       = f.curvature_form();
      c.density_scaled  = f.curvature_form() && f.density_scaled_surface_force;
      c.epsilon         = epsilon;
      c.gamma           = gamma;
      c.delta           = 1e-3 / epsilon;
      c.pull_delta      = 1e-6 / epsilon;
      c.pull_factor     = f.contact_angle_sine();
      c.supg            = f.supg;
      c.grad_div        = f.grad_div;
      c.backflow        = f.backflow;
      c.p_open          = prm.boundary_conditions.open_pressure;
      c.do_nothing      = prm.boundary_conditions.open_form == "do-nothing";
      c.phi_inflow      = f.inflow_phase_field;
      c.mesh_rows       = f.mesh_motion == "harmonic";
      c.finest_h        = coarse_h / std::pow(2., prm.refinement.max_level);
      c.mesh_scale      = f.liquid_density / dt * c.finest_h * c.finest_h;
      c.mesh_chi        = f.mesh_size_exponent;
      c.mesh_beta       = f.mesh_jacobian_exponent;
      c.mesh_gamma      = f.mesh_stretch_exponent;
      c.velocity_degree = prm.finite_elements.velocity_degree;
      return c;
    }



    StepContext
    make_context(const Parameters::All &prm,
                 const double           dt,
                 const double           dt_old)
    {
      StepContext c;
      c.bdf2 = prm.time_stepping.scheme == TimeScheme::bdf2 && dt_old > 0.;
      c.ddt  = FluidKernels::time_derivative_weights(dt, c.bdf2 ? dt_old : 0.);
      c.coordinates  = prm.geometry.coordinate_system;
      c.scheme       = prm.time_stepping.scheme;
      c.quasi_static = prm.time_stepping.quasi_static;
      c.theta        = prm.time_stepping.implicit_weight();
      c.dt           = dt;
      c.rho          = prm.solid.density;
      c.lambda       = prm.solid.lambda();
      c.mu           = prm.solid.mu();
      c.c_p          = prm.solid.p_wave_speed();
      c.c_s          = prm.solid.s_wave_speed();
      c.gravity      = prm.physics.gravity;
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
    const StepContext  ctx = make_context(prm, dt, previous_dt);
    const FluidContext fc  = make_fluid_context(
      prm, dt, interface_thickness, mobility, coarse_cell_edge);
    const auto &bc = prm.boundary_conditions;
    // The Schur-complement matrices serve the block preconditioner only.
    const bool pressure_matrices =
      with_matrix && has_fluid && prm.linear_solver.method != "direct";

    if (with_matrix)
      {
        system_matrix                = 0.;
        jacobian_reusable            = false;
        direct_factorization_current = false;
      }
    system_rhs = 0.;
    if (pressure_matrices)
      {
        pressure_mass    = 0.;
        pressure_laplace = 0.;
      }

    const QGauss<dim>     quadrature(fe.degree + 1);
    const QGauss<dim - 1> face_quadrature(fe.degree + 1);
    FEValues<dim>         fev(mapping,
                      fe,
                      quadrature,
                      update_values | update_gradients |
                        update_quadrature_points | update_JxW_values);
    FEValues<dim>         fluid_fev(mapping,
                            fe,
                            quadrature,
                            update_values | update_gradients |
                              (prm.fluid.supg ? update_hessians :
                                                        update_default) |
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

    // The displacement shape function at the support point of each
    // velocity shape function (same component, same base index): the
    // interface work pairs the velocity rows with the displacement increment.
    std::vector<unsigned int> u_of(n, numbers::invalid_unsigned_int);
    for (unsigned int i = 0; i < n; ++i)
      if (component[i] < Layout::displacement)
        for (unsigned int j = 0; j < n; ++j)
          if (component[j] == component[i] + Layout::displacement &&
              fe.system_to_component_index(j).second ==
                fe.system_to_component_index(i).second)
            u_of[i] = j;
    // The displacement DoFs of a cell, and the derivative slots of the
    // other DoFs when the displacement is held constant (linearize below).
    std::vector<unsigned int> u_local;
    std::vector<int>          reduced_slots(n, -1);
    unsigned int              n_free = 0;
    for (unsigned int i = 0; i < n; ++i)
      if (component[i] >= Layout::displacement &&
          component[i] < Layout::pressure)
        u_local.push_back(i);
      else
        reduced_slots[i] = n_free++;
    const unsigned int n_reduced_slots = n == 44 ? 26 : n == 24 ? 16 : 0;
    // The slots of the phase field alone, for a cell on which v, u and p are
    // all fixed (a prescribed velocity): the transport of phi; and the
    // local index of each phase-field DoF.
    std::vector<int>          phi_slots(n, -1);
    std::vector<unsigned int> phi_local;
    unsigned int              n_phi = 0;
    for (unsigned int i = 0; i < n; ++i)
      if (component[i] == Layout::phase_field)
        {
          phi_slots[i] = n_phi++;
          phi_local.push_back(i);
        }

    const bool track_loads =
      !with_matrix && (has_solid || !prm.output.force_ids.empty());
    InterfaceLoads loads;

    // The pressure shape functions of a cell, for the Schur complement
    // matrices of the preconditioner.
    std::vector<unsigned int> p_local;
    for (unsigned int i = 0; i < n; ++i)
      if (component[i] == Layout::pressure)
        p_local.push_back(i);
    const unsigned int np = p_local.size();
    FullMatrix<double> cell_mass(np, np), cell_laplace(np, np);
    std::vector<types::global_dof_index> p_dofs(np);

    std::vector<types::global_dof_index> local_dofs(n);
    std::vector<double>                  x(n), x_old(n), x_older(n);
    std::vector<double> current_values, old_values, older_values;
    relevant_values(current, current_values);
    relevant_values(old, old_values);
    if (ctx.bdf2)
      relevant_values(older, older_values);
    Vector<double>              cell_rhs(n);
    FullMatrix<double>          cell_matrix(n, n);
    std::vector<double>         R(n);
    std::vector<Tensor<1, dim>> body(quadrature.size());
    std::vector<double>         kappa(quadrature.size(), 0.);
    std::vector<Tensor<1, dim>> nodal_normal(quadrature.size());
    std::vector<double>         kappa_nodes(phi_local.size());
    std::vector<Tensor<1, dim>> normal_nodes(phi_local.size());
    std::vector<Tensor<1, dim>> face_traction(face_quadrature.size());

    // The mesh equation is tested with functions that vanish on the
    // fluid-solid interface, whose displacement rows are the solid's
    // kinematic equation. A fluid cell's own interface rows are dropped in
    // cell_residual; but a hanging node of the fluid beside the interface
    // (where the fluid cells along it change level) passes its mesh row on
    // to its masters, and those on the interface would sum it with their
    // kinematic rows, leaving v there unrelated to du/dt. This withdraws
    // that share, w (row i) for each interface master m of a constrained
    // mesh DoF i with weight w, in the matrix and in the right-hand side,
    // with the inhomogeneous columns that the distribution moved to the
    // right-hand side.
    std::vector<types::global_dof_index> share_rows;
    FullMatrix<double>                   share_matrix;
    Vector<double>                       share_rhs;
    const auto                           withdraw_interface_share =
      [&](const AffineConstraints<double> &c, const bool matrix) {
        share_rows.clear();
        std::vector<std::pair<unsigned int, std::pair<unsigned int, double>>>
          shares; // (local i, (share row, w))
        for (unsigned int i = 0; i < n; ++i)
          {
            if (component[i] < Layout::displacement ||
                component[i] >= Layout::pressure)
              continue;
            const auto *line = c.get_constraint_entries(local_dofs[i]);
            if (line == nullptr)
              continue;
            for (const auto &[m, w] : *line)
              if (locally_relevant.is_element(m) &&
                  solid_dof[locally_relevant.index_within_set(m)])
                {
                  const auto it =
                    std::find(share_rows.begin(), share_rows.end(), m);
                  const unsigned int k = it - share_rows.begin();
                  if (it == share_rows.end())
                    share_rows.push_back(m);
                  shares.push_back({i, {k, w}});
                }
          }
        if (share_rows.empty())
          return;
        share_rhs.reinit(share_rows.size());
        if (matrix)
          share_matrix.reinit(share_rows.size(), n);
        for (const auto &[i, kw] : shares)
          {
            const auto [k, w] = kw;
            share_rhs[k] -= w * cell_rhs[i];
            if (matrix)
              for (unsigned int j = 0; j < n; ++j)
                {
                  share_matrix(k, j) -= w * cell_matrix(i, j);
                  if (c.is_inhomogeneously_constrained(local_dofs[j]))
                    share_rhs[k] += w * cell_matrix(i, j) *
                                    c.get_inhomogeneity(local_dofs[j]);
                }
          }
        c.distribute_local_to_global(share_rhs, share_rows, system_rhs);
        if (matrix)
          c.distribute_local_to_global(share_matrix,
                                       share_rows,
                                       local_dofs,
                                       system_matrix);
      };

    for (const auto &cell : dofs.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        const bool     solid = Geometry::is_solid(cell);
        FEValues<dim> &cv    = solid ? fev : fluid_fev;
        cv.reinit(cell);
        cell->get_dof_indices(local_dofs);
        const unsigned int *relevant = relevant_dofs_of(cell);
        for (unsigned int i = 0; i < n; ++i)
          {
            x[i]     = current_values[relevant[i]];
            x_old[i] = old_values[relevant[i]];
          }
        if (ctx.bdf2)
          for (unsigned int i = 0; i < n; ++i)
            x_older[i] = older_values[relevant[i]];
        weighted_values(body_force.get(),
                        cv.get_quadrature_points(),
                        current_time,
                        current_time + dt,
                        solid ? ctx.theta : 1.,
                        body);

        if (!solid && fc.curvature)
          {
            // The nodal values are read once per cell: an entry of a
            // ghosted Trilinos vector is found by a search of its map.
            for (unsigned int a = 0; a < phi_local.size(); ++a)
              {
                const auto dof = local_dofs[phi_local[a]];
                kappa_nodes[a] = curvature(dof);
                for (unsigned int d = 0; d < dim; ++d)
                  normal_nodes[a][d] = interface_normal[d](dof);
              }
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                kappa[q]        = 0.;
                nodal_normal[q] = 0.;
                for (unsigned int a = 0; a < phi_local.size(); ++a)
                  {
                    const double N = fluid_fev.shape_value(phi_local[a], q);
                    kappa[q] += kappa_nodes[a] * N;
                    nodal_normal[q] += N * normal_nodes[a];
                  }
              }
          }

        // Boundary faces of this cell that carry boundary terms.
        const auto faces =
          solid ? loaded_faces(cell, bc) : fluid_faces(cell, bc);
        const double cell_h = cell->minimum_vertex_distance();

        // The residual of the cell and its boundary faces, for any number
        // type: double for residual-only passes, AD numbers for the Jacobian.
        const auto cell_residual = [&](const auto &xs, auto &Rs) {
          if (solid)
            solid_cell_residual(
              fev, component, xs, x_old, x_older, body, ctx, Rs);
          else
            fluid_cell_residual(fluid_fev,
                                component,
                                xs,
                                x_old,
                                x_older,
                                body,
                                kappa,
                                nodal_normal,
                                ctx,
                                fc,
                                cell_h,
                                Rs);
          if (!solid && fc.curvature && has_solid)
            for (const auto f : cell->face_indices())
              if (!cell->at_boundary(f) &&
                  Geometry::is_solid(cell->neighbor(f)))
                {
                  ffev.reinit(cell, f);
                  capillary_face_residual(
                    ffev, component, xs, x_old, ctx, fc, Rs);
                }
          for (const auto &[f, flag] : faces)
            {
              ffev.reinit(cell, f);
              if (!solid)
                fluid_face_residual(
                  ffev, component, xs, x_old, x_older, flag, ctx, fc, Rs);
              else
                {
                  if (!flag)
                    weighted_values(traction.get(),
                                    ffev.get_quadrature_points(),
                                    current_time,
                                    current_time + dt,
                                    ctx.theta,
                                    face_traction);
                  solid_face_residual(
                    ffev, component, xs, x_old, face_traction, flag, ctx, Rs);
                }
            }
          // The displacement rows of the fluid-solid interface are the
          // solid's kinematic equation: the mesh equation stays out.
          if (!solid && has_solid)
            for (unsigned int i = 0; i < n; ++i)
              if (component[i] >= Layout::displacement &&
                  component[i] < Layout::pressure && solid_dof[relevant[i]])
                Rs[i] = 0.;
        };

        // With AD numbers of type AD the derivatives of the residual are
        // the exact cell Jacobian. With @p slots the DoFs of slot -1 are
        // held constant: their columns are left zero.
        const auto linearize = [&](auto ad_zero, const int *slots) {
          using AD = decltype(ad_zero);
          // A statically sized number's size() is its number of slots.
          const unsigned int m = slots ? ad_zero.size() : n;
          std::vector<AD>    xa(n), Ra(n);
          for (unsigned int i = 0; i < n; ++i)
            {
              const int s = slots ? slots[i] : static_cast<int>(i);
              xa[i]       = s >= 0 ? AD(m, s, x[i]) : AD(x[i]);
            }
          {
            const ScopedIndependentSlots scope(slots);
            cell_residual(xa, Ra);
          }
          for (unsigned int i = 0; i < n; ++i)
            {
              cell_rhs[i] = -Ra[i].val();
              for (unsigned int j = 0; j < n; ++j)
                {
                  const int s       = slots ? slots[j] : static_cast<int>(j);
                  cell_matrix(i, j) = s >= 0 ? Ra[i].dx(s) : 0.;
                }
            }
        };

        if (with_matrix)
          {
            // Statically sized AD numbers for the default elements
            // (Q2/Q2/Q1/Q1: 44 DoFs per cell; all Q1: 24), dynamically
            // sized ones otherwise. A fluid cell whose displacement DoFs
            // are all fixed at zero (a fixed mesh) is linearised in the
            // other fields only (26 or 16 slots), one whose v and p are
            // fixed too in phi only (4 slots).
            // Fixed: constrained with no entries, so the distribution
            // writes nothing into its row or column. Held at zero change
            // (fixed and homogeneous): the columns of such a DoF meet only
            // a zero increment, so they need no derivative slot.
            const auto fixed = [&](const unsigned int i) {
              const auto *entries = cm.get_constraint_entries(local_dofs[i]);
              return entries != nullptr && entries->empty();
            };
            const auto held = [&](const unsigned int i) {
              return fixed(i) &&
                     !cm.is_inhomogeneously_constrained(local_dofs[i]);
            };
            // The pattern of a fixed mesh (Simulator::fixed_mesh_pattern())
            // has no displacement couplings but the diagonal: this
            // assembly's constraints must fix those DoFs as well, or the
            // distribution would write outside the pattern.
            AssertThrow(solid || !fixed_mesh_pattern(local_dofs) ||
                          std::all_of(u_local.begin(), u_local.end(), fixed),
                        ExcMessage("A fluid cell whose displacement DoFs the "
                                   "Newton constraints fix, and whose "
                                   "sparsity pattern therefore has no "
                                   "displacement couplings, is assembled "
                                   "with constraints that leave one free."));
            const bool fixed_mesh =
              !solid && n_free == n_reduced_slots &&
              std::all_of(u_local.begin(), u_local.end(), held);
            // With v and p held as well only phi's columns remain.
            bool phi_only = fixed_mesh && n_phi == 4;
            for (unsigned int i = 0; i < n && phi_only; ++i)
              phi_only = phi_slots[i] >= 0 || held(i);
            fixed_mesh_linearizations += fixed_mesh ? 1 : 0;
            if (phi_only)
              linearize(Sacado::Fad::SFad<double, 4>(), phi_slots.data());
            else if (fixed_mesh && n == 44)
              linearize(Sacado::Fad::SFad<double, 26>(), reduced_slots.data());
            else if (fixed_mesh && n == 24)
              linearize(Sacado::Fad::SFad<double, 16>(), reduced_slots.data());
            else if (n == 44)
              linearize(Sacado::Fad::SFad<double, 44>(), nullptr);
            else if (n == 24)
              linearize(Sacado::Fad::SFad<double, 24>(), nullptr);
            else
              linearize(ADNumber(), nullptr);
            // The sparsity pattern leaves these out (setup_dofs()), unless
            // the row or column is fixed.
            for (const auto &[i, j] : uncoupled_entries[solid ? 1 : 0])
              AssertThrow(cell_matrix(i, j) == 0. || fixed(i) || fixed(j),
                          ExcMessage("The cell Jacobian couples DoFs that "
                                     "the sparsity pattern leaves apart "
                                     "(Simulator::make_cell_couplings()): "
                                     "component " +
                                     std::to_string(component[i]) +
                                     " on component " +
                                     std::to_string(component[j]) +
                                     (solid ? " in a solid cell." :
                                              " in a fluid cell.")));
            cm.distribute_local_to_global(
              cell_matrix, cell_rhs, local_dofs, system_matrix, system_rhs);
            if (!solid && has_solid)
              withdraw_interface_share(cm, true);
            if (pressure_matrices)
              {
                for (unsigned int a = 0; a < np; ++a)
                  p_dofs[a] =
                    local_dofs[p_local[a]] -
                    owned_partitioning[Layout::velocity_block].size() -
                    owned_partitioning[Layout::displacement_block].size();
                cell_mass    = 0.;
                cell_laplace = 0.;
                if (!solid)
                  schur_cell_matrices(fluid_fev,
                                      p_local,
                                      x,
                                      component,
                                      fc,
                                      cell_h,
                                      faces,
                                      cell,
                                      ffev,
                                      ctx,
                                      cell_mass,
                                      cell_laplace);
                pressure_constraints.distribute_local_to_global(cell_mass,
                                                                p_dofs,
                                                                pressure_mass);
                pressure_constraints.distribute_local_to_global(
                  cell_laplace, p_dofs, pressure_laplace);
              }
          }
        else
          {
            cell_residual(x, R);
            for (unsigned int i = 0; i < n; ++i)
              cell_rhs[i] = -R[i];
            if (track_loads)
              for (unsigned int i = 0; i < n; ++i)
                if (component[i] < Layout::displacement)
                  {
                    const char         kind = load_dof[relevant[i]];
                    const unsigned int d    = component[i];
                    if ((kind & LoadDof::interface) && solid)
                      {
                        loads.on_solid[d] += R[i];
                        if (u_of[i] != numbers::invalid_unsigned_int)
                          loads.work_increment +=
                            R[i] * (x[u_of[i]] - x_old[u_of[i]]);
                      }
                    else if (kind & LoadDof::interface)
                      loads.from_fluid[d] -= R[i];
                    if ((kind & LoadDof::support) && solid)
                      loads.support[d] += R[i];
                    // A DoF on both (where a beam meets its support) counts
                    // once, with the interface.
                    if ((kind & LoadDof::force_boundary) &&
                        !(kind & LoadDof::interface) && !solid)
                      loads.on_boundaries[d] -= R[i];
                  }
            newton_constraints.distribute_local_to_global(cell_rhs,
                                                          local_dofs,
                                                          system_rhs);
            if (!solid && has_solid)
              withdraw_interface_share(newton_constraints, false);
          }
      }

    if (with_matrix)
      system_matrix.compress(VectorOperation::add);
    if (pressure_matrices)
      {
        pressure_mass.compress(VectorOperation::add);
        pressure_laplace.compress(VectorOperation::add);
      }
    system_rhs.compress(VectorOperation::add);
    if (track_loads)
      {
        // One reduction for all of them.
        std::array<double, 4 * dim + 1> sums;
        for (unsigned int d = 0; d < dim; ++d)
          {
            sums[d]           = loads.on_solid[d];
            sums[dim + d]     = loads.from_fluid[d];
            sums[2 * dim + d] = loads.support[d];
            sums[3 * dim + d] = loads.on_boundaries[d];
          }
        sums[4 * dim] = loads.work_increment;
        MPI_Allreduce(MPI_IN_PLACE,
                      sums.data(),
                      sums.size(),
                      MPI_DOUBLE,
                      MPI_SUM,
                      mpi_communicator);
        for (unsigned int d = 0; d < dim; ++d)
          {
            interface_loads.on_solid[d]      = sums[d];
            interface_loads.from_fluid[d]    = sums[dim + d];
            interface_loads.support[d]       = sums[2 * dim + d];
            interface_loads.on_boundaries[d] = sums[3 * dim + d];
          }
        interface_loads.work_increment = sums[4 * dim];
      }
    return system_rhs.l2_norm();
  }


  void
  Simulator::integrate_boundary_power(const double dt,
                                      double      &external_power,
                                      double      &absorbed_power) const
  {
    const StepContext                ctx = make_context(prm, dt, previous_dt);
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
    const FEValuesExtractors::Vector displacement(Layout::displacement);
    // The rate at which a load does work over the step is the one that
    // takes the solid from u_n to u_{n+1}: the theta-weighted velocity of
    // the theta and midpoint schemes, whose kinematics are
    // u_{n+1} - u_n = dt (theta v_{n+1} + (1 - theta) v_n), and
    // (u_{n+1} - u_n)/dt with BDF2, where dt v_{n+1} differs from the
    // increment by (u_{n+1} - 2 u_n + u_{n-1})/2 (equal steps). Booked with
    // dt v_{n+1} instead, the work of a steady load f after step n would be
    // off by the telescoped sum f (u_{n+1} - u_n - (u_1 - u_0))/2: first
    // order in dt, and read as an energy gain or loss of the scheme.
    const bool by_increment =
      ctx.scheme == TimeScheme::bdf2 && !ctx.quasi_static;
    std::vector<Tensor<1, dim>> v_new(quadrature.size()),
      v_old(quadrature.size()), u_new(quadrature.size()),
      u_old(quadrature.size());
    std::vector<Tensor<1, dim>> body(quadrature.size());
    std::vector<Tensor<1, dim>> fv_new(face_quadrature.size()),
      fv_old(face_quadrature.size()), fu_new(face_quadrature.size()),
      fu_old(face_quadrature.size()), t(face_quadrature.size());
    std::vector<double> values_new(fe.n_dofs_per_cell()),
      values_old(fe.n_dofs_per_cell());
    const ArrayView<double> view_new = make_array_view(values_new),
                            view_old = make_array_view(values_old);

    double ext = 0., abs = 0.;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && Geometry::is_solid(cell))
        {
          fev.reinit(cell);
          // Read once per cell: an entry of a ghosted Trilinos vector is
          // found by a search of its map.
          cell->get_dof_values(current, values_new.begin(), values_new.end());
          cell->get_dof_values(old, values_old.begin(), values_old.end());
          fev[velocity].get_function_values_from_local_dof_values(view_new,
                                                                  v_new);
          fev[velocity].get_function_values_from_local_dof_values(view_old,
                                                                  v_old);
          if (by_increment)
            {
              fev[displacement].get_function_values_from_local_dof_values(
                view_new, u_new);
              fev[displacement].get_function_values_from_local_dof_values(
                view_old, u_old);
            }
          weighted_values(body_force.get(),
                          fev.get_quadrature_points(),
                          current_time,
                          current_time + dt,
                          ctx.theta,
                          body);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const Tensor<1, dim> rate =
                by_increment ?
                  (u_new[q] - u_old[q]) / dt :
                  ctx.theta * v_new[q] + (1. - ctx.theta) * v_old[q];
              ext += (ctx.rho * ctx.gravity + body[q]) * rate * fev.JxW(q) *
                     geometric_weight(fev.quadrature_point(q), ctx.coordinates);
            }
          for (const auto &[f, absorbing] : loaded_faces(cell, bc))
            {
              ffev.reinit(cell, f);
              ffev[velocity].get_function_values_from_local_dof_values(view_new,
                                                                       fv_new);
              ffev[velocity].get_function_values_from_local_dof_values(view_old,
                                                                       fv_old);
              if (by_increment)
                {
                  ffev[displacement].get_function_values_from_local_dof_values(
                    view_new, fu_new);
                  ffev[displacement].get_function_values_from_local_dof_values(
                    view_old, fu_old);
                }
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
                  const Tensor<1, dim> rate =
                    by_increment ? (fu_new[q] - fu_old[q]) / dt : v;
                  const double w =
                    ffev.JxW(q) *
                    geometric_weight(ffev.quadrature_point(q), ctx.coordinates);
                  if (absorbing)
                    abs -= SolidKernels::dashpot_traction(v,
                                                          ffev.normal_vector(q),
                                                          ctx.rho,
                                                          ctx.c_p,
                                                          ctx.c_s) *
                           rate * w;
                  else
                    ext += t[q] * rate * w;
                }
            }
        }
    external_power = Utilities::MPI::sum(ext, mpi_communicator);
    absorbed_power = Utilities::MPI::sum(abs, mpi_communicator);
  }
} // namespace impinge
