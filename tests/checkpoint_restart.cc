// A run that stops and resumes from its checkpoint must continue as if it
// had not stopped. The coupled drop on the soft substrate (tests.h), BDF2,
// the mesh adapted every second step, 7 steps of 0.02 s: once straight
// through, once as 5 steps with checkpoints at steps 3 and 5 and a resume
// to the end. Between the two parts the second run is made to look killed
// at the worst moments: a row of a later step is appended to
// time_series.csv (it must be cut off) and the checkpoint is left under
// the name a run killed between the two renames leaves (checkpoint.old).
// The time series of the two runs must agree byte for byte, the
// statistics and the state to round-off. Resuming where there is no
// checkpoint must stop with a message that names <Output/Resume>.

#include <deal.II/base/mpi.h>

#include <impinge/core/types.h>
#include <impinge/solver/simulator.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::agree;
using impinge_tests::check;

namespace
{
  std::string
  input(const std::string &directory,
        const double       end_time,
        const unsigned int checkpoint_interval,
        const bool         resume)
  {
    std::ostringstream rest;
    rest << "subsection Time stepping\n  set Scheme = BDF2\n"
         << "  set End time = " << end_time << "\nend\n"
         << "subsection Mesh refinement\n  set Refinement interval = 2\nend\n"
         << "subsection Linear solver\n  set Method = direct\nend\n"
         << "subsection Output\n  set Directory = " << directory << "\n"
         << "  set Progress = false\n  set Points = 0.1, 0\n"
         << "  set Checkpoint interval = " << checkpoint_interval << "\n"
         << "  set Resume = " << (resume ? "true" : "false") << "\nend\n";
    return impinge_tests::drop_on_soft_substrate(true, "", rest.str());
  }

  struct Result
  {
    RunStatistics       stats;
    std::vector<double> points;
    std::vector<double> block_norms;
    double              time = 0.;
  };

  Result
  run(const std::string &text)
  {
    Parameters::All  parameters;
    ParameterHandler prm;
    parameters.read_from_string(text, prm);
    Simulator sim(parameters, MPI_COMM_WORLD);
    sim.run();
    Result r;
    r.stats  = sim.statistics();
    r.points = sim.point_values();
    for (unsigned int b = 0; b < sim.solution().n_blocks(); ++b)
      {
        // Norms of the owned entries (the solution is ghosted).
        TrilinosWrappers::MPI::Vector owned(
          sim.solution().block(b).locally_owned_elements(), MPI_COMM_WORLD);
        owned = sim.solution().block(b);
        r.block_norms.push_back(owned.l2_norm());
      }
    r.time = sim.time();
    return r;
  }

  std::string
  contents(const std::string &file)
  {
    std::ifstream      in(file);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  out << std::setprecision(4);

  const Result straight = run(input("straight", 0.14, 0, false));
  run(input("resumed", 0.1, 3, false));
  const bool wrote_checkpoint = !Parameters::find_checkpoint("resumed").empty();
  if (root)
    {
      std::ofstream("resumed/time_series.csv", std::ios::app)
        << "a row of a step after the checkpoint\n";
      std::filesystem::rename("resumed/checkpoint", "resumed/checkpoint.old");
    }
  MPI_Barrier(MPI_COMM_WORLD);
  const Result resumed = run(input("resumed", 0.14, 3, true));

  bool same_series = false;
  if (root)
    same_series =
      contents("straight/time_series.csv") ==
        contents("resumed/time_series.csv") &&
      contents("straight/points.csv") == contents("resumed/points.csv");
  same_series = Utilities::MPI::broadcast(MPI_COMM_WORLD, same_series, 0);

  const RunStatistics &a = straight.stats, &b = resumed.stats;
  const bool           same_counts = a.steps == b.steps &&
                           a.newton_iterations == b.newton_iterations &&
                           a.max_newton_per_step == b.max_newton_per_step;
  const double energy = a.max_energy, load = a.last.loads.on_solid.norm();
  const double volume = a.last.liquid_volume;
  // The resumed mesh numbers its cells and DoFs afresh (the straight run's
  // numbering comes from its refinement history), so sums are taken in
  // another order: equal to round-off, not bit for bit.
  const bool same_stats =
    agree(a.last.kinetic_energy, b.last.kinetic_energy, energy, 1e-10) &&
    agree(a.last.elastic_energy, b.last.elastic_energy, energy, 1e-10) &&
    agree(a.last.fluid_kinetic_energy,
          b.last.fluid_kinetic_energy,
          energy,
          1e-10) &&
    agree(a.interface_work, b.interface_work, energy, 1e-10) &&
    agree(a.external_work, b.external_work, energy, 1e-10) &&
    agree(a.adaptation_energy, b.adaptation_energy, energy, 1e-10) &&
    agree(a.max_energy_error, b.max_energy_error, energy, 1e-10) &&
    agree(a.last.liquid_volume, b.last.liquid_volume, volume, 1e-10) &&
    agree(a.max_volume_drift, b.max_volume_drift, 1., 1e-10) &&
    agree(a.last.loads.on_solid[1], b.last.loads.on_solid[1], load, 1e-10);
  bool same_state = straight.points.size() == resumed.points.size() &&
                    straight.block_norms.size() == resumed.block_norms.size();
  double point_scale = 0.;
  for (const double x : straight.points)
    point_scale = std::max(point_scale, std::abs(x));
  for (unsigned int i = 0; same_state && i < straight.points.size(); ++i)
    same_state =
      agree(straight.points[i], resumed.points[i], point_scale, 1e-10);
  for (unsigned int i = 0; same_state && i < straight.block_norms.size(); ++i)
    same_state = agree(straight.block_norms[i],
                       resumed.block_norms[i],
                       straight.block_norms[i],
                       1e-10);

  out << "straight run: " << a.steps << " steps to t = " << straight.time
      << " s, fluid kinetic energy " << a.last.fluid_kinetic_energy
      << " J, load on the substrate " << a.last.loads.on_solid[1] << " N\n"
      << "part 1 wrote a checkpoint: " << check(wrote_checkpoint) << '\n'
      << "resumed run ends at the same time: "
      << check(agree(straight.time, resumed.time, straight.time, 1e-12)) << '\n'
      << "time_series.csv and points.csv the same, byte for byte: "
      << check(same_series) << '\n'
      << "steps and Newton iterations the same: " << check(same_counts) << '\n'
      << "energies, work, volume and load the same to 1e-10 of their scale: "
      << check(same_stats) << '\n'
      << "point values and block norms of the final state the same to "
         "1e-10: "
      << check(same_state) << '\n';

  // No checkpoint: a clear error, before any output is written.
  std::string message;
  try
    {
      run(input("no_checkpoint_here", 0.14, 0, true));
    }
  catch (ExcInvalidInput &e)
    {
      message = e.what();
    }
  out << "resume without a checkpoint stops, naming <Output/Resume>: "
      << check(message.find("<Output/Resume>") != std::string::npos &&
               !std::filesystem::exists("no_checkpoint_here"))
      << '\n';
}
