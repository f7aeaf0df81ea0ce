#include <deal.II/base/mpi.h>
#include <deal.II/base/mpi_remote_point_evaluation.h>

#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/numerics/vector_tools_evaluate.h>

#include <impinge/core/parameters.h>
#include <impinge/geometry/mesh.h>
#include <impinge/solver/simulator.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace impinge
{
  using namespace dealii;

  namespace fs = std::filesystem;

  /**
   * The scalar state of a run as "name value" lines. One visitor
   * (visit_state) lists every field for both directions, so a field that
   * is written is also read; reading checks each name, so a checkpoint
   * of another layout stops with a message instead of shifting values.
   * Doubles are written with 17 digits and read with strtod, which
   * round-trips them exactly (inf and nan included).
   */
  class StateArchive
  {
  public:
    /** Write into @p out. */
    explicit StateArchive(std::ostream &out)
      : out(&out)
    {
      out << std::setprecision(17);
    }

    /** Read from @p in; @p file names it in messages. */
    StateArchive(std::istream &in, const std::string &file)
      : in(&in)
      , file(file)
    {}

    bool
    reading() const
    {
      return in != nullptr;
    }

    void
    operator()(const std::string &name, double &x)
    {
      if (out)
        *out << name << ' ' << x << '\n';
      else
        {
          const std::string text = next(name);
          char             *end  = nullptr;
          x                      = std::strtod(text.c_str(), &end);
          if (end == text.c_str())
            fail(name, "holds '" + text + "', not a number");
        }
    }

    void
    operator()(const std::string &name, unsigned int &x)
    {
      double d = x;
      (*this)(name, d);
      x = static_cast<unsigned int>(d);
    }

    void
    operator()(const std::string &name, std::size_t &x)
    {
      double d = static_cast<double>(x);
      (*this)(name, d);
      x = static_cast<std::size_t>(d);
    }

    void
    operator()(const std::string &name, bool &x)
    {
      double d = x ? 1. : 0.;
      (*this)(name, d);
      x = d != 0.;
    }

    /** A string without white space (a file name, an element name). */
    void
    operator()(const std::string &name, std::string &x)
    {
      if (out)
        *out << name << ' ' << x << '\n';
      else
        x = next(name);
    }

    template <int rank, int d>
    void
    operator()(const std::string &name, Tensor<rank, d> &t)
    {
      for (unsigned int i = 0; i < t.n_independent_components; ++i)
        {
          const auto index = t.unrolled_to_component_indices(i);
          (*this)(name + '_' + std::to_string(i), t[index]);
        }
    }

    void
    operator()(const std::string &name, std::vector<double> &v)
    {
      std::size_t n = v.size();
      (*this)(name + "_size", n);
      v.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        (*this)(name + '_' + std::to_string(i), v[i]);
    }

    /** Whether the next entry is named @p name (always when writing): for
     * entries appended to the layout, which the checkpoints of earlier
     * versions end without. The read position is left where it was. */
    bool
    has_next(const std::string &name) const
    {
      if (in == nullptr)
        return true;
      const auto  position = in->tellg();
      std::string line;
      const bool  found =
        std::getline(*in, line) && line.substr(0, line.find(' ')) == name;
      in->clear();
      in->seekg(position);
      return found;
    }

    /** Stop a read at once when the file's layout @p found is not
     * @p expected: the entries after it follow another list. */
    void
    expect_format(const std::string &found, const std::string &expected) const
    {
      if (in != nullptr && found != expected)
        fail("format",
             "is '" + found + "', this version reads '" + expected + "'");
    }

  private:
    /** The value of the next line, which must be named @p name. */
    std::string
    next(const std::string &name)
    {
      std::string line;
      if (!std::getline(*in, line))
        fail(name, "is missing (the file ends early)");
      const auto space = line.find(' ');
      if (line.substr(0, space) != name)
        fail(name, "was expected, the line reads '" + line + "'");
      return space == std::string::npos ? "" : line.substr(space + 1);
    }

    [[noreturn]] void
    fail(const std::string &name, const std::string &what) const
    {
      throw ExcInvalidInput("The checkpoint file '" + file + "': the entry " +
                            name + ' ' + what +
                            ". It was not written by this version of "
                            "impinge, or it is damaged.");
    }

    std::ostream *out = nullptr;
    std::istream *in  = nullptr;
    std::string   file;
  };

  namespace
  {

    void
    visit(StateArchive &a, const std::string &prefix, InterfaceLoads &l)
    {
      a(prefix + "on_solid", l.on_solid);
      a(prefix + "from_fluid", l.from_fluid);
      a(prefix + "support", l.support);
      a(prefix + "on_boundaries", l.on_boundaries);
      a(prefix + "work_increment", l.work_increment);
    }

    void
    visit(StateArchive &a, const std::string &prefix, StepQuantities &q)
    {
      const std::string p = prefix;
      a(p + "kinetic_energy", q.kinetic_energy);
      a(p + "elastic_energy", q.elastic_energy);
      a(p + "max_von_mises", q.max_von_mises);
      a(p + "max_displacement", q.max_displacement);
      a(p + "max_sigma_zz", q.max_sigma_zz);
      a(p + "solid_volume", q.solid_volume);
      a(p + "mean_cauchy_stress", q.mean_cauchy_stress);
      a(p + "liquid_volume", q.liquid_volume);
      a(p + "fluid_kinetic_energy", q.fluid_kinetic_energy);
      a(p + "max_wall_pressure", q.max_wall_pressure);
      a(p + "wall_force", q.wall_force);
      a(p + "wetted_radius", q.wetted_radius);
      a(p + "max_radial_velocity", q.max_radial_velocity);
      a(p + "max_fluid_speed", q.max_fluid_speed);
      a(p + "max_pressure", q.max_pressure);
      a(p + "min_pressure", q.min_pressure);
      a(p + "min_phi", q.min_phi);
      a(p + "max_phi", q.max_phi);
      a(p + "centroid_y", q.centroid_y);
      a(p + "phase_velocity_y", q.phase_velocity_y);
      a(p + "interface_measure", q.interface_measure);
      a(p + "contour_length", q.contour_length);
      a(p + "contour_volume", q.contour_volume);
      a(p + "circularity", q.circularity);
      a(p + "max_interface_displacement", q.max_interface_displacement);
      a(p + "min_mesh_jacobian", q.min_mesh_jacobian);
      visit(a, p + "loads.", q.loads);
    }

    void
    visit(StateArchive &a, RunStatistics &s)
    {
      visit(a, "last.", s.last);
      a("initial_energy", s.initial_energy);
      a("max_energy", s.max_energy);
      a("max_energy_error", s.max_energy_error);
      a("external_work", s.external_work);
      a("absorbed_energy", s.absorbed_energy);
      a("interface_work", s.interface_work);
      a("adaptation_energy", s.adaptation_energy);
      a("peak_absorbed_power", s.peak_absorbed_power);
      a("time_of_peak_absorbed_power", s.time_of_peak_absorbed_power);
      a("max_von_mises", s.max_von_mises);
      a("max_displacement", s.max_displacement);
      a("max_sigma_zz", s.max_sigma_zz);
      a("max_interface_displacement", s.max_interface_displacement);
      a("min_mesh_jacobian", s.min_mesh_jacobian);
      a("steps", s.steps);
      a("newton_iterations", s.newton_iterations);
      a("linear_iterations", s.linear_iterations);
      a("max_newton_per_step", s.max_newton_per_step);
      a("coupling_iterations", s.coupling_iterations);
      a("max_coupling_per_step", s.max_coupling_per_step);
      a("direct_fallbacks", s.direct_fallbacks);
      a("reused_jacobians", s.reused_jacobians);
      a("kept_preconditioners", s.kept_preconditioners);
      a("first_step_residuals", s.first_step_residuals);
      a("initial_liquid_volume", s.initial_liquid_volume);
      a("max_volume_drift", s.max_volume_drift);
      a("limiter_correction", s.limiter_correction);
      a("max_limiter_correction", s.max_limiter_correction);
      a("min_phi", s.min_phi);
      a("max_phi", s.max_phi);
      a("max_wall_pressure", s.max_wall_pressure);
      a("time_of_max_wall_pressure", s.time_of_max_wall_pressure);
      a("first_step_max_pressure", s.first_step_max_pressure);
      a("max_rise_velocity", s.max_rise_velocity);
      a("time_of_max_rise_velocity", s.time_of_max_rise_velocity);
      a("min_circularity", s.min_circularity);
      a("time_of_min_circularity", s.time_of_min_circularity);
      // Appended later: a checkpoint without them resumes with the counts
      // from zero.
      if (a.has_next("velocity_ilu_setups"))
        {
          a("velocity_ilu_setups", s.velocity_ilu_setups);
          a("velocity_amg_setups", s.velocity_amg_setups);
          a("min_fluid_diffusion_number", s.min_fluid_diffusion_number);
          a("max_fluid_diffusion_number", s.max_fluid_diffusion_number);
        }
    }

    /** The checkpoint's folder names in <Output/Directory>. */
    std::string
    checkpoint_path(const std::string &directory, const char *name = "")
    {
      return directory + "/checkpoint" + name;
    }
  } // namespace

  void
  Simulator::state_visit(StateArchive &a, CheckpointState &c)
  {
    // The layout the mesh and the vectors were written for.
    a("format", c.format);
    // The previous layout lacks x_{n-2} and its step, and is read as well.
    const bool two_levels = a.reading() && c.format == c.two_level_format;
    if (!two_levels)
      a.expect_format(c.format, CheckpointState().format);
    a("finite_element", c.fe_name);
    a("n_coarse_cells", c.n_coarse_cells);
    a("n_dofs", c.n_dofs);
    a("n_ranks", c.n_ranks);
    a("has_older", c.has_older);
    // The time loop.
    a("current_time", current_time);
    a("current_dt", current_dt);
    a("previous_dt", previous_dt);
    if (!two_levels)
      a("older_dt", older_dt);
    else
      older_dt = 0.;
    a("step_number", step_number);
    a("next_dt", c.next_dt);
    a("time_step_parameter", c.time_step_parameter);
    a("successful_since_cut", c.successful_since_cut);
    a("mobility", mobility);
    a("reference_residual", reference_residual);
    // Output.
    a("output_count", output_count);
    a("next_output_time", next_output_time);
    a("next_profile", next_profile);
    a("time_series_bytes", c.csv_bytes[0]);
    a("points_bytes", c.csv_bytes[1]);
    a("wall_traction_bytes", c.csv_bytes[2]);
    std::size_t n_records = pvd_records.size();
    a("pvd_records", n_records);
    pvd_records.resize(n_records);
    for (std::size_t i = 0; i < n_records; ++i)
      {
        a("pvd_time_" + std::to_string(i), pvd_records[i].first);
        a("pvd_file_" + std::to_string(i), pvd_records[i].second);
      }
    visit(a, stats);
  }

  void
  Simulator::write_checkpoint(const double       next_dt,
                              const unsigned int successful_since_cut)
  {
    TimerOutput::Scope t(timer, "checkpoint");
    const bool root = Utilities::MPI::this_mpi_process(mpi_communicator) == 0;
    const std::string &dir   = prm.output.directory;
    const std::string  fresh = checkpoint_path(dir, ".new");

    CheckpointState c;
    c.fe_name              = fe.get_name();
    c.n_coarse_cells       = triangulation.n_cells(0);
    c.n_dofs               = dofs.n_dofs();
    c.n_ranks              = Utilities::MPI::n_mpi_processes(mpi_communicator);
    c.has_older            = keeps_history() && previous_dt > 0.;
    c.next_dt              = next_dt;
    c.time_step_parameter  = prm.time_stepping.time_step;
    c.successful_since_cut = successful_since_cut;
    // Rank 0's file operations; a failure (a full disk) stops every rank
    // with its message rather than leaving the others at a barrier.
    const auto on_root = [&](const auto &work) {
      std::string failure;
      if (root)
        try
          {
            work();
          }
        catch (std::exception &e)
          {
            failure = std::string("Writing the checkpoint into <") + fresh +
                      "> failed: " + e.what();
          }
      failure = Utilities::MPI::broadcast(mpi_communicator, failure, 0);
      AssertThrow(failure.empty(), ExcMessage(failure));
    };

    on_root([&]() {
      // The CSV files up to this step: on resume they are cut back to
      // these lengths, so that rows of steps after the checkpoint (of a
      // run killed later) are not repeated.
      std::ofstream *files[3] = {time_series.get(),
                                 points_file.get(),
                                 wall_traction_file.get()};
      for (unsigned int i = 0; i < 3; ++i)
        if (files[i])
          {
            files[i]->flush();
            c.csv_bytes[i] = static_cast<std::size_t>(files[i]->tellp());
          }
      fs::remove_all(fresh);
      fs::create_directories(fresh);
    });

    parallel::distributed::SolutionTransfer<dim, BlockVector> transfer(dofs);
    std::vector<const BlockVector *>                          levels{&current};
    if (c.has_older)
      levels.push_back(&older);
    // x_{n-2} is kept (older_dt > 0) only for the quadratic guess.
    if (c.has_older && older_dt > 0.)
      levels.push_back(&oldest);
    transfer.prepare_for_serialization(levels);
    triangulation.save(fresh + "/mesh");

    on_root([&]() {
      // state.txt appears by a rename, after the mesh: a folder with it is
      // complete (Parameters::find_checkpoint()).
      {
        std::ofstream out(fresh + "/state.txt.tmp");
        StateArchive  a(out);
        state_visit(a, c);
        out.flush();
        if (!out)
          throw std::runtime_error("cannot write state.txt");
      }
      fs::rename(fresh + "/state.txt.tmp", fresh + "/state.txt");
      // Replace the previous checkpoint only now that this one is
      // complete. A run killed between the steps leaves a complete
      // checkpoint, checkpoint.new or checkpoint.old.
      const std::string current_path = checkpoint_path(dir);
      const std::string previous     = checkpoint_path(dir, ".old");
      fs::remove_all(previous);
      if (fs::exists(current_path))
        fs::rename(current_path, previous);
      fs::rename(fresh, current_path);
      fs::remove_all(previous);
    });
  }

  void
  Simulator::load_checkpoint()
  {
    const std::string &dir = prm.output.directory;
    // Rank 0 looks and renames (below); the others take its answer.
    const std::string found =
      Utilities::MPI::broadcast(mpi_communicator,
                                Parameters::find_checkpoint(dir),
                                0);
    const std::string in_file =
      "In parameter file '" + prm.input_file + "': <Output/Resume> = true: ";
    // Checked when the input was read; the folder may have gone since.
    if (found.empty())
      throw ExcInvalidInput(in_file + "<Output/Directory> = '" + dir +
                            "' holds no checkpoint.");
    // The checkpoint.new or .old a killed run left becomes the checkpoint,
    // so that the next write_checkpoint() replaces it like any other.
    const std::string path = checkpoint_path(dir);
    if (found != path &&
        Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      fs::rename(found, path);
    MPI_Barrier(mpi_communicator);

    CheckpointState c;
    {
      std::ifstream in(path + "/state.txt");
      StateArchive  a(in, path + "/state.txt");
      state_visit(a, c);
    }
    const auto mismatch = [&](const std::string &what,
                              const std::string &theirs,
                              const std::string &ours) {
      throw ExcInvalidInput(in_file + "the checkpoint in <" + path +
                            "> was written for " + what + " " + theirs +
                            ", this input gives " + ours +
                            ". A run resumes with the mesh and elements it "
                            "was started with.");
    };
    if (c.format != CheckpointState().format && c.format != c.two_level_format)
      mismatch("the checkpoint format", c.format, CheckpointState().format);
    if (c.fe_name != fe.get_name())
      mismatch("the element (<Finite elements>)", c.fe_name, fe.get_name());
    if (c.n_coarse_cells != triangulation.n_cells(0))
      mismatch("a coarse mesh (<Geometry>) of",
               std::to_string(c.n_coarse_cells) + " cells",
               std::to_string(triangulation.n_cells(0)));

    triangulation.load(path + "/mesh");
    setup_dofs();
    if (dofs.n_dofs() != c.n_dofs)
      mismatch("a mesh with",
               std::to_string(c.n_dofs) + " DoFs",
               std::to_string(dofs.n_dofs()));

    parallel::distributed::SolutionTransfer<dim, BlockVector> transfer(dofs);
    BlockVector older_owned(owned_partitioning, mpi_communicator);
    BlockVector oldest_owned(owned_partitioning, mpi_communicator);
    std::vector<BlockVector *> levels{&owned_work};
    if (c.has_older)
      levels.push_back(&older_owned);
    const bool has_oldest = c.has_older && older_dt > 0.;
    if (has_oldest)
      levels.push_back(&oldest_owned);
    transfer.deserialize(levels);
    current = owned_work;
    old     = owned_work;
    if (keeps_history() && c.has_older)
      older = older_owned;
    else
      previous_dt = 0.; // BDF2 starts afresh, as after the first step
    if (keeps_third_level() && has_oldest && previous_dt > 0.)
      oldest = oldest_owned;
    else
      older_dt = 0.; // the quadratic guess waits for three levels

    // The step size to continue with: the controller's, or after a cut the
    // reduced one; a changed <Time stepping/Time step> takes effect.
    const auto &ts = prm.time_stepping;
    resumed_dt     = c.next_dt;
    if (ts.cfl == 0. && (c.next_dt >= c.time_step_parameter * (1. - 1e-12) ||
                         c.time_step_parameter != ts.time_step))
      resumed_dt = ts.time_step;
    resumed_cuts      = c.successful_since_cut;
    resumed_csv_bytes = c.csv_bytes;

    pcout << "impinge: resumed from <" << path << ">: step " << step_number
          << ", t = " << current_time << " s, written by " << c.n_ranks
          << " MPI rank(s)" << std::endl;
  }

  void
  Simulator::interpolate_checkpoint()
  {
    const auto       &ic      = prm.initial_conditions;
    const std::string in_file = "In parameter file '" + prm.input_file +
                                "': <Initial conditions/State from run> = '" +
                                ic.state_from_run + "': ";
    const std::string path =
      Utilities::MPI::broadcast(mpi_communicator,
                                Parameters::find_checkpoint(ic.state_from_run),
                                0);
    // Checked when the input was read; the folder may have gone since.
    if (path.empty())
      throw ExcInvalidInput(in_file + "the folder holds no checkpoint.");

    // The time loop's fields come from the checkpoint; the statistics, the
    // output counters and the Newton reference are this run's own.
    const RunStatistics fresh_stats        = stats;
    const double        fresh_mobility     = mobility;
    const double        fresh_reference    = reference_residual;
    const unsigned int  fresh_output_count = output_count;
    const double        fresh_output_time  = next_output_time;
    const auto          fresh_pvd_records  = pvd_records;
    CheckpointState     c;
    {
      std::ifstream in(path + "/state.txt");
      StateArchive  a(in, path + "/state.txt");
      state_visit(a, c);
    }
    stats                      = fresh_stats;
    mobility                   = fresh_mobility;
    reference_residual         = fresh_reference;
    reset_reference_after_step = true;
    output_count               = fresh_output_count;
    next_output_time           = fresh_output_time;
    pvd_records                = fresh_pvd_records;
    // Profiles due before the checkpoint's time are not written.
    const auto &profile_times = prm.output.profile_times;
    next_profile              = 0;
    while (next_profile < profile_times.size() &&
           profile_times[next_profile] < prm.t_star(current_time) - 1e-9)
      ++next_profile;

    const auto mismatch = [&](const std::string &what,
                              const std::string &theirs,
                              const std::string &ours) {
      throw ExcInvalidInput(in_file + "the checkpoint in <" + path +
                            "> was written for " + what + " " + theirs +
                            ", this input gives " + ours + ".");
    };
    if (c.format != CheckpointState().format && c.format != c.two_level_format)
      mismatch("the checkpoint format", c.format, CheckpointState().format);
    if (c.fe_name != fe.get_name())
      mismatch("the element (<Finite elements>)", c.fe_name, fe.get_name());

    // The other run's mesh, DoFs and time levels.
    parallel::distributed::Triangulation<dim> source_mesh(
      mpi_communicator, Triangulation<dim>::limit_level_difference_at_vertices);
    Parameters::Geometry source_geometry = prm.geometry;
    if (!ic.state_mesh_file.empty())
      source_geometry.mesh_file = ic.state_mesh_file;
    Geometry::create_coarse_mesh(source_geometry, source_mesh);
    if (c.n_coarse_cells != source_mesh.n_cells(0))
      mismatch("a coarse mesh (<Initial conditions/State mesh file>, or "
               "else <Geometry>) of",
               std::to_string(c.n_coarse_cells) + " cells",
               std::to_string(source_mesh.n_cells(0)));
    source_mesh.load(path + "/mesh");
    DoFHandler<dim> source_dofs(source_mesh);
    source_dofs.distribute_dofs(fe);
    DoFRenumbering::block_wise(source_dofs);
    if (source_dofs.n_dofs() != c.n_dofs)
      mismatch("a mesh with",
               std::to_string(c.n_dofs) + " DoFs",
               std::to_string(source_dofs.n_dofs()));
    std::vector<IndexSet> owned_blocks, relevant_blocks;
    {
      IndexSet source_relevant;
      DoFTools::extract_locally_relevant_dofs(source_dofs, source_relevant);
      block_index_sets(source_dofs,
                       source_dofs.locally_owned_dofs(),
                       source_relevant,
                       owned_blocks,
                       relevant_blocks);
    }
    // The levels as stored (x_{n-2} too after a quadratic guess); two at
    // most are taken over.
    std::vector<BlockVector> levels(c.has_older ? (older_dt > 0. ? 3 : 2) : 1,
                                    BlockVector(owned_blocks,
                                                mpi_communicator));
    {
      std::vector<BlockVector *> targets;
      for (auto &l : levels)
        targets.push_back(&l);
      parallel::distributed::SolutionTransfer<dim, BlockVector> transfer(
        source_dofs);
      transfer.deserialize(targets);
    }
    levels.resize(std::min<std::size_t>(levels.size(), 2));

    // This mesh's locally owned DoFs, each at its support point in the
    // reference configuration: every field is continuous (one FE_Q system
    // on the whole domain), so the value there is the nodal value.
    std::vector<Point<dim>>              points;
    std::vector<types::global_dof_index> point_dof;
    std::vector<unsigned int>            point_component;
    {
      std::vector<bool> seen(locally_owned.n_elements(), false);
      std::vector<types::global_dof_index> local_dofs(fe.n_dofs_per_cell());
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_indices(local_dofs);
            for (unsigned int i = 0; i < local_dofs.size(); ++i)
              if (locally_owned.is_element(local_dofs[i]))
                {
                  const auto k = locally_owned.index_within_set(local_dofs[i]);
                  if (seen[k])
                    continue;
                  seen[k] = true;
                  points.push_back(mapping.transform_unit_to_real_cell(
                    cell, fe.unit_support_point(i)));
                  point_dof.push_back(local_dofs[i]);
                  point_component.push_back(
                    fe.system_to_component_index(i).first);
                }
          }
    }
    // A point may lie outside the other mesh by round-off, or by the chord
    // of a curved boundary that the other mesh follows more closely: a
    // coarser mesh's chord midpoints lie in the hole of a finer one, by its
    // sagitta, a fraction of the finer cells there. The tolerance is in the
    // unit cell's coordinates. Such points are on the boundary and take the
    // values extrapolated from the nearest cell; on a Dirichlet boundary,
    // as the cylinder's, the constraints replace them.
    const double                               tolerance = 0.25;
    Utilities::MPI::RemotePointEvaluation<dim> cache(tolerance);
    cache.reinit(points, source_mesh, mapping);
    if (!cache.all_points_found())
      throw ExcInvalidInput(
        in_file +
        "support points of this mesh lie outside the mesh of "
        "that run (by more than a quarter of a cell). The two runs must "
        "mesh the same domain.");

    // The current level takes the hanging nodes and the boundary values of
    // the checkpoint's time (setup_dofs() made them for t = 0); the older
    // level the hanging nodes only, as after a mesh adaptation.
    make_constraints(current_time, current_time);
    AffineConstraints<double> hanging(locally_relevant);
    DoFTools::make_hanging_node_constraints(dofs, hanging);
    hanging.close();
    std::vector<BlockVector> interpolated;
    for (const auto &level : levels)
      {
        BlockVector ghosted(owned_blocks, relevant_blocks, mpi_communicator);
        ghosted           = level;
        const auto values = VectorTools::point_values<Layout::n_components>(
          cache, source_dofs, ghosted, VectorTools::EvaluationFlags::avg);
        owned_work = 0.;
        for (std::size_t k = 0; k < points.size(); ++k)
          owned_work(point_dof[k]) = values[k][point_component[k]];
        owned_work.compress(VectorOperation::insert);
        (interpolated.empty() ? constraints : hanging).distribute(owned_work);
        interpolated.push_back(owned_work);
      }
    current = interpolated[0];
    old     = interpolated[0];
    if (keeps_history() && c.has_older)
      older = interpolated[1];
    else
      previous_dt = 0.; // BDF2 starts afresh, as after the first step
    // The state of another run brings two levels at most.
    older_dt = 0.;

    const StepQuantities q      = compute_step_quantities();
    stats.initial_energy        = q.kinetic_energy + q.elastic_energy;
    stats.initial_liquid_volume = q.liquid_volume;
    stats.max_energy            = stats.initial_energy;
    stats.last                  = q;

    pcout << "impinge: initial state from <" << path << ">: step "
          << step_number << ", t = " << current_time << " s, "
          << source_dofs.n_dofs() << " DoFs interpolated onto " << dofs.n_dofs()
          << std::endl;
    source_dofs.clear();
  }
} // namespace impinge
