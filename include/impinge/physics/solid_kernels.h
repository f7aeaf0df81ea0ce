#ifndef impinge_physics_solid_kernels_h
#define impinge_physics_solid_kernels_h

#include <deal.II/base/tensor.h>

#include <impinge/core/types.h>

#include <cmath>

/**
 * Pointwise kernels of the St. Venant-Kirchhoff solid (doc/formulation.md,
 * section "Solid"). They are free functions on tensors, templated on the
 * number type so that the same code runs with double and with Sacado's
 * forward AD numbers, which is how the cell assembly obtains its exact
 * Jacobian. The 2-D gradients are lifted to 3x3 tensors: in axisymmetric
 * coordinates the third (hoop) diagonal entry of grad u is u_r / r, in planar
 * (plane strain) it is zero.
 */
namespace impinge
{
  namespace SolidKernels
  {
    using dealii::Tensor;

    /**
     * The 3x3 gradient of a displacement-like field from its 2-D gradient
     * @p grad and its radial component @p radial_value at radius @p r. This
     * also lifts test-function gradients, for which it returns delta F.
     */
    template <typename Number>
    Tensor<2, 3, Number>
    lifted_gradient(const Tensor<2, dim, Number> &grad,
                    const Number                 &radial_value,
                    const double                  r,
                    const CoordinateSystem        coordinates)
    {
      Tensor<2, 3, Number> H;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = 0; j < dim; ++j)
          H[i][j] = grad[i][j];
      if (coordinates == CoordinateSystem::axisymmetric)
        H[2][2] = radial_value / r;
      return H;
    }

    /** The divergence of a vector field, with v_r / r in axisymmetric. */
    template <typename Number>
    Number
    divergence(const Tensor<2, dim, Number> &grad,
               const Number                 &radial_value,
               const double                  r,
               const CoordinateSystem        coordinates)
    {
      Number div = grad[0][0] + grad[1][1];
      if (coordinates == CoordinateSystem::axisymmetric)
        div += radial_value / r;
      return div;
    }

    /** F = I + H. */
    template <typename Number>
    Tensor<2, 3, Number>
    deformation_gradient(const Tensor<2, 3, Number> &H)
    {
      Tensor<2, 3, Number> F = H;
      for (unsigned int i = 0; i < 3; ++i)
        F[i][i] += 1.;
      return F;
    }

    /**
     * The material gradient grad_X u from the spatial gradient grad_x u of
     * the same displacement, which is what FEValues returns on a mesh moved
     * by an Eulerian mapping x = X + u: grad_x u = I - F^{-1}, so
     * grad_X u = (I - grad_x u)^{-1} - I. The output builds the stresses of
     * the deformed configuration from it.
     */
    inline Tensor<2, dim>
    material_gradient(const Tensor<2, dim> &spatial_gradient)
    {
      Tensor<2, dim> F_inverse = -spatial_gradient;
      for (unsigned int i = 0; i < dim; ++i)
        F_inverse[i][i] += 1.;
      Tensor<2, dim> H = dealii::invert(F_inverse);
      for (unsigned int i = 0; i < dim; ++i)
        H[i][i] -= 1.;
      return H;
    }

    /** Green-Lagrange strain E = (F^T F - I)/2, eq. (9) of the seed. */
    template <typename Number>
    Tensor<2, 3, Number>
    green_lagrange_strain(const Tensor<2, 3, Number> &F)
    {
      Tensor<2, 3, Number> E;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          {
            Number s = 0.;
            for (unsigned int k = 0; k < 3; ++k)
              s += F[k][i] * F[k][j];
            E[i][j] = 0.5 * (s - (i == j ? 1. : 0.));
          }
      return E;
    }

