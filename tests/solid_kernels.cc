// Pointwise kernels of the St. Venant-Kirchhoff solid against finite
// differences, automatic differentiation and closed-form answers: the stress
// is the derivative of the stored energy (planar and with the hoop entry),
// the energy-conserving stress has the exact discrete-gradient property, a
// rigid rotation carries no stress, a uniaxial stretch gives the analytic
// stress, and the dashpot only dissipates.

#include <deal.II/base/tensor.h>

#include <deal.II/differentiation/ad.h>

#include <impinge/physics/solid_kernels.h>

#include <cmath>
#include <random>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using namespace impinge::SolidKernels;

namespace
{
  const double lambda = 91.77e9, mu = 42.40e9; // Ti-6Al-4V [Pa]

  std::mt19937                           rng(42);
  std::uniform_real_distribution<double> uniform(-1., 1.);

  Tensor<2, dim>
  random_gradient(const double scale)
  {
    Tensor<2, dim> g;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        g[i][j] = scale * uniform(rng);
    return g;
  }

  double
  energy(const Tensor<2, dim>  &grad_u,
         const double           u_r,
         const double           r,
         const CoordinateSystem c)
  {
    const auto F = deformation_gradient(lifted_gradient(grad_u, u_r, r, c));
    return svk_energy_density(green_lagrange_strain(F), lambda, mu);
  }

  void
  report(const std::string &what, const double error, const double bound)
  {
    impinge_tests::output()
      << what << " (error below " << bound
      << "): " << (error < bound ? "yes" : "NO") << std::endl;
  }

  /** P : delta F(w) equals d/de W(u + e w), for all test directions w:
   * the weak form, hoop term included, is the energy's derivative. */
  void
  check_energy_derivative(const CoordinateSystem c, const std::string &name)
  {
    double max_error = 0.;
    for (unsigned int trial = 0; trial < 20; ++trial)
      {
        const Tensor<2, dim> grad_u = random_gradient(0.2);
        const double         r      = 0.5 + 0.5 * std::abs(uniform(rng));
        const double         u_r    = 0.1 * uniform(rng);
        const auto F = deformation_gradient(lifted_gradient(grad_u, u_r, r, c));
        const auto P = svk_first_piola(F, lambda, mu);

        const Tensor<2, dim> grad_w = random_gradient(1.);
        const double         w_r    = uniform(rng);
        const auto           dF     = lifted_gradient(grad_w, w_r, r, c);
        const double         weak   = scalar_product(P, dF);

        const double h  = 1e-6;
        const double fd = (energy(grad_u + h * grad_w, u_r + h * w_r, r, c) -
                           energy(grad_u - h * grad_w, u_r - h * w_r, r, c)) /
                          (2. * h);
        max_error = std::max(max_error, std::abs(weak - fd) / P.norm());
      }
    report(name + ": P : dF(w) = dW/du[w] by finite differences",
           max_error,
           1e-6);
  }

  /** The tangent dP/dF from Sacado against finite differences of P. */
  void
  check_tangent()
  {
    using AD = Differentiation::AD::NumberTraits<
      double,
      Differentiation::AD::NumberTypes::sacado_dfad>::ad_type;
    double max_error = 0.;
    for (unsigned int trial = 0; trial < 10; ++trial)
      {
        Tensor<2, 3> F0;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            F0[i][j] = (i == j ? 1. : 0.) + 0.2 * uniform(rng);
        Tensor<2, 3, AD> F;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            {
              F[i][j] = F0[i][j];
              F[i][j].diff(3 * i + j, 9);
            }
        const Tensor<2, 3, AD> P = svk_first_piola(F, lambda, mu);
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int l = 0; l < 3; ++l)
            {
              const double h  = 1e-6;
              Tensor<2, 3> Fp = F0, Fm = F0;
              Fp[k][l] += h;
              Fm[k][l] -= h;
              const Tensor<2, 3> dP = (svk_first_piola(Fp, lambda, mu) -
                                       svk_first_piola(Fm, lambda, mu)) /
                                      (2. * h);
              for (unsigned int i = 0; i < 3; ++i)
                for (unsigned int j = 0; j < 3; ++j)
                  max_error =
                    std::max(max_error,
                             std::abs(P[i][j].dx(3 * k + l) - dP[i][j]) /
                               (lambda + 2. * mu));
            }
      }
    report("Sacado tangent dP/dF = finite differences", max_error, 1e-6);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();

  check_energy_derivative(CoordinateSystem::planar, "planar");
  check_energy_derivative(CoordinateSystem::axisymmetric, "axisymmetric");
  check_tangent();

  // Hoop entries: a uniform radial expansion u_r = a r.
  {
    const double   a = 0.1;
    Tensor<2, dim> grad_u;
    grad_u[0][0] = a;
    const auto H =
      lifted_gradient(grad_u, a * 0.7, 0.7, CoordinateSystem::axisymmetric);
    const auto E = green_lagrange_strain(deformation_gradient(H));
    out << "hoop strain E_tt of u_r = 0.1 r: " << E[2][2] << " (exact 0.105)"
        << std::endl;
    Tensor<2, dim> grad_v;
    grad_v[0][0] = 1.;
    out << "div of v = (r, 0): axisymmetric "
        << divergence(grad_v, 0.3, 0.3, CoordinateSystem::axisymmetric)
        << ", planar " << divergence(grad_v, 0.3, 0.3, CoordinateSystem::planar)
        << std::endl;
  }

