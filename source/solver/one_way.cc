#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>

#include <impinge/solver/one_way.h>
#include <impinge/solver/simulator.h>

#include <iostream>

namespace impinge
{
  namespace
  {
    /** Remove the boundary ids in @p ids from every kind of boundary. */
    void
    drop_ids(Parameters::BoundaryConditions             &bc,
             const std::set<dealii::types::boundary_id> &ids)
    {
      for (auto *set : {&bc.fixed,
                        &bc.roller,
                        &bc.absorbing,
                        &bc.traction,
                        &bc.prescribed,
                        &bc.open})
        for (const auto id : ids)
          set->erase(id);
    }

    /** @p prm's output redirected into the subfolder @p name. */
    void
    redirect_output(Parameters::All &prm, const std::string &name)
    {
      prm.output.directory += "/" + name;
      if (!prm.output.summary_file.empty())
        prm.output.summary_file = prm.output.directory + "/summary.txt";
    }
  } // namespace

  Parameters::All
  one_way_fluid_parameters(const Parameters::All &prm)
  {
    Parameters::All p     = prm;
    p.geometry.with_solid = false;
    p.physics.coupling    = "rigid";
    drop_ids(p.boundary_conditions,
             {BoundaryId::solid_bottom, BoundaryId::solid_side});
    drop_ids(p.boundary_conditions, {BoundaryId::surface});
    p.boundary_conditions.fixed.insert(BoundaryId::surface);
    p.output.wall_traction = true;
    p.output.wall_id       = BoundaryId::surface;
    redirect_output(p, "fluid");
    return p;
  }

  Parameters::All
  one_way_solid_parameters(const Parameters::All &prm,
                           const std::string     &traction_file)
  {
    Parameters::All p     = prm;
    p.geometry.with_fluid = false;
    drop_ids(p.boundary_conditions,
             {BoundaryId::fluid_top, BoundaryId::fluid_side});
    drop_ids(p.boundary_conditions, {BoundaryId::surface});
    p.boundary_conditions.open.clear();
    p.boundary_conditions.traction.insert(BoundaryId::surface);
    p.boundary_conditions.traction_file = traction_file;
    p.output.wall_traction              = false;
    p.output.profile_times.clear();
    redirect_output(p, "solid");
    return p;
  }

  OneWayResult
  run_one_way(const Parameters::All &prm, MPI_Comm communicator)
  {
    dealii::ConditionalOStream pcout(
      std::cout, dealii::Utilities::MPI::this_mpi_process(communicator) == 0);
    OneWayResult result;

    // <Output/Resume>: the fluid run continues from its checkpoint; the
    // solid run from its own if it wrote one, else afresh (it starts after
    // the fluid run has ended).
    const Parameters::All fluid = one_way_fluid_parameters(prm);
    pcout << "one-way coupling, 1/2: the fluid on a rigid substrate, into <"
          << fluid.output.directory << ">" << std::endl;
    {
      Simulator simulator(fluid, communicator);
      simulator.run();
      result.fluid = simulator.statistics();
    }
    // Rank 0 wrote the traction history; every rank reads it.
    MPI_Barrier(communicator);

    Parameters::All solid =
      one_way_solid_parameters(prm,
                               fluid.output.directory + "/wall_traction.csv");
    solid.output.resume =
      prm.output.resume &&
      !Parameters::find_checkpoint(solid.output.directory).empty();
    pcout << "\none-way coupling, 2/2: the solid under the recorded wall "
             "traction, into <"
          << solid.output.directory << ">" << std::endl;
    {
      Simulator simulator(solid, communicator);
      simulator.run();
      result.solid = simulator.statistics();
    }
    return result;
  }
} // namespace impinge
