#include <deal.II/base/mpi.h>

#include <deal.II/grid/grid_generator.h>

#include <grainshear/geometry/microstructure_file.h>
#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/roughness.h>
#include <grainshear/geometry/stack.h>
#include <grainshear/geometry/surface_manifold.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <functional>
#include <limits>
#include <iomanip>
#include <memory>
#include <numeric>
#include <sstream>

namespace GrainShear
{
  namespace Geometry
  {
    using namespace dealii;

    const char *
    body_name(const types::material_id body)
    {
      switch (body)
        {
          case Body::target:
            return "target";
          case Body::specimen:
            return "specimen";
          case Body::flyer:
            return "flyer";
          default:
            return "unknown body";
        }
    }

    void
    StackParameters::declare(ParameterHandler &prm)
    {
      prm.enter_subsection("Geometry");
      prm.enter_subsection("Stack");
      prm.add_parameter("Width",
                        width_um,
                        "L: width of the periodic cell in x (µm).",
                        Patterns::Double(1e-3));
      prm.add_parameter("Specimen height",
                        specimen_height_um,
                        "H: thickness of the ceramic specimen (µm). "
                        "Experiment 7-1025: 540.",
                        Patterns::Double(1e-3));
      prm.add_parameter("Anvil layer height",
                        anvil_height_um,
                        "H1: thickness of the steel target and flyer layers "
                        "kept in the mesh; the rest of each anvil is the "
                        "absorbing boundary of Eqs. (8)-(11) (µm).",
                        Patterns::Double(1e-3));
      prm.add_parameter("Gap",
                        gap_um,
                        "g: gap between specimen and flyer at t = 0 (µm), "
                        "Fig. 1: the flyer closes it at the closing speed. "
                        "Needs Flyer interface = contact.",
                        Patterns::Double(0.));
      prm.add_parameter("Element size",
                        element_size_um,
                        "h: coarse element size at the specimen surfaces "
                        "(µm); each global refinement halves it.",
                        Patterns::Double(1e-4));
      prm.add_parameter("Grading ratio",
                        grading_ratio,
                        "Ratio of the sizes of neighbouring elements in y "
                        "away from the specimen surfaces (1 = uniform).",
                        Patterns::Double(1., 2.));
      prm.add_parameter("Maximum element size",
                        max_element_size_um,
                        "Cap on the graded element size in y (µm); must not be "
                        "smaller than the element size.",
                        Patterns::Double(1e-4));
      prm.add_parameter("Cell limit",
                        cell_limit,
                        "Setup refuses a mesh estimated above this many cells "
                        "(the specimen at Element size, the anvils at Maximum "
                        "element size, times 4^Global refinements): a typo in "
                        "a size must not allocate the machine away. About "
                        "2 kB of memory per cell; raise it for larger runs.",
                        Patterns::Double(1.));
      prm.add_parameter("Global refinements",
                        global_refinements,
                        "Number of uniform refinements of the coarse mesh of "
                        "the anvils and of a structured specimen (a "
                        "polycrystal is refined to its own Element size).",
                        Patterns::Integer(0, 12));
      prm.add_parameter("Target interface",
                        target_interface,
                        "Specimen-target interface: bonded (the bodies share "
                        "their nodes: no sliding, no opening) or contact "
                        "(separate bodies, Physics/Contact: they may slide, "
                        "open and close, Sec. 2.4).",
                        Patterns::Selection("bonded|contact"));
      prm.add_parameter("Flyer interface",
                        flyer_interface,
                        "Flyer-specimen interface: bonded or contact (see "
                        "Target interface). A non-zero Gap needs contact.",
                        Patterns::Selection("bonded|contact"));
      prm.add_parameter("Flyer",
                        with_flyer,
                        "true: the flyer layer is part of the mesh; false: "
                        "the stack ends at the specimen's top, which is then "
                        "the absorbing top boundary with the ceramic's "
                        "impedance (the friction cell of Sec. 3; Gap and "
                        "Flyer interface are not used).",
                        Patterns::Bool());
      prm.add_parameter("Specimen mesh",
                        specimen_mesh,
                        "structured: a graded block whose coarse cells are "
                        "the grains; polycrystal: Voronoi grains with "
                        "cohesive grain boundaries (Geometry/Polycrystal, "
                        "Materials/Grain boundaries); needs both interfaces "
                        "to be contact.",
                        Patterns::Selection("structured|polycrystal"));
      prm.leave_subsection();
      prm.leave_subsection();
    }

