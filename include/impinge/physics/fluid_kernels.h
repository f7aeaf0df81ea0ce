#ifndef impinge_physics_fluid_kernels_h
#define impinge_physics_fluid_kernels_h

#include <deal.II/base/tensor.h>

#include <impinge/core/types.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

/**
 * Pointwise kernels of the two-phase ALE fluid (doc/fluid.md). Like the solid
 * kernels they are free functions templated on the number type, so that the
 * cell residual written with them is differentiated by Sacado into the exact
 * Jacobian. Gradients on the reference configuration are lifted to 3x3
 * tensors (hoop entry v_r / R in axisymmetric); F = I + Grad u is block
 * diagonal (2x2 plus the hoop stretch r / R), so spatial gradients are
 * Grad(.) F^{-1}, with the hoop entry v_r / r.
 */
namespace impinge
{
  namespace FluidKernels
  {
    using dealii::Tensor;

    /** The number type of a product of double and an AD type (or of two
     * equal types), without Sacado's expression templates. */
    template <typename NA, typename NB>
    using Promote = std::conditional_t<std::is_same_v<NA, double>, NB, NA>;

    /**
     * Weights (c_0, c_1, c_2) of the time derivative
     * dy/dt(t_{n+1}) = c_0 y_{n+1} + c_1 y_n + c_2 y_{n-1}: BDF2 with the
     * variable-step weights for dt = t_{n+1} - t_n and @p dt_old =
     * t_n - t_{n-1}, exact for quadratics in t; backward Euler
     * (1/dt, -1/dt, 0) when @p dt_old is 0 (no history).
     */
    inline std::array<double, 3>
    time_derivative_weights(const double dt, const double dt_old)
    {
      if (dt_old <= 0.)
        return {{1. / dt, -1. / dt, 0.}};
      const double omega = dt / dt_old;
      return {{(1. + 2. * omega) / ((1. + omega) * dt),
               -(1. + omega) / dt,
               omega * omega / ((1. + omega) * dt)}};
    }

    /** Inverse of the block-diagonal 3x3 F (2x2 block plus F_tt). */
    template <typename Number>
    Tensor<2, 3, Number>
    inverse_deformation_gradient(const Tensor<2, 3, Number> &F)
    {
      Tensor<2, 3, Number> Fi;
      const Number         det2 = F[0][0] * F[1][1] - F[0][1] * F[1][0];
      Fi[0][0]                  = F[1][1] / det2;
      Fi[1][1]                  = F[0][0] / det2;
      Fi[0][1]                  = -F[0][1] / det2;
      Fi[1][0]                  = -F[1][0] / det2;
      Fi[2][2]                  = 1. / F[2][2];
      return Fi;
    }

    /** J = det F of the block-diagonal F: the 2x2 determinant times the
     * hoop stretch (1 in planar). */
    template <typename Number>
    Number
    jacobian(const Tensor<2, 3, Number> &F)
    {
      return (F[0][0] * F[1][1] - F[0][1] * F[1][0]) * F[2][2];
    }

    /** A * B for 3x3 tensors of possibly different number types. */
    template <typename NA, typename NB>
    auto
    product(const Tensor<2, 3, NA> &A, const Tensor<2, 3, NB> &B)
    {
      using N = Promote<NA, NB>;
      Tensor<2, 3, N> C;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          for (unsigned int k = 0; k < 3; ++k)
            C[i][j] += A[i][k] * B[k][j];
      return C;
    }

    /** Spatial gradient of a scalar: F^{-T} Grad q (in-plane part). */
    template <typename NF, typename NG>
    auto
    spatial_gradient(const Tensor<2, 3, NF> &Finv, const Tensor<1, dim, NG> &g)
    {
      using N = Promote<NF, NG>;
      Tensor<1, dim, N> s;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int k = 0; k < dim; ++k)
          s[i] += Finv[k][i] * g[k];
      return s;
    }