    /** Second Piola-Kirchhoff stress of St. Venant-Kirchhoff,
     * S = lambda tr(E) I + 2 mu E [Pa]. */
    template <typename Number>
    Tensor<2, 3, Number>
    svk_second_piola(const Tensor<2, 3, Number> &E,
                     const double                lambda,
                     const double                mu)
    {
      const Number         trE = E[0][0] + E[1][1] + E[2][2];
      Tensor<2, 3, Number> S   = 2. * mu * E;
      for (unsigned int i = 0; i < 3; ++i)
        S[i][i] += lambda * trE;
      return S;
    }

    /** Stored energy density W = lambda/2 tr(E)^2 + mu E:E [J/m^3]. */
    template <typename Number>
    Number
    svk_energy_density(const Tensor<2, 3, Number> &E,
                       const double                lambda,
                       const double                mu)
    {
      const Number trE = E[0][0] + E[1][1] + E[2][2];
      Number       EE  = 0.;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          EE += E[i][j] * E[i][j];
      return 0.5 * lambda * trE * trE + mu * EE;
    }

    /** First Piola-Kirchhoff stress P = F S [Pa]. */
    template <typename Number>
    Tensor<2, 3, Number>
    svk_first_piola(const Tensor<2, 3, Number> &F,
                    const double                lambda,
                    const double                mu)
    {
      return F * svk_second_piola(green_lagrange_strain(F), lambda, mu);
    }

    /**
     * The stress of the energy-conserving midpoint rule for St.
     * Venant-Kirchhoff: P_alg = F_{n+1/2} (S_n + S_{n+1})/2. Because E is
     * quadratic in F and S linear in E, P_alg : (F_{n+1} - F_n) equals
     * W(E_{n+1}) - W(E_n) exactly (doc/formulation.md, eq. (S7)).
     */
    template <typename Number>
    Tensor<2, 3, Number>
    svk_energy_conserving_stress(const Tensor<2, 3, Number> &F_old,
                                 const Tensor<2, 3, Number> &F_new,
                                 const double                lambda,
                                 const double                mu)
    {
      const Tensor<2, 3, Number> S_avg =
        0.5 * (svk_second_piola(green_lagrange_strain(F_old), lambda, mu) +
               svk_second_piola(green_lagrange_strain(F_new), lambda, mu));
      return (0.5 * (F_old + F_new)) * S_avg;
    }

    /** Cauchy stress sigma = F S F^T / J, eq. (7) of the seed [Pa]. */
    template <typename Number>
    Tensor<2, 3, Number>
    cauchy_stress(const Tensor<2, 3, Number> &F,
                  const double                lambda,
                  const double                mu)
    {
      const Tensor<2, 3, Number> S =
        svk_second_piola(green_lagrange_strain(F), lambda, mu);
      return (F * S * transpose(F)) / determinant(F);
    }

    /** von Mises equivalent stress of a 3x3 Cauchy stress [Pa]. */
    inline double
    von_mises(const Tensor<2, 3, double> &s)
    {
      const double d = (s[0][0] - s[1][1]) * (s[0][0] - s[1][1]) +
                       (s[1][1] - s[2][2]) * (s[1][1] - s[2][2]) +
                       (s[2][2] - s[0][0]) * (s[2][2] - s[0][0]);
      const double o =
        s[0][1] * s[0][1] + s[1][2] * s[1][2] + s[0][2] * s[0][2];
      return std::sqrt(0.5 * d + 3. * o);
    }

    /**
     * Traction of a viscous dashpot (Lysmer-Kuhlemeyer) that absorbs waves at
     * normal incidence: t = -rho (c_P (v.n) n + c_S (v - (v.n) n)) [Pa].
     */
    template <typename Number>
    Tensor<1, dim, Number>
    dashpot_traction(const Tensor<1, dim, Number> &v,
                     const Tensor<1, dim, double> &n,
                     const double                  rho,
                     const double                  c_p,
                     const double                  c_s)
    {
      const Number           vn = v * n;
      Tensor<1, dim, Number> t;
      for (unsigned int d = 0; d < dim; ++d)
        t[d] = -rho * (c_p * vn * n[d] + c_s * (v[d] - vn * n[d]));
      return t;
    }
  } // namespace SolidKernels
} // namespace impinge

#endif