    void
    StackParameters::check() const
    {
      AssertThrow(gap_um == 0. || (with_flyer && flyer_interface == "contact"),
                  ExcMessage("Geometry/Stack/Gap = " + std::to_string(gap_um) +
                             " µm needs Geometry/Stack/Flyer = true and "
                             "Flyer interface = contact: bonded bodies share "
                             "their nodes."));
      AssertThrow(specimen_mesh == "structured" ||
                    (target_interface == "contact" &&
                     (flyer_interface == "contact" || !with_flyer)),
                  ExcMessage("Geometry/Stack/Specimen mesh = polycrystal "
                             "needs Target interface = contact and Flyer "
                             "interface = contact: the grains' boundary nodes "
                             "do not match the anvils' nodes."));
      AssertThrow(max_element_size_um >= element_size_um,
                  ExcMessage("Geometry/Stack/Maximum element size (" +
                             std::to_string(max_element_size_um) +
                             " µm) is smaller than Element size (" +
                             std::to_string(element_size_um) + " µm)."));
      AssertThrow(element_size_um <= std::min(width_um, anvil_height_um),
                  ExcMessage("Geometry/Stack/Element size must not exceed "
                             "the width or the anvil layer height."));
      const double cells = estimated_cells();
      const auto   g     = [](const double x) {
        std::ostringstream o;
        o << std::setprecision(3) << x;
        return o.str();
      };
      AssertThrow(std::isfinite(cells) && cells <= cell_limit,
                  ExcMessage("Geometry/Stack: the mesh would have at least " +
                             g(cells) + " cells (Width / Element size = " +
                             g(width_um / element_size_um) +
                             " across), more than Geometry/Stack/Cell limit = " +
                             g(cell_limit) +
                             ". Check the sizes, or raise the limit."));
    }

    double
    StackParameters::estimated_cells() const
    {
      const double across = std::ceil(width_um / element_size_um);
      const double up     = specimen_height_um / element_size_um +
                        (with_flyer ? 2. : 1.) * anvil_height_um /
                          max_element_size_um;
      return across * std::max(1., up) * std::pow(4., global_refinements);
    }

    double
    StackParameters::total_height() const
    {
      return 1e-6 * (specimen_height_um + 2. * anvil_height_um + gap_um);
    }

    std::vector<double>
    graded_steps(const double length,
                 const double h0,
                 const double ratio,
                 const double h_max,
                 const bool   fine_at_start,
                 const bool   fine_at_end)
    {
      Assert(fine_at_start || fine_at_end, ExcInternalError());
      // Grow from each fine end toward the middle (or the far end).
      std::vector<double> from_start, from_end;
      double              covered = 0, h_start = h0, h_end = h0;
      bool                last_at_end = false;
      while (covered < length)
        {
          if (fine_at_start)
            {
              from_start.push_back(h_start);
              covered += h_start;
              h_start     = std::min(h_start * ratio, h_max);
              last_at_end = false;
            }
          if (fine_at_end && covered < length)
            {
              from_end.push_back(h_end);
              covered += h_end;
              h_end       = std::min(h_end * ratio, h_max);
              last_at_end = true;
            }
        }
      std::vector<double> steps(from_start);
      steps.insert(steps.end(), from_end.rbegin(), from_end.rend());
      // Drop a last cell that overshoots by more than half of itself, then
      // rescale so the sizes sum exactly to the length.
      const double overshoot = covered - length;
      if (steps.size() > 1 &&
          overshoot > 0.5 * (last_at_end ? from_end.back() : from_start.back()))
        steps.erase(last_at_end ? steps.begin() + from_start.size() :
                                  steps.end() - 1);
      const double sum = std::accumulate(steps.begin(), steps.end(), 0.);
      for (double &s : steps)
        s *= length / sum;
      return steps;
    }

