// A run may start from the checkpoint of another run on another mesh
// (<Initial conditions/State from run>): the solution is interpolated at
// this mesh's support points. The coupled drop on the soft substrate
// (tests.h), BDF2, adapted every second step, runs 5 steps and writes its
// checkpoint. A second run on the uniformly refined mesh (level 2, the
// adapted mesh's finest level everywhere) starts from it. Every field of
// the first run is a piecewise polynomial on the second mesh, so the
// interpolation is exact: the point values (u, v, p at nine points in the
// drop, the gas and the substrate), the liquid volume and the solid's
// kinetic energy must be those of the first run to round-off, and the
// second run must continue at the checkpoint's time and step, and resume
// from its own checkpoint with <Output/Resume> in the same file. The first
// run is made on one rank, so the 2-rank variant reads a checkpoint written
// by another number of ranks. A folder without a checkpoint must stop with
// a message naming the entry.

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
        const std::string &state_from_run,
        const bool         resume = false)
  {
    std::ostringstream rest;
    rest << "subsection Time stepping\n  set Scheme = BDF2\n"
         << "  set End time = " << end_time << "\nend\n"
         << "subsection Mesh refinement\n  set Refinement interval = 2\n"
         << "  set Initial global refinements = "
         << (state_from_run.empty() ? 1 : 2) << "\nend\n"
         << "subsection Linear solver\n  set Method = direct\nend\n"
         << "subsection Output\n  set Directory = " << directory << "\n"
         << "  set Progress = false\n"
         << "  set Points = 0.1, 0; 0.2, 0.3; 0.05, 0.45; 0.3, 0.1; "
            "0.6, 0.6; 0.9, 0.9; 0.4, -0.1; 0.15, -0.35; 0.8, -0.45\n"
         << "  set Checkpoint interval = 5\n"
         << "  set Resume = " << (resume ? "true" : "false") << "\nend\n";
    if (!state_from_run.empty())
      rest << "subsection Initial conditions\n  set State from run = "
           << state_from_run << "\nend\n";
    return impinge_tests::drop_on_soft_substrate(true, "", rest.str());
  }

  struct Result
  {
    RunStatistics       stats;
    std::vector<double> points;
    double              time   = 0.;
    unsigned int        n_dofs = 0;
  };

  /** Set up (and with @p steps run) the case. */
  Result
  run(const std::string &text,
      const bool         steps,
      const MPI_Comm     comm = MPI_COMM_WORLD)
  {
    Parameters::All  parameters;
    ParameterHandler prm;
    parameters.read_from_string(text, prm);
    Simulator sim(parameters, comm);
    if (steps)
      sim.run();
    else
      sim.setup();
    Result r;
    r.stats  = sim.statistics();
    r.points = sim.point_values();
    r.time   = sim.time();
    r.n_dofs = sim.solution().size();
    return r;
  }

} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(4);

  // The first run on rank 0 alone: with two ranks the second run reads a
  // checkpoint written by another number of ranks.
  const unsigned int rank = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  MPI_Comm           first_comm;
  MPI_Comm_split(MPI_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, 0, &first_comm);
  Result coarse;
  if (rank == 0)
    {
      coarse = run(input("coarse", 0.1, ""), true, first_comm);
      MPI_Comm_free(&first_comm);
    }
  {
    std::vector<double> packed = coarse.points;
    packed.insert(packed.end(),
                  {coarse.stats.last.liquid_volume,
                   coarse.stats.last.kinetic_energy,
                   double(coarse.stats.steps),
                   coarse.time,
                   double(coarse.n_dofs)});
    packed        = Utilities::MPI::broadcast(MPI_COMM_WORLD, packed, 0);
    coarse.n_dofs = static_cast<unsigned int>(packed.back());
    packed.pop_back();
    coarse.time = packed.back();
    packed.pop_back();
    coarse.stats.steps = static_cast<unsigned int>(packed.back());
    packed.pop_back();
    coarse.stats.last.kinetic_energy = packed.back();
    packed.pop_back();
    coarse.stats.last.liquid_volume = packed.back();
    packed.pop_back();
    coarse.points = packed;
  }
  const Result fine = run(input("fine", 0.1, "coarse"), false);

  const bool same_points =
    impinge_tests::largest_difference(fine.points, coarse.points).within(1e-10);
  const auto &a = coarse.stats.last, &b = fine.stats.last;

  out << "first run: " << coarse.stats.steps << " steps to t = " << coarse.time
      << " s, liquid volume " << a.liquid_volume << " m^3, solid kinetic "
      << "energy " << a.kinetic_energy << " J\n"
      << "second run starts at the checkpoint's time: "
      << check(agree(fine.time, coarse.time, coarse.time, 1e-12)) << '\n'
      << "on a finer mesh: " << check(fine.n_dofs > coarse.n_dofs) << '\n'
      << "u, v, p at the nine points the same to 1e-10 of their scale: "
      << check(same_points) << '\n'
      << "liquid volume the same to 1e-10: "
      << check(agree(a.liquid_volume, b.liquid_volume, a.liquid_volume, 1e-10))
      << '\n'
      << "solid kinetic energy the same to 1e-10: "
      << check(
           agree(a.kinetic_energy, b.kinetic_energy, a.kinetic_energy, 1e-10))
      << '\n';

  // Continued on the finer mesh: the steps count on from the checkpoint's
  // (the first column of time_series.csv: its initial row and two steps).
  const auto rows = []() {
    std::vector<int> steps;
    if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      {
        std::ifstream in("fine/time_series.csv");
        std::string   line;
        std::getline(in, line);
        while (std::getline(in, line))
          steps.push_back(std::stoi(line.substr(0, line.find(','))));
      }
    return Utilities::MPI::broadcast(MPI_COMM_WORLD, steps, 0);
  };
  const auto print = [&](const std::vector<int> &steps) {
    for (const int k : steps)
      out << ' ' << k;
    out << ": ";
  };
  const Result continued = run(input("fine", 0.14, "coarse"), true);
  const auto   steps     = rows();
  out << "continued on the finer mesh to t = " << continued.time
      << " s, time_series.csv rows of steps";
  print(steps);
  out << check(continued.stats.steps == 2 &&
               agree(continued.time, 0.14, 0.14, 1e-12) &&
               steps == std::vector<int>{5, 6, 7})
      << '\n';

  // The same file with <Output/Resume>: the run continues from its own
  // checkpoint (step 7), not from the other run's (step 5).
  const Result resumed       = run(input("fine", 0.16, "coarse", true), true);
  const auto   resumed_steps = rows();
  out << "resumed with the same file to t = " << resumed.time
      << " s, rows of steps";
  print(resumed_steps);
  out << check(agree(resumed.time, 0.16, 0.16, 1e-12) &&
               resumed_steps == std::vector<int>{5, 6, 7, 8})
      << '\n';

  // A folder without a checkpoint: a clear error before any output.
  std::string message;
  try
    {
      run(input("no_state_here", 0.14, "no_such_run"), false);
    }
  catch (ExcInvalidInput &e)
    {
      message = e.what();
    }
  out << "a folder without a checkpoint stops, naming <Initial "
         "conditions/State from run>: "
      << check(message.find("<Initial conditions/State from run>") !=
                 std::string::npos &&
               !std::filesystem::exists("no_state_here"))
      << '\n';
}
