// The choice of Linear solver/Fluid velocity preconditioner = auto: the AMG
// where the largest cell diffusion number nu dt / h^2 of the fluid reaches
// <Fluid velocity AMG diffusion number>, ILU(0) below. The coupled drop on
// the soft substrate (tests.h: two steps of 0.02 s, FGMRES under the block
// preconditioner and Newton to 1e-10; nu = 0.01 / 10 m^2/s in the gas, the
// larger of the two phases; the finest cells, in the interface band,
// h = 0.25 / 4 m). Checked: the diffusion numbers the run reports are the
// closed forms nu dt / h^2 of its steps and of the projection of the initial
// velocity before them (a step of 1e-8 dt, whose block is the mass alone);
// with the threshold below the smaller every set-up takes
// the AMG and the run repeats the one with `amg` exactly (the same Newton
// and FGMRES counts and point values); with the threshold above the larger
// every set-up takes ILU(0) and the run repeats the one with `ilu`; with
// the threshold between them one run takes both; and the preconditioners
// reach the same state to 1e-6 of its scale. The counts survive a
// checkpoint: the run between, stopped after its first step and resumed,
// reports those of the run straight through, and a checkpoint written
// before the counts were added still resumes, counting from the resume.

#include <deal.II/base/mpi.h>

#include <impinge/solver/simulator.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  impinge_tests::DropRun
  run(const std::string &velocity,
      const double       threshold = 2.,
      const std::string &rest      = "",
      const std::string &directory = "velocity_preconditioner_auto")
  {
    std::ostringstream option;
    option << std::setprecision(17)
           << "subsection Linear solver\n  set Method = fgmres\n"
           << "  set Fluid velocity preconditioner = " << velocity
           << "\n  set Fluid velocity AMG diffusion number = " << threshold
           << "\n  set Relative tolerance = 1e-10\nend\n"
           << "subsection Newton\n  set Relative residual tolerance = 1e-10\n"
           << "end\n"
           << rest;
    return impinge_tests::run_drop_with_points(option.str(), directory);
  }

  bool
  same_run(const impinge_tests::DropRun &a, const impinge_tests::DropRun &b)
  {
    return a.stats.linear_iterations == b.stats.linear_iterations &&
           a.stats.newton_iterations == b.stats.newton_iterations &&
           a.points == b.points;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(6);

  // The steps, on the mesh refined at the interface (h = 0.0625 m), and
  // the projection of the initial velocity before them, a step of 1e-8 dt.
  const double step       = (0.01 / 10.) * 0.02 / (0.0625 * 0.0625);
  const double projection = 1e-8 * step;

  const auto  ilu   = run("ilu");
  const auto  amg   = run("amg");
  const auto &s     = ilu.stats;
  const auto  close = [](const double a, const double b) {
    return std::abs(a - b) <= 1e-12 * b;
  };
  out << "cell diffusion number " << s.min_fluid_diffusion_number << " to "
      << s.max_fluid_diffusion_number << ", closed form " << projection
      << " to " << step << ": "
      << impinge_tests::check(close(s.min_fluid_diffusion_number, projection) &&
                              close(s.max_fluid_diffusion_number, step))
      << '\n'
      << "ilu: every set-up ILU(0): "
      << impinge_tests::check(s.velocity_amg_setups == 0 &&
                              s.velocity_ilu_setups > 0)
      << "\namg: every set-up AMG: "
      << impinge_tests::check(amg.stats.velocity_ilu_setups == 0 &&
                              amg.stats.velocity_amg_setups ==
                                s.velocity_ilu_setups)
      << '\n';

  const auto below = run("auto", 0.999 * projection);
  out << "auto, threshold below the smallest: every set-up AMG: "
      << impinge_tests::check(below.stats.velocity_ilu_setups == 0 &&
                              below.stats.velocity_amg_setups ==
                                amg.stats.velocity_amg_setups)
      << ", the run of amg: " << impinge_tests::check(same_run(below, amg))
      << '\n';

  const auto above = run("auto", 1.001 * step);
  out << "auto, threshold above the largest: every set-up ILU(0): "
      << impinge_tests::check(above.stats.velocity_amg_setups == 0 &&
                              above.stats.velocity_ilu_setups ==
                                s.velocity_ilu_setups)
      << ", the run of ilu: " << impinge_tests::check(same_run(above, ilu))
      << '\n';

  const double middle  = std::sqrt(projection * step);
  const auto   between = run("auto", middle);
  out << "auto, threshold between them: ILU(0) for the projection, AMG for "
         "the steps, "
      << between.stats.velocity_ilu_setups << " ILU(0) and "
      << between.stats.velocity_amg_setups << " AMG set-ups: "
      << impinge_tests::check(between.stats.velocity_ilu_setups == 1 &&
                              between.stats.velocity_amg_setups > 0 &&
                              between.stats.velocity_ilu_setups +
                                  between.stats.velocity_amg_setups ==
                                s.velocity_ilu_setups)
      << '\n';
  impinge_tests::compare_drop_runs(out, between, ilu);

  // The counts go through a checkpoint: the same run stopped after its
  // first step and resumed reports the set-ups and diffusion numbers of
  // the whole run, the projection's among them.
  run("auto",
      middle,
      "subsection Time stepping\n  set End time = 0.02\nend\n"
      "subsection Output\n  set Checkpoint interval = 1\nend\n");
  // A checkpoint of the layout before the counts were added: the same
  // without its last four entries.
  const std::string older = "velocity_preconditioner_auto_older_checkpoint";
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    {
      std::filesystem::remove_all(older);
      std::filesystem::copy("velocity_preconditioner_auto",
                            older,
                            std::filesystem::copy_options::recursive);
      const std::string        state = older + "/checkpoint/state.txt";
      std::vector<std::string> lines;
      {
        std::ifstream in(state);
        for (std::string line; std::getline(in, line);)
          lines.push_back(line);
      }
      std::ofstream file(state);
      for (unsigned int i = 0; i + 4 < lines.size(); ++i)
        file << lines[i] << '\n';
    }
  MPI_Barrier(MPI_COMM_WORLD);
  const auto resumed =
    run("auto", middle, "subsection Output\n  set Resume = true\nend\n");
  const auto &r = resumed.stats, &b = between.stats;
  out << "stopped after step 1 and resumed: " << r.steps << " steps, "
      << r.velocity_ilu_setups << " ILU(0) and " << r.velocity_amg_setups
      << " AMG set-ups, diffusion numbers those of the straight run: "
      << impinge_tests::check(
           r.steps == b.steps &&
           r.velocity_ilu_setups == b.velocity_ilu_setups &&
           r.velocity_amg_setups == b.velocity_amg_setups &&
           close(r.min_fluid_diffusion_number, b.min_fluid_diffusion_number) &&
           close(r.max_fluid_diffusion_number, b.max_fluid_diffusion_number))
      << '\n';
  const auto from_older =
    run("auto", middle, "subsection Output\n  set Resume = true\nend\n", older);
  out << "resumed from a checkpoint without the counts: "
      << from_older.stats.steps << " steps, the counts from the resume on ("
      << from_older.stats.velocity_ilu_setups << " ILU(0) and "
      << from_older.stats.velocity_amg_setups
      << " AMG set-ups), the same state: "
      << impinge_tests::check(from_older.stats.steps == b.steps &&
                              from_older.stats.velocity_ilu_setups == 0 &&
                              from_older.stats.velocity_amg_setups == 1 &&
                              from_older.points == resumed.points)
      << '\n';

  out << "amg against ilu:\n";
  impinge_tests::compare_drop_runs(out, amg, ilu);
  // The counts depend on round-off near the tolerances; they go to the
  // terminal, not into the compared output.
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "FGMRES: ilu " << ilu.stats.linear_iterations << ", amg "
              << amg.stats.linear_iterations << "; set-ups "
              << s.velocity_ilu_setups << ", " << amg.stats.velocity_amg_setups
              << std::endl;
}
