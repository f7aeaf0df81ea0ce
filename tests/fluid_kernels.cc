// Unit tests of the pointwise fluid kernels (include/impinge/physics/
// fluid_kernels.h) and of the initial drop flow:
// - F^{-1} F = I and J = det F for a block-diagonal F with a hoop stretch;
// - the capillary stress is tangential (T g = 0 in the plane) with trace
//   sigma |g| (planar) and 2 sigma |g| (axisymmetric, hoop direction);
// - the semi-implicit capillary stress adds dt sigma |g| L P: nothing for
//   a normal velocity gradient, all of a tangential or hoop one;
// - the regularisation flux vanishes on the equilibrium profile; the
//   recovered normal's length in it is the pointwise normal's on the
//   profile and fades in the tails;
// - the profile distance inverts the equilibrium profile; the curvature
//   of the normal field of a circle (planar) and a sphere (axisymmetric,
//   hoop term n_r / r) is 1/R and 2/R; the curvature force is
//   sigma kappa grad phi; the wall-normal part of a nodal gradient is
//   removed along one wall and at a corner;
// - the level-line pieces of a linear field on a triangle are exact, and
//   the circle assembled from them has its length and area;
// - the Newtonian stress has trace -3 p + 2 mu div v;
// - the spatial Laplacian of a field on a curved mesh map x = X + u(X),
//   from its reference Hessian, is the Laplacian in x (and differs from
//   the reference one);
// - the potential flow around the drop is divergence-free outside it (with
//   the hoop term v_r / r in axisymmetric) and its normal component matches
//   U.n on the drop surface.

#include <deal.II/base/parameter_handler.h>

#include <impinge/physics/fluid_kernels.h>
#include <impinge/physics/solid_kernels.h>
#include <impinge/solver/functions.h>

#include <cmath>
#include <iomanip>

#include "tests.h"

