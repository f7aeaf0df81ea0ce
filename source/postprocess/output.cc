#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/numerics/data_out.h>

#include <impinge/geometry/mesh.h>
#include <impinge/physics/fluid_kernels.h>
#include <impinge/physics/solid_kernels.h>
#include <impinge/postprocess/displacement_mapping.h>
#include <impinge/postprocess/stress_postprocessor.h>
#include <impinge/solver/block_preconditioner.h>
#include <impinge/solver/simulator.h>

#include <algorithm>
#include <array>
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

    /** The phase-field component of a vector under another name: kappa_h
     * of the curvature form lives in the phase-field block. */
    class PhaseFieldComponent : public DataPostprocessorScalar<dim>
    {
    public:
      explicit PhaseFieldComponent(const std::string &name)
        : DataPostprocessorScalar<dim>(name, update_values)
      {}
      void
      evaluate_vector_field(
        const DataPostprocessorInputs::Vector<dim> &inputs,
        std::vector<Vector<double>> &computed_quantities) const override
      {
        for (unsigned int q = 0; q < computed_quantities.size(); ++q)
          computed_quantities[q](0) =
            inputs.solution_values[q](Layout::phase_field);
      }
    };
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
    std::vector<double>              cell_values(fe.n_dofs_per_cell());
    const ArrayView<double>          cell_view = make_array_view(cell_values);

    StepQuantities q;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && Geometry::is_solid(cell))
        {
          fev.reinit(cell);
          cell->get_dof_values(current, cell_values.begin(), cell_values.end());
          fev[velocity].get_function_values_from_local_dof_values(cell_view, v);
          fev[displacement].get_function_values_from_local_dof_values(cell_view,
                                                                      u);
          fev[displacement].get_function_gradients_from_local_dof_values(
            cell_view, grad_u);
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
              q.max_sigma_zz     = std::max(q.max_sigma_zz, -sigma[1][1]);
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
    q.max_sigma_zz = Utilities::MPI::max(q.max_sigma_zz, mpi_communicator);
    if (has_fluid)
      add_fluid_quantities(q);
    return q;
  }

  void
  Simulator::for_each_fluid_point(
    const BlockVector                                 &state,
    const std::function<void(double, double, double)> &visit,
    const bool                                         skip_undeformed) const
  {
    const auto                       cs  = prm.geometry.coordinate_system;
    const bool                       axi = cs == CoordinateSystem::axisymmetric;
    const QGauss<dim>                quadrature(fe.degree + 1);
    FEValues<dim>                    fev(mapping,
                      fe,
                      quadrature,
                      update_values | update_gradients |
                        update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Vector displacement(Layout::displacement);
    const FEValuesExtractors::Scalar phase(Layout::phase_field);
    std::vector<double>              phi(quadrature.size());
    std::vector<Tensor<1, dim>>      u(quadrature.size());
    std::vector<Tensor<2, dim>>      grad_u(quadrature.size());
    const unsigned int               n = fe.n_dofs_per_cell();
    std::vector<double>              cell_values(n);
    const ArrayView<double>          cell_view = make_array_view(cell_values);
    std::vector<double>              values;
    relevant_values(state, values);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && !Geometry::is_solid(cell))
        {
          const unsigned int *relevant = relevant_dofs_of(cell);
          for (unsigned int i = 0; i < n; ++i)
            cell_values[i] = values[relevant[i]];
          bool undeformed = skip_undeformed;
          for (unsigned int i = 0; i < n && undeformed; ++i)
            {
              const unsigned int c = fe.system_to_component_index(i).first;
              undeformed           = !(c >= Layout::displacement &&
                             c < Layout::pressure && cell_values[i] != 0.);
            }
          if (undeformed)
            {
              visit(1., 0., 0.);
              continue;
            }
          fev.reinit(cell);
          fev[phase].get_function_values_from_local_dof_values(cell_view, phi);
          fev[displacement].get_function_values_from_local_dof_values(cell_view,
                                                                      u);
          fev[displacement].get_function_gradients_from_local_dof_values(
            cell_view, grad_u);
          for (unsigned int k = 0; k < quadrature.size(); ++k)
            {
              const Point<dim> &X = fev.quadrature_point(k);
              const double      J =
                FluidKernels::jacobian(SolidKernels::deformation_gradient(
                  SolidKernels::lifted_gradient(grad_u[k], u[k][0], X[0], cs)));
              visit(J,
                    fev.JxW(k) * (axi ? 2. * numbers::PI * X[0] : 1.),
                    phi[k]);
            }
        }
  }

  double
  Simulator::min_mesh_jacobian() const
  {
    // Its own timer section: the line search calls it for every trial step.
    TimerOutput::Scope t(timer, "mesh check");
    double             j_min = 1e300;
    for_each_fluid_point(
      current,
      [&](const double J, double, double) { j_min = std::min(j_min, J); },
      true);
    return Utilities::MPI::min(j_min, mpi_communicator);
  }

  void
  Simulator::add_fluid_quantities(StepQuantities &q) const
  {
    const auto            cs  = prm.geometry.coordinate_system;
    const bool            axi = cs == CoordinateSystem::axisymmetric;
    const auto           &fp  = prm.fluid;
    const QGauss<dim>     quadrature(fe.degree + 1);
    const QGauss<dim - 1> face_quadrature(fe.degree + 1);
    const UpdateFlags     flags = update_values | update_gradients |
                              update_quadrature_points | update_JxW_values;
    FEValues<dim>                    fev(mapping, fe, quadrature, flags);
    FEFaceValues<dim>                ffev(mapping,
                           fe,
                           face_quadrature,
                           flags | update_normal_vectors);
    const FEValuesExtractors::Vector velocity(Layout::velocity);
    const FEValuesExtractors::Vector displacement(Layout::displacement);
    const FEValuesExtractors::Scalar pressure(Layout::pressure);
    const FEValuesExtractors::Scalar phase(Layout::phase_field);
    const unsigned int               nq = quadrature.size();
    std::vector<Tensor<1, dim>>      v(nq), u(nq);
    std::vector<Tensor<2, dim>>      grad_u(nq), grad_v(nq);
    std::vector<double>              p(nq), phi(nq);
    std::vector<Tensor<1, dim>>      grad_phi(nq);
    std::vector<double>              cell_values(fe.n_dofs_per_cell());
    const ArrayView<double>          cell_view = make_array_view(cell_values);

    double volume = 0., ke = 0., max_p = -1e300, min_p = 1e300;
    double min_phi = 1e300, max_phi = -1e300, y_moment = 0., vy_moment = 0.;
    double measure = 0., max_vr = -1e300, max_speed = 0.;
    double wall_p = -1e300, force = 0., wetted = 0.;
    double min_j = 1e300, interface_u = 0.;
    // The contour phi = 1/2 on a grid of n x n split squares per cell, on
    // the deformed configuration.
    const unsigned int      n_sub = 4;
    std::vector<Point<dim>> sub_points;
    for (unsigned int j = 0; j <= n_sub; ++j)
      for (unsigned int i = 0; i <= n_sub; ++i)
        sub_points.emplace_back(double(i) / n_sub, double(j) / n_sub);
    const Quadrature<dim>       sub_quadrature(sub_points);
    FEValues<dim>               sub_fev(mapping,
                          fe,
                          sub_quadrature,
                          update_values | update_quadrature_points);
    std::vector<double>         sub_phi(sub_points.size());
    std::vector<Tensor<1, dim>> sub_u(sub_points.size());
    std::vector<Tensor<1, dim>> sub_x(sub_points.size());
    FluidKernels::ContourPiece  contour;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && !Geometry::is_solid(cell))
        {
          // The cell's values are read once: an entry of a ghosted
          // Trilinos vector is found by a search of its map.
          cell->get_dof_values(current, cell_values.begin(), cell_values.end());
          sub_fev.reinit(cell);
          sub_fev[phase].get_function_values_from_local_dof_values(cell_view,
                                                                   sub_phi);
          sub_fev[displacement].get_function_values_from_local_dof_values(
            cell_view, sub_u);
          const double hi = *std::max_element(sub_phi.begin(), sub_phi.end());
          // Cells wholly in the gas add nothing; the others add their
          // part above 1/2 (all of it inside the liquid) and the level line.
          if (hi > 0.5)
            {
              for (unsigned int k = 0; k < sub_points.size(); ++k)
                sub_x[k] = sub_fev.quadrature_point(k) + sub_u[k];
              for (unsigned int j = 0; j < n_sub; ++j)
                for (unsigned int i = 0; i < n_sub; ++i)
                  {
                    const unsigned int a = j * (n_sub + 1) + i, b = a + 1,
                                       c = a + n_sub + 1, d = c + 1;
                    for (const auto &t :
                         {std::array<unsigned int, 3>{{a, b, d}},
                          std::array<unsigned int, 3>{{a, d, c}}})
                      {
                        const auto piece = FluidKernels::contour_in_triangle(
                          {{sub_x[t[0]], sub_x[t[1]], sub_x[t[2]]}},
                          {{sub_phi[t[0]], sub_phi[t[1]], sub_phi[t[2]]}},
                          0.5);
                        contour.length += piece.length;
                        contour.area += piece.area;
                        contour.length_x += piece.length_x;
                        contour.area_x += piece.area_x;
                      }
                  }
            }

          fev.reinit(cell);
          fev[velocity].get_function_values_from_local_dof_values(cell_view, v);
          fev[displacement].get_function_values_from_local_dof_values(cell_view,
                                                                      u);
          fev[displacement].get_function_gradients_from_local_dof_values(
            cell_view, grad_u);
          fev[pressure].get_function_values_from_local_dof_values(cell_view, p);
          fev[phase].get_function_values_from_local_dof_values(cell_view, phi);
          fev[phase].get_function_gradients_from_local_dof_values(cell_view,
                                                                  grad_phi);
          for (unsigned int k = 0; k < nq; ++k)
            {
              const Point<dim>  &X = fev.quadrature_point(k);
              const Tensor<2, 3> F = SolidKernels::deformation_gradient(
                SolidKernels::lifted_gradient(grad_u[k], u[k][0], X[0], cs));
              const Tensor<2, 3> Finv =
                FluidKernels::inverse_deformation_gradient(F);
              const double J = FluidKernels::jacobian(F);
              const double w =
                fev.JxW(k) * J * (axi ? 2. * numbers::PI * X[0] : 1.);
              min_j            = std::min(min_j, J);
              const double rho = fp.density(phi[k]);
              volume += phi[k] * w;
              ke += 0.5 * rho * (v[k] * v[k]) * w;
              y_moment += phi[k] * (X[1] + u[k][1]) * w;
              vy_moment += phi[k] * v[k][1] * w;
              measure +=
                FluidKernels::spatial_gradient(Finv, grad_phi[k]).norm() * w;
              max_p     = std::max(max_p, p[k]);
              min_p     = std::min(min_p, p[k]);
              min_phi   = std::min(min_phi, phi[k]);
              max_phi   = std::max(max_phi, phi[k]);
              max_vr    = std::max(max_vr, v[k][0]);
              max_speed = std::max(max_speed, v[k].norm());
            }
          // The wall: the substrate surface, a boundary of the fluid when
          // the substrate is rigid, else the faces shared with solid cells.
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() ?
                  cell->face(f)->boundary_id() == prm.output.wall_id :
                  Geometry::is_solid(cell->neighbor(f)))
              {
                ffev.reinit(cell, f);
                const unsigned int          nf = face_quadrature.size();
                std::vector<double>         pf(nf), phif(nf);
                std::vector<Tensor<2, dim>> gvf(nf);
                std::vector<Tensor<1, dim>> uf(nf);
                ffev[displacement].get_function_values_from_local_dof_values(
                  cell_view, uf);
                for (const auto &uk : uf)
                  interface_u = std::max(interface_u, uk.norm());
                ffev[pressure].get_function_values_from_local_dof_values(
                  cell_view, pf);
                ffev[phase].get_function_values_from_local_dof_values(cell_view,
                                                                      phif);
                ffev[velocity].get_function_gradients_from_local_dof_values(
                  cell_view, gvf);
                for (unsigned int k = 0; k < nf; ++k)
                  {
                    const Point<dim>     &X = ffev.quadrature_point(k);
                    const Tensor<1, dim> &n = ffev.normal_vector(k);
                    const double          w =
                      ffev.JxW(k) * (axi ? 2. * numbers::PI * X[0] : 1.);
                    // Normal force on the wall: -n.sigma.n with the fluid's
                    // outward normal n.
                    force += FluidKernels::wall_traction(pf[k],
                                                         fp.viscosity(phif[k]),
                                                         gvf[k],
                                                         n) *
                             n * w;
                    wall_p = std::max(wall_p, pf[k]);
                    if (phif[k] > 0.5)
                      wetted = std::max(wetted, X[0]);
                  }
              }
        }
    const MPI_Comm c       = mpi_communicator;
    q.liquid_volume        = Utilities::MPI::sum(volume, c);
    q.fluid_kinetic_energy = Utilities::MPI::sum(ke, c);
    const double ym        = Utilities::MPI::sum(y_moment, c);
    const double vym       = Utilities::MPI::sum(vy_moment, c);
    q.interface_measure    = Utilities::MPI::sum(measure, c);
    {
      const double local[4] = {contour.length,
                               contour.area,
                               contour.length_x,
                               contour.area_x};
      double       global[4];
      Utilities::MPI::sum(ArrayView<const double>(local, 4),
                          c,
                          ArrayView<double>(global, 4));
      q.contour_length = axi ? 2. * numbers::PI * global[2] : global[0];
      q.contour_volume = axi ? 2. * numbers::PI * global[3] : global[1];
    }
    q.wall_force          = Utilities::MPI::sum(force, c);
    q.max_pressure        = Utilities::MPI::max(max_p, c);
    q.min_pressure        = Utilities::MPI::min(min_p, c);
    q.min_phi             = Utilities::MPI::min(min_phi, c);
    q.max_phi             = Utilities::MPI::max(max_phi, c);
    q.max_radial_velocity = Utilities::MPI::max(max_vr, c);
    q.max_fluid_speed     = Utilities::MPI::max(max_speed, c);
    q.max_wall_pressure   = Utilities::MPI::max(wall_p, c);
    if (q.max_wall_pressure < -1e299)
      q.max_wall_pressure = 0.;
    q.wetted_radius              = Utilities::MPI::max(wetted, c);
    q.min_mesh_jacobian          = Utilities::MPI::min(min_j, c);
    q.max_interface_displacement = Utilities::MPI::max(interface_u, c);
    if (q.liquid_volume > 0.)
      {
        q.centroid_y       = ym / q.liquid_volume;
        q.phase_velocity_y = vym / q.liquid_volume;
        // Perimeter (area) of the circle (sphere) of the area (volume)
        // inside the contour phi = 1/2 over the contour's length (area).
        const double V = q.contour_volume;
        const double equal =
          axi ? std::pow(numbers::PI, 1. / 3.) * std::pow(6. * V, 2. / 3.) :
                2. * std::sqrt(numbers::PI * V);
        q.circularity = q.contour_length > 0. ? equal / q.contour_length : 0.;
      }
  }

  void
  Simulator::open_output()
  {
    const std::string &dir = prm.output.directory;
    // Rank 0 opens the files; a resume that finds them damaged stops every
    // rank with its message.
    std::string failure;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      try
        {
          std::filesystem::create_directories(dir);
          // A resumed run keeps the first run's copy and adds its own.
          if (prm.input_file != "<string>")
            std::filesystem::copy_file(
              prm.input_file,
              dir + (prm.output.resume ?
                       "/input_resumed_at_step_" + std::to_string(step_number) +
                         ".prm" :
                       "/input.prm"),
              std::filesystem::copy_options::overwrite_existing);
          // A resumed run cuts each file back to its length at the checkpoint
          // (rows of a killed run's later steps go) and appends; a file the
          // checkpoint did not have (length 0) starts afresh.
          const bool resume = prm.output.resume;
          const auto open   = [&](const std::string &name,
                                const std::size_t  bytes) {
            const std::string file = dir + "/" + name;
            if (resume && bytes > 0)
              {
                if (!std::filesystem::exists(file) ||
                    std::filesystem::file_size(file) < bytes)
                  throw ExcInvalidInput("In parameter file '" + prm.input_file +
                                        "': <Output/Resume> = true, but <" +
                                        file +
                                        "> is missing or shorter than at the "
                                          "checkpoint.");
                std::filesystem::resize_file(file, bytes);
              }
            auto stream = std::make_unique<std::ofstream>(
              file, resume && bytes > 0 ? std::ios::app : std::ios::out);
            AssertThrow(*stream,
                        ExcMessage("Cannot write to the output folder <" + dir +
                                   "> (<Output/Directory>)."));
            return std::make_pair(std::move(stream), !(resume && bytes > 0));
          };
          auto [series, series_header] =
            open("time_series.csv", resumed_csv_bytes[0]);
          time_series = std::move(series);
          if (!prm.output.points.empty())
            {
              auto [file, header] = open("points.csv", resumed_csv_bytes[1]);
              points_file         = std::move(file);
              if (header)
                {
                  *points_file << "time";
                  for (unsigned int k = 1; k <= prm.output.points.size(); ++k)
                    for (const char *name : {"u_x", "u_y", "v_x", "v_y", "p"})
                      *points_file << ',' << name << '_' << k;
                  *points_file << '\n';
                }
            }
          if (prm.output.wall_traction)
            {
              auto [file, header] =
                open("wall_traction.csv", resumed_csv_bytes[2]);
              wall_traction_file = std::move(file);
              if (header)
                *wall_traction_file << "time,x,traction_x,traction_y\n";
            }
          if (series_header)
            *time_series
              << "step,time,t_star,dt,newton_iterations,linear_iterations,n_dofs,"
                 "n_cells,max_von_mises,max_displacement,kinetic_energy,"
                 "elastic_energy,external_work,absorbed_energy,liquid_volume,"
                 "max_wall_pressure,wall_force,wetted_radius,max_radial_velocity,"
                 "fluid_kinetic_energy,max_pressure,min_phi,max_phi,centroid_y,"
                 "phase_velocity_y,circularity,max_interface_pressure,"
                 "max_sigma_zz,max_interface_displacement,min_mesh_jacobian,"
                 "interface_force_x,interface_force_y,fluid_traction_x,"
                 "fluid_traction_y,support_force_y,interface_work,fluid_force_x,"
                 "fluid_force_y,phase_field_clipped\n";
        }
      catch (ExcInvalidInput &e)
        {
          failure = e.what();
        }
    failure = Utilities::MPI::broadcast(mpi_communicator, failure, 0);
    if (!failure.empty())
      throw ExcInvalidInput(failure);

    pcout << "impinge: "
          << (prm.geometry.coordinate_system == CoordinateSystem::axisymmetric ?
                "axisymmetric" :
                "planar")
          << (has_fluid && has_solid ? " fluid + solid, " :
              has_fluid              ? " fluid, " :
                                       " solid, ")
          << triangulation.n_global_active_cells() << " cells, "
          << dofs.n_dofs() << " DoFs (";
    for (unsigned int b = 0; b < Layout::n_blocks; ++b)
      pcout << (b ? " + " : "") << owned_partitioning[b].size();
    pcout << "), " << Utilities::MPI::n_mpi_processes(mpi_communicator)
          << " MPI rank(s)";
    if (has_solid)
      pcout << "; c_P = " << prm.solid.p_wave_speed()
            << " m/s, c_S = " << prm.solid.s_wave_speed() << " m/s";
    if (has_fluid)
      pcout << "; interface thickness " << interface_thickness << " m";
    pcout << std::endl;
  }

  std::vector<double>
  Simulator::point_values() const
  {
    // The owning rank of the first cell found around a point evaluates the
    // solution there; a vertex shared by cells of several ranks is taken
    // from the lowest of them.
    const auto        &pts = prm.output.points;
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const unsigned int none = Utilities::MPI::n_mpi_processes(mpi_communicator);
    std::vector<double>       values(5 * pts.size(), 0.);
    std::vector<unsigned int> owner(pts.size(), none);
    std::vector<
      std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>
      found(pts.size());
    for (unsigned int k = 0; k < pts.size(); ++k)
      {
        try
          {
            found[k] =
              GridTools::find_active_cell_around_point(mapping, dofs, pts[k]);
            if (found[k].first.state() == IteratorState::valid &&
                found[k].first->is_locally_owned())
              owner[k] = rank;
          }
        catch (...)
          {
            // Not among this rank's cells.
          }
      }
    MPI_Allreduce(MPI_IN_PLACE,
                  owner.data(),
                  owner.size(),
                  MPI_UNSIGNED,
                  MPI_MIN,
                  mpi_communicator);
    Vector<double> local(Layout::n_components);
    for (unsigned int k = 0; k < pts.size(); ++k)
      if (owner[k] == rank)
        {
          const Quadrature<dim> q(
            GeometryInfo<dim>::project_to_unit_cell(found[k].second));
          FEValues<dim> fev(mapping, fe, q, update_values);
          fev.reinit(found[k].first);
          std::vector<Vector<double>> v(1,
                                        Vector<double>(Layout::n_components));
          fev.get_function_values(current, v);
          for (unsigned int d = 0; d < dim; ++d)
            {
              values[5 * k + d]     = v[0][Layout::displacement + d];
              values[5 * k + 2 + d] = v[0][Layout::velocity + d];
            }
          values[5 * k + 4] = v[0][Layout::pressure];
        }
    MPI_Allreduce(MPI_IN_PLACE,
                  values.data(),
                  values.size(),
                  MPI_DOUBLE,
                  MPI_SUM,
                  mpi_communicator);
    return values;
  }

  void
  Simulator::write_wall_traction()
  {
    // The force per area the fluid exerts on the wall
    // (FluidKernels::wall_traction) at the face quadrature points of the
    // wall; rank 0 writes all ranks' points.
    const auto                 &fp = prm.fluid;
    const QGauss<dim - 1>       face_quadrature(fe.degree + 1);
    FEFaceValues<dim>           ffev(mapping,
                           fe,
                           face_quadrature,
                           update_values | update_gradients |
                             update_quadrature_points | update_normal_vectors);
    const unsigned int          nf = face_quadrature.size();
    std::vector<double>         pf(nf), phif(nf);
    std::vector<Tensor<2, dim>> gvf(nf);
    std::vector<double>         local; // x, t_x, t_y per point
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && !Geometry::is_solid(cell))
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              cell->face(f)->boundary_id() == prm.output.wall_id)
            {
              ffev.reinit(cell, f);
              ffev[FEValuesExtractors::Scalar(Layout::pressure)]
                .get_function_values(current, pf);
              ffev[FEValuesExtractors::Scalar(Layout::phase_field)]
                .get_function_values(current, phif);
              ffev[FEValuesExtractors::Vector(Layout::velocity)]
                .get_function_gradients(current, gvf);
              for (unsigned int k = 0; k < nf; ++k)
                {
                  const Tensor<1, dim> t =
                    FluidKernels::wall_traction(pf[k],
                                                fp.viscosity(phif[k]),
                                                gvf[k],
                                                ffev.normal_vector(k));
                  local.push_back(ffev.quadrature_point(k)[0]);
                  local.push_back(t[0]);
                  local.push_back(t[1]);
                }
            }
    const auto all = Utilities::MPI::gather(mpi_communicator, local, 0);
    if (!wall_traction_file)
      return;
    for (const auto &part : all)
      for (std::size_t i = 0; i + 2 < part.size(); i += 3)
        *wall_traction_file << sci(current_time, 12) << ',' << sci(part[i], 10)
                            << ',' << sci(part[i + 1], 10) << ','
                            << sci(part[i + 2], 10) << '\n';
    wall_traction_file->flush();
  }

  void
  Simulator::write_time_series_row()
  {
    if (prm.output.wall_traction && has_fluid)
      write_wall_traction();
    if (!prm.output.points.empty())
      {
        const auto values = point_values();
        if (points_file)
          {
            *points_file << sci(current_time, 12);
            for (const double v : values)
              *points_file << ',' << sci(v, 10);
            *points_file << '\n';
            points_file->flush();
          }
      }
    if (!time_series)
      return;
    const auto &q = stats.last;
    *time_series
      << step_number << ',' << sci(current_time, 10) << ','
      << sci(prm.t_star(current_time), 8) << ',' << sci(current_dt, 6) << ','
      << newton_iterations << ',' << linear_iterations << ',' << dofs.n_dofs()
      << ',' << triangulation.n_global_active_cells() << ','
      << sci(q.max_von_mises, 8) << ',' << sci(q.max_displacement, 8) << ','
      << sci(q.kinetic_energy, 10) << ',' << sci(q.elastic_energy, 10) << ','
      << sci(stats.external_work, 10) << ',' << sci(stats.absorbed_energy, 10)
      << ',' << sci(q.liquid_volume, 10) << ',' << sci(q.max_wall_pressure, 8)
      << ',' << sci(q.wall_force, 8) << ',' << sci(q.wetted_radius, 6) << ','
      << sci(q.max_radial_velocity, 6) << ',' << sci(q.fluid_kinetic_energy, 8)
      << ',' << sci(q.max_pressure, 8) << ',' << sci(q.min_phi, 4) << ','
      << sci(q.max_phi, 4) << ',' << sci(q.centroid_y, 8) << ','
      << sci(q.phase_velocity_y, 8) << ',' << sci(q.circularity, 6) << ','
      << sci(q.max_wall_pressure, 8) << ',' << sci(q.max_sigma_zz, 8) << ','
      << sci(q.max_interface_displacement, 8) << ','
      << sci(q.min_mesh_jacobian, 8) << ',' << sci(q.loads.on_solid[0], 8)
      << ',' << sci(q.loads.on_solid[1], 8) << ','
      << sci(q.loads.from_fluid[0], 8) << ',' << sci(q.loads.from_fluid[1], 8)
      << ',' << sci(q.loads.support[1], 8) << ','
      << sci(stats.interface_work, 10) << ','
      << sci(q.loads.on_boundaries[0] + q.loads.from_fluid[0], 10) << ','
      << sci(q.loads.on_boundaries[1] + q.loads.from_fluid[1], 10) << ','
      << sci(stats.limiter_correction, 4) << '\n';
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

    // The deformed configuration through x = X + u, or the reference mesh.
    std::unique_ptr<DisplacementMapping> moved;
    if (prm.output.deformed_mesh)
      moved = std::make_unique<DisplacementMapping>(
        dofs, current, prm.finite_elements.displacement_degree);
    const Mapping<dim> &output_mapping = moved ? moved->mapping() : mapping;

    StressPostprocessor stress(prm, prm.output.deformed_mesh);
    DataOut<dim>        data_out;
    data_out.attach_dof_handler(dofs);
    data_out.add_data_vector(current,
                             names,
                             DataOut<dim>::type_dof_data,
                             interpretation);
    data_out.add_data_vector(current, stress);
    FluidPostprocessor fluid(prm);
    if (has_fluid)
      data_out.add_data_vector(current, fluid);
    // kappa_h [1/m] that the last step used (computed from phi_n).
    const PhaseFieldComponent curvature_field("curvature");
    if (has_fluid && prm.fluid.curvature_form())
      data_out.add_data_vector(curvature, curvature_field);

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
    data_out.build_patches(output_mapping,
                           fe.degree,
                           moved ? DataOut<dim>::curved_inner_cells :
                                   DataOut<dim>::curved_boundary);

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
  Simulator::write_profiles(const double t_star) const
  {
    TimerOutput::Scope t(timer, "output");
    const double       R  = prm.physics.reference_length;
    const double       V0 = prm.physics.reference_velocity;
    const double       P  = prm.physics.reference_pressure;
    const double       y0 = prm.output.profile_height;
    const QGauss<1>    line(3);

    // Rows (position along the line, p, v_x, v_y, phi) from the owned fluid
    // cells the line crosses: the wall line y = y0 and the axis x = 0.
    for (const bool wall : {true, false})
      {
        std::vector<std::array<double, 5>> rows;
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned() && !Geometry::is_solid(cell))
            {
              const auto [lo, hi] = cell->bounding_box().get_boundary_points();
              const unsigned int across = wall ? 1 : 0, along = wall ? 0 : 1;
              const double       c = wall ? y0 : 0.;
              if (c < lo[across] || c >= hi[across])
                continue;
              std::vector<Point<dim>> unit(line.size());
              for (unsigned int k = 0; k < line.size(); ++k)
                {
                  Point<dim> x;
                  x[along] =
                    lo[along] + line.point(k)[0] * (hi[along] - lo[along]);
                  x[across] = c;
                  unit[k]   = mapping.transform_real_to_unit_cell(cell, x);
                  // Keep the points inside the reference cell.
                  for (unsigned int d = 0; d < dim; ++d)
                    unit[k][d] = std::min(1., std::max(0., unit[k][d]));
                }
              FEValues<dim> fev(mapping,
                                fe,
                                Quadrature<dim>(unit),
                                update_values | update_quadrature_points);
              fev.reinit(cell);
              std::vector<Vector<double>> values(
                unit.size(), Vector<double>(Layout::n_components));
              fev.get_function_values(current, values);
              for (unsigned int k = 0; k < unit.size(); ++k)
                rows.push_back({{fev.quadrature_point(k)[along] / R,
                                 values[k][Layout::pressure] / P,
                                 values[k][Layout::velocity] / V0,
                                 values[k][Layout::velocity + 1] / V0,
                                 values[k][Layout::phase_field]}});
            }
        const auto all = Utilities::MPI::gather(mpi_communicator, rows, 0);
        if (Utilities::MPI::this_mpi_process(mpi_communicator) != 0)
          continue;
        std::vector<std::array<double, 5>> merged;
        for (const auto &r : all)
          merged.insert(merged.end(), r.begin(), r.end());
        std::sort(merged.begin(), merged.end());
        char tag[32];
        std::snprintf(tag, sizeof(tag), "%.4f", t_star);
        const std::string name = prm.output.directory + "/profile_" +
                                 (wall ? "wall_" : "axis_") + tag + ".csv";
        {
          std::ofstream out(name + ".tmp");
          out << (wall ? "r_star" : "z_star")
              << ",p_star,V_r_star,V_z_star,phi\n";
          for (const auto &r : merged)
            out << sci(r[0], 6) << ',' << sci(r[1], 6) << ',' << sci(r[2], 6)
                << ',' << sci(r[3], 6) << ',' << sci(r[4], 4) << '\n';
        }
        std::filesystem::rename(name + ".tmp", name);
      }
  }

  void
  Simulator::print_progress(const double wall_seconds,
                            const double mean_wall_seconds) const
  {
    if (!prm.output.progress)
      return;
    const double left =
      mean_wall_seconds *
      std::ceil(std::max(0., prm.time_stepping.end_time - current_time) /
                std::max(current_dt, 1e-300));
    pcout << "step " << std::setw(5) << step_number << "  t* " << std::setw(10)
          << std::setprecision(4) << prm.t_star(current_time) << "  dt "
          << sci(current_dt, 2);
    if (coupling_iterations > 0)
      pcout << "  coupling " << coupling_iterations;
    pcout << "  newton " << newton_iterations << "  linear " << std::setw(4)
          << linear_iterations << "  dofs " << dofs.n_dofs() << "  wall "
          << std::fixed << std::setprecision(2) << wall_seconds << " s  left "
          << std::setprecision(0) << left << " s" << std::defaultfloat
          << std::setprecision(6) << std::endl;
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
          << std::setprecision(6);
    if (s.direct_fallbacks > 0)
      pcout << "\n  " << s.direct_fallbacks
            << " Newton steps solved by the direct fallback";
    if (s.reused_jacobians > 0)
      pcout << "\n  " << s.reused_jacobians
            << " chord updates (Newton updates solved with a kept Jacobian)";
    if (s.kept_preconditioners > 0)
      pcout << "\n  " << s.kept_preconditioners
            << " steps solved with the preconditioner of an earlier step";
    if (s.velocity_ilu_setups + s.velocity_amg_setups > 0)
      pcout << "\n  velocity block preconditioner: ILU(0) in "
            << s.velocity_ilu_setups << ", AMG in " << s.velocity_amg_setups
            << " set-ups (cell diffusion number nu dt / h^2 "
            << s.min_fluid_diffusion_number << " to "
            << s.max_fluid_diffusion_number << ")";
    if (s.coupling_iterations > 0)
      pcout << "\n  partitioned coupling: " << s.coupling_iterations
            << " fluid-solid iterations (max " << s.max_coupling_per_step
            << " per step)";
    if (has_solid && !has_fluid)
      pcout << "\n  solid energy " << E1 << " J, relative energy balance error "
            << energy_error << ", max von Mises " << s.max_von_mises << " Pa";
    else if (has_solid)
      pcout << "\n  solid: max von Mises " << s.max_von_mises
            << " Pa, max compressive sigma_zz " << s.max_sigma_zz
            << " Pa, max interface displacement "
            << s.max_interface_displacement << " m, min mesh Jacobian "
            << s.min_mesh_jacobian << "\n  solid energy " << E1
            << " J, interface work " << s.interface_work
            << " J, relative energy balance error " << energy_error;
    if (has_fluid)
      pcout << "\n  liquid volume drift " << s.max_volume_drift << ", phi in ["
            << s.min_phi << ", " << s.max_phi << "], max wall pressure "
            << s.max_wall_pressure << " Pa";
    if (has_fluid && prm.fluid.phase_field_limiter)
      pcout << ", largest limiter correction " << s.max_limiter_correction;
    pcout << std::endl;

    // One machine-readable line for contrib/benchmark_substrate.sh.
    {
      const auto times = timer.get_summary_data(TimerOutput::total_wall_time);
      const auto get   = [&](const std::string &name) {
        const auto it = times.find(name);
        return it == times.end() ? 0. : it->second;
      };
      pcout << "benchmark: dofs " << dofs.n_dofs() << " cells "
            << triangulation.n_global_active_cells() << " steps " << s.steps
            << " coupling " << s.coupling_iterations << " newton "
            << s.newton_iterations << " linear " << s.linear_iterations
            << " setup_s " << get("setup") << " assembly_s "
            << get("assembly (Jacobian)") + get("assembly (residual)")
            << " preconditioner_s " << get("preconditioner setup")
            << " solve_s " << get("linear solve") << " refinement_s "
            << get("refinement") << " peak_memory_MB " << mem << std::endl;
    }

    // Collective: before rank 0 alone goes on.
    const std::vector<double> at_points =
      prm.output.points.empty() ? std::vector<double>() : point_values();
    if (prm.output.summary_file.empty() ||
        Utilities::MPI::this_mpi_process(mpi_communicator) != 0)
      return;

    const std::filesystem::path summary_path(prm.output.summary_file);
    if (summary_path.has_parent_path())
      std::filesystem::create_directories(summary_path.parent_path());
    std::ofstream out(prm.output.summary_file);
    const auto   &m = s.last.mean_cauchy_stress;
    out << "impinge run summary\n"
        << "steps: " << s.steps << '\n'
        << "final time [s]: " << sci(current_time) << '\n'
        << "cells: " << triangulation.n_global_active_cells() << '\n'
        << "DoFs: " << dofs.n_dofs() << '\n';
    for (unsigned int k = 0; k < prm.output.points.size(); ++k)
      out << "final u at point " << k + 1
          << " [m]: " << sci(at_points[5 * k], 4) << ' '
          << sci(at_points[5 * k + 1], 4) << '\n';
    const bool quasi_static = prm.time_stepping.quasi_static;
    if (has_solid)
      {
        out << "initial energy [J]: " << sci(s.initial_energy) << '\n'
            << "final kinetic energy [J]: " << sci(s.last.kinetic_energy)
            << '\n'
            << "final elastic energy [J]: " << sci(s.last.elastic_energy)
            << '\n'
            << "external work [J]: " << sci(s.external_work) << '\n'
            << "absorbed energy [J]: " << sci(s.absorbed_energy) << '\n'
            << "energy change by mesh adaptation [J]: "
            << sci(s.adaptation_energy, 2) << '\n';
        if (has_fluid)
          out << "work of the fluid on the solid [J]: " << sci(s.interface_work)
              << '\n';
        // The balance includes the interface work in coupled runs; there
        // it is checked for the energy-conserving scheme only (the theta
        // scheme with theta > 1/2 dissipates, which the solid-only
        // tests show).
        if (!quasi_static && (!has_fluid || prm.time_stepping.scheme ==
                                              TimeScheme::energy_conserving))
          out << "energy balance holds to 1e-6 (relative): "
              << (energy_error < 1e-6 ? "yes" : "NO") << '\n';
        if (!prm.boundary_conditions.absorbing.empty() && !quasi_static)
          {
            // The input is everything the solid received: its initial
            // energy, the work of the boundary loads and, in coupled runs,
            // the net work of the fluid, which there is most of it.
            const double input = s.external_work + s.initial_energy +
                                 (has_fluid ? s.interface_work : 0.);
            if (input > 0.)
              out << "absorbed fraction of the input energy: " << std::fixed
                  << std::setprecision(3) << s.absorbed_energy / input
                  << std::defaultfloat << '\n';
            out << "time of peak absorbed power [s]: "
                << sci(s.time_of_peak_absorbed_power, 3) << '\n';
          }
        out << "max von Mises over the run [Pa]: " << sci(s.max_von_mises, 3)
            << '\n'
            << "max |u| over the run [m]: " << sci(s.max_displacement, 3)
            << '\n'
            << "mean Cauchy stress [Pa] (rr, zz, rz, tt): " << sci(m[0][0], 4)
            << ' ' << sci(m[1][1], 4) << ' ' << sci(m[0][1], 4) << ' '
            << sci(m[2][2], 4) << '\n';
      }

    if (has_fluid)
      {
        out << "liquid volume, initial [m^3]: "
            << sci(s.initial_liquid_volume, 5) << '\n'
            << "max relative liquid volume drift: "
            << sci(s.max_volume_drift, 2) << '\n'
            << "phi range over the run: " << sci(s.min_phi, 2) << ' '
            << sci(s.max_phi, 2) << '\n';
        if (prm.fluid.phase_field_limiter)
          out << "largest phase-field limiter correction (relative volume): "
              << sci(s.max_limiter_correction, 2) << '\n';
        out << "max wall pressure [Pa]: " << sci(s.max_wall_pressure, 4)
            << " at t* " << sci(prm.t_star(s.time_of_max_wall_pressure), 3)
            << '\n'
            << "final wall force [N]: " << sci(s.last.wall_force, 4) << '\n'
            << "final wetted radius [m]: " << sci(s.last.wetted_radius, 3)
            << '\n'
            << "final max fluid speed [m/s]: " << sci(s.last.max_fluid_speed, 3)
            << '\n'
            << "final pressure range [Pa]: " << sci(s.last.min_pressure, 4)
            << ' ' << sci(s.last.max_pressure, 4) << '\n';
      }
    if (has_fluid && has_solid)
      out << "coupling: " << prm.physics.coupling << '\n'
          << "max compressive sigma_zz over the run [Pa]: "
          << sci(s.max_sigma_zz, 3) << '\n'
          << "max interface displacement over the run [m]: "
          << sci(s.max_interface_displacement, 3) << '\n'
          << "min mesh Jacobian over the run: " << sci(s.min_mesh_jacobian, 4)
          << '\n'
          << "final load on the solid through the interface [N]: "
          << sci(s.last.loads.on_solid[0], 4) << ' '
          << sci(s.last.loads.on_solid[1], 4) << '\n'
          << "final fluid traction integrated over the interface [N]: "
          << sci(s.last.loads.from_fluid[0], 4) << ' '
          << sci(s.last.loads.from_fluid[1], 4) << '\n';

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
