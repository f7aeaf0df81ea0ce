#ifndef impinge_core_extrapolation_h
#define impinge_core_extrapolation_h

#include <array>

namespace impinge
{
  /**
   * The weights of x_n, x_{n-1}, x_{n-2} in the quadratic through the three
   * levels, evaluated at t_n + @p dt, for the steps @p dt_1 = t_n - t_{n-1}
   * and @p dt_2 = t_{n-1} - t_{n-2} (Lagrange interpolation on
   * variable steps; with equal steps 3, -3, 1). The Newton guess from it
   * (`Newton/Extrapolated initial guess = quadratic`) is exact for states
   * quadratic in time, where the linear guess is exact only for linear ones.
   */
  inline std::array<double, 3>
  quadratic_extrapolation_weights(const double dt,
                                  const double dt_1,
                                  const double dt_2)
  {
    return {{(dt + dt_1) * (dt + dt_1 + dt_2) / (dt_1 * (dt_1 + dt_2)),
             -dt * (dt + dt_1 + dt_2) / (dt_1 * dt_2),
             dt * (dt + dt_1) / (dt_2 * (dt_1 + dt_2))}};
  }
} // namespace impinge

#endif
