#ifndef impinge_geometry_mesh_h
#define impinge_geometry_mesh_h

#include <deal.II/grid/tria.h>

#include <impinge/core/parameters.h>

namespace impinge
{
  namespace Geometry
  {
    /**
     * Create the coarse mesh: the seed's layout (fluid box r in [0, W],
     * z in [0, H_f] above the solid box z in [-H_s, 0]) with the material and
     * boundary ids of impinge::MaterialId and impinge::BoundaryId, or the
     * mesh of a gmsh file, whose physical tags give those ids.
     */
    void
    create_coarse_mesh(const Parameters::Geometry &parameters,
                       dealii::Triangulation<dim> &triangulation);

    /** Is this a solid cell? */
    template <typename CellIterator>
    inline bool
    is_solid(const CellIterator &cell)
    {
      return cell->material_id() == MaterialId::solid;
    }
  } // namespace Geometry
} // namespace impinge

#endif