    const char *
    surface_name(const unsigned int surface)
    {
      static const char *names[4] = {"Target top",
                                     "Specimen bottom",
                                     "Specimen top",
                                     "Flyer bottom"};
      AssertIndexRange(surface, 4);
      return names[surface];
    }

    namespace
    {
      /// A coarse mesh in deal.II's input form, assembled from pieces that
      /// own their vertices.
      struct CoarseMesh
      {
        std::vector<Point<2>>     vertices;
        std::vector<CellData<2>>  cells;
        SubCellData               boundary;
        std::vector<unsigned int> grain; ///< per cell

        /// A structured block with node coordinates @p xs, @p ys: row j of
        /// cells gets body[j], cells of the specimen are their own grain
        /// (numbered here by coarse cell index), and
        /// the bottom and top lines get the given boundary ids.
        void
        add_block(const std::vector<double>           &xs,
                  const std::vector<double>           &ys,
                  const std::vector<types::material_id> &body,
                  const types::boundary_id             bottom_id,
                  const types::boundary_id             top_id)
        {
          const unsigned int nx = xs.size(), offset = vertices.size();
          for (const double y : ys)
            for (const double x : xs)
              vertices.emplace_back(x, y);
          auto v = [&](const unsigned int i, const unsigned int j) {
            return offset + j * nx + i;
          };
          for (unsigned int j = 0; j + 1 < ys.size(); ++j)
            for (unsigned int i = 0; i + 1 < nx; ++i)
              {
                CellData<2> cell;
                cell.vertices    = {v(i, j), v(i + 1, j), v(i, j + 1),
                                    v(i + 1, j + 1)};
                cell.material_id = body[j];
                grain.push_back(body[j] == Body::specimen ?
                                  cells.size() :
                                  numbers::invalid_unsigned_int);
                // (renumbered by coarse cell id in make_stack_mesh)
                cells.push_back(cell);
              }
          auto line = [&](const unsigned int a,
                          const unsigned int b,
                          const types::boundary_id id) {
            CellData<1> l;
            l.vertices    = {a, b};
            l.boundary_id = id;
            boundary.boundary_lines.push_back(l);
          };
          for (unsigned int i = 0; i + 1 < nx; ++i)
            {
              line(v(i, 0), v(i + 1, 0), bottom_id);
              line(v(i, ys.size() - 1), v(i + 1, ys.size() - 1), top_id);
            }
          for (unsigned int j = 0; j + 1 < ys.size(); ++j)
            {
              line(v(0, j), v(0, j + 1), BoundaryId::left);
              line(v(nx - 1, j), v(nx - 1, j + 1), BoundaryId::right);
            }
        }

        /// The polycrystal's cells, its bottom and top faces renamed to the
        /// specimen's contact surfaces (the top stays the stack's top
        /// without a flyer).
        void
        add_polycrystal(const PolycrystalMesh &mesh, const bool with_flyer)
        {
          const unsigned int offset = vertices.size();
          vertices.insert(vertices.end(),
                          mesh.vertices.begin(),
                          mesh.vertices.end());
          for (auto cell : mesh.cells)
            {
              for (auto &i : cell.vertices)
                i += offset;
              cells.push_back(cell);
            }
          grain.insert(grain.end(),
                       mesh.grain_of_cell.begin(),
                       mesh.grain_of_cell.end());
          for (auto line : mesh.boundary.boundary_lines)
            {
              for (auto &i : line.vertices)
                i += offset;
              if (line.boundary_id == BoundaryId::bottom)
                line.boundary_id = BoundaryId::specimen_bottom;
              else if (line.boundary_id == BoundaryId::top && with_flyer)
                line.boundary_id = BoundaryId::specimen_top;
              boundary.boundary_lines.push_back(line);
            }
        }
      };