    /**
     * In-plane spatial Laplacian of one velocity component on the ALE mesh
     * x = X + u(X), from its reference Hessian @p hessian_v, its spatial
     * gradient @p grad_x_v and the reference Hessians of the mesh
     * displacement @p hessian_u:
     * Delta_x v = sum_i Finv_ai Finv_bi (H_ab(v) - sum_k (grad_x v)_k
     * H_ab(u_k)). The second term is the curvature of the mesh map; without
     * it the strong residual of SUPG misses the velocity gradient times that
     * curvature and is not consistent on a deformed mesh.
     */
    template <typename Number>
    Number
    spatial_laplacian(const Tensor<2, 3, Number>   &Finv,
                      const Tensor<2, dim, Number> &hessian_v,
                      const Tensor<1, dim, Number> &grad_x_v,
                      const Tensor<3, dim, Number> &hessian_u)
    {
      Number lap = 0.;
      for (unsigned int a = 0; a < dim; ++a)
        for (unsigned int b = 0; b < dim; ++b)
          {
            Number m = hessian_v[a][b];
            for (unsigned int k = 0; k < dim; ++k)
              m -= grad_x_v[k] * hessian_u[k][a][b];
            Number c = 0.;
            for (unsigned int i = 0; i < dim; ++i)
              c += Finv[a][i] * Finv[b][i];
            lap += c * m;
          }
      return lap;
    }

    /** Newtonian stress sigma = -p I + mu (L + L^T), 3x3 (the hoop entry is
     * -p + 2 mu v_r / r in axisymmetric; in planar the third row is unused).
     */
    template <typename Number>
    Tensor<2, 3, Number>
    newtonian_stress(const Tensor<2, 3, Number> &L,
                     const Number               &p,
                     const Number               &mu)
    {
      Tensor<2, 3, Number> s;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          s[i][j] = mu * (L[i][j] + L[j][i]);
      for (unsigned int i = 0; i < 3; ++i)
        s[i][i] -= p;
      return s;
    }

    /**
     * Capillary stress of the continuum surface force in its weak
     * (surface-stress) form, T = sigma (|g| I_s - g (x) g / |g|) with
     * g = grad phi: div T = sigma kappa grad phi for the diffuse interface,
     * and testing with grad psi needs no curvature. I_s is the identity of
     * the surface: in axisymmetric it holds the hoop direction (the second
     * principal curvature 1/r n_r), in planar only the plane. |g| is
     * regularised by @p delta so that T stays smooth where phi is flat.
     */
    template <typename Number>
    Tensor<2, 3, Number>
    capillary_stress(const Tensor<1, dim, Number> &g,
                     const double                  sigma,
                     const double                  delta,
                     const CoordinateSystem        coordinates)
    {
      using std::sqrt;
      const Number         norm = sqrt(g * g + delta * delta);
      Tensor<2, 3, Number> T;
      for (unsigned int i = 0; i < dim; ++i)
        {
          T[i][i] = sigma * norm;
          for (unsigned int j = 0; j < dim; ++j)
            T[i][j] -= sigma * g[i] * g[j] / norm;
        }
      if (coordinates == CoordinateSystem::axisymmetric)
        T[2][2] = sigma * norm;
      return T;
    }

    /**
     * Semi-implicit capillary stress T_n + dt L T_n (Hysing 2006), with the
     * capillary stress T_n = sigma |grad phi_n| P_n of the old phase field
     * and the velocity gradient L of the new step. Since T_n is sigma |g|
     * times the tangential projector, L T_n : grad psi = sigma |g|
     * (L P) : (grad psi P): the surface Laplacian of the velocity, the
     * implicit part of the interface's motion over the step. It damps the
     * capillary waves that make explicit surface tension unstable above the
     * capillary time step, vanishes at rest (the static balance is that of
     * T_n) and leaves the momentum rows independent of phi_{n+1}.
     */
    template <typename NT, typename NL>
    Tensor<2, 3, Promote<NT, NL>>
    semi_implicit_capillary_stress(const Tensor<2, 3, NT> &T_old,
                                   const Tensor<2, 3, NL> &L,
                                   const double            dt)
    {
      Tensor<2, 3, Promote<NT, NL>> S = product(L, T_old);
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          S[i][j] = T_old[i][j] + dt * S[i][j];
      return S;
    }

