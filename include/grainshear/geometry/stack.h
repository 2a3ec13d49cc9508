#ifndef grainshear_geometry_stack_h
#define grainshear_geometry_stack_h

#include <deal.II/base/parameter_handler.h>

#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_tools.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace GrainShear
{
  namespace Geometry
  {
    struct PolycrystalParameters;
    struct RoughnessParameters;

    /// Which body a cell belongs to; stored as the cell's material_id.
    enum Body : dealii::types::material_id
    {
      target   = 0, ///< steel target layer, y in [0, H1]
      specimen = 1, ///< ceramic specimen, y in [H1, H1 + H]
      flyer    = 2  ///< steel flyer layer, y in [H1 + H + g, H*]
    };

    /// Human-readable name of a body, for logs and diagnostics.
    const char *
    body_name(const dealii::types::material_id body);

    /// Boundary ids of the stack. 4 is the grain-boundary id of
    /// polycrystal.h; 5-8 are the contact surfaces, present when the
    /// interface they belong to is a contact interface.
    enum BoundaryId : dealii::types::boundary_id
    {
      left            = 0, ///< x = 0, periodic with right
      right           = 1, ///< x = L
      bottom          = 2, ///< y = 0, rear (free) surface of the target
      top             = 3, ///< y = H*, front of the flyer
      target_top      = 5, ///< target surface facing the specimen
      specimen_bottom = 6, ///< specimen surface facing the target
      specimen_top    = 7, ///< specimen surface facing the flyer
      flyer_bottom    = 8  ///< flyer surface facing the specimen
    };

    /// The four surfaces that may carry roughness, in the order of
    /// StackMesh::roughness and of the subsections
    /// "Geometry/Roughness/<surface_name(i)>".
    constexpr std::array<dealii::types::boundary_id, 4> contact_surfaces = {
      {BoundaryId::target_top,
       BoundaryId::specimen_bottom,
       BoundaryId::specimen_top,
       BoundaryId::flyer_bottom}};

    /// "Target top", "Specimen bottom", "Specimen top", "Flyer bottom".
    const char *
    surface_name(const unsigned int surface);

    /**
     * Geometry of the plate stack of doc/model.md (paper Sec. 2.3,
     * Fig. 3), in the paper's units (µm) as read from the parameter file,
     * subsection "Geometry/Stack".
     */
    struct StackParameters
    {
      double width_um           = 100.; ///< L: periodic cell width (µm)
      double specimen_height_um = 540.; ///< H: specimen thickness (µm)
      double anvil_height_um =
        20.; ///< H1: target and flyer layer thickness (µm)
      double gap_um          = 0.; ///< g: flyer-specimen gap (µm)
      double element_size_um = 2.; ///< h at the specimen surfaces (µm)
      double grading_ratio   = 1.; ///< growth of h per element away from them
      double max_element_size_um = 2.; ///< cap on the graded h (µm)
      unsigned int global_refinements =
        0; ///< uniform refinements of the coarse mesh
      /// Specimen-target interface: bonded (shared nodes) or contact.
      std::string target_interface = "bonded";
      /// Flyer-specimen interface: bonded (shared nodes) or contact.
      std::string flyer_interface = "bonded";
      /// false: no flyer layer; the stack ends at the specimen's top, which
      /// is the absorbing boundary (the Sec. 3 friction cell).
      bool with_flyer = true;
      /// structured (a graded block; each coarse cell is a grain) or
      /// polycrystal (Voronoi grains, Geometry/Polycrystal).
      std::string specimen_mesh = "structured";
      /// Setup refuses a stack mesh estimated above this many cells.
      double cell_limit = 2e7;

      void
      declare(dealii::ParameterHandler &prm);
      /// Cross-checks that single-entry patterns cannot express; throws with a
      /// message.
      void
      check() const;

      /// H* = H + 2 H1 + g (m).
      double
      total_height() const;

      /// A lower bound of the cell count of the stack mesh: the specimen at
      /// Element size, the anvils at Maximum element size, refined.
      double
      estimated_cells() const;
    };

    /**
     * Cell sizes (m) that tile [0, length] with size @p h0 at the graded
     * end(s), growing by @p ratio per cell up to @p h_max, rescaled so they
     * sum exactly to @p length.
     */
    std::vector<double>
    graded_steps(const double length,
                 const double h0,
                 const double ratio,
                 const double h_max,
                 const bool   fine_at_start,
                 const bool   fine_at_end);

    /// What make_stack_mesh() built besides the triangulation.
    struct StackMesh
    {
      /// Grain id of every coarse cell (by coarse cell index): the grain of
      /// a polycrystal piece, the coarse cell id (p4est tree) for a structured
      /// specimen (each coarse cell one grain), invalid_unsigned_int in steel.
      std::vector<unsigned int> grain_of_coarse_cell;
      /**
       * Per coarse cell, its index in the order the pieces were assembled
       * in (anvil blocks, then the polycrystal's cells in the polycrystal
       * mesh's order, by grain or by pixel), in which the grain-boundary
       * pairs, and so the facet ids and the strengths drawn from them, are
       * numbered (CohesiveForce::collect()). The cells are handed to the
       * triangulation in that order, so this is the identity; it is kept so
       * that a reordering of the coarse cells (tried for the partition,
       * make_stack_mesh()) leaves the facets as they are.
       */
      std::vector<unsigned int> coarse_cell_numbering;
      /// Per grain id of a polycrystal: a label that does not depend on the
      /// mesh (the grain's Voronoi seed position), for strengths drawn per
      /// grain boundary (the ids are numbered along the mesh's pieces and
      /// change with the element size). Empty for a structured specimen.
      std::vector<std::uint64_t> grain_label;
      /// Coarse periodic face pairs on x = 0/L (all bodies) given to
      /// add_periodicity; the DoFs weld only those of the same grain.
      std::vector<dealii::GridTools::PeriodicFacePair<
        typename dealii::parallel::distributed::Triangulation<2>::cell_iterator>>
        periodic_faces;
      /// Lines for the log: polycrystal statistics, roughness measured on
      /// the mesh nodes.
      std::vector<std::string> report;
    };

    /**
     * Build the plate stack of doc/model.md: target [0, H1], specimen
     * [H1, H1 + H], flyer [H1 + H + g, H*] (reference heights), periodic in x
     * (add_periodicity), material ids = Body, boundary ids = BoundaryId, and
     * refine (anvils and a structured specimen: Global refinements; a
     * polycrystal: the refinements its element size asks for).
     *
     * A bonded interface is a line of shared nodes; a contact interface
     * separates the bodies (each owns its nodes; surfaces get the ids
     * target_top ... flyer_bottom). A polycrystal specimen needs contact on
     * both interfaces (its boundary nodes do not match the anvils'). Rough
     * surfaces (@p roughness, in the order of contact_surfaces) are put on
     * their profiles by SurfaceShiftManifold (manifold id = body); a bonded
     * interface follows its lower surface's profile and its upper surface
     * must be flat. Each rough surface is measured back from the mesh nodes
     * (Eqs. 12-13, λ) and a generated one refused if it misses its request
     * by more than 10 % (check_measures).
     */
    StackMesh
    make_stack_mesh(dealii::parallel::distributed::Triangulation<2> &tria,
                    const StackParameters                           &stack,
                    const PolycrystalParameters                     &polycrystal,
                    const std::array<RoughnessParameters, 4>        &roughness);

    /// The same with a structured specimen and flat surfaces.
    StackMesh
    make_stack_mesh(dealii::parallel::distributed::Triangulation<2> &tria,
                    const StackParameters                           &stack);
  } // namespace Geometry
} // namespace GrainShear

#endif