      /// Node coordinates from cell sizes, starting at @p start.
      std::vector<double>
      nodes(const double start, const std::vector<double> &steps)
      {
        std::vector<double> x(1, start);
        for (const double s : steps)
          x.push_back(x.back() + s);
        return x;
      }

      /// The nodes of the mesh on one side of an interface or on one
      /// surface, from every rank, sorted by x and without the periodic
      /// duplicate at x = L or the grain-corner duplicates.
      std::vector<Point<2>>
      surface_nodes(const parallel::distributed::Triangulation<2> &tria,
                    const std::function<bool(
                      const Triangulation<2>::active_cell_iterator &,
                      const unsigned int)>                     &on_surface,
                    const double                                L)
      {
        std::vector<Point<2>> local;
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned())
            for (const unsigned int f : cell->face_indices())
              if (on_surface(cell, f))
                for (const unsigned int v : {0u, 1u})
                  local.push_back(cell->face(f)->vertex(v));
        std::vector<Point<2>> all;
        for (const auto &part :
             Utilities::MPI::all_gather(tria.get_communicator(), local))
          all.insert(all.end(), part.begin(), part.end());
        const double tol = 1e-9 * L;
        for (auto &p : all)
          if (p[0] > L - tol)
            p[0] -= L;
        std::sort(all.begin(), all.end(), [](const auto &a, const auto &b) {
          return a[0] < b[0];
        });
        all.erase(std::unique(all.begin(),
                              all.end(),
                              [&](const auto &a, const auto &b) {
                                return std::abs(a[0] - b[0]) < tol;
                              }),
                  all.end());
        return all;
      }
    } // namespace

    StackMesh
    make_stack_mesh(parallel::distributed::Triangulation<2> &tria,
                    const StackParameters                   &stack)
    {
      return make_stack_mesh(tria,
                             stack,
                             PolycrystalParameters(),
                             std::array<RoughnessParameters, 4>());
    }

