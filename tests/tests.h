#ifndef impinge_tests_tests_h
#define impinge_tests_tests_h

// Helpers of the .cc tests: the file "output" that the deal.II harness
// compares, written by rank 0 only.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <impinge/core/parameters.h>
#include <impinge/solver/simulator.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace impinge_tests
{
  inline std::ostream &
  output()
  {
    static std::unique_ptr<std::ostream> stream;
    if (!stream)
      {
        if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
          stream = std::make_unique<std::ofstream>("output");
        else
          stream = std::make_unique<std::ofstream>("/dev/null");
      }
    return *stream;
  }

  /**
   * Subsections Physics and Fluid of a one-phase flow without gravity: both
   * phases with density @p rho and viscosity @p mu, no surface tension,
   * phi = 1 carried in through inflow and open boundaries. @p extra is added
   * to subsection Fluid. With Newton iterating to 1e-12, as the flow tests
   * that compare with exact solutions need.
   */
  inline std::string
  one_phase_flow(const double rho, const double mu, const std::string &extra)
  {
    std::ostringstream s;
    s << std::setprecision(16)
      << "subsection Physics\n  set Gravity = 0, 0\nend\n"
      << "subsection Fluid\n  set Liquid density = " << rho
      << "\n  set Liquid viscosity = " << mu << "\n  set Gas density = " << rho
      << "\n  set Gas viscosity = " << mu
      << "\n  set Surface tension = 0\n  set Mobility = 1\n"
      << "  set Inflow phase field = 1\n"
      << extra << "end\n"
      << "subsection Newton\n  set Relative residual tolerance = 1e-12\n"
      << "  set Update tolerance = 1e-12\nend\n";
    return s.str();
  }

  /** A steady state as one backward-Euler step of 1e8 s, the linear solver
   * to 1e-12. */
  inline std::string
  steady_solve()
  {
    return "subsection Time stepping\n  set Time step = 1e8\n"
           "  set End time = 1e8\nend\n"
           "subsection Linear solver\n  set Relative tolerance = 1e-12\nend\n";
  }

  /**
   * Parameters of a small coupled case: a water drop (R = 0.25) falling at
   * 1 m/s onto a soft elastic substrate (E = 2e5 Pa), two-way coupled with
   * harmonic mesh motion, surface tension and gravity, two steps of 0.02 s
   * on an adaptive mesh with hanging nodes. @p fluid is added to subsection
   * Fluid, @p rest (the linear solver, output) after it.
   */
  inline std::string
  drop_on_soft_substrate(const bool         axisymmetric,
                         const std::string &fluid,
                         const std::string &rest)
  {
    std::ostringstream s;
    s << "subsection Geometry\n"
      << "  set Coordinate system = "
      << (axisymmetric ? "axisymmetric" : "planar") << "\n"
      << "  set Width = 1\n  set Fluid height = 1\n  set Solid height = 0.5\n"
      << "  set Solid region = true\n  set Coarse cell size = 0.25\nend\n"
      << "subsection Solid\n  set Density = 1500\n"
      << "  set Young's modulus = 2e5\n  set Poisson ratio = 0.3\nend\n"
      << "subsection Physics\n  set Gravity = 0, -10\n"
      << "  set Coupling = two-way\n  set Reference length = 0.25\n"
      << "  set Reference velocity = 1\nend\n"
      << "subsection Fluid\n"
      << "  set Liquid density = 1000\n  set Liquid viscosity = 0.1\n"
      << "  set Gas density = 10\n  set Gas viscosity = 0.01\n"
      << "  set Surface tension = 1\n  set Mesh motion = harmonic\n"
      << fluid << "end\n"
      << "subsection Time stepping\n  set Scheme = theta\n  set Theta = 1\n"
      << "  set Time step = 0.02\n  set CFL number = 0\n"
      << "  set End time = 0.04\nend\n"
      << "subsection Mesh refinement\n"
      << "  set Initial global refinements = 1\n  set Maximum level = 2\n"
      << "  set Interface refinement = true\nend\n"
      << "subsection Boundary conditions\n"
      << "  set Roller = 0, 3, 5\n  set Fixed = 2\n  set Open = 4\nend\n"
      << "subsection Initial conditions\n  set Drop radius = 0.25\n"
      << "  set Drop center = " << (axisymmetric ? "0" : "0.5")
      << ", 0.3\n  set Drop velocity = 0, -1\nend\n"
      << rest;
    return s.str();
  }

  /** Run the axisymmetric drop_on_soft_substrate() case with @p rest and
   * return what @p after reads off the simulator at the end. */
  template <typename After>
  auto
  run_drop_on_soft_substrate(const std::string &rest, After &&after)
  {
    impinge::Parameters::All parameters;
    dealii::ParameterHandler prm;
    parameters.read_from_string(drop_on_soft_substrate(true, "", rest), prm);
    impinge::Simulator sim(parameters, MPI_COMM_WORLD);
    sim.run();
    return after(sim);
  }

  /** |a - b| <= tol scale: agreement to a tolerance relative to the
   * quantity's scale (not to |a|, which may pass through zero). */
  inline bool
  agree(const double a, const double b, const double scale, const double tol)
  {
    return std::abs(a - b) <= tol * scale;
  }

  /** How far two lists of point values are apart, against their scale. */
  struct PointDifference
  {
    /** The lists have the same length (else the difference is meaningless). */
    bool same_size;
    /** max_i |a_i - b_i|. */
    double largest;
    /** max_i |b_i|: the values' scale. */
    double scale;

    /** The lists agree to @p tol of their scale. */
    bool
    within(const double tol) const
    {
      return same_size && largest <= tol * scale;
    }
  };

  /** The largest pointwise difference of @p a and @p b and the scale of
   * @p b, so that tests compare point values relative to the field's size
   * rather than to each value (many pass through zero). */
  inline PointDifference
  largest_difference(const std::vector<double> &a, const std::vector<double> &b)
  {
    PointDifference d{a.size() == b.size(), 0., 0.};
    for (const double x : b)
      d.scale = std::max(d.scale, std::abs(x));
    for (unsigned int i = 0; d.same_size && i < a.size(); ++i)
      d.largest = std::max(d.largest, std::abs(a[i] - b[i]));
    return d;
  }

  /** The answer of an assertion in the expected output. */
  inline const char *
  check(const bool ok)
  {
    return ok ? "yes" : "NO";
  }

  /** What the tests that compare two Newton paths read off a run of the
   * drop on the soft substrate. */
  struct DropRun
  {
    impinge::RunStatistics stats;
    std::vector<double>    points;
    double                 time = 0.;
  };

  /** The settings under which the Newton-path tests compare an option on
   * and off: backward Euler from the extrapolated guess, CFL-controlled
   * steps (no two of the same size) to t = 0.1 s, FGMRES under the block
   * preconditioner to 1e-8, the mesh adapted every @p interval steps. The
   * option under test follows in subsection entries of its own. */
  inline std::string
  cfl_drop_settings(const unsigned int interval)
  {
    return "subsection Time stepping\n  set Scheme = theta\n"
           "  set Theta = 1\n  set CFL number = 0.25\n"
           "  set Maximum time step = 0.02\n  set End time = 0.1\nend\n"
           "subsection Mesh refinement\n  set Refinement interval = " +
           std::to_string(interval) +
           "\nend\n"
           "subsection Linear solver\n  set Method = fgmres\n"
           "  set Relative tolerance = 1e-8\nend\n"
           "subsection Newton\n  set Extrapolated initial guess = always\n"
           "end\n";
  }

  /** Subsection Output of a drop run into @p directory, without progress
   * lines, with nine points: one on the substrate surface, five in the
   * drop and the gas, three in the substrate. */
  inline std::string
  drop_output_with_points(const std::string &directory)
  {
    return "subsection Output\n  set Directory = " + directory +
           "\n  set Progress = false\n"
           "  set Points = 0.1, 0; 0.2, 0.3; 0.05, 0.45; 0.3, 0.1; "
           "0.6, 0.6; 0.9, 0.9; 0.4, -0.1; 0.15, -0.35; 0.8, -0.45\nend\n";
  }

  /** Run run_drop_on_soft_substrate() with @p rest, output into
   * @p directory, and u, v, p at nine points in the drop, the gas and the
   * substrate. */
  inline DropRun
  run_drop_with_points(const std::string &rest, const std::string &directory)
  {
    return run_drop_on_soft_substrate(
      rest + drop_output_with_points(directory),
      [](const impinge::Simulator &sim) {
        return DropRun{sim.statistics(), sim.point_values(), sim.time()};
      });
  }

  /** Print that runs @p a and @p b took the same steps and that their point
   * values, liquid volume and solid kinetic energy agree to 1e-6 of their
   * scale; returns the point difference. */
  inline PointDifference
  compare_drop_runs(std::ostream &out, const DropRun &a, const DropRun &b)
  {
    const auto  points = largest_difference(a.points, b.points);
    const auto &la = a.stats.last, &lb = b.stats.last;
    out << "both runs: " << a.stats.steps << " and " << b.stats.steps
        << " steps to t = " << a.time << " and " << b.time << " s\n"
        << "liquid volume " << lb.liquid_volume << " m^3, solid kinetic energy "
        << lb.kinetic_energy << " J\n"
        << "u, v, p at the nine points agree to 1e-6 of their scale: "
        << check(points.within(1e-6)) << '\n'
        << "liquid volume agrees to 1e-6: "
        << check(
             agree(la.liquid_volume, lb.liquid_volume, lb.liquid_volume, 1e-6))
        << '\n'
        << "solid kinetic energy agrees to 1e-6: "
        << check(agree(
             la.kinetic_energy, lb.kinetic_energy, lb.kinetic_energy, 1e-6))
        << '\n';
    return points;
  }
  /**
   * The sessile drop of prm/sessile_drop.prm (axisymmetric, two-way
   * coupled, curvature form, direct solver, extrapolated guess with reused
   * factors), with or without gravity, the interface band at refinement
   * @p level, steps of @p dt to @p end_time. @p fluid is added to subsection
   * Fluid (e.g. a contact angle), @p drop_y is the height of the drop's
   * centre (0: the hemisphere; -R cos theta: the cap of angle theta).
   */
  inline std::string
  sessile_drop_input(const bool         gravity,
                     const unsigned int level,
                     const double       dt,
                     const double       end_time,
                     const std::string &fluid  = "",
                     const double       drop_y = 0.)
  {
    std::ostringstream s;
    s << "subsection Geometry\n"
      << "  set Coordinate system = axisymmetric\n"
      << "  set Width = 2.5e-3\n  set Fluid height = 2.5e-3\n"
      << "  set Solid height = 1e-3\n  set Solid region = true\n"
      << "  set Coarse cell size = 2.5e-4\nend\n"
      << "subsection Solid\n  set Density = 2000\n"
      << "  set Young's modulus = 1e8\n  set Poisson ratio = 0.3\nend\n"
      << "subsection Physics\n"
      << "  set Gravity = 0, " << (gravity ? -10 : 0) << "\n"
      << "  set Coupling = two-way\n  set Reference length = 1e-3\n"
      << "  set Reference velocity = 0.07\n"
      << "  set Reference pressure = 140\nend\n"
      << "subsection Fluid\n"
      << "  set Liquid density = 1000\n  set Liquid viscosity = 1\n"
      << "  set Gas density = 1\n  set Gas viscosity = 0.01\n"
      << "  set Surface tension = 0.07\n"
      << "  set Surface tension treatment = semi-implicit\n"
      << "  set Surface force = curvature\n"
      << "  set Density-scaled surface force = true\n"
      << "  set Mesh motion = harmonic\n  set Phase field limiter = true\n"
      << "  set Mobility = 1e-3\n  set Curvature tail threshold = 1e-3\n"
      << fluid << "end\n"
      << "subsection Time stepping\n  set Scheme = theta\n  set Theta = 1\n"
      << "  set Time step = " << dt << "\n  set CFL number = 0\n"
      << "  set End time = " << end_time << "\nend\n"
      << "subsection Mesh refinement\n"
      << "  set Initial global refinements = 0\n"
      << "  set Maximum level = " << level << "\n"
      << "  set Interface refinement = true\n"
      << "  set Refinement interval = 5\nend\n"
      << "subsection Linear solver\n  set Method = direct\nend\n"
      << "subsection Newton\n  set Extrapolated initial guess = always\n"
      << "  set Reuse Jacobian = true\nend\n"
      << "subsection Boundary conditions\n  set Roller = 0, 3, 5\n"
      << "  set Fixed = 2\n  set Open = 4\nend\n"
      << "subsection Initial conditions\n  set Drop radius = 1e-3\n"
      << "  set Drop center = 0, " << drop_y
      << "\n  set Drop velocity = 0, 0\nend\n"
      << "subsection Output\n  set Directory = output_sessile_drop\n"
      << "  set Progress = false\nend\n";
    return s.str();
  }
} // namespace impinge_tests

#endif