    /**
     * Unit normal at a node from the recovered gradient G of phi,
     * G / (|G|^2 + delta^2)^{1/2}: regularised, so that it fades to zero
     * where phi is flat instead of taking a random direction.
     */
    inline Tensor<1, dim>
    nodal_normal(const Tensor<1, dim> &G, const double delta)
    {
      return G / std::sqrt(G * G + delta * delta);
    }

    /**
     * Length of the recovered normal in the regularisation flux,
     * p / (p^2 + c^2)^{1/2} with p = phi (1 - phi) and c = delta epsilon.
     * The recovered normal of the curvature form is a unit vector wherever
     * the profile distance is not clipped, |d| < 13.8 epsilon, also in the
     * tails of the profile where phi is set by numerical diffusion. There
     * the net flux gamma phi (1 - phi) (1 - 1/|grad d|) grad d of the
     * regularisation is anti-diffusive where the tail is flatter than the
     * profile (|grad d| < 1), so a local maximum of phi grows (in the
     * sessile drop, a filament of phi = 0.07-0.10 on the axis 0.7 mm above
     * the apex after 50-70 ms). The pointwise normal -grad phi / |grad
     * phi|_delta fades in the tails by delta; on the profile, |grad phi| = p /
     * epsilon, its length is this factor, which gives the recovered normal the
     * same fade: 1 - 8e-6 at phi = 1/2 (c = 1e-3), 0.71 at p = c, p / c below.
     */
    inline double
    recovered_normal_length(const double phi, const double c)
    {
      const double p = std::max(phi * (1. - phi), 0.);
      return p / std::sqrt(p * p + c * c);
    }

    /**
     * Signed distance to the interface (positive in the liquid) that the
     * equilibrium profile phi = 1/(1 + exp(-d/epsilon)) gives, d = epsilon
     * ln(phi/(1 - phi)) [m]; phi is clipped to [1e-6, 1 - 1e-6], so d is
     * bounded by 13.8 epsilon and constant beyond.
     */
    inline double
    profile_distance(const double phi, const double epsilon)
    {
      const double p = std::min(std::max(phi, 1e-6), 1. - 1e-6);
      return epsilon * std::log(p / (1. - p));
    }

    /**
     * How far phi is inside the band, on a log scale: 0 where p = min(phi,
     * 1 - phi) <= tau, 1 where p >= 10 tau, log10(p / tau) between [-].
     * The recovery of the normal weights the band's nodes with it, so that
     * a node entering or leaving the band changes the curvature
     * continuously.
     */
    inline double
    tail_weight(const double phi, const double tau)
    {
      const double p = std::min(phi, 1. - phi);
      return p <= tau ? 0. : std::min(std::log10(p / tau), 1.);
    }

    /**
     * The distance at a node x_i of the tail of the profile, extrapolated
     * from a node x_j of the band along its unit normal: d_j + G_j . (x_i -
     * x_j) / |G_j| [m], exact for a plane interface. In the tails phi is set
     * by numerical diffusion and transport rather than by the profile, so
     * that the profile distance there carries no geometry; a tail node
     * whose phi runs to 0 is a dip of several epsilon in it, and a large
     * curvature in the recovery.
     */
    inline double
    extrapolated_distance(const double          d_j,
                          const Tensor<1, dim> &G_j,
                          const Tensor<1, dim> &x_i,
                          const Tensor<1, dim> &x_j)
    {
      return d_j + G_j * (x_i - x_j) / G_j.norm();
    }