    StackMesh
    make_stack_mesh(parallel::distributed::Triangulation<2> &tria,
                    const StackParameters                   &stack,
                    const PolycrystalParameters             &polycrystal,
                    const std::array<RoughnessParameters, 4> &roughness)
    {
      stack.check();
      const double L  = 1e-6 * stack.width_um;
      const double H  = 1e-6 * stack.specimen_height_um;
      const double H1 = 1e-6 * stack.anvil_height_um;
      const double g  = 1e-6 * stack.gap_um;
      const double h0 = 1e-6 * stack.element_size_um;
      const double hm = 1e-6 * stack.max_element_size_um;
      const double r  = stack.grading_ratio;
      const bool   target_contact = stack.target_interface == "contact";
      const bool   flyer_contact =
        stack.with_flyer && stack.flyer_interface == "contact";
      const bool   grains         = stack.specimen_mesh == "polycrystal";

      // Profiles: a bonded interface follows its lower surface.
      std::array<std::shared_ptr<const SurfaceProfile>, 4> profile;
      const bool contact_of_surface[4] = {target_contact,
                                          target_contact,
                                          flyer_contact,
                                          flyer_contact};
      for (unsigned int s = 0; s < 4; ++s)
        if (roughness[s].model != "none")
          {
            AssertThrow(s < 2 || stack.with_flyer,
                        ExcMessage("Geometry/Roughness/" +
                                   std::string(surface_name(s)) +
                                   "/Model = " + roughness[s].model +
                                   ": there is no flyer (Geometry/Stack/Flyer "
                                   "= false), so this surface is not a "
                                   "contact surface; set it to none."));
            AssertThrow(contact_of_surface[s] || s % 2 == 0,
                        ExcMessage("Geometry/Roughness/" +
                                   std::string(surface_name(s)) +
                                   "/Model = " + roughness[s].model +
                                   ": this surface is on a bonded interface, "
                                   "which follows the profile of its lower "
                                   "surface (" + surface_name(s - 1) +
                                   "); set it to none or make the interface "
                                   "contact."));
            profile[s] = std::make_shared<const SurfaceProfile>(
              make_profile(roughness[s], L));
          }
      // A contact interface starts closed at its highest point: the upper
      // body is lifted by max (p_lower − p_upper) (plus a clearance far below
      // the element size, for the chords between the nodes), so that the
      // rough surfaces touch without overlapping.
      auto lift = [&](const unsigned int lower_surface) {
        const auto &lo = profile[lower_surface], &up = profile[lower_surface + 1];
        if (!lo && !up)
          return 0.;
        double       most = -std::numeric_limits<double>::max();
        const unsigned int n = 8192;
        for (unsigned int i = 0; i < n; ++i)
          {
            const double x = L * i / n;
            most = std::max(most,
                            (lo ? lo->value(x) : 0.) - (up ? up->value(x) : 0.));
          }
        return most + 1e-4 * h0;
      };
      const double lift_target = target_contact ? lift(0) : 0.;
      const double lift_flyer  = flyer_contact ? lift(2) : 0.;
      StackMesh    result;
      for (const double l : {lift_target, lift_flyer})
        if (l > 1e-4 * h0 * 1.5)
          result.report.push_back(
            std::string("Rough contact interface (") +
            (l == lift_target ? "target" : "flyer") +
            "): the upper body is lifted by " + std::to_string(1e6 * l) +
            " µm so that the surfaces touch at their highest point");

      // x: uniform; y: target fine at its top, specimen fine at both faces,
      // flyer fine at its bottom. Bonded neighbours are one block (shared
      // nodes); a contact interface starts a new block.
      const unsigned int  n_x = std::max(2., std::round(L / h0));
      const auto          xs  = nodes(0., std::vector<double>(n_x, L / n_x));
      const auto target_steps = graded_steps(H1, h0, r, hm, false, true);
      const auto specimen_steps = graded_steps(H, h0, r, hm, true, true);
      const auto flyer_steps  = graded_steps(H1, h0, r, hm, true, false);
      struct Layer
      {
        std::vector<double> steps;
        types::material_id  body;
        double              bottom;
      };
      std::vector<std::vector<Layer>> blocks(1);
      blocks.back().push_back({target_steps, Body::target, 0.});
      if (target_contact)
        blocks.emplace_back();
      if (!grains)
        blocks.back().push_back(
          {specimen_steps, Body::specimen, H1 + lift_target});
      if (flyer_contact)
        blocks.emplace_back();
      if (stack.with_flyer)
        blocks.back().push_back(
          {flyer_steps, Body::flyer, H1 + lift_target + H + lift_flyer + g});

      CoarseMesh coarse;
      for (const auto &block : blocks)
        {
          if (block.empty())
            continue;
          std::vector<double>             ys(1, block.front().bottom);
          std::vector<types::material_id> body;
          for (const auto &layer : block)
            for (const double s : layer.steps)
              {
                ys.push_back(ys.back() + s);
                body.push_back(layer.body);
              }
          const auto first = block.front().body, last = block.back().body;
          coarse.add_block(xs,
                           ys,
                           body,
                           first == Body::target ?
                             BoundaryId::bottom :
                             (first == Body::specimen ?
                                BoundaryId::specimen_bottom :
                                BoundaryId::flyer_bottom),
                           last == Body::flyer ||
                               (last == Body::specimen && !stack.with_flyer) ?
                             BoundaryId::top :
                             (last == Body::specimen ? BoundaryId::specimen_top :
                                                       BoundaryId::target_top));
        }
      PolycrystalMesh grain_mesh;
      if (grains && !polycrystal.microstructure_file.empty())
        {
          grain_mesh = read_microstructure_file(polycrystal.microstructure_file,
                                                L,
                                                H1 + lift_target,
                                                H,
                                                1e-6 * polycrystal.element_size_um,
                                                result.grain_label);
          coarse.add_polycrystal(grain_mesh, stack.with_flyer);
          std::ostringstream s;
          s << std::setprecision(4) << "Polycrystal from "
            << polycrystal.microstructure_file << ": " << grain_mesh.n_grains
            << " grains, mean size " << 1e6 * std::sqrt(L * H / grain_mesh.n_grains)
            << " µm, " << grain_mesh.cells.size() << " cells; Q_shape min "
            << grain_mesh.quality.min << ", mean " << grain_mesh.quality.mean;
          result.report.push_back(s.str());
        }
      else if (grains)
        {
          const auto tessellation =
            make_tessellation(polycrystal, L, H1 + lift_target, H);
          grain_mesh = make_polycrystal_mesh(tessellation, polycrystal);
          // The seeds come from the tessellation alone (not the mesh): a
          // grain keeps its label at any element size.
          for (const auto &seed : tessellation.seeds)
            result.grain_label.push_back(
              (static_cast<std::uint64_t>(std::llround(1e9 * seed[0]) & 0xffffffff)
               << 32) |
              static_cast<std::uint64_t>(std::llround(1e9 * seed[1]) & 0xffffffff));
          coarse.add_polycrystal(grain_mesh, stack.with_flyer);
          std::ostringstream s;
          s << std::setprecision(4) << "Polycrystal: " << grain_mesh.n_grains
            << " grains, mean size " << 1e6 * tessellation.measured_grain_size
            << " µm (requested " << 1e6 * tessellation.requested_grain_size
            << "), mean intercept " << 1e6 * tessellation.mean_intercept_length
            << " µm, grain-boundary length "
            << 1e6 * tessellation.grain_boundary_length << " µm; Q_shape min "
            << grain_mesh.refined_quality.min << ", mean "
            << grain_mesh.refined_quality.mean << " after "
            << grain_mesh.global_refinements << " refinements";
          result.report.push_back(s.str());
        }

      // Each body's chart: its own surfaces, or across a bonded interface
      // the lower body's profile (so both sides of the shared line agree).
      const double bottom_of[3] = {0.,
                                   H1 + lift_target,
                                   H1 + lift_target + H + lift_flyer + g};
      const double top_of[3]    = {H1,
                                   H1 + lift_target + H,
                                   bottom_of[2] + H1};
      std::array<std::shared_ptr<const SurfaceProfile>, 3> lower, upper;
      upper[Body::target]   = profile[0];
      lower[Body::specimen] = target_contact ? profile[1] : profile[0];
      upper[Body::specimen] = profile[2];
      lower[Body::flyer]    = flyer_contact ? profile[3] : profile[2];
      std::array<std::unique_ptr<SurfaceShiftManifold>, 3> chart;
      for (unsigned int b = 0; b < 3; ++b)
        if (lower[b] || upper[b])
          chart[b] = std::make_unique<SurfaceShiftManifold>(bottom_of[b],
                                                            top_of[b],
                                                            lower[b],
                                                            upper[b]);
      // Move the coarse vertices onto the charts' images.
      std::vector<int> body_of_vertex(coarse.vertices.size(), -1);
      for (const auto &cell : coarse.cells)
        for (const unsigned int i : cell.vertices)
          body_of_vertex[i] = cell.material_id;
      for (unsigned int i = 0; i < coarse.vertices.size(); ++i)
        if (chart[body_of_vertex[i]])
          coarse.vertices[i] =
            chart[body_of_vertex[i]]->push_forward(coarse.vertices[i]);

      for (auto &cell : coarse.cells)
        cell.manifold_id = chart[cell.material_id] ? cell.material_id :
                                                     numbers::flat_manifold_id;

      // The coarse cells go to the triangulation in the polycrystal mesh's
      // order (grain by grain). Ordering them by position instead lowered
      // the ghost exchange of the polycrystal only by 7 % at 8 ranks (p4est's
      // tree order comes from SparsityTools::reorder_hierarchical() on the
      // vertex connectivity, and every grain is a component of its own) but
      // made the bulk kernel 35 % slower on the full-scale case on 2 ranks
      // (the gather of a batch's cells reached further): doc/benchmarks.md,
      // "Communication volume". coarse_cell_numbering, each cell's index in
      // the order the grain-boundary pairs (facet ids, strengths) are
      // numbered in, is therefore the identity; it is kept so that a
      // reordering leaves the facets and their strengths as they are.
      result.coarse_cell_numbering.resize(coarse.cells.size());
      std::iota(result.coarse_cell_numbering.begin(),
                result.coarse_cell_numbering.end(),
                0u);
      tria.create_triangulation(coarse.vertices, coarse.cells, coarse.boundary);
      for (unsigned int b = 0; b < 3; ++b)
        if (chart[b])
          tria.set_manifold(b, *chart[b]);
      // Lines take the manifold of their cells (bonded interface lines get
      // either body's, which agree there).
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->manifold_id() != numbers::flat_manifold_id)
          for (const unsigned int f : cell->face_indices())
            cell->face(f)->set_manifold_id(cell->manifold_id());
      // A structured specimen's grains are numbered by coarse cell id (the
      // p4est tree), as the backbone did, so its orientations stay the same.
      result.grain_of_coarse_cell = coarse.grain;
      if (!grains)
        for (const auto &cell : tria.cell_iterators_on_level(0))
          if (coarse.grain[cell->index()] != numbers::invalid_unsigned_int)
            result.grain_of_coarse_cell[cell->index()] =
              cell->id().get_coarse_cell_id();

