#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/vector.h>

#include <impinge/core/parameters.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace impinge
{
  namespace Parameters
  {
    using namespace dealii;

    namespace
    {
      /** Parse a comma separated list of boundary ids. */
      std::set<types::boundary_id>
      parse_ids(const std::string &text)
      {
        std::set<types::boundary_id> ids;
        for (const auto &s : Utilities::split_string_list(text, ','))
          ids.insert(
            static_cast<types::boundary_id>(Utilities::string_to_int(s)));
        return ids;
      }

      /** Folder of the parameter file being read ("" for a string). */
      std::string input_directory;

      /** A file named in the input: as given if it exists there (absolute,
       * or relative to the working directory), else relative to the
       * parameter file's folder if it exists there; unchanged otherwise
       * (the caller reports it). */
      std::string
      resolve_input_path(const std::string &name)
      {
        if (name.empty() || std::ifstream(name) || input_directory.empty() ||
            std::filesystem::path(name).is_absolute())
          return name;
        const std::string beside =
          (std::filesystem::path(input_directory) / name).string();
        return std::ifstream(beside) ? beside : name;
      }

      /** Throw an input error naming the entry. */
      [[noreturn]] void
      input_error(const std::string &entry, const std::string &what)
      {
        throw ExcInvalidInput("The entry <" + entry + "> " + what);
      }

      /** 'a=1, b=2' into a map (with pi); throws on malformed pairs. */
      std::map<std::string, double>
      parse_constants(const std::string &text)
      {
        std::map<std::string, double> c = {{"pi", numbers::PI},
                                           {"Pi", numbers::PI}};
        for (const auto &s : Utilities::split_string_list(text, ','))
          {
            const auto kv = Utilities::split_string_list(s, '=');
            if (kv.size() != 2)
              throw std::runtime_error("not a name=value pair: " + s);
            c[kv[0]] = Utilities::string_to_double(kv[1]);
          }
        return c;
      }

      const std::string id_list_pattern_doc =
        " Comma separated boundary ids (see doc/geometry.md).";
    } // namespace


    // ------------------------------------------------------------ Geometry
    void
    Geometry::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Geometry");
      prm.declare_entry("Coordinate system",
                        "axisymmetric",
                        Patterns::Selection("planar|axisymmetric"),
                        "planar: plane strain / planar flow in (x, y); "
                        "axisymmetric: (r, z) = (x, y), integrals carry "
                        "2 pi r, hoop terms active.");
      prm.declare_entry("Width",
                        "2e-3",
                        Patterns::Double(0., 1e3),
                        "Radial (or x) extent W of both boxes [m]. Seed: 8R.");
      prm.declare_entry("Inner radius",
                        "0",
                        Patterns::Double(0., 1e3),
                        "r (or x) of the left side of both boxes [m]; 0: the "
                        "axis. A positive value makes an annulus (its left "
                        "side keeps boundary id 0).");
      prm.declare_entry("Fluid height",
                        "1e-3",
                        Patterns::Double(0., 1e3),
                        "Height H_f of the fluid box z in [0, H_f] [m]. "
                        "Seed: 4R.");
      prm.declare_entry("Solid height",
                        "2.5e-3",
                        Patterns::Double(0., 1e3),
                        "Height H_s of the solid box z in [-H_s, 0] [m]. "
                        "Seed: 10R.");
      prm.declare_entry("Fluid region",
                        "true",
                        Patterns::Bool(),
                        "Mesh the fluid box (material id 0).");
      prm.declare_entry("Solid region",
                        "true",
                        Patterns::Bool(),
                        "Mesh the solid box (material id 1).");
      prm.declare_entry("Coarse cell size",
                        "5e-4",
                        Patterns::Double(0., 1e3),
                        "Edge length of the coarse cells before refinement "
                        "[m]; the box sides are rounded to a whole number of "
                        "cells.");
      prm.declare_entry("Mesh file",
                        "",
                        Patterns::Anything(),
                        "A gmsh .msh file (a relative path is taken from the "
                        "working directory, else from the parameter file's "
                        "folder) with material ids 0 (fluid) / 1 (solid) "
                        "as physical surface tags and boundary ids as physical "
                        "line tags. Empty: generate the box layout.");
      prm.leave_subsection();
    }

    void
    Geometry::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Geometry");
      coordinate_system = prm.get("Coordinate system") == "planar" ?
                            CoordinateSystem::planar :
                            CoordinateSystem::axisymmetric;
      width             = prm.get_double("Width");
      inner_radius      = prm.get_double("Inner radius");
      fluid_height      = prm.get_double("Fluid height");
      solid_height      = prm.get_double("Solid height");
      with_fluid        = prm.get_bool("Fluid region");
      with_solid        = prm.get_bool("Solid region");
      coarse_cell_size  = prm.get_double("Coarse cell size");
      mesh_file         = resolve_input_path(prm.get("Mesh file"));
      prm.leave_subsection();

      if (mesh_file.empty())
        {
          if (!with_fluid && !with_solid)
            input_error("Geometry/Solid region",
                        "and <Geometry/Fluid region> are both false: there "
                        "is nothing to mesh.");
          if (width <= 0.)
            input_error("Geometry/Width", "must be positive.");
          if (with_solid && solid_height <= 0.)
            input_error("Geometry/Solid height", "must be positive.");
          if (with_fluid && fluid_height <= 0.)
            input_error("Geometry/Fluid height", "must be positive.");
          if (coarse_cell_size <= 0.)
            input_error("Geometry/Coarse cell size", "must be positive.");
        }
      else if (!std::ifstream(mesh_file))
        input_error("Geometry/Mesh file",
                    "names the file '" + mesh_file +
                      "', which cannot be opened.");
    }


    // ------------------------------------------------------ FiniteElements
    void
    FiniteElements::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Finite elements");
      prm.declare_entry("Velocity degree",
                        "2",
                        Patterns::Integer(1, 4),
                        "Degree k of the continuous Q_k velocity [-].");
      prm.declare_entry("Displacement degree",
                        "2",
                        Patterns::Integer(1, 4),
                        "Degree of the continuous displacement (solid "
                        "displacement and mesh displacement) [-].");
      prm.declare_entry("Pressure degree",
                        "1",
                        Patterns::Integer(1, 3),
                        "Degree of the continuous pressure [-].");
      prm.declare_entry("Phase field degree",
                        "1",
                        Patterns::Integer(1, 3),
                        "Degree of the continuous phase field [-].");
      prm.leave_subsection();
    }

    void
    FiniteElements::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Finite elements");
      velocity_degree     = prm.get_integer("Velocity degree");
      displacement_degree = prm.get_integer("Displacement degree");
      pressure_degree     = prm.get_integer("Pressure degree");
      phase_field_degree  = prm.get_integer("Phase field degree");
      prm.leave_subsection();
      if (velocity_degree != displacement_degree)
        input_error("Finite elements/Velocity degree",
                    "must equal <Displacement degree>: the kinematic "
                    "equation du/dt = v is posed in one space.");
    }


    // --------------------------------------------------------------- Solid
    void
    Solid::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Solid");
      prm.declare_entry("Density",
                        "4430",
                        Patterns::Double(0.),
                        "Reference density rho_s [kg/m^3] (Ti-6Al-4V).");
      prm.declare_entry("Young's modulus",
                        "113.8e9",
                        Patterns::Double(0.),
                        "Young's modulus E [Pa] (Ti-6Al-4V).");
      prm.declare_entry("Poisson ratio",
                        "0.342",
                        Patterns::Double(-1., 0.5),
                        "Poisson ratio nu [-], in (-1, 0.5).");
      prm.leave_subsection();
    }

    void
    Solid::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Solid");
      density        = prm.get_double("Density");
      youngs_modulus = prm.get_double("Young's modulus");
      poisson_ratio  = prm.get_double("Poisson ratio");
      prm.leave_subsection();
      if (density <= 0.)
        input_error("Solid/Density", "must be positive.");
      if (youngs_modulus <= 0.)
        input_error("Solid/Young's modulus", "must be positive.");
      if (poisson_ratio >= 0.5 || poisson_ratio <= -1.)
        input_error("Solid/Poisson ratio", "must lie in (-1, 0.5).");
    }

    double
    Solid::lambda() const
    {
      return poisson_ratio * youngs_modulus /
             ((1. + poisson_ratio) * (1. - 2. * poisson_ratio));
    }

    double
    Solid::mu() const
    {
      return youngs_modulus / (2. * (1. + poisson_ratio));
    }

    double
    Solid::p_wave_speed() const
    {
      return std::sqrt((lambda() + 2. * mu()) / density);
    }

    double
    Solid::s_wave_speed() const
    {
      return std::sqrt(mu() / density);
    }


    // ------------------------------------------------------------- Physics
    void
    Physics::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Physics");
      prm.declare_entry("Gravity",
                        "0, -9.81",
                        Patterns::List(Patterns::Double(), dim, dim),
                        "Gravitational acceleration g (x, y) [m/s^2]; the "
                        "seed's points in the impact direction, -y.");
      prm.declare_entry("Reference length",
                        "250e-6",
                        Patterns::Double(0.),
                        "R [m]: r* = r/R, t* = t V0/R.");
      prm.declare_entry("Reference velocity",
                        "100",
                        Patterns::Double(0.),
                        "V0 [m/s]: V* = V/V0, t* = t V0/R.");
      prm.declare_entry("Reference pressure",
                        "143e6",
                        Patterns::Double(0.),
                        "p_wh [Pa]: p* = p/p_wh, stresses in units of p_wh.");
      prm.declare_entry("Contact time",
                        "-1",
                        Patterns::Double(),
                        "Time [s] at which t* = 0. Negative: the geometric "
                        "contact time of the drop, gap / V0 (0 without a "
                        "drop).");
      prm.declare_entry("Coupling",
                        "two-way",
                        Patterns::Selection(
                          "two-way|partitioned|one-way|rigid"),
                        "With fluid and solid cells: two-way solves fluid, "
                        "mesh motion and solid in one Newton system; rigid "
                        "holds the solid at rest (v = u = 0 on its DoFs), a "
                        "no-slip substrate; one-way runs the fluid on a "
                        "rigid substrate (no solid cells, the surface a "
                        "fixed wall) into <Output/Directory>/fluid, writing "
                        "the wall traction history, then the solid alone "
                        "driven by it on its surface into "
                        "<Output/Directory>/solid; partitioned solves the "
                        "two-way problem by fixed-point iterations between "
                        "fluid and solid with Aitken relaxation "
                        "(<Partitioned coupling>, doc/coupling.md).");
      prm.leave_subsection();
    }

    void
    Physics::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Physics");
      const auto g = Utilities::string_to_double(
        Utilities::split_string_list(prm.get("Gravity"), ','));
      for (unsigned int d = 0; d < dim; ++d)
        gravity[d] = g[d];
      reference_length   = prm.get_double("Reference length");
      reference_velocity = prm.get_double("Reference velocity");
      reference_pressure = prm.get_double("Reference pressure");
      contact_time       = prm.get_double("Contact time");
      coupling           = prm.get("Coupling");
      prm.leave_subsection();
      if (reference_length <= 0.)
        input_error("Physics/Reference length", "must be positive.");
      if (reference_velocity <= 0.)
        input_error("Physics/Reference velocity", "must be positive.");
      if (reference_pressure <= 0.)
        input_error("Physics/Reference pressure", "must be positive.");
    }


    // ------------------------------------------------- PartitionedCoupling
    void
    PartitionedCoupling::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Partitioned coupling");
      prm.declare_entry("Maximum iterations",
                        "50",
                        Patterns::Integer(1),
                        "Fluid-solid iterations per time step of <Physics/"
                        "Coupling> = partitioned; a step that needs more is "
                        "retried with half the step size.");
      prm.declare_entry("Initial relaxation",
                        "0.5",
                        Patterns::Double(),
                        "Relaxation factor of the interface state in the "
                        "first iteration of a step [-]; Aitken's rule sets "
                        "the later ones. Must lie in (0, 1].");
      prm.declare_entry("Tolerance",
                        "1e-8",
                        Patterns::Double(0.),
                        "Converged when the interface state (u, v at the "
                        "interface DoFs) changes by less than this in one "
                        "iteration, relative to its change over the step "
                        "[-], or when the residual of the monolithic system "
                        "meets the <Newton> tolerances.");
      prm.leave_subsection();
    }

    void
    PartitionedCoupling::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Partitioned coupling");
      max_iterations     = prm.get_integer("Maximum iterations");
      initial_relaxation = prm.get_double("Initial relaxation");
      tolerance          = prm.get_double("Tolerance");
      prm.leave_subsection();
      if (!(initial_relaxation > 0. && initial_relaxation <= 1.))
        input_error("Partitioned coupling/Initial relaxation",
                    "must lie in (0, 1].");
    }


    // -------------------------------------------------------- TimeStepping
    void
    TimeStepping::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Time stepping");
      prm.declare_entry("Scheme",
                        "energy conserving",
                        Patterns::Selection("energy conserving|theta|BDF2"),
                        "energy conserving: midpoint rule with the SVK stress "
                        "F_{n+1/2} (S_n + S_{n+1})/2, conserves the discrete "
                        "energy exactly (doc/formulation.md, eq. (S7)); theta: "
                        "theta-weighted stresses and kinematics, dissipative "
                        "for theta > 1/2. With both, the fluid is backward "
                        "Euler. BDF2: fluid, mesh velocity and solid by the "
                        "variable-step BDF2 formula, all terms at t_{n+1} "
                        "(second order, A-stable, mildly dissipative; the "
                        "first step is backward Euler); the phase field "
                        "stays backward Euler.");
      prm.declare_entry("Theta",
                        "0.5",
                        Patterns::Double(0.5, 1.),
                        "theta of the theta scheme [-]: 1 backward Euler, 0.5 "
                        "Crank-Nicolson, 0.5 + dt/T for mild damping.");
      prm.declare_entry("Time step",
                        "1e-9",
                        Patterns::Double(0.),
                        "Time step dt [s].");
      prm.declare_entry("End time",
                        "1e-7",
                        Patterns::Double(0.),
                        "Final time [s].");
      prm.declare_entry("Maximum number of steps",
                        "1000000",
                        Patterns::Integer(1),
                        "The run stops after this many steps [-].");
      prm.declare_entry("Quasi-static",
                        "false",
                        Patterns::Bool(),
                        "Drop the inertia term: each step solves static "
                        "equilibrium under the loads at the new time (load "
                        "stepping).");
      prm.declare_entry("CFL number",
                        "0",
                        Patterns::Double(0.),
                        "Target Courant number max |v| dt / h over the fluid "
                        "cells [-]; the step adapts between <Minimum time "
                        "step> and <Maximum time step>. 0: fixed <Time "
                        "step>.");
      prm.declare_entry("Minimum time step",
                        "0",
                        Patterns::Double(0.),
                        "Lower bound of the CFL-controlled step [s].");
      prm.declare_entry("Maximum time step",
                        "0",
                        Patterns::Double(0.),
                        "Upper bound of the CFL-controlled step [s]; 0: "
                        "<Time step>.");
      prm.leave_subsection();
    }

    void
    TimeStepping::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Time stepping");
      const std::string s = prm.get("Scheme");
      scheme              = s == "theta" ? TimeScheme::theta :
                            s == "BDF2"  ? TimeScheme::bdf2 :
                                           TimeScheme::energy_conserving;
      theta               = prm.get_double("Theta");
      time_step           = prm.get_double("Time step");
      end_time            = prm.get_double("End time");
      max_steps           = prm.get_integer("Maximum number of steps");
      quasi_static        = prm.get_bool("Quasi-static");
      cfl                 = prm.get_double("CFL number");
      minimum_time_step   = prm.get_double("Minimum time step");
      maximum_time_step   = prm.get_double("Maximum time step");
      prm.leave_subsection();
      if (maximum_time_step == 0.)
        maximum_time_step = time_step;
      if (cfl > 0. && minimum_time_step > maximum_time_step)
        input_error("Time stepping/Minimum time step",
                    "exceeds <Time stepping/Maximum time step>.");
      if (time_step <= 0.)
        input_error("Time stepping/Time step", "must be positive.");
      if (end_time <= 0.)
        input_error("Time stepping/End time", "must be positive.");
    }


    // -------------------------------------------------------------- Newton
    void
    Newton::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Newton");
      prm.declare_entry("Relative residual tolerance",
                        "1e-8",
                        Patterns::Double(0., 1.),
                        "Stop when |R| < tol R_ref [-]; R_ref is the largest "
                        "residual of a step's initial guess so far in the run, "
                        "so that steps starting near equilibrium do not chase "
                        "round-off.");
      prm.declare_entry("Absolute residual tolerance",
                        "1e-14",
                        Patterns::Double(0.),
                        "Stop when |R| is below this (units of the residual, "
                        "N for the momentum rows).");
      prm.declare_entry("Update tolerance",
                        "1e-8",
                        Patterns::Double(0., 1.),
                        "Stop when |dx_k| < tol |dx_1| [-], dx_1 being the "
                        "first update of the step (the step's change); "
                        "checked from the second iteration on.");
      prm.declare_entry(
        "Maximum iterations",
        "20",
        Patterns::Integer(1, 1000),
        "Newton iterations per step before the step fails [-].");
      prm.declare_entry("Line search",
                        "true",
                        Patterns::Bool(),
                        "Backtracking on the residual norm (halving).");
      prm.declare_entry("Maximum line search steps",
                        "6",
                        Patterns::Integer(0, 30),
                        "Halvings of the Newton update before it is taken "
                        "as it is [-].");
      prm.declare_entry(
        "Extrapolated initial guess",
        "true",
        Patterns::Selection("true|false|always|quadratic"),
        "true: with Time stepping/Scheme = BDF2, start each step from "
        "x_n + (dt/dt_prev) (x_n - x_{n-1}) instead of x_n, with the boundary "
        "values of the new time; always: the same with every scheme; "
        "quadratic: with every scheme, from the quadratic through x_n, "
        "x_{n-1} and x_{n-2} at the new time once three levels exist (the "
        "linear guess before); false: from x_n.");
      prm.declare_entry("Verbose",
                        "false",
                        Patterns::Bool(),
                        "Print |R|, the line-search factor and |dx| of every "
                        "Newton iteration, also per block (v, u, p, phi); the "
                        "largest residual entry with its component and "
                        "support point; the smallest det F of a moving fluid "
                        "mesh; the relative residual of each direct solve; "
                        "the iterations of each Krylov solve with its final "
                        "residual, the true one |b - J x| beside it.");
      prm.declare_entry(
        "Check Jacobian",
        "false",
        Patterns::Bool(),
        "Diagnostic: at every Newton iteration print, per block, "
        "|R(x + e dx) - R(x) - e J dx| / |e J dx| for e = 1e-2, 1e-4, 1e-6 "
        "of the update dx (with an exact Jacobian it falls in proportion to "
        "e down to round-off), the same with the central difference "
        "(R(x + e dx) - R(x - e dx)) / 2 (in proportion to e^2), for a "
        "coupled mesh also the velocity rows of the fluid, the interface "
        "and the solid apart, and where the central difference is largest. "
        "Seven residual assemblies per iteration.");
      prm.declare_entry(
        "Reuse Jacobian",
        "false",
        Patterns::Bool(),
        "true: a step that starts from the extrapolated guess solves its "
        "first update with the Jacobian and preconditioner (or direct "
        "factors) kept from an earlier step, when the mesh and the time "
        "steps are those it was assembled with (a chord update); the kept "
        "matrix serves the following updates, in this step and later ones, "
        "while each reduces |R| at least tenfold, and the first that does not "
        "is followed by a fresh Jacobian, which is kept in turn. The "
        "converged state changes within the Newton tolerance; a resumed run "
        "starts with a fresh Jacobian.");
      prm.declare_entry(
        "Reuse Jacobian within step",
        "false",
        Patterns::Bool(),
        "true: within a step, once an update solved with a fresh Jacobian "
        "has reduced |R| at least tenfold, the next update is solved with the "
        "same Jacobian and preconditioner (or direct factors), a chord update; "
        "it serves while each update reduces |R| tenfold, then a fresh "
        "Jacobian is assembled. Needs no equal step sizes, so it applies to "
        "CFL-controlled runs. The converged state changes within the Newton "
        "tolerance.");
      prm.leave_subsection();
    }

    void
    Newton::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Newton");
      relative_residual_tolerance =
        prm.get_double("Relative residual tolerance");
      absolute_residual_tolerance =
        prm.get_double("Absolute residual tolerance");
      update_tolerance           = prm.get_double("Update tolerance");
      max_iterations             = prm.get_integer("Maximum iterations");
      line_search                = prm.get_bool("Line search");
      max_line_search_steps      = prm.get_integer("Maximum line search steps");
      const std::string guess    = prm.get("Extrapolated initial guess");
      extrapolate                = guess != "false";
      extrapolate_always         = guess == "always" || guess == "quadratic";
      extrapolate_quadratic      = guess == "quadratic";
      verbose                    = prm.get_bool("Verbose");
      check_jacobian             = prm.get_bool("Check Jacobian");
      reuse_jacobian             = prm.get_bool("Reuse Jacobian");
      reuse_jacobian_within_step = prm.get_bool("Reuse Jacobian within step");
      prm.leave_subsection();
    }


    // -------------------------------------------------------- LinearSolver
    void
    LinearSolver::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Linear solver");
      prm.declare_entry("Method",
                        "fgmres",
                        Patterns::Selection("fgmres|gmres|bicgstab|direct"),
                        "Krylov method preconditioned by the block "
                        "preconditioner (doc/solver.md), or a direct solve of "
                        "the whole Newton system.");
      prm.declare_entry("Direct solver",
                        "mumps",
                        Patterns::Selection("klu|mumps|umfpack"),
                        "Direct solver: Amesos KLU, Amesos MUMPS, or UMFPACK "
                        "(one MPI rank only). Also used for the small "
                        "systems of the tests.");
      prm.declare_entry("Relative tolerance",
                        "1e-8",
                        Patterns::Double(0., 1.),
                        "Krylov stopping criterion |r| < tol |b| [-].");
      prm.declare_entry("Maximum iterations",
                        "1000",
                        Patterns::Integer(1),
                        "Krylov iteration limit [-].");
      prm.declare_entry("GMRES restart",
                        "100",
                        Patterns::Integer(5),
                        "Krylov vectors kept by (F)GMRES [-].");
      prm.declare_entry("AMG threshold",
                        "0.02",
                        Patterns::Double(0., 1.),
                        "ML aggregation threshold [-].");
      prm.declare_entry("AMG smoother sweeps",
                        "4",
                        Patterns::Integer(1, 10),
                        "ML smoother sweeps per level of the displacement "
                        "and pressure AMGs [-] (the fluid velocity AMG has "
                        "its own, <Fluid velocity AMG sweeps>).");
      prm.declare_entry(
        "Fluid velocity preconditioner",
        "auto",
        Patterns::Selection("auto|ilu|amg"),
        "Inner preconditioner of the velocity block when the mesh has fluid "
        "cells: ILU(0), ML AMG (smoothed aggregation over all couplings, "
        "aggregation threshold 0, with <Fluid velocity AMG smoother>), or "
        "auto: the AMG where the largest cell diffusion number nu dt / h^2 "
        "of the fluid (nu the larger kinematic viscosity of the two phases, "
        "h the smallest vertex distance of a fluid cell) reaches <Fluid "
        "velocity AMG diffusion number>, ILU(0) below, chosen at each "
        "set-up of the preconditioner. Below it rho M / dt dominates the "
        "block and ILU(0) takes as long or less (seed cases: the AMG "
        "0.95-1.17 times as long); above it the viscous part does, ILU(0)'s "
        "iterations grow under refinement and the AMG's do not (Turek-Hron "
        "CFD3 at level 3, diffusion number 10: the AMG in 0.61 times the "
        "time; doc/solver.md, section 8).");
      prm.declare_entry(
        "Fluid velocity AMG diffusion number",
        "3",
        Patterns::Double(0.),
        "Threshold of <Fluid velocity preconditioner> = auto [-]: the AMG "
        "from this cell diffusion number nu dt / h^2 on. In Turek-Hron CFD3 "
        "the two take the same time near 2.7 (the AMG 1.04 times ILU(0)'s time "
        "at 2.5, 0.61 times at 10; doc/solver.md, section 8).");
      prm.declare_entry("Fluid velocity AMG smoother",
                        "symmetric Gauss-Seidel",
                        Patterns::Selection(
                          "Jacobi|symmetric Gauss-Seidel|ILU"),
                        "ML smoother of the fluid velocity AMG "
                        "(<Fluid velocity preconditioner> = amg).");
      prm.declare_entry("Fluid velocity AMG sweeps",
                        "1",
                        Patterns::Integer(1, 10),
                        "Sweeps of <Fluid velocity AMG smoother> per level "
                        "[-].");
      prm.declare_entry("Fluid velocity AMG smoothing",
                        "both",
                        Patterns::Selection("both|pre|post"),
                        "Where the fluid velocity AMG smooths on each level: "
                        "before and after the coarse correction, or only "
                        "before or only after it (ML's <smoother: pre or "
                        "post>).");
      prm.declare_entry(
        "Displacement AMG",
        "symmetric",
        Patterns::Selection("symmetric|nonsymmetric"),
        "ML settings of the AMG on the displacement Schur complement: "
        "symmetric (smoothed aggregation, Chebyshev smoother) or nonsymmetric "
        "(Petrov-Galerkin smoothed aggregation, SSOR smoother). With fluid and "
        "solid cells the operator is not symmetric (the mesh rows couple to "
        "the interface columns one way); nonsymmetric keeps the iterations of "
        "the droplet cases flat under refinement (doc/solver.md).");
      prm.declare_entry(
        "Keep preconditioner",
        "false",
        Patterns::Bool(),
        "true: the block preconditioner set up in one step also serves the "
        "following steps while the mesh is unchanged and the time step is "
        "within 10 % of the one it was set up with; a solve with it may take "
        "1.5 times (plus 2) the iterations of its first solve, and one that "
        "needs more is done again with a new preconditioner. After "
        "refinement, a failed step and on resuming it is set up anew. Only "
        "the preconditioner is kept: each Newton update still solves with "
        "the present Jacobian, so the converged state is unchanged within "
        "the linear and Newton tolerances. Iterative methods only.");
      prm.declare_entry(
        "Displacement coupling",
        "full",
        Patterns::Selection("triangular|full"),
        "How the block preconditioner treats the dependence of the fluid rows "
        "(momentum, continuity, phase field) on the displacement, the ALE "
        "geometry terms, when the fluid mesh moves: triangular leaves it out "
        "(one fluid solve per iteration); full adds the back substitution of "
        "the block LU factorisation (two fluid solves per iteration).");
      prm.declare_entry("Direct fallback",
                        "false",
                        Patterns::Bool(),
                        "When the Krylov method reaches <Maximum iterations>, "
                        "solve that Newton step again with <Direct solver>. "
                        "The run summary counts these solves.");
      prm.leave_subsection();
    }

    void
    LinearSolver::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Linear solver");
      method                        = prm.get("Method");
      direct_solver                 = prm.get("Direct solver");
      relative_tolerance            = prm.get_double("Relative tolerance");
      max_iterations                = prm.get_integer("Maximum iterations");
      gmres_restart                 = prm.get_integer("GMRES restart");
      amg_threshold                 = prm.get_double("AMG threshold");
      amg_smoother_sweeps           = prm.get_integer("AMG smoother sweeps");
      fluid_velocity_preconditioner = prm.get("Fluid velocity preconditioner");
      fluid_velocity_amg_diffusion_number =
        prm.get_double("Fluid velocity AMG diffusion number");
      fluid_velocity_amg_smoother = prm.get("Fluid velocity AMG smoother");
      fluid_velocity_amg_sweeps = prm.get_integer("Fluid velocity AMG sweeps");
      fluid_velocity_amg_smoothing = prm.get("Fluid velocity AMG smoothing");
      displacement_amg             = prm.get("Displacement AMG");
      direct_fallback              = prm.get_bool("Direct fallback");
      keep_preconditioner          = prm.get_bool("Keep preconditioner");
      displacement_coupling        = prm.get("Displacement coupling");
      prm.leave_subsection();
    }


    // ---------------------------------------------------------- Refinement
    void
    Refinement::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Mesh refinement");
      prm.declare_entry("Initial global refinements",
                        "2",
                        Patterns::Integer(0, 20),
                        "Uniform refinements of the coarse mesh [-].");
      prm.declare_entry("Minimum level",
                        "0",
                        Patterns::Integer(0, 30),
                        "Adaptive coarsening stops at this level [-].");
      prm.declare_entry("Maximum level",
                        "6",
                        Patterns::Integer(0, 30),
                        "Adaptive and region refinement stop at this level "
                        "[-].");
      prm.declare_entry("Refine fraction",
                        "0.3",
                        Patterns::Double(0., 1.),
                        "Fraction of cells (by Kelly indicator) refined [-].");
      prm.declare_entry("Coarsen fraction",
                        "0.05",
                        Patterns::Double(0., 1.),
                        "Fraction of cells coarsened [-].");
      prm.declare_entry("Refinement interval",
                        "0",
                        Patterns::Integer(0),
                        "Adapt the mesh every N steps [-]; 0: never.");
      prm.declare_entry("Kelly field",
                        "displacement",
                        Patterns::Selection("displacement|velocity"),
                        "Field whose gradient jumps drive the Kelly "
                        "indicator.");
      prm.declare_entry("Refinement regions",
                        "",
                        Patterns::Anything(),
                        "Boxes refined to at least a level, at start and "
                        "at every adaptation: 'x0, y0, x1, y1, level; ...' "
                        "with coordinates in [m].");
      prm.declare_entry("Interface refinement",
                        "false",
                        Patterns::Bool(),
                        "Keep the cells around the interface (phi in [band, "
                        "1 - band], grown by <Interface layers> cells) at the "
                        "maximum level and coarsen the other fluid cells "
                        "towards the minimum level; the solid keeps the Kelly "
                        "criterion.");
      prm.declare_entry("Interface band",
                        "0.01",
                        Patterns::Double(0., 0.5),
                        "phi threshold of the interface band [-].");
      prm.declare_entry("Interface layers",
                        "2",
                        Patterns::Integer(0, 20),
                        "Cell layers added around the band [-]; with the "
                        "refinement interval they keep the interface inside "
                        "the fine band between adaptations.");
      prm.declare_entry("Interface level",
                        "0",
                        Patterns::Integer(0, 30),
                        "Refinement level of the interface band [-]; 0 means "
                        "<Maximum level>. A lower value leaves the finest "
                        "level to the refinement regions, e.g. the contact "
                        "zone of an impact.");
      prm.declare_entry("Solid cell weight",
                        "1",
                        Patterns::Double(0.01, 100.),
                        "Cost of a solid cell relative to that of a fluid "
                        "cell [-]: the mesh is partitioned over the ranks so "
                        "that the sums of these weights, not the numbers of "
                        "cells, are balanced.");
      prm.leave_subsection();
    }

    void
    Refinement::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Mesh refinement");
      initial_global_refinements =
        prm.get_integer("Initial global refinements");
      min_level              = prm.get_integer("Minimum level");
      max_level              = prm.get_integer("Maximum level");
      refine_fraction        = prm.get_double("Refine fraction");
      coarsen_fraction       = prm.get_double("Coarsen fraction");
      interval               = prm.get_integer("Refinement interval");
      interface_refinement   = prm.get_bool("Interface refinement");
      interface_band         = prm.get_double("Interface band");
      interface_layers       = prm.get_integer("Interface layers");
      interface_level        = prm.get_integer("Interface level");
      solid_cell_weight      = prm.get_double("Solid cell weight");
      kelly_field            = prm.get("Kelly field");
      const std::string text = prm.get("Refinement regions");
      prm.leave_subsection();

      if (min_level > max_level)
        input_error("Mesh refinement/Minimum level",
                    "is larger than <Maximum level>.");
      if (interface_level == 0)
        interface_level = max_level;
      if (interface_level < min_level || interface_level > max_level)
        input_error("Mesh refinement/Interface level",
                    "lies outside [<Minimum level>, <Maximum level>].");
      if (refine_fraction + coarsen_fraction > 1.)
        input_error("Mesh refinement/Refine fraction",
                    "plus <Coarsen fraction> exceeds 1.");

      regions.clear();
      for (const auto &box : Utilities::split_string_list(text, ';'))
        {
          const auto v = Utilities::split_string_list(box, ',');
          if (v.size() != 5)
            input_error("Mesh refinement/Refinement regions",
                        "must hold boxes 'x0, y0, x1, y1, level' separated "
                        "by ';', not '" +
                          box + "'.");
          RefinementRegion r;
          try
            {
              r.lower = Point<dim>(Utilities::string_to_double(v[0]),
                                   Utilities::string_to_double(v[1]));
              r.upper = Point<dim>(Utilities::string_to_double(v[2]),
                                   Utilities::string_to_double(v[3]));
              r.level = Utilities::string_to_int(v[4]);
            }
          catch (...)
            {
              input_error("Mesh refinement/Refinement regions",
                          "holds a value that is not a number in '" + box +
                            "'.");
            }
          regions.push_back(r);
        }
    }


    // ------------------------------------------------------ VectorFunction
    void
    VectorFunction::declare_parameters(ParameterHandler  &prm,
                                       const std::string &default_expression)
    {
      prm.declare_entry("Function expression",
                        default_expression,
                        Patterns::Anything(),
                        "dim components of a function of x, y and t, "
                        "separated by ';' (muparser syntax; x = r, y = z in "
                        "axisymmetric).");
      prm.declare_entry("Function constants",
                        "",
                        Patterns::Anything(),
                        "Constants used in the expression: 'a=1, b=2'.");
    }

    void
    VectorFunction::parse_parameters(ParameterHandler &prm)
    {
      expression = prm.get("Function expression");
      constants  = prm.get("Function constants");
    }

    namespace
    {
      /** Build a parser from a VectorFunction; throws ExcInvalidInput. */
      void
      check_function(const VectorFunction &f, const std::string &entry)
      {
        std::map<std::string, double> c = {{"pi", numbers::PI},
                                           {"Pi", numbers::PI}};
        for (const auto &s : Utilities::split_string_list(f.constants, ','))
          {
            const auto kv = Utilities::split_string_list(s, '=');
            if (kv.size() != 2)
              input_error(entry + "/Function constants",
                          "must be 'name=value' pairs, not '" + s + "'.");
            try
              {
                c[kv[0]] = Utilities::string_to_double(kv[1]);
              }
            catch (...)
              {
                input_error(entry + "/Function constants",
                            "holds a value that is not a number: '" + s + "'.");
              }
          }
        const auto parts = Utilities::split_string_list(f.expression, ';');
        if (parts.size() != dim)
          input_error(entry + "/Function expression",
                      "must have " + std::to_string(dim) +
                        " components separated by ';', not '" + f.expression +
                        "'.");
        try
          {
            FunctionParser<dim> parser(dim);
            parser.initialize("x,y,t", parts, c, true);
            Vector<double> value(dim);
            parser.vector_value(Point<dim>(0.5, 0.5), value);
          }
        catch (std::exception &e)
          {
            input_error(entry + "/Function expression",
                        "'" + f.expression + "' cannot be parsed.");
          }
      }
    } // namespace


    // -------------------------------------------------- BoundaryConditions
    void
    BoundaryConditions::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Boundary conditions");
      prm.declare_entry("Fixed",
                        "",
                        Patterns::List(Patterns::Integer(0, 255)),
                        "v = u = 0." + id_list_pattern_doc);
      prm.declare_entry("Roller",
                        "0",
                        Patterns::List(Patterns::Integer(0, 255)),
                        "Normal components of v and u are zero (the axis "
                        "carries v_r = u_r = 0)." +
                          id_list_pattern_doc);
      prm.declare_entry("Absorbing",
                        "",
                        Patterns::List(Patterns::Integer(0, 255)),
                        "Viscous dashpots t = -rho_s c_P (v.n) n - rho_s c_S "
                        "(v - (v.n) n) that let P and S waves leave." +
                          id_list_pattern_doc);
      prm.declare_entry("Traction",
                        "",
                        Patterns::List(Patterns::Integer(0, 255)),
                        "Nominal traction of <Traction function> [Pa]." +
                          id_list_pattern_doc);
      prm.declare_entry("Prescribed displacement",
                        "",
                        Patterns::List(Patterns::Integer(0, 255)),
                        "u and v from <Displacement function> and <Velocity "
                        "function>." +
                          id_list_pattern_doc);
      prm.declare_entry("Open",
                        "",
                        Patterns::List(Patterns::Integer(0, 255)),
                        "Fluid open boundaries: traction -p_open n "
                        "(see <Open form>), a backflow term against "
                        "inflow, phi leaves with the flow and enters as "
                        "<Fluid/Inflow phase field>; the mesh is fixed there." +
                          id_list_pattern_doc);
      prm.declare_entry("Open pressure",
                        "0",
                        Patterns::Double(),
                        "p_open on the open boundaries [Pa].");
      prm.declare_entry("Open form",
                        "traction",
                        Patterns::Selection("traction|do-nothing"),
                        "What the open boundaries hold at -p_open n [-]: "
                        "traction, the Cauchy traction sigma n = -p n + mu "
                        "(grad v + grad v^T) n (the natural condition of the "
                        "symmetric viscous term); do-nothing, the "
                        "pseudo-traction -p n + mu (grad v) n, which a "
                        "developed channel profile satisfies at p = p_open "
                        "(the usual outflow of channel benchmarks).");
      prm.declare_entry("Traction file",
                        "",
                        Patterns::Anything(),
                        "If set, the traction on the <Traction> boundaries "
                        "comes from this wall traction history "
                        "(wall_traction.csv of a rigid-substrate fluid run: "
                        "time [s], x [m], traction_x, traction_y [Pa]), "
                        "linear in x and t, zero outside the recorded x "
                        "range, held after the last record; it replaces "
                        "<Traction function>. A relative path is taken from "
                        "the working directory, else from the parameter "
                        "file's folder.");
      prm.enter_subsection("Traction function");
      VectorFunction::declare_parameters(prm, "0; 0");
      prm.leave_subsection();
      prm.enter_subsection("Displacement function");
      VectorFunction::declare_parameters(prm, "0; 0");
      prm.leave_subsection();
      prm.enter_subsection("Velocity function");
      VectorFunction::declare_parameters(prm, "0; 0");
      prm.leave_subsection();
      prm.leave_subsection();
    }

    void
    BoundaryConditions::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Boundary conditions");
      fixed         = parse_ids(prm.get("Fixed"));
      roller        = parse_ids(prm.get("Roller"));
      absorbing     = parse_ids(prm.get("Absorbing"));
      traction      = parse_ids(prm.get("Traction"));
      prescribed    = parse_ids(prm.get("Prescribed displacement"));
      open          = parse_ids(prm.get("Open"));
      open_pressure = prm.get_double("Open pressure");
      open_form     = prm.get("Open form");
      traction_file = resolve_input_path(prm.get("Traction file"));
      if (!traction_file.empty() && !std::ifstream(traction_file))
        input_error("Boundary conditions/Traction file",
                    "names '" + traction_file + "', which cannot be read.");
      prm.enter_subsection("Traction function");
      traction_function.parse_parameters(prm);
      prm.leave_subsection();
      prm.enter_subsection("Displacement function");
      displacement_function.parse_parameters(prm);
      prm.leave_subsection();
      prm.enter_subsection("Velocity function");
      velocity_function.parse_parameters(prm);
      prm.leave_subsection();
      prm.leave_subsection();

      check_function(traction_function,
                     "Boundary conditions/Traction function");
      check_function(displacement_function,
                     "Boundary conditions/Displacement function");
      check_function(velocity_function,
                     "Boundary conditions/Velocity function");

      // A boundary has one kind of condition.
      const std::vector<
        std::pair<std::string, const std::set<types::boundary_id> *>>
        kinds = {{"Fixed", &fixed},
                 {"Roller", &roller},
                 {"Absorbing", &absorbing},
                 {"Traction", &traction},
                 {"Prescribed displacement", &prescribed},
                 {"Open", &open}};
      for (unsigned int a = 0; a < kinds.size(); ++a)
        for (unsigned int b = a + 1; b < kinds.size(); ++b)
          for (const auto id : *kinds[a].second)
            if (kinds[b].second->count(id))
              input_error("Boundary conditions/" + kinds[a].first,
                          "and <Boundary conditions/" + kinds[b].first +
                            "> both list boundary id " + std::to_string(id) +
                            ".");
    }


    // --------------------------------------------------- InitialConditions
    void
    InitialConditions::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Initial conditions");
      prm.enter_subsection("Displacement");
      VectorFunction::declare_parameters(prm, "0; 0");
      prm.leave_subsection();
      prm.enter_subsection("Velocity");
      VectorFunction::declare_parameters(prm, "0; 0");
      prm.leave_subsection();
      prm.declare_entry("Phase field",
                        "0",
                        Patterns::Anything(),
                        "phi(x, y) in the fluid [-] (muparser; 1 liquid, 0 "
                        "gas). Replaced by the drop if <Drop radius> > 0.");
      prm.declare_entry("Phase field constants",
                        "",
                        Patterns::Anything(),
                        "Constants of <Phase field>: 'a=1, b=2'.");
      prm.declare_entry("Drop radius",
                        "0",
                        Patterns::Double(0.),
                        "R of a liquid drop (sphere in axisymmetric, circle "
                        "in planar) [m]; 0: no drop.");
      prm.declare_entry(
        "Drop center",
        "0, 0",
        Patterns::List(Patterns::Double(), dim, dim),
        "Centre of the drop [m]; below the wall (y < 0) the drop is the "
        "cap above it, a sessile drop of contact angle theta at "
        "y = -R cos theta.");
      prm.declare_entry("Drop velocity",
                        "0, 0",
                        Patterns::List(Patterns::Double(), dim, dim),
                        "Velocity of the drop [m/s]; the gas around it starts "
                        "with the potential flow of the moving drop.");
      prm.declare_entry("Wall image",
                        "true",
                        Patterns::Bool(),
                        "Add the mirror image of the drop's potential flow "
                        "about y = 0, so that the initial gas velocity has no "
                        "normal component on the wall.");
      prm.declare_entry("Project velocity",
                        "true",
                        Patterns::Bool(),
                        "Project the initial fluid velocity onto discretely "
                        "divergence-free fields that meet the boundary "
                        "conditions (a density-weighted projection), so that "
                        "the first step starts without a pressure impulse.");
      prm.declare_entry("State from run",
                        "",
                        Patterns::Anything(),
                        "The <Output/Directory> of an earlier run that wrote "
                        "a checkpoint (<Output/Checkpoint interval>), on "
                        "another mesh or at another resolution: this run "
                        "starts at the checkpoint's time and step, with its "
                        "solution (both time levels of BDF2) interpolated "
                        "onto this mesh, and the entries above are not used. "
                        "With <Output/Resume> = true the run continues from "
                        "its own checkpoint instead, so a run started from "
                        "another resumes with the same file. Empty: off.");
      prm.declare_entry("State mesh file",
                        "",
                        Patterns::Anything(),
                        "The gmsh file of the coarse mesh <State from run> "
                        "was run on (its <Geometry/Mesh file>); empty: the "
                        "coarse mesh of this run's <Geometry>.");
      prm.leave_subsection();
    }

    void
    InitialConditions::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Initial conditions");
      prm.enter_subsection("Displacement");
      displacement.parse_parameters(prm);
      prm.leave_subsection();
      prm.enter_subsection("Velocity");
      velocity.parse_parameters(prm);
      prm.leave_subsection();
      phase_field           = prm.get("Phase field");
      phase_field_constants = prm.get("Phase field constants");
      drop_radius           = prm.get_double("Drop radius");
      const auto c          = Utilities::string_to_double(
        Utilities::split_string_list(prm.get("Drop center"), ','));
      const auto w = Utilities::string_to_double(
        Utilities::split_string_list(prm.get("Drop velocity"), ','));
      for (unsigned int d = 0; d < dim; ++d)
        {
          drop_center[d]   = c[d];
          drop_velocity[d] = w[d];
        }
      wall_image       = prm.get_bool("Wall image");
      project_velocity = prm.get_bool("Project velocity");
      state_from_run   = prm.get("State from run");
      state_mesh_file  = resolve_input_path(prm.get("State mesh file"));
      prm.leave_subsection();

      if (!state_from_run.empty() && find_checkpoint(state_from_run).empty())
        input_error("Initial conditions/State from run",
                    "= '" + state_from_run +
                      "' holds no checkpoint (written with <Output/"
                      "Checkpoint interval>).");
      if (!state_mesh_file.empty() && !std::ifstream(state_mesh_file))
        input_error("Initial conditions/State mesh file",
                    "names the file '" + state_mesh_file +
                      "', which cannot be read.");

      check_function(displacement, "Initial conditions/Displacement");
      check_function(velocity, "Initial conditions/Velocity");
      try
        {
          FunctionParser<dim> parser(1);
          parser.initialize("x,y",
                            phase_field,
                            parse_constants(phase_field_constants));
          parser.value(Point<dim>(0.5, 0.5));
        }
      catch (...)
        {
          input_error("Initial conditions/Phase field",
                      "'" + phase_field + "' (with the constants '" +
                        phase_field_constants + "') cannot be parsed.");
        }
      // A drop may sit on the wall (a sessile drop of contact angle theta
      // has its centre at y = -R cos theta), but part of it must be in the
      // fluid.
      if (drop_radius > 0. && drop_center[1] <= -drop_radius)
        input_error("Initial conditions/Drop center",
                    "puts the whole drop below y = 0, inside the wall (the "
                    "centre must lie above y = -<Drop radius>).");
    }


    // --------------------------------------------------------------- Fluid
    double
    Fluid::density(const double phi) const
    {
      const double c = std::min(1., std::max(0., phi));
      return gas_density + (liquid_density - gas_density) * c;
    }

    double
    Fluid::viscosity(const double phi) const
    {
      const double c = std::min(1., std::max(0., phi));
      return gas_viscosity + (liquid_viscosity - gas_viscosity) * c;
    }

    void
    Fluid::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Fluid");
      prm.declare_entry("Liquid density",
                        "998.2",
                        Patterns::Double(0.),
                        "rho of the phase phi = 1 [kg/m^3]. Seed: water.");
      prm.declare_entry("Liquid viscosity",
                        "1.003e-3",
                        Patterns::Double(0.),
                        "Dynamic viscosity of the phase phi = 1 [Pa s].");
      prm.declare_entry("Gas density",
                        "1.225",
                        Patterns::Double(0.),
                        "rho of the phase phi = 0 [kg/m^3]. Seed: air.");
      prm.declare_entry("Gas viscosity",
                        "1.79e-5",
                        Patterns::Double(0.),
                        "Dynamic viscosity of the phase phi = 0 [Pa s].");
      prm.declare_entry("Surface tension",
                        "0.0728",
                        Patterns::Double(0.),
                        "sigma [N/m].");
      prm.declare_entry(
        "Surface tension treatment",
        "implicit",
        Patterns::Selection("implicit|semi-implicit"),
        "implicit: the capillary stress of the new phase field, "
        "fully coupled in Newton's Jacobian; semi-implicit: the "
        "capillary stress T_n of the old phase field plus the "
        "implicit surface viscosity dt T_n grad v (the discrete "
        "surface Laplacian of the new velocity, Hysing 2006), which "
        "removes the phi-to-velocity coupling from the linear "
        "system and keeps steps near the capillary limit stable.");
      prm.declare_entry(
        "Surface force",
        "stress",
        Patterns::Selection("stress|curvature"),
        "stress: the capillary stress sigma (|g| I - g g / |g|), "
        "g = grad phi, tested with grad psi (no curvature needed); "
        "curvature: the balanced force sigma kappa_h grad phi, with "
        "kappa_h = -div n_h projected onto the phase-field space from "
        "the nodal normal n_h of the old phase field. The pressure "
        "balances a constant kappa_h exactly, because sigma kappa_h phi "
        "lies in the pressure space when phi and p share the element. "
        "With semi-implicit treatment the surface viscosity "
        "dt T_n grad v is kept.");
      prm.declare_entry(
        "Density-scaled surface force",
        "false",
        Patterns::Bool(),
        "Curvature form only: multiply the force sigma kappa_h grad phi "
        "and the contact-line pull by 2 rho(phi) / (rho_l + rho_g) [-]. "
        "Its mean over the profile is 1, so the pressure jump is kept and "
        "the force stays balanced by the pressure; in the gas side of the "
        "band it is smaller by 2 rho_g / (rho_l + rho_g).");
      prm.declare_entry(
        "Curvature tail threshold",
        "0",
        Patterns::Double(0., 0.5),
        "Curvature form only: at nodes where phi < tau or phi > 1 - tau the "
        "distance from which the normal and the curvature are recovered is "
        "extrapolated from the band along its normal, instead of being the "
        "profile distance epsilon ln(phi / (1 - phi)) of their phi [-]. In "
        "the tails phi is set by numerical diffusion and transport, not by "
        "the profile. 0: the profile distance everywhere.");
      prm.declare_entry(
        "Contact angle",
        "90",
        Patterns::Double(0., 180.),
        "Static contact angle of the interface on the walls (no-slip and "
        "slip boundaries and the faces shared with the solid), measured "
        "through the liquid, in (0, 180) [degrees]. The curvature form sets "
        "the nodal normal where the interface meets a wall to n . nu = "
        "cos theta (nu the wall's outward normal), which the phase field "
        "then meets as its natural boundary condition; the contact line "
        "pulls the solid with sigma sin theta. Other than 90 needs <Surface "
        "force> = curvature.");
      prm.declare_entry("Interface thickness",
                        "0",
                        Patterns::Double(0.),
                        "epsilon of the profile phi = 1/(1 + exp(d/epsilon)) "
                        "[m]; 0: <Interface thickness factor> times the "
                        "edge of the interface cells (coarse edge / "
                        "2^<Interface level>).");
      prm.declare_entry("Interface thickness factor",
                        "0.5",
                        Patterns::Double(0.),
                        "epsilon / interface cell edge [-], if <Interface "
                        "thickness> = 0.");
      prm.declare_entry("Mobility",
                        "0",
                        Patterns::Double(0.),
                        "Velocity scale gamma of the interface "
                        "regularisation [m/s]; 0: <Mobility factor> times the "
                        "largest fluid speed of the previous step, at least "
                        "<Physics/Reference velocity>.");
      prm.declare_entry("Mobility factor",
                        "1",
                        Patterns::Double(0.),
                        "gamma / max |v| [-], if <Mobility> = 0.");
      prm.declare_entry("SUPG",
                        "true",
                        Patterns::Bool(),
                        "Streamline-upwind Petrov-Galerkin term on the "
                        "momentum equation.");
      prm.declare_entry("Grad-div",
                        "0",
                        Patterns::Double(0.),
                        "Grad-div coefficient gamma_gd / (mu + rho |v| h) "
                        "[-]. Off by default: at the seed's density ratio it "
                        "makes the AMG velocity solve stall "
                        "(doc/fluid-validation.md).");
      prm.declare_entry("Backflow",
                        "1",
                        Patterns::Double(0.),
                        "beta of the backflow term on open boundaries [-].");
      prm.declare_entry("Mesh motion",
                        "none",
                        Patterns::Selection("none|prescribed|harmonic"),
                        "Displacement of the fluid mesh: none (fixed mesh, "
                        "u = 0), prescribed (<Mesh displacement>), harmonic "
                        "(extension of the boundary and solid displacement, "
                        "stiffened in small cells).");
      prm.declare_entry("Phase field limiter",
                        "false",
                        Patterns::Bool(),
                        "Clip phi to [0, 1] at the nodes after each step and "
                        "add the clipped volume back in proportion to "
                        "phi (1 - phi), so that phi stays bounded and the "
                        "liquid volume is kept; the volume moved is written "
                        "as phase_field_clipped (relative) to "
                        "time_series.csv.");
      prm.declare_entry("Mesh size exponent",
                        "1",
                        Patterns::Double(0.),
                        "chi of the harmonic mesh stiffness k_f (h_f/h_K)^chi "
                        "J^-beta [-]: cells smaller than others are stiffer "
                        "and deform less.");
      prm.declare_entry("Mesh Jacobian exponent",
                        "0",
                        Patterns::Double(0.),
                        "beta of the harmonic mesh stiffness k_f (h_f/h_K)^chi "
                        "J^-beta [-], J = det F of the mesh motion: a "
                        "compressed cell stiffens and passes the motion on to "
                        "better-shaped ones.");
      prm.declare_entry(
        "Mesh stretch exponent",
        "0",
        Patterns::Double(0.),
        "gamma of the harmonic mesh stiffness k_f (h_f/h_K)^chi (J^-beta + "
        "J^gamma - 1) [-]: a stretched cell stiffens too, so that the "
        "stretching spreads over many cells instead of one layer (which "
        "J^-beta alone, softening stretched cells, lets happen). 0: off; "
        "gamma = beta keeps the factor's slope zero at J = 1.");
      prm.declare_entry("Minimum mesh Jacobian",
                        "0.1",
                        Patterns::Double(0., 1.),
                        "Smallest det F of the mesh motion accepted in the "
                        "fluid [-]; a step that goes below is retried with "
                        "half the time step (a cell about to invert).");
      prm.declare_entry(
        "Mesh motion region",
        "",
        Patterns::Anything(),
        "With <Mesh motion> = harmonic: the box 'x0, y0, x1, y1' of the "
        "reference configuration [m] in which the fluid mesh moves; outside "
        "it the fluid displacement is held at zero, and those cells are "
        "linearised without displacement columns. The box must hold the "
        "fluid-solid interface. Empty: the whole fluid region moves.");
      prm.enter_subsection("Mesh displacement");
      VectorFunction::declare_parameters(prm, "0; 0");
      prm.leave_subsection();
      prm.declare_entry("Prescribed velocity",
                        "false",
                        Patterns::Bool(),
                        "Take the fluid velocity from <Initial "
                        "conditions/Velocity> at every time and solve the "
                        "phase field only (advection tests).");
      prm.declare_entry("Inflow phase field",
                        "0",
                        Patterns::Double(0., 1.),
                        "phi carried in through open and prescribed-velocity "
                        "boundaries [-].");
      prm.leave_subsection();
    }

    void
    Fluid::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Fluid");
      liquid_density   = prm.get_double("Liquid density");
      liquid_viscosity = prm.get_double("Liquid viscosity");
      gas_density      = prm.get_double("Gas density");
      gas_viscosity    = prm.get_double("Gas viscosity");
      surface_tension  = prm.get_double("Surface tension");
      semi_implicit_surface_tension =
        prm.get("Surface tension treatment") == "semi-implicit";
      curvature_surface_force = prm.get("Surface force") == "curvature";
      density_scaled_surface_force =
        prm.get_bool("Density-scaled surface force");
      curvature_tail_threshold   = prm.get_double("Curvature tail threshold");
      contact_angle              = prm.get_double("Contact angle");
      interface_thickness        = prm.get_double("Interface thickness");
      interface_thickness_factor = prm.get_double("Interface thickness factor");
      mobility                   = prm.get_double("Mobility");
      mobility_factor            = prm.get_double("Mobility factor");
      supg                       = prm.get_bool("SUPG");
      grad_div                   = prm.get_double("Grad-div");
      backflow                   = prm.get_double("Backflow");
      mesh_motion                = prm.get("Mesh motion");
      minimum_mesh_jacobian      = prm.get_double("Minimum mesh Jacobian");
      const std::string region   = prm.get("Mesh motion region");
      mesh_size_exponent         = prm.get_double("Mesh size exponent");
      mesh_jacobian_exponent     = prm.get_double("Mesh Jacobian exponent");
      mesh_stretch_exponent      = prm.get_double("Mesh stretch exponent");
      phase_field_limiter        = prm.get_bool("Phase field limiter");
      prm.enter_subsection("Mesh displacement");
      mesh_displacement.parse_parameters(prm);
      prm.leave_subsection();
      prescribed_velocity = prm.get_bool("Prescribed velocity");
      inflow_phase_field  = prm.get_double("Inflow phase field");
      prm.leave_subsection();
      mesh_motion_region.reset();
      if (!Utilities::trim(region).empty())
        {
          const auto          v = Utilities::split_string_list(region, ',');
          std::vector<double> c;
          try
            {
              for (const auto &e : v)
                c.push_back(Utilities::string_to_double(e));
            }
          catch (...)
            {
              input_error("Fluid/Mesh motion region",
                          "holds a value that is not a number: '" + region +
                            "'.");
            }
          if (c.size() != 4)
            input_error("Fluid/Mesh motion region",
                        "must be a box 'x0, y0, x1, y1', not '" + region +
                          "'.");
          if (!(c[0] < c[2] && c[1] < c[3]))
            input_error("Fluid/Mesh motion region",
                        "needs x0 < x1 and y0 < y1: '" + region + "'.");
          if (mesh_motion != "harmonic")
            input_error("Fluid/Mesh motion region",
                        "needs <Fluid/Mesh motion> = harmonic.");
          mesh_motion_region.emplace(Point<dim>(c[0], c[1]),
                                     Point<dim>(c[2], c[3]));
        }
      if (liquid_density <= 0.)
        input_error("Fluid/Liquid density", "must be positive.");
      if (gas_density <= 0.)
        input_error("Fluid/Gas density", "must be positive.");
      if (liquid_viscosity <= 0.)
        input_error("Fluid/Liquid viscosity", "must be positive.");
      if (gas_viscosity <= 0.)
        input_error("Fluid/Gas viscosity", "must be positive.");
      if (!(contact_angle > 0. && contact_angle < 180.))
        input_error("Fluid/Contact angle",
                    "must lie strictly between 0 and 180 degrees.");
      if (contact_angle != 90. && !curvature_surface_force)
        input_error("Fluid/Contact angle",
                    "other than 90 degrees needs <Fluid/Surface force> = "
                    "curvature: the stress form has no nodal normal to carry "
                    "it.");
      if (interface_thickness == 0. && interface_thickness_factor <= 0.)
        input_error("Fluid/Interface thickness factor",
                    "must be positive when <Fluid/Interface thickness> = 0.");
      check_function(mesh_displacement, "Fluid/Mesh displacement");
    }


    // -------------------------------------------------------------- Output
    void
    Output::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Output");
      prm.declare_entry("Directory",
                        "output",
                        Patterns::Anything(),
                        "Folder for time_series.csv, VTU files and the copy "
                        "of the .prm; created if missing.");
      prm.declare_entry("Step interval",
                        "0",
                        Patterns::Integer(0),
                        "Write VTU every N steps [-]; 0: off.");
      prm.declare_entry("Time interval",
                        "0",
                        Patterns::Double(0.),
                        "Write VTU every T [s] of simulated time; 0: off.");
      prm.declare_entry("Summary file",
                        "",
                        Patterns::Anything(),
                        "If set, rank 0 writes the physics summary of the run "
                        "(energies, extrema, wave arrival) to this file, "
                        "relative to the working directory.");
      prm.declare_entry("Progress",
                        "true",
                        Patterns::Bool(),
                        "One progress line per step on screen.");
      prm.declare_entry("Deformed mesh",
                        "true",
                        Patterns::Bool(),
                        "Write the VTU on the deformed configuration "
                        "x = X + u (an Eulerian mapping: the geometry moves "
                        "with the mesh and the solid, stresses and vorticity "
                        "come from spatial gradients), or on the reference "
                        "mesh with the displacement as a field.");
      prm.declare_entry("Profile times",
                        "",
                        Patterns::List(Patterns::Double()),
                        "t* values at which profiles along the wall and the "
                        "axis are written as CSV (profile_wall_<t*>.csv, "
                        "profile_axis_<t*>.csv) [-].");
      prm.declare_entry("Profile height",
                        "0",
                        Patterns::Double(0.),
                        "y of the wall profile line [m]; 0: on the wall.");
      prm.declare_entry("Wall traction",
                        "false",
                        Patterns::Bool(),
                        "Write wall_traction.csv: the fluid's traction on "
                        "the wall (<Wall boundary id>) at the face "
                        "quadrature points, every step (time [s], x [m], "
                        "traction_x, traction_y [Pa], the force per area "
                        "the fluid exerts on the wall). The input of a "
                        "one-way solid run (<Boundary conditions/Traction "
                        "file>).");
      prm.declare_entry("Points",
                        "",
                        Patterns::Anything(),
                        "Points 'x1, y1; x2, y2' of the reference "
                        "configuration whose displacement, velocity and "
                        "pressure are written every step to points.csv "
                        "(u_x, u_y [m], v_x, v_y [m/s], p [Pa] per point) "
                        "and, at the end, to the summary [m].");
      prm.declare_entry("Force boundaries",
                        "",
                        Patterns::List(Patterns::Integer(0, 255)),
                        "Boundary ids of bodies in the flow (a cylinder): "
                        "the force of the fluid on them plus that on the "
                        "fluid-solid interface is written to time_series.csv "
                        "as fluid_force_x, fluid_force_y (drag and lift, per "
                        "unit depth in planar) [N]. Consistent forces, from "
                        "the fluid's residual rows.");
      prm.declare_entry("Wall boundary id",
                        "1",
                        Patterns::Integer(0, 255),
                        "Boundary id of the substrate surface, where the wall "
                        "pressure, force and wetted radius are measured.");
      prm.declare_entry("Checkpoint interval",
                        "0",
                        Patterns::Integer(0),
                        "Write a checkpoint into <Directory>/checkpoint every "
                        "N steps and at the end of the run [-]: the mesh, "
                        "the time levels of the solution, the step size, the "
                        "run statistics and the length of the CSV files. "
                        "The previous checkpoint is replaced only once the "
                        "new one is complete. 0: none.");
      prm.declare_entry("Resume",
                        "false",
                        Patterns::Bool(),
                        "Continue the run from the checkpoint in "
                        "<Directory> (written with <Checkpoint interval>): "
                        "the CSV files are cut back to the checkpoint and "
                        "continued, the .pvd record is kept. The mesh, "
                        "elements and geometry must be those of the run "
                        "that wrote it; time stepping, output, solver and "
                        "<End time> may change. Any number of MPI ranks.");
      prm.leave_subsection();
    }

    void
    Output::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Output");
      directory           = prm.get("Directory");
      step_interval       = prm.get_integer("Step interval");
      time_interval       = prm.get_double("Time interval");
      summary_file        = prm.get("Summary file");
      wall_traction       = prm.get_bool("Wall traction");
      progress            = prm.get_bool("Progress");
      deformed_mesh       = prm.get_bool("Deformed mesh");
      checkpoint_interval = prm.get_integer("Checkpoint interval");
      resume              = prm.get_bool("Resume");
      profile_times       = Utilities::string_to_double(
        Utilities::split_string_list(prm.get("Profile times"), ','));
      profile_height = prm.get_double("Profile height");
      wall_id =
        static_cast<types::boundary_id>(prm.get_integer("Wall boundary id"));
      force_ids = parse_ids(prm.get("Force boundaries"));
      points.clear();
      for (const auto &text :
           Utilities::split_string_list(prm.get("Points"), ';'))
        {
          if (text.empty())
            continue;
          const auto xy = Utilities::split_string_list(text, ',');
          try
            {
              if (xy.size() != dim)
                throw std::invalid_argument(text);
              points.emplace_back(Utilities::string_to_double(xy[0]),
                                  Utilities::string_to_double(xy[1]));
            }
          catch (...)
            {
              input_error("Output/Points",
                          "holds '" + text + "', not a point 'x, y'.");
            }
        }
      prm.leave_subsection();
      if (directory.empty())
        input_error("Output/Directory", "must not be empty.");
    }


    // ----------------------------------------------------------------- All
    void
    All::declare_parameters(ParameterHandler &prm)
    {
      Geometry::declare_parameters(prm);
      FiniteElements::declare_parameters(prm);
      Solid::declare_parameters(prm);
      Fluid::declare_parameters(prm);
      Physics::declare_parameters(prm);
      PartitionedCoupling::declare_parameters(prm);
      TimeStepping::declare_parameters(prm);
      Newton::declare_parameters(prm);
      LinearSolver::declare_parameters(prm);
      Refinement::declare_parameters(prm);
      BoundaryConditions::declare_parameters(prm);
      InitialConditions::declare_parameters(prm);
      Output::declare_parameters(prm);
    }

    void
    All::parse_parameters(ParameterHandler &prm)
    {
      geometry.parse_parameters(prm);
      finite_elements.parse_parameters(prm);
      solid.parse_parameters(prm);
      fluid.parse_parameters(prm);
      physics.parse_parameters(prm);
      partitioned.parse_parameters(prm);
      time_stepping.parse_parameters(prm);
      newton.parse_parameters(prm);
      linear_solver.parse_parameters(prm);
      refinement.parse_parameters(prm);
      boundary_conditions.parse_parameters(prm);
      initial_conditions.parse_parameters(prm);
      output.parse_parameters(prm);
      check_consistency();
    }

    double
    All::contact_time() const
    {
      if (physics.contact_time >= 0.)
        return physics.contact_time;
      const auto &ic = initial_conditions;
      if (ic.drop_radius > 0. && ic.drop_velocity[1] < 0.)
        return (ic.drop_center[1] - ic.drop_radius) / -ic.drop_velocity[1];
      return 0.;
    }

    double
    All::t_star(const double t) const
    {
      return (t - contact_time()) * physics.reference_velocity /
             physics.reference_length;
    }

    void
    All::check_consistency() const
    {
      if (physics.coupling == "one-way" &&
          !(geometry.with_fluid && geometry.with_solid &&
            geometry.mesh_file.empty()))
        input_error("Physics/Coupling",
                    "= one-way needs the generated layout with a fluid and a "
                    "solid region (<Geometry/Fluid region> and <Geometry/"
                    "Solid region> true, no <Geometry/Mesh file>).");
      if (physics.coupling == "partitioned" && linear_solver.method != "direct")
        input_error("Physics/Coupling",
                    "= partitioned needs <Linear solver/Method> = direct: the "
                    "block preconditioner is built for the monolithic "
                    "system, not for its fluid and solid sub-problems.");
      // The generated layout's fluid-solid interface is y = 0 across the
      // width; a mesh file's is checked when the mesh is there.
      if (fluid.mesh_motion_region && geometry.mesh_file.empty() &&
          geometry.with_fluid && geometry.with_solid)
        {
          const auto  &box = *fluid.mesh_motion_region;
          const double x0  = geometry.inner_radius;
          const double x1  = geometry.inner_radius + geometry.width;
          if (box.first[0] > x0 || box.second[0] < x1 || box.first[1] > 0. ||
              box.second[1] < 0.)
            input_error("Fluid/Mesh motion region",
                        "does not hold the fluid-solid interface (y = 0, " +
                          Utilities::to_string(x0) +
                          " <= x <= " + Utilities::to_string(x1) +
                          "): the mesh must move wherever the solid does.");
        }
      if (fluid.prescribed_velocity && fluid.mesh_motion != "none")
        input_error("Fluid/Prescribed velocity",
                    "needs <Fluid/Mesh motion> = none.");
      if ((linear_solver.method == "direct" || linear_solver.direct_fallback) &&
          linear_solver.direct_solver == "umfpack" &&
          Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1)
        input_error("Linear solver/Direct solver",
                    "= umfpack runs on one MPI rank only; use klu or mumps.");
      // A one-way run checks its fluid run's folder, where it resumes.
      if (output.resume &&
          find_checkpoint(output.directory +
                          (physics.coupling == "one-way" ? "/fluid" : ""))
            .empty())
        input_error("Output/Resume",
                    "= true, but <Output/Directory> = '" + output.directory +
                      "' holds no checkpoint (written with <Output/"
                      "Checkpoint interval>).");
      if (!initial_conditions.state_from_run.empty() &&
          std::filesystem::weakly_canonical(
            initial_conditions.state_from_run) ==
            std::filesystem::weakly_canonical(output.directory))
        input_error("Initial conditions/State from run",
                    "names this run's own <Output/Directory>, whose files "
                    "the run would overwrite; to continue a run, use "
                    "<Output/Resume>.");
      if (!initial_conditions.state_from_run.empty() &&
          physics.coupling == "one-way")
        input_error("Initial conditions/State from run",
                    "is not available with <Physics/Coupling> = one-way, "
                    "whose fluid and solid runs have a checkpoint each.");
      if (refinement.initial_global_refinements > refinement.max_level)
        input_error("Mesh refinement/Initial global refinements",
                    "exceeds <Mesh refinement/Maximum level>.");
      if (geometry.coordinate_system == CoordinateSystem::axisymmetric &&
          geometry.mesh_file.empty() && geometry.inner_radius == 0. &&
          boundary_conditions.roller.count(BoundaryId::axis) == 0 &&
          boundary_conditions.fixed.count(BoundaryId::axis) == 0)
        input_error("Boundary conditions/Roller",
                    "must contain the axis (boundary id 0) in axisymmetric "
                    "runs: the axis carries v_r = u_r = 0.");
    }

    std::string
    find_checkpoint(const std::string &directory)
    {
      // state.txt is written last, by a rename: its folder is complete.
      // checkpoint.new is newer than checkpoint.old when both are there.
      for (const char *name :
           {"/checkpoint", "/checkpoint.new", "/checkpoint.old"})
        if (std::filesystem::exists(directory + name + "/state.txt"))
          return directory + name;
      return "";
    }

    void
    All::read(const std::string &file, ParameterHandler &prm)
    {
      input_file      = file;
      input_directory = std::filesystem::path(file).parent_path().string();
      if (input_directory.empty())
        input_directory = ".";
      declare_parameters(prm);
      if (!std::ifstream(file))
        throw ExcInvalidInput("The parameter file '" + file +
                              "' cannot be opened.");
      try
        {
          prm.parse_input(file, "", false);
          parse_parameters(prm);
        }
      catch (ExcInvalidInput &e)
        {
          throw ExcInvalidInput("In parameter file '" + file +
                                "': " + e.what());
        }
      catch (dealii::ExceptionBase &e)
        {
          // deal.II's ParameterHandler messages name the line, the entry and
          // the pattern; keep their text without the stack trace.
          std::string msg = e.what();
          const auto  pos = msg.find("Additional information:");
          if (pos != std::string::npos)
            msg = msg.substr(pos + 23);
          while (!msg.empty() && (msg.front() == '\n' || msg.front() == ' '))
            msg.erase(msg.begin());
          const auto end = msg.find("\n\nStacktrace");
          if (end != std::string::npos)
            msg = msg.substr(0, end);
          throw ExcInvalidInput("In parameter file '" + file + "': " + msg);
        }
    }

    void
    All::read_from_string(const std::string &text, ParameterHandler &prm)
    {
      input_file      = "<string>";
      input_directory = "";
      declare_parameters(prm);
      prm.parse_input_from_string(text, "", false);
      parse_parameters(prm);
    }
  } // namespace Parameters
} // namespace impinge