    /**
     * The part of @p G tangent to the walls at a node, given the sum
     * W = sum nu (x) nu of the unit normals of its wall faces (W_xx, W_xy,
     * W_yy): the component along each eigenvector of W whose eigenvalue is
     * at least a tenth of the largest is removed, so one wall direction on
     * a straight wall (however many faces) and both at a corner.
     */
    inline Tensor<1, dim>
    tangential_part(const Tensor<1, dim> &G,
                    const double          wxx,
                    const double          wxy,
                    const double          wyy)
    {
      const double mean = 0.5 * (wxx + wyy);
      const double rad =
        std::sqrt(0.25 * (wxx - wyy) * (wxx - wyy) + wxy * wxy);
      const double lmax = mean + rad, lmin = mean - rad;
      if (lmin >= 0.1 * lmax)
        return Tensor<1, dim>();
      // Eigenvector of lmax.
      Tensor<1, dim> e;
      if (std::abs(wxy) > 1e-14 * lmax)
        e = Tensor<1, dim>({lmax - wyy, wxy});
      else
        e = wxx >= wyy ? Tensor<1, dim>({1., 0.}) : Tensor<1, dim>({0., 1.});
      e /= e.norm();
      return G - (G * e) * e;
    }

    /**
     * The recovered gradient @p G_t, tangent to a wall of unit outward
     * normal @p nu, turned to meet the wall at the contact angle theta:
     * G_t + |G_t| cot(theta) nu, whose unit vector n has n . nu = cos theta
     * (G points into the liquid, so theta is measured through it) and the
     * tangential direction of G_t. The tangential part is the derivative
     * of the distance along the wall, an accurate difference; the normal
     * part of the recovery is one-sided there and is replaced, as for 90
     * degrees (cot theta = 0), where it is removed. At a corner @p G_t is
     * zero and stays zero.
     */
    inline Tensor<1, dim>
    wetting_gradient(const Tensor<1, dim> &G_t,
                     const Tensor<1, dim> &nu,
                     const double          cot_theta)
    {
      return G_t + (G_t.norm() * cot_theta) * nu;
    }

    /**
     * Total curvature kappa = -div n of the normal field n = grad phi /
     * |grad phi| (phi = 1 in the liquid, so that kappa > 0 for a drop):
     * the trace of the spatial gradient of n, plus n_r / r in axisymmetric
     * (the second principal curvature). @p r is the spatial radius.
     */
    inline double
    interface_curvature(const Tensor<2, dim>  &grad_x_n,
                        const double           n_r,
                        const double           r,
                        const CoordinateSystem coordinates)
    {
      double div = 0.;
      for (unsigned int d = 0; d < dim; ++d)
        div += grad_x_n[d][d];
      if (coordinates == CoordinateSystem::axisymmetric)
        div += n_r / r;
      return -div;
    }

    /**
     * Balanced continuum surface force sigma kappa grad phi [N/m^3]. With
     * kappa constant it is the gradient of sigma kappa phi, which a
     * pressure in the space of phi balances exactly: only the error of the
     * curvature drives spurious currents.
     */
    template <typename Number>
    Tensor<1, dim, Number>
    curvature_force(const double                  kappa,
                    const Tensor<1, dim, Number> &grad_phi,
                    const double                  sigma)
    {
      Tensor<1, dim, Number> f;
      for (unsigned int d = 0; d < dim; ++d)
        f[d] = sigma * kappa * grad_phi[d];
      return f;
    }

    /**
     * Weight of the density-scaled surface force, 2 rho(phi) / (rho_l +
     * rho_g) with rho(phi) = rho_g + (rho_l - rho_g) phi, phi clipped to
     * [0, 1] [-]. Its integral over phi in [0, 1] is 1: the weighted force
     * sigma kappa w(phi) grad phi is the gradient of sigma kappa W(phi) with
     * W(1) - W(0) = 1, the same jump as without the weight.
     */
    template <typename Number>
    Number
    density_scaled_weight(const Number &phi,
                          const double  rho_l,
                          const double  rho_g)
    {
      const Number c = phi < 0. ? Number(0.) : phi > 1. ? Number(1.) : phi;
      return 2. * (rho_g + (rho_l - rho_g) * c) / (rho_l + rho_g);
    }

