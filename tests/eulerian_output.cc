// The output on the deformed configuration: the finite uniaxial tension of
// tests/uniaxial_stretch_axisymmetric.prm (a cylinder, nominal traction
// T = 0.1 E on the top, rollers on the axis and the bottom z = -1), whose
// exact state is homogeneous with radial and hoop stretch a = 0.972036 and
// axial stretch b = 1.088034. Through the Eulerian mapping of
// DisplacementMapping:
//  - every vertex lands at X + u_h(X), and at the exact (a r, -1 + b (z + 1));
//  - the stress postprocessor fed with the spatial gradients and the moved
//    points of the mapped cells gives the same stress as fed with the
//    reference ones, and that stress is the exact sigma_zz = T / a^2,
//    sigma_rr = sigma_tt = 0.

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <deal.II/numerics/data_postprocessor.h>

#include <impinge/postprocess/displacement_mapping.h>
#include <impinge/postprocess/stress_postprocessor.h>
#include <impinge/solver/simulator.h>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  const char *input = R"(
subsection Geometry
  set Coordinate system = axisymmetric
  set Fluid region      = false
  set Width             = 1
  set Solid height      = 1
  set Coarse cell size  = 0.5
end
subsection Solid
  set Density         = 1
  set Young's modulus = 1
  set Poisson ratio   = 0.3
end
subsection Physics
  set Gravity = 0, 0
end
subsection Mesh refinement
  set Initial global refinements = 1
end
subsection Time stepping
  set Quasi-static = true
  set Time step    = 0.25
  set End time     = 1
end
subsection Newton
  set Relative residual tolerance = 1e-12
  set Update tolerance            = 1e-12
end
subsection Linear solver
  set Method = direct
end
subsection Boundary conditions
  set Roller   = 0, 2
  set Traction = 1
  subsection Traction function
    set Function expression = 0; 0.1 * t
  end
end
subsection Output
  set Directory = output_eulerian
  set Progress  = false
end
)";

  /** The stress postprocessor's output at the points of @p fev. */
  std::vector<Vector<double>>
  stresses(const StressPostprocessor    &post,
           const FEValues<dim>          &fev,
           const Simulator::BlockVector &state)
  {
    const unsigned int                   n = fev.n_quadrature_points;
    DataPostprocessorInputs::Vector<dim> inputs;
    inputs.solution_values.assign(n, Vector<double>(Layout::n_components));
    inputs.solution_gradients.assign(
      n, std::vector<Tensor<1, dim>>(Layout::n_components));
    fev.get_function_values(state, inputs.solution_values);
    fev.get_function_gradients(state, inputs.solution_gradients);
    inputs.evaluation_points = fev.get_quadrature_points();
    std::vector<Vector<double>> computed(n, Vector<double>(5));
    post.evaluate_vector_field(inputs, computed);
    return computed;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();

  Parameters::All  parameters;
  ParameterHandler handler;
  parameters.read_from_string(input, handler);
  Simulator sim(parameters, MPI_COMM_WORLD);
  sim.run();

  const auto               &dofs  = sim.dof_handler();
  const auto               &state = sim.solution();
  const DisplacementMapping moved(dofs, state, 2);
  const MappingQ<dim>       reference(1);
  const double              a = 0.972036, b = 1.088034, T = 0.1;

  // Vertices: moved = X + u_h(X), and close to the exact deformation.
  std::vector<Point<dim>> unit_vertices;
  for (const auto v : GeometryInfo<dim>::vertex_indices())
    unit_vertices.push_back(GeometryInfo<dim>::unit_cell_vertex(v));
  FEValues<dim>                    fev_vertices(reference,
                             dofs.get_fe(),
                             Quadrature<dim>(unit_vertices),
                             update_values | update_quadrature_points);
  const FEValuesExtractors::Vector displacement(Layout::displacement);
  std::vector<Tensor<1, dim>>      u(unit_vertices.size());
  double                           vertex_error = 0., exact_error = 0.;
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        fev_vertices.reinit(cell);
        fev_vertices[displacement].get_function_values(state, u);
        for (unsigned int v = 0; v < unit_vertices.size(); ++v)
          {
            const Point<dim> X = fev_vertices.quadrature_point(v);
            const Point<dim> x =
              moved.mapping().transform_unit_to_real_cell(cell,
                                                          unit_vertices[v]);
            vertex_error = std::max(vertex_error, (x - (X + u[v])).norm());
            const Point<dim> exact(a * X[0], -1. + b * (X[1] + 1.));
            exact_error = std::max(exact_error, (x - exact).norm());
          }
      }
  vertex_error = Utilities::MPI::max(vertex_error, MPI_COMM_WORLD);
  exact_error  = Utilities::MPI::max(exact_error, MPI_COMM_WORLD);
  out << "moved vertices at X + u_h (to 1e-12): "
      << (vertex_error < 1e-12 ? "yes" : "NO") << '\n'
      << "moved vertices at the exact deformation (to 1e-5): "
      << (exact_error < 1e-5 ? "yes" : "NO") << '\n';

  // Stresses at two points per cell, from the moved and the reference mesh.
  const Quadrature<dim> points(
    std::vector<Point<dim>>{Point<dim>(0.5, 0.5), Point<dim>(0.2, 0.7)});
  const UpdateFlags flags =
    update_values | update_gradients | update_quadrature_points;
  FEValues<dim> fev_moved(moved.mapping(), dofs.get_fe(), points, flags);
  FEValues<dim> fev_reference(reference, dofs.get_fe(), points, flags);
  const StressPostprocessor spatial(parameters, true), material(parameters);
  double                    difference = 0., sigma_error = 0.;
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        fev_moved.reinit(cell);
        fev_reference.reinit(cell);
        const auto s_moved     = stresses(spatial, fev_moved, state);
        const auto s_reference = stresses(material, fev_reference, state);
        for (unsigned int q = 0; q < points.size(); ++q)
          {
            for (unsigned int c = 0; c < 5; ++c)
              difference =
                std::max(difference,
                         std::abs(s_moved[q][c] - s_reference[q][c]));
            sigma_error = std::max({sigma_error,
                                    std::abs(s_moved[q][1] - T / (a * a)),
                                    std::abs(s_moved[q][0]),
                                    std::abs(s_moved[q][3])});
          }
      }
  difference  = Utilities::MPI::max(difference, MPI_COMM_WORLD);
  sigma_error = Utilities::MPI::max(sigma_error, MPI_COMM_WORLD);
  out << "stress from the spatial gradients = from the material ones "
         "(to 1e-10 E): "
      << (difference < 1e-10 ? "yes" : "NO") << '\n'
      << "stress on the moved mesh: sigma_zz = T / a^2, sigma_rr = sigma_tt "
         "= 0 (to 1e-5 E): "
      << (sigma_error < 1e-5 ? "yes" : "NO") << '\n';
}