  // Symmetry of S and sigma.
  {
    const auto F     = deformation_gradient(lifted_gradient(
      random_gradient(0.3), 0.05, 0.5, CoordinateSystem::axisymmetric));
    const auto S     = svk_second_piola(green_lagrange_strain(F), lambda, mu);
    const auto sigma = cauchy_stress(F, lambda, mu);
    report("S and sigma symmetric",
           ((S - transpose(S)).norm() + (sigma - transpose(sigma)).norm()) /
             S.norm(),
           1e-14);
  }

  // Discrete gradient: P_alg : (F1 - F0) = W(F1) - W(F0).
  {
    double max_error = 0.;
    for (unsigned int trial = 0; trial < 20; ++trial)
      {
        const auto F0 =
          deformation_gradient(lifted_gradient(random_gradient(0.3),
                                               0.1 * uniform(rng),
                                               0.6,
                                               CoordinateSystem::axisymmetric));
        const auto F1 =
          deformation_gradient(lifted_gradient(random_gradient(0.3),
                                               0.1 * uniform(rng),
                                               0.6,
                                               CoordinateSystem::axisymmetric));
        const double dW =
          svk_energy_density(green_lagrange_strain(F1), lambda, mu) -
          svk_energy_density(green_lagrange_strain(F0), lambda, mu);
        const double work =
          scalar_product(svk_energy_conserving_stress(F0, F1, lambda, mu),
                         F1 - F0);
        max_error =
          std::max(max_error, std::abs(work - dW) / (lambda + 2. * mu));
      }
    report("energy-conserving stress: P_alg : (F1 - F0) = W1 - W0",
           max_error,
           1e-12);
  }

  // A rigid rotation by 60 degrees carries no stress.
  {
    const double c = std::cos(numbers::PI / 3.), s = std::sin(numbers::PI / 3.);
    Tensor<2, 3> R;
    R[0][0] = c;
    R[0][1] = -s;
    R[1][0] = s;
    R[1][1] = c;
    R[2][2] = 1.;
    report("rigid rotation: sigma = 0 relative to lambda + 2 mu",
           cauchy_stress(R, lambda, mu).norm() / (lambda + 2. * mu),
           1e-14);
  }

  // Uniaxial stretch F = diag(l, 1, 1): S_11 = (lambda + 2 mu) E_11,
  // S_22 = S_33 = lambda E_11, E_11 = (l^2 - 1)/2.
  {
    const double l = 1.3, E11 = 0.5 * (l * l - 1.);
    Tensor<2, 3> F;
    F[0][0] = l;
    F[1][1] = F[2][2] = 1.;
    const auto   S    = svk_second_piola(green_lagrange_strain(F), lambda, mu);
    const double err  = std::abs(S[0][0] - (lambda + 2. * mu) * E11) +
                       std::abs(S[1][1] - lambda * E11) +
                       std::abs(S[2][2] - lambda * E11);
    report("uniaxial stretch 1.3: analytic S", err / (lambda * E11), 1e-14);
    out << "  sigma_11 / (lambda + 2 mu) = "
        << cauchy_stress(F, lambda, mu)[0][0] / (lambda + 2. * mu)
        << " (exact l E_11 = " << l * E11 << ")" << std::endl;
  }

  // von Mises: uniaxial sigma gives sigma, pure shear tau gives sqrt(3) tau.
  {
    Tensor<2, 3> s;
    s[0][0] = 2.;
    out << "von Mises of uniaxial 2: " << von_mises(s) << std::endl;
    s       = 0;
    s[0][1] = s[1][0] = 1.;
    out << "von Mises of shear 1: " << von_mises(s) << std::endl;
  }

  // The material gradient from the spatial one (Eulerian output): a
  // homogeneous deformation u = H X seen on the moved mesh has
  // grad_x u = H (I + H)^{-1}.
  {
    Tensor<2, dim> H;
    H[0][0]          = 0.12;
    H[0][1]          = -0.31;
    H[1][0]          = 0.07;
    H[1][1]          = -0.22;
    Tensor<2, dim> F = H;
    for (unsigned int i = 0; i < dim; ++i)
      F[i][i] += 1.;
    const Tensor<2, dim> spatial = H * invert(F);
    const double err = (material_gradient(spatial) - H).norm() / H.norm();
    report("material gradient from the spatial gradient", err, 1e-14);
  }

  // Dashpot power -rho (c_P v_n^2 + c_S v_t^2).
  {
    Tensor<1, dim> v, n;
    v[0]         = 0.3;
    v[1]         = -2.;
    n[1]         = -1.;
    const auto t = dashpot_traction(v, n, 4430., 6313., 3094.);
    out << "dashpot power t.v / (-rho): " << t * v / -4430.
        << " (exact 6313 * 4 + 3094 * 0.09 = " << 6313. * 4. + 3094. * 0.09
        << ")" << std::endl;
  }
  return 0;
}