    /**
     * Pull of the contact line on a substrate face per unit area, with the
     * tangential part @p g_t of grad phi on the face [N/m^2]:
     * sigma |g_t|^2 / (|g_t|^2 + c^2)^{1/2}. Across the profile it must
     * integrate to sigma, the line force that balances the Laplace push on
     * the wetted area; the small @p c [1/m] only keeps the derivative
     * bounded where g_t vanishes. It has to be much smaller than the
     * delta of the capillary stress: with c = delta = 1e-3/epsilon the
     * tails of the profile (phi (1 - phi) < 1e-3) lose 2e-3 of the pull
     * (with the density-scaled weight all of it on the liquid side), which
     * on the sessile drop is 4 % of its weight, whatever the mesh. The square
     * over the regularised length leaves no isotropic sigma c where phi is
     * flat.
     */
    template <typename Number>
    Number
    contact_line_pull(const Tensor<1, dim, Number> &g_t,
                      const double                  sigma,
                      const double                  c)
    {
      using std::sqrt;
      const Number g2 = g_t * g_t;
      return sigma * g2 / sqrt(g2 + c * c);
    }

    /**
     * SUPG parameter of the momentum equation, tau = ((2 rho / dt)^2 +
     * (2 rho |a| / h)^2 + (4 mu / h^2)^2)^{-1/2} [m^3 s / kg], h the element
     * length divided by the velocity degree.
     */
    template <typename Number>
    Number
    supg_tau(const Number &rho,
             const Number &mu,
             const Number &speed,
             const double  h,
             const double  dt)
    {
      using std::sqrt;
      const Number a = 2. * rho / dt;
      const Number b = 2. * rho * speed / h;
      const Number c = 4. * mu / (h * h);
      return 1. / sqrt(a * a + b * b + c * c);
    }

    /**
     * Coefficient of the mesh equation (F6) at a point [kg/(m s)]:
     * k_f (h_f/h_K)^chi (J^-beta + J^gamma - 1), with @p size_ratio = h_f/h_K
     * and J the det F of the mesh motion there. The size factor makes small
     * cells (next to the interface and at corners) stiffer than the large
     * ones that can take the deformation. The factor J^-beta stiffens a cell
     * as it is compressed, so the motion moves on to the cells that are
     * still well shaped instead of folding the first one (Jacobian-based
     * stiffening, Stein, Tezduyar and Benson 2003). With J^-beta alone a
     * stretched cell softens, and stretches further: in Turek-Hron FSI2 at
     * level 2 one layer of cells below the raised beam took all the motion
     * (det F 5) and Newton stalled there. J^gamma - 1 stiffens stretching
     * too; the factor is 1 with zero slope at J = 1 when gamma = beta.
     * J is bounded below by @p j_floor so that the coefficient stays finite
     * at a Newton iterate that has inverted a cell; the step is then
     * rejected by the mesh check.
     */
    template <typename Number>
    Number
    mesh_stiffness(const double  k_f,
                   const double  size_ratio,
                   const double  chi,
                   const Number &J,
                   const double  beta,
                   const double  gamma   = 0.,
                   const double  j_floor = 1e-2)
    {
      using std::pow;
      const double k = k_f * std::pow(size_ratio, chi);
      if (beta == 0. && gamma == 0.)
        return Number(k);
      const Number Jc = J < j_floor ? Number(j_floor) : J;
      Number       f  = pow(Jc, -beta);
      if (gamma != 0.)
        f += pow(Jc, gamma) - 1.;
      return k * f;
    }

    /** The equilibrium profile of the conservative phase field at signed
     * distance @p d from the interface (d > 0 outside the liquid). */
    inline double
    interface_profile(const double d, const double epsilon)
    {
      return 0.5 * (1. - std::tanh(0.5 * d / epsilon));
    }