      GridTools::collect_periodic_faces(tria,
                                        BoundaryId::left,
                                        BoundaryId::right,
                                        0,
                                        result.periodic_faces);
      tria.add_periodicity(result.periodic_faces);

      // Refine: every body by Global refinements, a polycrystal to its own
      // element size. Separate bodies share no face, so refining one body
      // alone leaves no hanging node.
      tria.refine_global(stack.global_refinements);
      if (grains)
        for (unsigned int level = stack.global_refinements;
             level < grain_mesh.global_refinements;
             ++level)
          {
            for (const auto &cell : tria.active_cell_iterators())
              if (cell->is_locally_owned() &&
                  cell->material_id() == Body::specimen)
                cell->set_refine_flag();
            tria.execute_coarsening_and_refinement();
          }

      // Measure every rough surface back from its nodes.
      for (unsigned int s = 0; s < 4; ++s)
        if (profile[s])
          {
            const types::boundary_id id = contact_surfaces[s];
            const bool bonded = !contact_of_surface[s];
            const auto points = surface_nodes(
              tria,
              [&](const auto &cell, const unsigned int f) {
                if (!bonded)
                  return cell->face(f)->at_boundary() &&
                         cell->face(f)->boundary_id() == id;
                // The shared line: lower body's faces towards the upper one.
                const types::material_id lower_body =
                  s == 0 ? Body::target : Body::specimen;
                return cell->material_id() == lower_body &&
                       !cell->face(f)->at_boundary() &&
                       cell->neighbor(f)->material_id() == lower_body + 1;
              },
              L);
            const auto measures = measure_profile(points, L);
            result.report.push_back(std::string("Roughness of the ") +
                                    surface_name(s) + " (" +
                                    std::to_string(points.size()) +
                                    " nodes): " + to_string(measures));
            if (roughness[s].model == "generated")
              check_measures(measures,
                             roughness[s],
                             std::string("mesh nodes of the ") +
                               surface_name(s));
          }
      return result;
    }
  } // namespace Geometry
} // namespace GrainShear
