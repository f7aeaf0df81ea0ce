#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/numerics/data_out.h>

#include <impinge/geometry/mesh.h>
#include <impinge/physics/solid_kernels.h>
#include <impinge/postprocess/stress_postprocessor.h>
#include <impinge/solver/block_preconditioner.h>
#include <impinge/solver/simulator.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace impinge
{
  using namespace dealii;

  namespace
  {
    std::string
    sci(const double x, const int digits = 4)
    {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.*e", digits, x);
      return buf;
    }
  } // namespace

  StepQuantities
  Simulator::compute_step_quantities() const
  {
    using namespace SolidKernels;
    const auto   cs     = prm.geometry.coordinate_system;
    const double lambda = prm.solid.lambda(), mu = prm.solid.mu();
    const double rho = prm.solid.density;

    const QGauss<dim>                quadrature(fe.degree + 1);
    FEValues<dim>                    fev(mapping,
                      fe,
                      quadrature,
                      update_values | update_gradients |
                        update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Vector velocity(Layout::velocity);
    const FEValuesExtractors::Vector displacement(Layout::displacement);
    std::vector<Tensor<1, dim>>      v(quadrature.size()), u(quadrature.size());
    std::vector<Tensor<2, dim>>      grad_u(quadrature.size());

    StepQuantities q;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && Geometry::is_solid(cell))
        {
          fev.reinit(cell);
          fev[velocity].get_function_values(current, v);
          fev[displacement].get_function_values(current, u);
          fev[displacement].get_function_gradients(current, grad_u);
          for (unsigned int k = 0; k < quadrature.size(); ++k)
            {
              const double r = fev.quadrature_point(k)[0];
              const double w =
                fev.JxW(k) * (cs == CoordinateSystem::axisymmetric ?
                                2. * numbers::PI * r :
                                1.);
              const Tensor<2, 3> F = deformation_gradient(
                lifted_gradient(grad_u[k], u[k][0], r, cs));
              const Tensor<2, 3> E     = green_lagrange_strain(F);
              const Tensor<2, 3> sigma = cauchy_stress(F, lambda, mu);
              q.kinetic_energy += 0.5 * rho * (v[k] * v[k]) * w;
              q.elastic_energy += svk_energy_density(E, lambda, mu) * w;
              q.solid_volume += w;
              q.mean_cauchy_stress += sigma * w;
              q.max_von_mises    = std::max(q.max_von_mises, von_mises(sigma));
              q.max_displacement = std::max(q.max_displacement, u[k].norm());
            }
        }
    q.kinetic_energy = Utilities::MPI::sum(q.kinetic_energy, mpi_communicator);
    q.elastic_energy = Utilities::MPI::sum(q.elastic_energy, mpi_communicator);
    q.solid_volume   = Utilities::MPI::sum(q.solid_volume, mpi_communicator);
    q.mean_cauchy_stress =
      Utilities::MPI::sum(q.mean_cauchy_stress, mpi_communicator);
    if (q.solid_volume > 0.)
      q.mean_cauchy_stress /= q.solid_volume;
    q.max_von_mises = Utilities::MPI::max(q.max_von_mises, mpi_communicator);
    q.max_displacement =
      Utilities::MPI::max(q.max_displacement, mpi_communicator);
    return q;
  }

  void
  Simulator::open_output()
  {
    const std::string &dir = prm.output.directory;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        std::filesystem::create_directories(dir);
        if (prm.input_file != "<string>")
          std::filesystem::copy_file(
            prm.input_file,
            dir + "/input.prm",
            std::filesystem::copy_options::overwrite_existing);
        time_series = std::make_unique<std::ofstream>(dir + "/time_series.csv");
        AssertThrow(*time_series,
                    ExcMessage("Cannot write to the output folder <" + dir +
                               "> (<Output/Directory>)."));
        *time_series
          << "step,time,t_star,dt,newton_iterations,linear_iterations,n_dofs,"
             "n_cells,max_von_mises,max_displacement,kinetic_energy,"
             "elastic_energy,external_work,absorbed_energy\n";
      }
    MPI_Barrier(mpi_communicator);

    pcout << "impinge: "
          << (prm.geometry.coordinate_system == CoordinateSystem::axisymmetric ?
                "axisymmetric" :
                "planar")
          << " solid, " << triangulation.n_global_active_cells() << " cells, "
          << dofs.n_dofs() << " DoFs (";
    for (unsigned int b = 0; b < Layout::n_blocks; ++b)
      pcout << (b ? " + " : "") << owned_partitioning[b].size();
    pcout << "), " << Utilities::MPI::n_mpi_processes(mpi_communicator)
          << " MPI rank(s); c_P = " << prm.solid.p_wave_speed()
          << " m/s, c_S = " << prm.solid.s_wave_speed() << " m/s" << std::endl;
  }

  void
  Simulator::write_time_series_row()
  {
    if (!time_series)
      return;
    const auto &q = stats.last;
    *time_series << step_number << ',' << sci(current_time, 10) << ','
                 << sci(current_time * prm.physics.reference_velocity /
                          prm.physics.reference_length,
                        8)
                 << ',' << sci(current_dt, 6) << ',' << newton_iterations << ','
                 << linear_iterations << ',' << dofs.n_dofs() << ','
                 << triangulation.n_global_active_cells() << ','
                 << sci(q.max_von_mises, 8) << ',' << sci(q.max_displacement, 8)
                 << ',' << sci(q.kinetic_energy, 10) << ','
                 << sci(q.elastic_energy, 10) << ','
                 << sci(stats.external_work, 10) << ','
                 << sci(stats.absorbed_energy, 10) << '\n';
    time_series->flush();
  }

  void
  Simulator::write_vtu()
  {
    TimerOutput::Scope       t(timer, "output");
    std::vector<std::string> names(dim, "velocity");
    for (unsigned int d = 0; d < dim; ++d)
      names.emplace_back("displacement");
    names.emplace_back("pressure");
    names.emplace_back("phase_field");
    std::vector<DataComponentInterpretation::DataComponentInterpretation>
      interpretation(2 * dim,
                     DataComponentInterpretation::component_is_part_of_vector);
    interpretation.push_back(DataComponentInterpretation::component_is_scalar);
    interpretation.push_back(DataComponentInterpretation::component_is_scalar);

    StressPostprocessor stress(prm);
    DataOut<dim>        data_out;
    data_out.attach_dof_handler(dofs);
    data_out.add_data_vector(current,
                             names,
                             DataOut<dim>::type_dof_data,
                             interpretation);
    data_out.add_data_vector(current, stress);

    Vector<float> material(triangulation.n_active_cells()),
      partition(triangulation.n_active_cells());
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          material[cell->active_cell_index()]  = cell->material_id();
          partition[cell->active_cell_index()] = cell->subdomain_id();
        }
    data_out.add_data_vector(material, "material_id");
    data_out.add_data_vector(partition, "partition");
    data_out.build_patches(mapping, fe.degree);

    const std::string pvtu =
      data_out.write_vtu_with_pvtu_record(prm.output.directory + "/",
                                          "solution",
                                          output_count,
                                          mpi_communicator,
                                          5);
    ++output_count;
    pvd_records.emplace_back(current_time, pvtu);
    if (prm.output.time_interval > 0.)
      while (next_output_time <= current_time * (1. + 1e-10))
        next_output_time += prm.output.time_interval;

    // Write the .pvd beside and rename, so a killed run never leaves a
    // truncated record.
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        const std::string pvd = prm.output.directory + "/solution.pvd";
        {
          std::ofstream out(pvd + ".tmp");
          DataOutBase::write_pvd_record(out, pvd_records);
        }
        std::filesystem::rename(pvd + ".tmp", pvd);
      }
  }

  void
  Simulator::print_progress(const double wall_seconds) const
  {
    if (!prm.output.progress)
      return;
    const double elapsed = std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - run_start)
                             .count();
    const double left = elapsed / std::max(current_time, 1e-300) *
                        std::max(0., prm.time_stepping.end_time - current_time);
    pcout << "step " << std::setw(5) << step_number << "  t* " << std::setw(10)
          << std::setprecision(4)
          << current_time * prm.physics.reference_velocity /
               prm.physics.reference_length
          << "  dt " << sci(current_dt, 2) << "  newton " << newton_iterations
          << "  linear " << std::setw(4) << linear_iterations << "  dofs "
          << dofs.n_dofs() << "  wall " << std::fixed << std::setprecision(2)
          << wall_seconds << " s  left " << std::setprecision(0) << left << " s"
          << std::defaultfloat << std::setprecision(6) << std::endl;
  }

  void
  Simulator::write_summary() const
  {
    const auto  &s     = stats;
    const double E1    = s.last.kinetic_energy + s.last.elastic_energy;
    const double scale = std::max(s.max_energy, std::abs(s.external_work));
    const double energy_error = scale > 0. ? s.max_energy_error / scale : 0.;
    Utilities::System::MemoryStats memory;
    Utilities::System::get_memory_stats(memory);
    const double mem =
      Utilities::MPI::max(memory.VmHWM / 1024., mpi_communicator);

    pcout << "\nrun summary: " << s.steps << " steps, " << s.newton_iterations
          << " Newton iterations (max " << s.max_newton_per_step
          << " per step), " << s.linear_iterations
          << " linear iterations, peak memory " << std::fixed
          << std::setprecision(1) << mem << " MB per rank" << std::defaultfloat
          << std::setprecision(6) << "\n  energy " << E1
          << " J, relative energy balance error " << energy_error
          << ", max von Mises " << s.max_von_mises << " Pa" << std::endl;

    // One machine-readable line for contrib/benchmark_substrate.sh.
    {
      const auto times = timer.get_summary_data(TimerOutput::total_wall_time);
      const auto get   = [&](const std::string &name) {
        const auto it = times.find(name);
        return it == times.end() ? 0. : it->second;
      };
      pcout << "benchmark: dofs " << dofs.n_dofs() << " cells "
            << triangulation.n_global_active_cells() << " steps " << s.steps
            << " newton " << s.newton_iterations << " linear "
            << s.linear_iterations << " setup_s " << get("setup")
            << " assembly_s "
            << get("assembly (Jacobian)") + get("assembly (residual)")
            << " preconditioner_s " << get("preconditioner setup")
            << " solve_s " << get("linear solve") << " refinement_s "
            << get("refinement") << " peak_memory_MB " << mem << std::endl;
    }

    if (prm.output.summary_file.empty() ||
        Utilities::MPI::this_mpi_process(mpi_communicator) != 0)
      return;

    std::ofstream out(prm.output.summary_file);
    const auto   &m = s.last.mean_cauchy_stress;
    out << "impinge run summary\n"
        << "steps: " << s.steps << '\n'
        << "final time [s]: " << sci(current_time) << '\n'
        << "cells: " << triangulation.n_global_active_cells() << '\n'
        << "DoFs: " << dofs.n_dofs() << '\n'
        << "initial energy [J]: " << sci(s.initial_energy) << '\n'
        << "final kinetic energy [J]: " << sci(s.last.kinetic_energy) << '\n'
        << "final elastic energy [J]: " << sci(s.last.elastic_energy) << '\n'
        << "external work [J]: " << sci(s.external_work) << '\n'
        << "absorbed energy [J]: " << sci(s.absorbed_energy) << '\n'
        << "energy change by mesh adaptation [J]: "
        << sci(s.adaptation_energy, 2) << '\n';
    const bool quasi_static = prm.time_stepping.quasi_static;
    if (!quasi_static)
      out << "energy balance holds to 1e-6 (relative): "
          << (energy_error < 1e-6 ? "yes" : "NO") << '\n';
    if (!prm.boundary_conditions.absorbing.empty() && !quasi_static)
      {
        if (s.external_work + s.initial_energy > 0.)
          out << "absorbed fraction of the input energy: " << std::fixed
              << std::setprecision(3)
              << s.absorbed_energy / (s.external_work + s.initial_energy)
              << std::defaultfloat << '\n';
        out << "time of peak absorbed power [s]: "
            << sci(s.time_of_peak_absorbed_power, 3) << '\n';
      }
    out << "max von Mises over the run [Pa]: " << sci(s.max_von_mises, 3)
        << '\n'
        << "max |u| over the run [m]: " << sci(s.max_displacement, 3) << '\n'
        << "mean Cauchy stress [Pa] (rr, zz, rz, tt): " << sci(m[0][0], 4)
        << ' ' << sci(m[1][1], 4) << ' ' << sci(m[0][1], 4) << ' '
        << sci(m[2][2], 4) << '\n';

    // Newton's order of convergence over the first step: the best observed
    // log-ratio of successive residual reductions above round-off (linear
    // convergence gives 1, an inexact Jacobian never reaches 1.8).
    // Only quasi-static runs start a step far from the solution, where the
    // order shows; a dynamic step is dominated by its linear part.
    const auto &r = s.first_step_residuals;
    if (quasi_static && r.size() >= 3)
      {
        double order = -1e300;
        for (unsigned int k = 1; k + 1 < r.size(); ++k)
          if (r[k + 1] > 1e-13 * r[0] && r[k] < r[k - 1])
            order =
              std::max(order,
                       std::log(r[k + 1] / r[k]) / std::log(r[k] / r[k - 1]));
        if (order > -1e299)
          out << "Newton converges quadratically (order >= 1.8): "
              << (order >= 1.8 ? "yes" : "NO") << '\n';
      }
  }
} // namespace impinge