using namespace dealii;
using namespace impinge;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  using namespace FluidKernels;

  {
    Tensor<2, 3> F;
    F[0][0] = 1.1, F[0][1] = 0.2, F[1][0] = -0.1, F[1][1] = 0.9, F[2][2] = 1.05;
    const Tensor<2, 3> I = product(inverse_deformation_gradient(F), F);
    out << "F^-1 F = I: "
        << ((I - unit_symmetric_tensor<3>()).norm() < 1e-14 ? "yes" : "NO")
        << ", J = det F: "
        << (std::abs(jacobian(F) - determinant(F)) < 1e-14 ? "yes" : "NO")
        << std::endl;
  }
  {
    Tensor<1, dim> g;
    g[0] = 3., g[1] = -4.;
    for (const auto c :
         {CoordinateSystem::planar, CoordinateSystem::axisymmetric})
      {
        const Tensor<2, 3> T = capillary_stress(g, 2., 0., c);
        Tensor<1, dim>     Tg;
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            Tg[i] += T[i][j] * g[j];
        const double expected =
          (c == CoordinateSystem::planar ? 1. : 2.) * 2. * 5.;
        out << (c == CoordinateSystem::planar ? "planar" : "axisymmetric")
            << " capillary stress tangential: "
            << (Tg.norm() < 1e-13 ? "yes" : "NO") << ", trace sigma |g| x "
            << (c == CoordinateSystem::planar ? 1 : 2) << ": "
            << (std::abs(trace(T) - expected) < 1e-13 ? "yes" : "NO")
            << std::endl;
      }
  }
  {
    // Semi-implicit surface tension: a velocity varying along the normal
    // n = g/|g| adds nothing; one varying along the tangent t adds
    // dt sigma |g| (a x t); the hoop strain v_r/r adds dt sigma |g| v_r/r.
    Tensor<1, dim> g, t, a;
    g[0] = 3., g[1] = -4., t[0] = 0.8, t[1] = 0.6, a[0] = 0.3, a[1] = -1.1;
    const double       sigma = 2., dt = 0.1, norm = 5.;
    const Tensor<2, 3> T =
      capillary_stress(g, sigma, 0., CoordinateSystem::axisymmetric);
    Tensor<2, 3> L_normal, L_tangential;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        {
          L_normal[i][j]     = a[i] * g[j] / norm;
          L_tangential[i][j] = a[i] * t[j];
        }
    L_tangential[2][2] = 0.7;
    const Tensor<2, 3> extra_n =
      semi_implicit_capillary_stress(T, L_normal, dt) - T;
    Tensor<2, 3> extra_t = semi_implicit_capillary_stress(T, L_tangential, dt);
    extra_t -= T;
    Tensor<2, 3> expected;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        expected[i][j] = dt * sigma * norm * a[i] * t[j];
    expected[2][2] = dt * sigma * norm * 0.7;
    out << "semi-implicit capillary stress: no normal part: "
        << (extra_n.norm() < 1e-13 ? "yes" : "NO")
        << ", tangential and hoop parts dt sigma |g| L: "
        << ((extra_t - expected).norm() < 1e-13 ? "yes" : "NO") << std::endl;
  }
  {
    // Profile phi(d) = 1/(1 + exp(d/eps)) along the normal n.
    const double   eps = 0.01;
    Tensor<1, dim> n;
    n[0]         = 0.6;
    n[1]         = 0.8;
    double worst = 0.;
    for (double d = -0.05; d <= 0.05; d += 0.001)
      {
        const double   phi  = interface_profile(d, eps);
        const double   dphi = -phi * (1. - phi) / eps;
        Tensor<1, dim> grad = dphi * n;
        worst =
          std::max(worst, regularisation_flux(phi, grad, n, 1., eps).norm());
      }
    out << "regularisation flux vanishes on the profile: "
        << (worst < 1e-14 ? "yes" : "NO") << std::endl;
  }
  {
    // d = epsilon ln(phi / (1 - phi)) undoes phi = 1/(1 + exp(-d/eps)),
    // with d > 0 in the liquid.
    const double eps   = 0.01;
    double       worst = 0.;
    for (double d = -0.1; d <= 0.1; d += 0.005)
      worst = std::max(
        worst, std::abs(profile_distance(interface_profile(-d, eps), eps) - d));
    // The normal n = grad phi / |grad phi| of a drop of radius R centred at
    // the origin points inward, n = -x/|x|; grad n = -(I - n n)/|x|. At
    // |x| = R the curvature is 1/R in planar and 2/R (with n_r / r) in
    // axisymmetric.
    const double   R = 0.3;
    Tensor<1, dim> x;
    x[0] = 0.18, x[1] = 0.24; // |x| = R
    const Tensor<1, dim> n = -x / x.norm();
    Tensor<2, dim>       grad_n;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        grad_n[i][j] = -((i == j ? 1. : 0.) - n[i] * n[j]) / R;
    const double kp =
      interface_curvature(grad_n, n[0], x[0], CoordinateSystem::planar);
    const double ka =
      interface_curvature(grad_n, n[0], x[0], CoordinateSystem::axisymmetric);
    const Tensor<1, dim> g = 7. * n;
    const Tensor<1, dim> f = curvature_force(kp, g, 0.5);
    out
      << "profile distance inverts the profile: "
      << (worst < 1e-12 ? "yes" : "NO") << ", curvature of a circle 1/R: "
      << (std::abs(kp - 1. / R) < 1e-12 ? "yes" : "NO")
      << ", of a sphere 2/R: " << (std::abs(ka - 2. / R) < 1e-12 ? "yes" : "NO")
      << ", force sigma kappa grad phi: "
      << ((f - 0.5 * kp * g).norm() < 1e-12 ? "yes" : "NO")
      << ", wall part removed: "
      << ((tangential_part(g, 2., 0., 0.) - Tensor<1, dim>({0., g[1]})).norm() <
                1e-12 &&
              (tangential_part(g, 0.5, 0.5, 0.5) -
               0.5 * (g[0] - g[1]) * Tensor<1, dim>({1., -1.}))
                  .norm() < 1e-12 &&
              tangential_part(g, 1., 0., 1.).norm() == 0. ?
            "yes" :
            "NO")
      << ", nodal normal of a unit gradient: "
      << (std::abs(nodal_normal(g / 7., 1e-3).norm() - 1.) < 1e-6 ? "yes" :
                                                                    "NO")
      << std::endl;
    // The distance of a plane interface, d = e . x + c with |e| = 1, is
    // extrapolated exactly from any node, whatever the length of the
    // gradient given there; along the interface it does not change.
    {
      const Tensor<1, dim> e({0.6, -0.8}), xi({0.3, 0.7}), xj({-0.2, 0.1});
      const double         c = 0.05;
      const double         de =
        extrapolated_distance(e * xj + c, 3. * e, xi, xj) - (e * xi + c);
      const Tensor<1, dim> t({0.8, 0.6});
      out << "distance extrapolated along the normal: exact for a plane: "
          << (std::abs(de) < 1e-14 ? "yes" : "NO") << ", constant along it: "
          << (std::abs(extrapolated_distance(0.1, e, xj + 0.3 * t, xj) - 0.1) <
                  1e-14 ?
                "yes" :
                "NO")
          << ", tail weight 0 below tau, 1 from 10 tau, log in between, "
             "symmetric: "
          << (tail_weight(1e-3, 1e-3) == 0. && tail_weight(0.02, 1e-3) == 1. &&
                  std::abs(tail_weight(std::sqrt(10.) * 1e-4, 1e-4) - 0.5) <
                    1e-14 &&
                  tail_weight(0.25, 0.1) == tail_weight(0.75, 0.1) ?
                "yes" :
                "NO")
          << std::endl;
    }
  }
  {
    // Wall y = 0 below the fluid (outward normal -e_y): pressure p pushes
    // the wall down, the shear flow v_x = s y drags it along +x with mu s.
    const double   p = 3., mu = 0.5, shear = 2.;
    Tensor<1, dim> n;
    n[1] = -1.;
    Tensor<2, dim> grad_v;
    grad_v[0][1]           = shear;
    const Tensor<1, dim> t = wall_traction(p, mu, grad_v, n);
    out << "wall traction: pressure normal, viscous shear tangential: "
        << (std::abs(t[1] + p) < 1e-15 && std::abs(t[0] - mu * shear) < 1e-15 ?
              "yes" :
              "NO")
        << std::endl;
  }
  {
    // A linear field x on the unit right triangle, level 1/2: the cut
    // (0.5, 0)-(0.5, 0.5), the part (0.5, 0), (1, 0), (0.5, 0.5).
    std::array<Tensor<1, dim>, 3> x;
    x[1][0] = 1., x[2][1] = 1.;
    const ContourPiece c     = contour_in_triangle(x, {{0., 1., 0.}}, 0.5);
    const bool         exact = std::abs(c.length - 0.5) < 1e-15 &&
                       std::abs(c.area - 0.125) < 1e-15 &&
                       std::abs(c.length_x - 0.25) < 1e-15 &&
                       std::abs(c.area_x - 0.125 * 2. / 3.) < 1e-15;
    // The distance field of a circle (R = 0.3 about (0.5, 0.5)) sampled on
    // a 64 x 64 grid of split squares: length and area second order in h.
    double             length = 0., area = 0., area_x = 0.;
    const unsigned int n = 64;
    const double       h = 1. / n, R = 0.3;
    auto               f = [&](const Tensor<1, dim> &y) {
      Tensor<1, dim> d = y;
      d[0] -= 0.5, d[1] -= 0.5;
      return R - d.norm();
    };
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          std::array<Tensor<1, dim>, 4> q;
          for (unsigned int k = 0; k < 4; ++k)
            q[k][0] = (i + (k % 2)) * h, q[k][1] = (j + k / 2) * h;
          for (const auto &t : {std::array<unsigned int, 3>{{0, 1, 3}},
                                std::array<unsigned int, 3>{{0, 3, 2}}})
            {
              const std::array<Tensor<1, dim>, 3> y = {
                {q[t[0]], q[t[1]], q[t[2]]}};
              const ContourPiece c =
                contour_in_triangle(y, {{f(y[0]), f(y[1]), f(y[2])}}, 0.);
              length += c.length, area += c.area, area_x += c.area_x;
            }
        }
    const double pi = numbers::PI;
    out << "contour in a triangle: exact for a linear field: "
        << (exact ? "yes" : "NO") << std::fixed << std::setprecision(4)
        << ", circle length / 2 pi R " << length / (2. * pi * R)
        << ", area / pi R^2 " << area / (pi * R * R) << ", centroid x "
        << area_x / area << std::defaultfloat << std::endl;
  }
  {
    Tensor<2, 3> L;
    L[0][0] = 0.3, L[0][1] = 1.2, L[1][0] = -0.4, L[1][1] = 0.5, L[2][2] = -0.1;
    const Tensor<2, 3> s = newtonian_stress(L, 2., 0.7);
    out << "trace of the Newtonian stress: "
        << (std::abs(trace(s) - (-6. + 2. * 0.7 * 0.7)) < 1e-14 ? "yes" : "NO")
        << std::endl;
  }
  {
    // Mesh map with a quadratic displacement, u = (0.3 X0^2 + 0.1 X0 X1,
    // 0.2 X1^2 - 0.15 X0 X1), and the field q(x) = x0^2 x1 + sin(x1),
    // Delta_x q = 2 x1 - sin(x1). The reference Hessian of q(x(X)) is taken
    // by central differences.
    const auto map = [](const Tensor<1, dim> &X) {
      Tensor<1, dim> x = X;
      x[0] += 0.3 * X[0] * X[0] + 0.1 * X[0] * X[1];
      x[1] += 0.2 * X[1] * X[1] - 0.15 * X[0] * X[1];
      return x;
    };
    const auto q = [&](const Tensor<1, dim> &X) {
      const Tensor<1, dim> x = map(X);
      return x[0] * x[0] * x[1] + std::sin(x[1]);
    };
    const Tensor<1, dim> X({0.4, 0.7});
    const Tensor<1, dim> x = map(X);
    Tensor<2, 3>         F;
    F[0][0] = 1. + 0.6 * X[0] + 0.1 * X[1], F[0][1] = 0.1 * X[0];
    F[1][0] = -0.15 * X[1], F[1][1] = 1. + 0.4 * X[1] - 0.15 * X[0];
    F[2][2]                 = 1.;
    const Tensor<2, 3> Finv = inverse_deformation_gradient(F);
    Tensor<3, dim>     hessian_u;
    hessian_u[0][0][0] = 0.6, hessian_u[0][0][1] = hessian_u[0][1][0] = 0.1;
    hessian_u[1][1][1] = 0.4, hessian_u[1][0][1] = hessian_u[1][1][0] = -0.15;
    const Tensor<1, dim> grad_x_q(
      {2. * x[0] * x[1], x[0] * x[0] + std::cos(x[1])});
    const double   e = 1e-4;
    Tensor<2, dim> H;
    for (unsigned int a = 0; a < dim; ++a)
      for (unsigned int b = 0; b < dim; ++b)
        {
          Tensor<1, dim> ea, eb;
          ea[a] = e, eb[b] = e;
          H[a][b] = (q(X + ea + eb) - q(X + ea - eb) - q(X - ea + eb) +
                     q(X - ea - eb)) /
                    (4. * e * e);
        }
    const double exact = 2. * x[1] - std::sin(x[1]);
    const double lap   = spatial_laplacian(Finv, H, grad_x_q, hessian_u);
    // Without the curvature of the map: zero Hessians of u.
    const double lap_F = spatial_laplacian(Finv, H, grad_x_q, Tensor<3, dim>());
    out << "spatial Laplacian on a curved mesh map: exact: "
        << (std::abs(lap - exact) < 1e-6 ? "yes" : "NO")
        << ", the map's curvature term needed: "
        << (std::abs(lap_F - exact) > 0.1 ? "yes" : "NO") << std::endl;
  }
  for (const bool axi : {false, true})
    {
      Parameters::All  p;
      ParameterHandler prm;
      p.read_from_string(
        std::string("subsection Geometry\n set Coordinate system = ") +
          (axi ? "axisymmetric" : "planar") +
          "\n set Solid region = false\nend\n"
          "subsection Initial conditions\n set Drop radius = 0.25\n"
          " set Drop center = " +
          (axi ? "0" : "0.4") +
          ", 1\n set Drop velocity = 0.3, -1\n set Wall image = false\n"
          "end\n",
        prm);
      if (axi)
        p.initial_conditions.drop_velocity[0] = 0.; // on the axis
      const InitialFluidFunction f(p, 0.01);
      const Point<dim>           c       = p.initial_conditions.drop_center;
      double                     div_max = 0., jump_max = 0.;
      const double               h = 1e-5;
      for (unsigned int k = 0; k < 40; ++k)
        {
          const double   a = 0.1 + 3. * k / 40.;
          Tensor<1, dim> e;
          e[0] = std::cos(a), e[1] = std::sin(a);
          if (axi && e[0] < 0.)
            e[0] = -e[0];
          for (const double rr : {0.3, 0.45, 0.8})
            {
              const Point<dim> x   = c + rr * e;
              double           div = 0.;
              for (unsigned int d = 0; d < dim; ++d)
                {
                  Point<dim> xp = x, xm = x;
                  xp[d] += h, xm[d] -= h;
                  div += (f.drop_velocity(xp)[d] - f.drop_velocity(xm)[d]) /
                         (2. * h);
                }
              if (axi)
                div += f.drop_velocity(x)[0] / x[0];
              div_max = std::max(div_max, std::abs(div));
            }
          const Point<dim> xs = c + (0.25 + 1e-9) * e;
          jump_max            = std::max(jump_max,
                              std::abs((f.drop_velocity(xs) -
                                        p.initial_conditions.drop_velocity) *
                                       e));
        }
      out << (axi ? "axisymmetric" : "planar")
          << " drop flow divergence-free outside: "
          << (div_max < 1e-6 ? "yes" : "NO")
          << ", normal velocity continuous at the surface: "
          << (jump_max < 1e-6 ? "yes" : "NO") << std::endl;
    }

  // Time-derivative weights: BDF2 with variable steps is exact for
  // quadratics in t, backward Euler (no history) for linear ones.
  {
    const auto   y  = [](const double t) { return 1. + 3. * t - 2. * t * t; };
    const auto   dy = [](const double t) { return 3. - 4. * t; };
    double       error = 0.;
    const double t1    = 0.7;
    for (const auto &[dt, dt_old] : {std::make_pair(0.1, 0.1),
                                     std::make_pair(0.1, 0.25),
                                     std::make_pair(0.2, 0.05)})
      {
        const auto c = FluidKernels::time_derivative_weights(dt, dt_old);
        error        = std::max(error,
                         std::abs(c[0] * y(t1) + c[1] * y(t1 - dt) +
                                  c[2] * y(t1 - dt - dt_old) - dy(t1)));
      }
    const auto   be = FluidKernels::time_derivative_weights(0.1, 0.);
    const double lin =
      std::abs(be[0] * 2. * t1 + be[1] * 2. * (t1 - 0.1) - 2.) +
      std::abs(be[2]);
    out << "time-derivative weights: BDF2 exact for quadratics (variable "
           "steps): "
        << (error < 1e-12 ? "yes" : "NO")
        << ", backward Euler without history: " << (lin < 1e-12 ? "yes" : "NO")
        << std::endl;
  }

  // Mesh stiffness k_f (h_f/h_K)^chi J^-beta: the size and Jacobian
  // factors, J-independent for beta = 0, finite at an inverted cell.
  {
    using FluidKernels::mesh_stiffness;
    const double size = std::abs(mesh_stiffness(3., 0.5, 2., 0.5, 0.) - 0.75);
    const double jac  = std::abs(mesh_stiffness(3., 0.5, 2., 0.5, 2.) - 3.);
    const double floor =
      std::abs(mesh_stiffness(3., 1., 1., -0.5, 1.) - 3. / 1e-2);
    // With the stretch exponent: (J^-2 + J^2 - 1) is 1 at J = 1, 4 + 0.25 -
    // 1 at J = 1/2 and 0.25 + 4 - 1 at J = 2: a cell stretched twice is as
    // stiff as one compressed twice, where J^-2 alone gives 0.25.
    const double stretch =
      std::abs(mesh_stiffness(3., 1., 1., 2., 2., 2.) - 3. * 3.25) +
      std::abs(mesh_stiffness(3., 1., 1., 0.5, 2., 2.) - 3. * 3.25) +
      std::abs(mesh_stiffness(3., 1., 1., 1., 2., 2.) - 3.);
    out << "mesh stiffness: size factor: " << (size < 1e-14 ? "yes" : "NO")
        << ", Jacobian factor: " << (jac < 1e-14 ? "yes" : "NO")
        << ", bounded at an inverted cell: " << (floor < 1e-10 ? "yes" : "NO")
        << ", stretched as compressed: " << (stretch < 1e-13 ? "yes" : "NO")
        << std::endl;
  }
  // Density-scaled surface force: the weight's mean over the profile is 1
  // (midpoint rule, exact for the linear weight), so the jump is kept; it
  // is 2 rho_g / (rho_l + rho_g) in the gas and clipped outside [0, 1].
  {
    using FluidKernels::density_scaled_weight;
    const double       rho_l = 1000., rho_g = 1.2;
    const unsigned int m    = 1000;
    double             mean = 0.;
    for (unsigned int k = 0; k < m; ++k)
      mean += density_scaled_weight((k + 0.5) / m, rho_l, rho_g) / m;
    const double gas     = std::abs(density_scaled_weight(0., rho_l, rho_g) -
                                2. * rho_g / (rho_l + rho_g));
    const double clipped = std::abs(density_scaled_weight(-0.1, rho_l, rho_g) -
                                    density_scaled_weight(0., rho_l, rho_g)) +
                           std::abs(density_scaled_weight(1.1, rho_l, rho_g) -
                                    density_scaled_weight(1., rho_l, rho_g));
    out << "density-scaled surface force weight: mean 1 over the profile: "
        << (std::abs(mean - 1.) < 1e-12 ? "yes" : "NO")
        << ", gas value: " << (gas < 1e-15 ? "yes" : "NO")
        << ", clipped: " << (clipped < 1e-15 ? "yes" : "NO") << std::endl;
  }

  // The length of the recovered normal in the regularisation flux equals
  // that of the pointwise normal -grad phi / |grad phi|_delta on the
  // equilibrium profile, is 1 in the band and fades to 0 in the tails.
  {
    using FluidKernels::recovered_normal_length;
    const double epsilon = 0.01, delta = 1e-3 / epsilon;
    double       worst = 0.;
    for (double d = -20. * epsilon; d <= 20. * epsilon; d += 0.1 * epsilon)
      {
        const double phi  = FluidKernels::interface_profile(d, epsilon);
        const double grad = phi * (1. - phi) / epsilon;
        worst =
          std::max(worst,
                   std::abs(recovered_normal_length(phi, delta * epsilon) -
                            grad / std::sqrt(grad * grad + delta * delta)));
      }
    const double band = recovered_normal_length(0.5, delta * epsilon);
    const double tail = recovered_normal_length(1e-6, delta * epsilon);
    out << "recovered normal length: that of the pointwise normal on the "
        << "profile: " << (worst < 1e-12 ? "yes" : "NO")
        << ", 1 in the band: " << (std::abs(band - 1.) < 1e-5 ? "yes" : "NO")
        << ", faded in the tail: " << (tail < 1.01e-3 ? "yes" : "NO")
        << ", outside [0, 1]: "
        << (recovered_normal_length(-0.1, delta * epsilon) == 0. &&
                recovered_normal_length(1.1, delta * epsilon) == 0. ?
              "yes" :
              "NO")
        << std::endl;
  }

  // The contact-line pull integrates to sigma across the equilibrium
  // profile, with the density-scaled weight as in the assembly; with the
  // capillary stress's delta as its regularisation it would not.
  {
    using FluidKernels::contact_line_pull;
    using FluidKernels::density_scaled_weight;
    const double epsilon = 0.01, sigma = 0.07, dd = 1e-3 * epsilon;
    double       with_pull_delta = 0., with_delta = 0.;
    for (double d = -40. * epsilon; d <= 40. * epsilon; d += dd)
      {
        const double   phi = FluidKernels::interface_profile(d, epsilon);
        Tensor<1, dim> g_t;
        g_t[0]         = phi * (1. - phi) / epsilon;
        const double w = density_scaled_weight(phi, 1000., 1.);
        with_pull_delta +=
          w * contact_line_pull(g_t, sigma, 1e-6 / epsilon) * dd / sigma;
        with_delta +=
          w * contact_line_pull(g_t, sigma, 1e-3 / epsilon) * dd / sigma;
      }
    out << "contact-line pull across the profile / sigma: "
        << std::setprecision(6) << with_pull_delta
        << " (with the stress's delta: " << std::setprecision(4) << with_delta
        << "), zero where phi is flat: "
        << (contact_line_pull(Tensor<1, dim>(), sigma, 1e-6 / epsilon) == 0. ?
              "yes" :
              "NO")
        << std::endl;
  }

  // The wetting gradient meets the wall at the contact angle, measured
  // through the liquid (G points into it), keeps the tangential direction,
  // leaves 90 degrees alone and a corner's zero at zero.
  {
    using FluidKernels::wetting_gradient;
    const Tensor<1, dim> nu({0., -1.}), G_t({-0.3, 0.});
    bool                 angle = true;
    for (const double degrees : {30., 60., 120., 150.})
      {
        const double         theta = degrees * numbers::PI / 180.;
        const Tensor<1, dim> G =
          wetting_gradient(G_t, nu, std::cos(theta) / std::sin(theta));
        const Tensor<1, dim> n = G / G.norm();
        angle = angle && std::abs(n * nu - std::cos(theta)) < 1e-14 &&
                std::abs(n[0] + std::sin(theta)) < 1e-14;
      }
    out << "wetting gradient: n . nu = cos theta with the wall's tangent "
           "kept: "
        << (angle ? "yes" : "NO") << ", 90 degrees unchanged: "
        << (wetting_gradient(G_t, nu, 0.) == G_t ? "yes" : "NO")
        << ", zero at a corner: "
        << (wetting_gradient(Tensor<1, dim>(), nu, 1.).norm() == 0. ? "yes" :
                                                                      "NO")
        << std::endl;
  }
}
