#ifndef impinge_core_parameters_h
#define impinge_core_parameters_h

#include <deal.II/base/function_parser.h>
#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <impinge/core/types.h>

#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace impinge
{
  /**
   * All run-time parameters. One struct per subsection of the .prm file; each
   * struct declares its own entries (with pattern, default and a documentation
   * string that names the unit) and parses them back. Nothing outside this file
   * reads the ParameterHandler. The reference of every entry is in
   * doc/parameters.md and is printed by `impinge --print-parameters`.
   */
  namespace Parameters
  {
    /** Subsection "Geometry": the seed's layout of a fluid box above a solid
     * box, or a mesh file. */
    struct Geometry
    {
      CoordinateSystem coordinate_system = CoordinateSystem::axisymmetric;
      double           width             = 2.0e-3; ///< r (or x) extent W [m]
      double           inner_radius      = 0.;     ///< x of the left side [m]
      double           fluid_height      = 1.0e-3; ///< H_f [m]
      double           solid_height      = 2.5e-3; ///< H_s [m]
      bool             with_fluid        = true;
      bool             with_solid        = true;
      double           coarse_cell_size  = 5.0e-4; ///< edge of coarse cells [m]
      std::string      mesh_file;                  ///< gmsh .msh, or empty

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Finite elements": polynomial degrees of the four fields. */
    struct FiniteElements
    {
      unsigned int velocity_degree     = 2;
      unsigned int displacement_degree = 2;
      unsigned int pressure_degree     = 1;
      unsigned int phase_field_degree  = 1;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Solid": St. Venant-Kirchhoff material data. */
    struct Solid
    {
      double density        = 4430.;   ///< rho_s [kg/m^3]
      double youngs_modulus = 113.8e9; ///< E [Pa]
      double poisson_ratio  = 0.342;   ///< nu [-]

      double
      lambda() const;
      double
      mu() const;
      double
      p_wave_speed() const; ///< c_P = sqrt((lambda + 2 mu)/rho) [m/s]
      double
      s_wave_speed() const; ///< c_S = sqrt(mu/rho) [m/s]

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Physics": body force and reference scales. */
    struct Physics
    {
      dealii::Tensor<1, dim> gravity;                   ///< [m/s^2]
      double                 reference_length = 250e-6; ///< R [m], for r*, t*
      double reference_velocity               = 100.;  ///< V0 [m/s], for t*, V*
      double reference_pressure               = 143e6; ///< p_wh [Pa], for p*
      /** Time [s] at which t* = 0; negative: the drop's contact time
       * gap / V0 (0 without a drop). */
      double contact_time = -1.;
      /** With fluid and solid cells: "two-way" solves fluid, mesh and solid
       * in one Newton system; "rigid" holds the solid at rest (v = u = 0 on
       * every solid DoF), so that the substrate surface is a no-slip wall;
       * "one-way" runs the fluid on a rigid wall, then the solid under the
       * recorded wall traction (solver/one_way.h); "partitioned" solves the
       * two-way problem by Dirichlet-Neumann fixed-point iterations between
       * the fluid (with mesh) and the solid, with Aitken relaxation of the
       * interface state (solver/partitioned.cc). */
      std::string coupling = "two-way";

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Partitioned coupling": the fixed-point iterations of
     * <Physics/Coupling> = partitioned. */
    struct PartitionedCoupling
    {
      /** Coupling iterations per time step before the step is retried with
       * half the step size. */
      unsigned int max_iterations = 50;
      /** Relaxation factor omega_0 of the first iteration of a step [-];
       * Aitken's rule sets the later ones. */
      double initial_relaxation = 0.5;
      /** Converged when the interface state (u, v at the interface DoFs)
       * changes by less than this, relative to its change over the step
       * [-], or when the monolithic residual meets the Newton tolerances. */
      double tolerance = 1e-8;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** A vector-valued function of (x, y, t) read from the .prm. */
    struct VectorFunction
    {
      std::string expression; ///< dim expressions separated by ';'
      std::string constants;  ///< name=value, comma separated

      static void
      declare_parameters(dealii::ParameterHandler &prm,
                         const std::string        &default_expression);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Fluid": the two phases, surface tension, phase field and
     * stabilisation (doc/fluid.md). phi = 1 is the liquid, phi = 0 the gas. */
    struct Fluid
    {
      double liquid_density   = 998.2;    ///< rho_l [kg/m^3]
      double liquid_viscosity = 1.003e-3; ///< mu_l [Pa s]
      double gas_density      = 1.225;    ///< rho_g [kg/m^3]
      double gas_viscosity    = 1.79e-5;  ///< mu_g [Pa s]
      double surface_tension  = 0.0728;   ///< sigma [N/m]
      /** Capillary stress of phi_{n+1} (implicit), or of phi_n plus the
       * implicit surface viscosity dt T_n grad v (semi-implicit). */
      bool semi_implicit_surface_tension = false;
      /** Discrete surface force: the capillary stress tested with grad psi
       * (false), or sigma kappa_h grad phi with the curvature kappa_h
       * projected from the nodal normal (true, balanced force: with a
       * constant kappa_h the force is the gradient of sigma kappa_h phi,
       * which the pressure space holds). */
      bool curvature_surface_force = false;
      /** Curvature form only: weight the force (and the contact-line pull)
       * with 2 rho(phi) / (rho_l + rho_g), whose mean over phi in [0, 1] is
       * 1. The force is still the gradient of a function of phi times
       * sigma kappa_h, so the pressure balances it and the jump stays
       * sigma kappa; in the gas tail of the profile it falls by
       * 2 rho_g / (rho_l + rho_g), where the light phase would be
       * accelerated most by the curvature error. */
      bool density_scaled_surface_force = false;
      /** Curvature form only: nodes with min(phi, 1 - phi) < tau / 10 take,
       * instead of the profile distance of their phi, the distance
       * extrapolated from the band along its normal, nodes below tau a
       * log-linear blend of the two (0: off) [-]. */
      double curvature_tail_threshold = 0.;
      /** Static contact angle theta of the interface on the walls, measured
       * through the liquid [degrees]. The curvature form builds it into
       * the nodal normal where the interface meets a wall, n_h . nu =
       * cos theta, which the phase field's regularisation then imposes as
       * its natural boundary condition, and the contact line pulls the
       * solid with sigma sin theta. 90: the normal is tangent to the wall,
       * the natural condition grad phi . nu = 0 of every form. */
      double contact_angle = 90.;
      /** sin theta of the contact angle, exactly 1 at 90 degrees. */
      double
      contact_angle_sine() const
      {
        return contact_angle == 90. ?
                 1. :
                 std::sin(contact_angle * dealii::numbers::PI / 180.);
      }
      /** cot theta of the contact angle, exactly 0 at 90 degrees. */
      double
      contact_angle_cotangent() const
      {
        const double theta = contact_angle * dealii::numbers::PI / 180.;
        return contact_angle == 90. ? 0. : std::cos(theta) / std::sin(theta);
      }
      /** The curvature form is in use: chosen, and a surface tension to
       * act. */
      bool
      curvature_form() const
      {
        return curvature_surface_force && surface_tension > 0.;
      }
      /** epsilon of the phi profile 1/(1 + exp(d/epsilon)) [m]; 0: the
       * factor below times the finest cell edge. */
      double interface_thickness        = 0.;
      double interface_thickness_factor = 0.5; ///< [-]
      /** Velocity scale gamma of the interface regularisation [m/s]; 0:
       * the factor below times the largest fluid speed of the last step
       * (at least the reference velocity). */
      double      mobility        = 0.;
      double      mobility_factor = 1.; ///< [-]
      bool        supg            = true;
      double      grad_div        = 0.;     ///< gamma_gd / (mu + rho |v| h) [-]
      double      backflow        = 1.;     ///< beta of the backflow term [-]
      std::string mesh_motion     = "none"; ///< none|prescribed|harmonic
      /** Mesh stiffness k_f (h_f/h_K)^chi (J^-beta + J^gamma - 1) of the
       * harmonic extension (FluidKernels::mesh_stiffness): chi [-] stiffens
       * small cells, beta [-] compressed ones, gamma [-] stretched ones. */
      double mesh_size_exponent     = 1.;
      double mesh_jacobian_exponent = 0.;
      double mesh_stretch_exponent  = 0.;
      /** A step whose mesh motion gives det F below this anywhere in the
       * fluid is rejected and retried with half the time step [-]. */
      double minimum_mesh_jacobian = 0.1;
      /** With harmonic mesh motion the fluid mesh moves only inside this
       * box of the reference configuration, lower and upper corner [m];
       * fluid displacement DoFs outside it are held at zero. The box must
       * hold the fluid-solid interface. Empty: the whole fluid region. */
      std::optional<std::pair<dealii::Point<dim>, dealii::Point<dim>>>
                     mesh_motion_region;
      VectorFunction mesh_displacement; ///< [m], mesh motion = prescribed
      /** The fluid velocity is the <Initial conditions/Velocity> function at
       * every time: only the phase field is solved (advection tests). */
      bool   prescribed_velocity = false;
      double inflow_phase_field  = 0.; ///< phi entering open/inflow faces [-]
      /** Clip phi to [0, 1] after each step and give the clipped volume back
       * in the interface band (solver/phase_field_limiter.cc). */
      bool phase_field_limiter = false;

      double
      density(double phi) const;
      double
      viscosity(double phi) const;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Time stepping". */
    struct TimeStepping
    {
      TimeScheme   scheme       = TimeScheme::energy_conserving;
      double       theta        = 0.5;  ///< [-], theta scheme only
      double       time_step    = 1e-9; ///< dt [s]
      double       end_time     = 1e-7; ///< [s]
      unsigned int max_steps    = 1000000;
      bool         quasi_static = false; ///< drop the inertia term
      /** Target Courant number |v| dt / h of the fluid; 0: fixed dt. */
      double cfl               = 0.;
      double minimum_time_step = 0.; ///< [s], CFL control
      double maximum_time_step = 0.; ///< [s], CFL control; 0: Time step

      /** Weight of t_{n+1} in the solid's stresses, kinematics and loads:
       * 1 for quasi-static steps and BDF2, 1/2 for the energy-conserving
       * midpoint rule, theta for the theta scheme. */
      double
      implicit_weight() const
      {
        return quasi_static || scheme == TimeScheme::bdf2 ? 1. :
               scheme == TimeScheme::energy_conserving    ? 0.5 :
                                                            theta;
      }

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Newton". */
    struct Newton
    {
      double       relative_residual_tolerance = 1e-8;
      double       absolute_residual_tolerance = 1e-14;
      double       update_tolerance            = 1e-8; ///< relative to |dx_1|
      unsigned int max_iterations              = 20;
      bool         line_search                 = true;
      unsigned int max_line_search_steps       = 6;
      /** Start BDF2 steps from the state extrapolated linearly from the two
       * previous levels: the guess then has the step's mesh velocity and
       * acceleration, not minus half of them. */
      bool extrapolate = true;
      /** The same extrapolation with the other schemes (theta, energy
       * conserving); `Extrapolated initial guess = always`. */
      bool extrapolate_always = false;
      /** With `Extrapolated initial guess = quadratic`: like always, from
       * the quadratic through the last three levels once there are three;
       * the guess's error is then third order in the step instead of
       * second. */
      bool extrapolate_quadratic = false;
      bool verbose               = false;
      /** Compare the Jacobian's action on each update with a finite
       * difference of the residual, per block: a diagnostic for a Newton
       * iteration that converges only linearly. */
      bool check_jacobian = false;
      /** Chord updates: solve a step's first update with the Jacobian and
       * preconditioner (or direct factors) kept from an earlier step while
       * the mesh and the step sizes are those it was assembled with, and go
       * on with it while each update reduces |R| tenfold; then a fresh
       * Jacobian, kept in turn. In runs whose steps converge in one or two
       * updates this saves most assemblies and preconditioner set-ups; the
       * converged states differ within the Newton tolerance. */
      bool reuse_jacobian = false;
      /** Chord updates within a step: after a fresh Jacobian's update has
       * reduced |R| tenfold, the next update of the same step is solved with
       * that Jacobian and its preconditioner (or direct factors), and so on
       * while each reduces |R| tenfold. Unlike #reuse_jacobian this needs no
       * equal step sizes, so CFL-controlled runs use it: from the
       * extrapolated guess the second update of a step then costs a linear
       * solve and a residual, not a Jacobian. */
      bool reuse_jacobian_within_step = false;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Linear solver". */
    struct LinearSolver
    {
      std::string  method        = "fgmres"; ///< fgmres|gmres|bicgstab|direct
      std::string  direct_solver = "mumps";  ///< mumps|klu|umfpack
      double       relative_tolerance  = 1e-8;
      unsigned int max_iterations      = 1000;
      unsigned int gmres_restart       = 100;
      double       amg_threshold       = 0.02;
      unsigned int amg_smoother_sweeps = 4;
      /** Inner solver on the velocity block when there is fluid. auto:
       * the AMG where the largest cell diffusion number nu dt / h^2 of the
       * fluid reaches fluid_velocity_amg_diffusion_number, ILU(0) below
       * (the block dominated by rho M / dt, which ILU(0) solves at half
       * the AMG's cost per iteration; doc/solver.md, section 8). */
      std::string fluid_velocity_preconditioner = "auto"; ///< auto|ilu|amg
      /** Threshold of the auto choice [-]. */
      double fluid_velocity_amg_diffusion_number = 3.;
      /** ML smoother of the fluid velocity AMG (classical smoothed
       * aggregation). The block is rho M / dt plus convection at cell
       * Courant numbers near 1, which Chebyshev, tuned to a symmetric
       * spectrum, smooths poorly (doc/solver.md). */
      std::string fluid_velocity_amg_smoother =
        "symmetric Gauss-Seidel"; ///< Jacobi|symmetric Gauss-Seidel|ILU
      /** Sweeps of that smoother per level [-]. One: on the graded mesh of
       * the fine seed case two sweeps took more Newton updates and once
       * stalled FGMRES, and a second sweep costs more than the iterations
       * it saves (doc/solver.md, section 8). */
      unsigned int fluid_velocity_amg_sweeps = 1;
      /** Where the velocity AMG smooths on each level: "both" (before and
       * after the coarse correction), "pre" or "post". */
      std::string fluid_velocity_amg_smoothing = "both";
      /** Block factorisation over the (phi, p, v) and u blocks:
       * "triangular" leaves the fluid rows' dependence on u (the ALE
       * geometry terms) out; "full" adds the back substitution for it. */
      std::string displacement_coupling = "full"; ///< triangular|full
      /** ML settings of the AMG on the displacement Schur complement:
       * "symmetric" is smoothed aggregation with a Chebyshev smoother,
       * "nonsymmetric" Petrov-Galerkin smoothed aggregation with SSOR. With
       * fluid and solid cells S is not symmetric (the mesh rows couple to
       * the interface columns one way); in the two-way seed case the
       * nonsymmetric settings keep the iterations flat under refinement,
       * in Turek-Hron FSI2 they need more (doc/solver.md, section 8). */
      std::string displacement_amg = "symmetric"; ///< symmetric|nonsymmetric
      /** Solve a Newton step with the direct solver when the Krylov method
       * reaches its iteration limit. */
      bool direct_fallback = false;
      /** Keep the block preconditioner of one step for the next steps on
       * the same mesh: its set-up (the AMG hierarchies, above all the
       * displacement one) costs as much as the Jacobian, while the
       * matrices it approximates change little from step to step
       * (Simulator::preconditioner_serves() has the rules). */
      bool keep_preconditioner = false;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** A box of the (x,y) plane, refined to at least the given level. */
    struct RefinementRegion
    {
      dealii::Point<dim> lower, upper;
      unsigned int       level;
    };

    /** Subsection "Mesh refinement". */
    struct Refinement
    {
      unsigned int initial_global_refinements = 2;
      unsigned int min_level                  = 0;
      unsigned int max_level                  = 6;
      double       refine_fraction            = 0.3;
      double       coarsen_fraction           = 0.05;
      unsigned int interval                   = 0; ///< steps; 0: never
      std::string  kelly_field                = "displacement";
      /** Cells holding phi in [band, 1 - band] go to the maximum level. */
      bool         interface_refinement = false;
      double       interface_band       = 0.01; ///< [-]
      unsigned int interface_layers     = 2;    ///< cells around the band
      /// Level of the interface band [-]; 0 means <Maximum level>. Lower
      /// than the maximum, the finest level is left to the refinement
      /// regions (a contact zone finer than the rest of the interface).
      unsigned int                  interface_level = 0;
      std::vector<RefinementRegion> regions;
      /** Cost of a solid cell relative to a fluid cell [-], the weight with
       * which p4est balances the ranks' cells: a solid cell's assembly and
       * solve cost differ from a fluid cell's, and counting cells alone
       * leaves one rank waiting for the other. */
      double solid_cell_weight = 1.;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Boundary conditions": boundary ids sorted by kind. */
    struct BoundaryConditions
    {
      std::set<dealii::types::boundary_id> fixed;
      std::set<dealii::types::boundary_id> roller;
      std::set<dealii::types::boundary_id> absorbing;
      std::set<dealii::types::boundary_id> traction;
      std::set<dealii::types::boundary_id> prescribed;
      /** Fluid open boundaries: traction -p_open n, backflow term. */
      std::set<dealii::types::boundary_id> open;
      double                               open_pressure = 0.; ///< [Pa]
      /** What -p_open n prescribes on them: the Cauchy traction sigma n
       * ("traction") or the pseudo-traction -p n + mu (grad v) n
       * ("do-nothing"), which a developed channel profile satisfies. */
      std::string    open_form = "traction";
      VectorFunction traction_function; ///< [Pa]
      /** Wall traction history that replaces traction_function, or empty. */
      std::string    traction_file;
      VectorFunction displacement_function; ///< [m]
      VectorFunction velocity_function;     ///< [m/s]

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Initial conditions". */
    struct InitialConditions
    {
      VectorFunction displacement;      ///< [m]
      VectorFunction velocity;          ///< [m/s]
      std::string    phase_field = "0"; ///< phi(x, y), muparser
      std::string    phase_field_constants;
      /** A drop (sphere in axisymmetric, circle in planar) of this radius
       * [m] replaces phi and the fluid velocity; 0: no drop. */
      double                 drop_radius = 0.;
      dealii::Point<dim>     drop_center;   ///< [m]
      dealii::Tensor<1, dim> drop_velocity; ///< [m/s]
      /** Mirror the potential flow at y = 0 so that the wall sees no
       * normal velocity. */
      bool wall_image = true;
      /** Project the initial fluid velocity onto discretely
       * divergence-free fields before the first step. */
      bool project_velocity = true;
      /** An <Output/Directory> of an earlier run with a checkpoint, on
       * another mesh or at another resolution: this run starts at that
       * checkpoint's time and step, with its solution (both time levels of
       * BDF2) interpolated onto this mesh. Empty: off. */
      std::string state_from_run;
      /** The gmsh file of that run's coarse mesh; empty: this run's
       * <Geometry>. */
      std::string state_mesh_file;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Subsection "Output". */
    struct Output
    {
      std::string  directory     = "output";
      unsigned int step_interval = 0;  ///< write VTU every N steps; 0: off
      double       time_interval = 0.; ///< write VTU every T [s]; 0: off
      std::string  summary_file;       ///< physics summary, or empty
      bool         progress = true;
      /** Write the VTU on the deformed configuration x = X + u (an
       * Eulerian mapping; gradients, stresses and vorticity spatial), or on
       * the reference mesh. */
      bool deformed_mesh = true;
      /** Write the fluid's wall traction every step (wall_traction.csv). */
      bool wall_traction = false;
      /** t* values at which wall and axis profiles are written. */
      std::vector<double> profile_times;
      double profile_height = 0.; ///< y of the wall profile line [m]
      dealii::types::boundary_id wall_id = BoundaryId::surface;
      /** Points (in the reference configuration) whose u, v and p are
       * written every step to points.csv [m]. */
      std::vector<dealii::Point<dim>> points;
      /** Boundaries whose fluid force (with the interface's) is written as
       * fluid_force_x, fluid_force_y (drag and lift). */
      std::set<dealii::types::boundary_id> force_ids;
      /** Write a checkpoint (mesh, the time levels of the solution, the
       * scalar state) every N steps and at the end of the run [-]; 0: off. */
      unsigned int checkpoint_interval = 0;
      /** Continue from the checkpoint in <Directory>. */
      bool resume = false;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /**
     * The folder of the complete checkpoint in @p directory (an
     * <Output/Directory>): checkpoint, or checkpoint.new or checkpoint.old
     * that a run killed while replacing it leaves; an empty string if there
     * is none.
     */
    std::string
    find_checkpoint(const std::string &directory);

    /** Everything, with the name of the file it came from. */
    struct All
    {
      std::string         input_file;
      Geometry            geometry;
      FiniteElements      finite_elements;
      Solid               solid;
      Fluid               fluid;
      Physics             physics;
      PartitionedCoupling partitioned;
      TimeStepping        time_stepping;
      Newton              newton;
      LinearSolver        linear_solver;
      Refinement          refinement;
      BoundaryConditions  boundary_conditions;
      InitialConditions   initial_conditions;
      Output              output;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** t* = (t - t_contact) V0 / R. */
      double
      t_star(double t) const;
      /** The contact time t_contact [s]. */
      double
      contact_time() const;
      /** Declare, read @p file and parse it. Throws ExcInvalidInput with a
       * message naming the file and the entry on any error. */
      void
      read(const std::string &file, dealii::ParameterHandler &prm);
      /** Same from a string (used by the tests). */
      void
      read_from_string(const std::string &text, dealii::ParameterHandler &prm);

    private:
      /** Checks that involve more than one entry. */
      void
      check_consistency() const;
    };
  } // namespace Parameters
} // namespace impinge

#endif
