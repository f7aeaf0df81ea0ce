#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>

#include <impinge/geometry/mesh.h>

#include <cmath>
#include <fstream>
#include <vector>

namespace impinge
{
  namespace Geometry
  {
    using namespace dealii;

    void
    create_coarse_mesh(const Parameters::Geometry &p,
                       Triangulation<dim>         &triangulation)
    {
      if (!p.mesh_file.empty())
        {
          GridIn<dim>   grid_in(triangulation);
          std::ifstream in(p.mesh_file);
          if (!in)
            throw ExcInvalidInput("The mesh file '" + p.mesh_file +
                                  "' cannot be opened.");
          try
            {
              grid_in.read_msh(in);
            }
          catch (std::exception &e)
            {
              throw ExcInvalidInput("The mesh file '" + p.mesh_file +
                                    "' (entry <Geometry/Mesh file>) is not a "
                                    "readable gmsh file.");
            }
          for (const auto &cell : triangulation.active_cell_iterators())
            if (cell->material_id() != MaterialId::fluid &&
                cell->material_id() != MaterialId::solid)
              throw ExcInvalidInput(
                "The mesh file '" + p.mesh_file +
                "' holds a cell with material id " +
                std::to_string(cell->material_id()) +
                "; only 0 (fluid) and 1 (solid) are known.");
          return;
        }

      const auto n_cells = [&](const double length) {
        return std::max(
          1, static_cast<int>(std::round(length / p.coarse_cell_size)));
      };
      const double z_min = p.with_solid ? -p.solid_height : 0.;
      const double z_max = p.with_fluid ? p.fluid_height : 0.;
      // Cell counts per box, rounded, so that the interface lies exactly at
      // z = 0 whatever the coarse cell size.
      std::vector<std::vector<double>> steps(dim);
      steps[0].assign(n_cells(p.width), p.width / n_cells(p.width));
      if (p.with_solid)
        steps[1].insert(steps[1].end(),
                        n_cells(p.solid_height),
                        p.solid_height / n_cells(p.solid_height));
      if (p.with_fluid)
        steps[1].insert(steps[1].end(),
                        n_cells(p.fluid_height),
                        p.fluid_height / n_cells(p.fluid_height));
      GridGenerator::subdivided_hyper_rectangle(
        triangulation,
        steps,
        Point<dim>(p.inner_radius, z_min),
        Point<dim>(p.inner_radius + p.width, z_max));

      // Ids by position. A tolerance relative to the cell size keeps the
      // test robust to round-off in the generated vertices.
      const double tol = 1e-6 * p.coarse_cell_size;
      for (const auto &cell : triangulation.active_cell_iterators())
        {
          const bool solid = cell->center()[1] < 0.;
          cell->set_material_id(solid ? MaterialId::solid : MaterialId::fluid);
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const Point<dim>   c = cell->face(f)->center();
                types::boundary_id id;
                if (std::abs(c[0] - p.inner_radius) < tol)
                  id = BoundaryId::axis;
                else if (std::abs(c[0] - p.inner_radius - p.width) < tol)
                  id = solid ? BoundaryId::solid_side : BoundaryId::fluid_side;
                else if (std::abs(c[1] - z_min) < tol && p.with_solid)
                  id = BoundaryId::solid_bottom;
                else if (std::abs(c[1] - z_max) < tol && p.with_fluid)
                  id = BoundaryId::fluid_top;
                else
                  id = BoundaryId::surface; // z = 0 of a single region
                cell->face(f)->set_boundary_id(id);
              }
        }
    }
  } // namespace Geometry
} // namespace impinge