    /**
     * Flux of the interface regularisation (conservative phase field):
     * gamma (epsilon grad phi + phi (1 - phi) n), with the unit normal @p n
     * (pointing out of the liquid, -grad phi / |grad phi|, taken from the
     * previous time level). It vanishes on the profile above, where
     * epsilon |grad phi| = phi (1 - phi).
     */
    template <typename Number>
    Tensor<1, dim, Number>
    regularisation_flux(const Number                 &phi,
                        const Tensor<1, dim, Number> &grad_phi,
                        const Tensor<1, dim>         &n,
                        const double                  gamma,
                        const double                  epsilon)
    {
      Tensor<1, dim, Number> f;
      for (unsigned int d = 0; d < dim; ++d)
        f[d] = gamma * (epsilon * grad_phi[d] + phi * (1. - phi) * n[d]);
      return f;
    }

    /**
     * The force per area the fluid exerts on a wall, -sigma n with
     * sigma = -p I + mu (grad v + grad v^T) and the fluid's outward normal
     * @p n (pointing into the wall). Its normal part t.n is the wall load
     * p - 2 mu n.(grad v) n.
     */
    inline Tensor<1, dim>
    wall_traction(const double          p,
                  const double          mu,
                  const Tensor<2, dim> &grad_v,
                  const Tensor<1, dim> &n)
    {
      return p * n - mu * ((grad_v + transpose(grad_v)) * n);
    }

    /**
     * The part of a triangle on which a linear field exceeds a level: what
     * the sharp-interface measures of a diffuse phase field (the contour
     * phi = 1/2, its length and the area it encloses) are assembled from.
     * The integral of phi itself overestimates the enclosed area by
     * O(epsilon^2 / R) and int |grad phi| is biased by the discrete profile,
     * so a benchmark such as Hysing's circularity is taken from the contour.
     * The first moments in x give the axisymmetric surface and volume by
     * Pappus' theorem.
     */
    struct ContourPiece
    {
      double length   = 0.; ///< length of the level line in the triangle
      double area     = 0.; ///< area where the field exceeds the level
      double length_x = 0.; ///< int x dl over the level line
      double area_x   = 0.; ///< int x dA over that area
    };

    /** ContourPiece of the triangle @p x with vertex values @p f (linear
     * interpolation) and level @p level. */
    inline ContourPiece
    contour_in_triangle(const std::array<Tensor<1, dim>, 3> &x,
                        const std::array<double, 3>         &f,
                        const double                         level)
    {
      // Clip the triangle against f > level (Sutherland-Hodgman).
      std::array<Tensor<1, dim>, 4> poly;
      std::array<Tensor<1, dim>, 2> cut;
      unsigned int                  n = 0, m = 0;
      for (unsigned int i = 0; i < 3; ++i)
        {
          const unsigned int j  = (i + 1) % 3;
          const double       fi = f[i] - level, fj = f[j] - level;
          if (fi > 0.)
            poly[n++] = x[i];
          if ((fi > 0.) != (fj > 0.))
            {
              const double         s = fi / (fi - fj);
              const Tensor<1, dim> c = x[i] + s * (x[j] - x[i]);
              poly[n++]              = c;
              if (m < 2)
                cut[m++] = c;
            }
        }
      ContourPiece piece;
      if (m == 2)
        {
          piece.length   = (cut[1] - cut[0]).norm();
          piece.length_x = piece.length * 0.5 * (cut[0][0] + cut[1][0]);
        }
      // Shoelace formulas for the area and its first moment in x.
      for (unsigned int i = 0; i < n; ++i)
        {
          const Tensor<1, dim> &a = poly[i];
          const Tensor<1, dim> &b = poly[(i + 1) % n];
          const double          c = a[0] * b[1] - b[0] * a[1];
          piece.area += 0.5 * c;
          piece.area_x += c * (a[0] + b[0]) / 6.;
        }
      return piece;
    }
  } // namespace FluidKernels
} // namespace impinge

#endif
