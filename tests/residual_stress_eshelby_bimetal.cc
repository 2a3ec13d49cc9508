// The quasi-static thermal-stress solve (Solver::solve_residual_stress, CG
// with Trilinos ML) against two closed-form solutions of plane-strain
// linear elasticity with an eigenstrain, same elastic constants E = 400 GPa,
// nu = 0.25 everywhere:
//
// 1. Eshelby, circular inclusion: a disk r < a = 1 um with the isotropic
//    (3D) eigenstrain e0 = 1e-3 in a concentric free cylinder r < b = 4 um.
//    Inside, the stress is uniform, sigma_rr = sigma_tt
//      = -E e0 / (2 (1 - nu)) (1 - a^2/b^2)       (-250 MPa x 15/16),
//    the finite-matrix form of Eshelby's plane-strain result (Lame
//    solution with u_r = A r inside, B r + C/r outside, free at b). Printed:
//    the inclusion's mean sigma_xx, sigma_yy against it, the largest
//    deviation of a cell's sigma_xx from it (uniformity; cells whose centre
//    lies beyond 0.8 a are left out: their stress average straddles the
//    curved-boundary error), and the CG iterations for three meshes (h
//    halved each time: AMG keeps them bounded).
// 2. Timoshenko's bi-metal strip: two layers t1 = t2 = 1 um (E1 = E2),
//    length 40 um, free, eigenstrains 0 and e0 = 1e-3 (3D, isotropic).
//    Curvature kappa = 6 de (1 + m)^2 / (h [3 (1 + m)^2 + (1 + m n)(m^2 +
//    1/(m n))]) with m = t1/t2 = 1, n = E1/E2 = 1, h = t1 + t2, and in
//    plane strain de = (1 + nu) e0 (the in-plane eigenstrain with
//    eps_zz = 0): kappa = 1.5 de / h. Printed: kappa from the bottom face's
//    deflection between x = 0 and x = 10 um (pure bending there: 10 h from
//    the ends), kappa = 2 (u_y(0) - u_y(d)) / d^2, and its relative error.
// Same results on 1 and 2 ranks (the mpirun=2 output differs at most in the
// iteration counts).
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <grainshear/geometry/stack.h>
#include <grainshear/solver/residual_stress.h>

#include <functional>

#include "tests.h"

using namespace dealii;
using namespace GrainShear;

namespace
{
  const double E = 400e9, nu = 0.25, e0 = 1e-3;

  Materials::PlaneStrainStiffness
  stiffness()
  {
    return Materials::rotated_plane_strain_stiffness(
      Materials::isotropic_stiffness(E, nu),
      Tensor<2, 3>(unit_symmetric_tensor<3>()));
  }

  Materials::PlaneStrainEigenstress
  eigenstress(const double e)
  {
    return Materials::rotated_eigenstress(Materials::isotropic_stiffness(E, nu),
                                          Tensor<2, 3>(
                                            unit_symmetric_tensor<3>()),
                                          {{e, e, e}});
  }

  /// Boundary id 0 and 1 are the periodic pair of DofTables: none here.
  void
  free_boundaries(parallel::distributed::Triangulation<2> &tria)
  {
    for (const auto &cell : tria.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->at_boundary(f))
          cell->face(f)->set_boundary_id(Geometry::BoundaryId::bottom);
  }

  /// The DoFs (x, y) of the node at @p p (invalid where this rank does not
  /// see it), made global by a min over ranks.
  std::array<types::global_dof_index, 2>
  node_dofs(const Physics::DofTables &dofs, const Point<2> &p)
  {
    std::array<types::global_dof_index, 2> d = {numbers::invalid_dof_index,
                                                numbers::invalid_dof_index};
    for (const auto &cell : dofs.active_cells)
      for (const unsigned int v : cell->vertex_indices())
        if (cell->vertex(v).distance(p) < 1e-12)
          for (unsigned int c = 0; c < 2; ++c)
            d[c] = cell->vertex_dof_index(v, c);
    for (auto &x : d)
      x = Utilities::MPI::min(x, MPI_COMM_WORLD);
    return d;
  }

  /// Cell-averaged small-strain stress (xx, yy, xy) of owned cell c.
  std::array<double, 3>
  cell_stress(const Physics::DofTables                &dofs,
              const Physics::VectorType               &u,
              const unsigned int                       c,
              const Materials::PlaneStrainStiffness   &D,
              const Materials::PlaneStrainEigenstress &s)
  {
    FEValues<2> fe_values(dofs.fe,
                          QGauss<2>(2),
                          update_gradients | update_JxW_values);
    fe_values.reinit(dofs.active_cells[c]);
    std::vector<types::global_dof_index> idx(8);
    dofs.active_cells[c]->get_dof_indices(idx);
    std::array<double, 3> sigma{};
    double                area = 0;
    for (unsigned int q = 0; q < 4; ++q)
      {
        std::array<double, 3> eps{};
        for (unsigned int i = 0; i < 8; ++i)
          {
            const unsigned int comp =
              dofs.fe.system_to_component_index(i).first;
            const auto   g  = fe_values.shape_grad_component(i, q, comp);
            const double ui = u(idx[i]);
            if (comp == 0)
              {
                eps[0] += g[0] * ui;
                eps[2] += g[1] * ui;
              }
            else
              {
                eps[1] += g[1] * ui;
                eps[2] += g[0] * ui;
              }
          }
        for (unsigned int a = 0; a < 3; ++a)
          sigma[a] += (D.in_plane[a][0] * eps[0] + D.in_plane[a][1] * eps[1] +
                       D.in_plane[a][2] * eps[2] - s.in_plane[a]) *
                      fe_values.JxW(q);
        area += fe_values.JxW(q);
      }
    for (auto &x : sigma)
      x /= area;
    return sigma;
  }

  /// Disk of radius a (the ball's 5 cells) inside a shell to radius b
  /// (4 cells, turned to meet the ball's vertices), curved faces on circles.
  void
  make_inclusion_mesh(parallel::distributed::Triangulation<2> &tria,
                      const double                             a,
                      const double                             b)
  {
    Triangulation<2> ball, shell, merged;
    GridGenerator::hyper_ball(ball, Point<2>(), a);
    GridGenerator::hyper_shell(shell, Point<2>(), a, b, 4);
    GridTools::rotate(M_PI / 4., shell);
    GridGenerator::merge_triangulations(ball, shell, merged, 1e-12 * a);
    tria.copy_triangulation(merged);
    tria.set_all_manifold_ids(numbers::flat_manifold_id);
    for (const auto &cell : tria.active_cell_iterators())
      {
        const bool in_shell = cell->center().norm() > a;
        for (const unsigned int f : cell->face_indices())
          {
            const auto   face = cell->face(f);
            const double r0   = face->vertex(0).norm(),
                         r1   = face->vertex(1).norm();
            const bool on_circle =
              std::abs(r0 - r1) < 1e-9 * b &&
              (std::abs(r0 - a) < 1e-9 * b || std::abs(r0 - b) < 1e-9 * b);
            if (on_circle)
              face->set_manifold_id(0);
          }
        if (in_shell)
          cell->set_manifold_id(0);
        else if (cell->center().norm() > 1e-9 * a)
          cell->set_manifold_id(1);
      }
    tria.set_manifold(0, SphericalManifold<2>(Point<2>()));
    TransfiniteInterpolationManifold<2> transfinite;
    transfinite.initialize(tria);
    tria.set_manifold(1, transfinite);
  }

  /// The body of @p tria (free boundaries, refined @p refinements times),
  /// uniform stiffness, the eigenstrain e0 in the cells whose centre
  /// @p in_eigenstrained, solved with the DoFs of the nodes at @p held (x
  /// and y) and @p held_x (x only) fixed.
  struct EigenstrainProblem
  {
    EigenstrainProblem(
      parallel::distributed::Triangulation<2>     &tria,
      const unsigned int                           refinements,
      const std::function<bool(const Point<2> &)> &in_eigenstrained,
      const Point<2>                              &held,
      const Point<2>                              &held_x)
      : dofs(tria, 2)
    {
      free_boundaries(tria);
      tria.refine_global(refinements);
      dofs.reinit();
      const unsigned int n = dofs.active_cells.size();
      D.assign(n, stiffness());
      s.resize(n);
      for (unsigned int c = 0; c < n; ++c)
        if (in_eigenstrained(dofs.active_cells[c]->center()))
          s[c] = eigenstress(e0);
      const auto fixed   = node_dofs(dofs, held);
      const auto fixed_x = node_dofs(dofs, held_x);
      dofs.initialize_vector(u);
      report = Solver::solve_residual_stress(dofs,
                                             D,
                                             s,
                                             std::vector<bool>(n, true),
                                             {fixed[0], fixed[1], fixed_x[0]},
                                             nullptr,
                                             Solver::ResidualStressParameters(),
                                             u);
    }

    Physics::DofTables                             dofs;
    std::vector<Materials::PlaneStrainStiffness>   D;
    std::vector<Materials::PlaneStrainEigenstress> s;
    Physics::VectorType                            u;
    Solver::ResidualStressReport                   report;
  };

  void
  eshelby(const unsigned int refinements)
  {
    const double                            a = 1e-6, b = 4e-6;
    parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
    make_inclusion_mesh(tria, a, b);
    // Rigid modes: the centre, and u_x at (0, b) (rotation); both are
    // zero in the exact (axisymmetric) solution.
    EigenstrainProblem problem(
      tria,
      refinements,
      [&](const Point<2> &x) { return x.norm() < a; },
      Point<2>(),
      Point<2>(0., b));
    const auto        &dofs   = problem.dofs;
    const auto        &report = problem.report;
    const auto        &u      = problem.u;
    const auto        &D      = problem.D;
    const auto        &s      = problem.s;
    const unsigned int n      = dofs.active_cells.size();

    const double exact  = -E * e0 / (2. * (1. - nu)) * (1. - a * a / (b * b));
    double       sum[2] = {0, 0}, area = 0, deviation = 0;
    for (unsigned int c = 0; c < n; ++c)
      if (dofs.active_cells[c]->center().norm() < a)
        {
          const auto   sigma = cell_stress(dofs, u, c, D[c], s[c]);
          const double m     = dofs.active_cells[c]->measure();
          sum[0] += sigma[0] * m;
          sum[1] += sigma[1] * m;
          area += m;
          if (dofs.active_cells[c]->center().norm() < 0.8 * a)
            deviation = std::max(deviation, std::abs(sigma[0] - exact));
        }
    for (auto &x : sum)
      x = Utilities::MPI::sum(x, MPI_COMM_WORLD);
    area      = Utilities::MPI::sum(area, MPI_COMM_WORLD);
    deviation = Utilities::MPI::max(deviation, MPI_COMM_WORLD);
    deallog << "Eshelby, " << tria.n_global_active_cells()
            << " cells: mean sigma_xx = " << sum[0] / area / 1e6
            << " MPa, sigma_yy = " << sum[1] / area / 1e6
            << " MPa, exact = " << exact / 1e6 << " MPa (errors "
            << std::abs(sum[0] / area / exact - 1.) << ", "
            << std::abs(sum[1] / area / exact - 1.)
            << "); largest cell deviation " << deviation / std::abs(exact)
            << " of it; CG iterations " << report.iterations[0] << std::endl;
  }

  void
  bimetal(const unsigned int refinements)
  {
    const double                            t = 1e-6, L = 40e-6;
    parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
    GridGenerator::subdivided_hyper_rectangle(tria,
                                              {40, 2},
                                              Point<2>(-0.5 * L, 0.),
                                              Point<2>(0.5 * L, 2. * t));
    // The bottom centre held, and u_x of the top centre (rotation): zero
    // by symmetry.
    EigenstrainProblem problem(
      tria,
      refinements,
      [&](const Point<2> &x) { return x[1] > t; },
      Point<2>(0., 0.),
      Point<2>(0., 2. * t));
    const auto &dofs   = problem.dofs;
    const auto &report = problem.report;
    const auto &u      = problem.u;
    const auto  bottom = node_dofs(dofs, Point<2>(0., 0.));

    const double d     = 10e-6;
    const auto   probe = node_dofs(dofs, Point<2>(d, 0.));
    double       uy[2] = {-1e300, -1e300};
    if (u.in_local_range(bottom[1]) ||
        u.get_partitioner()->is_ghost_entry(bottom[1]))
      uy[0] = u(bottom[1]);
    if (u.in_local_range(probe[1]) ||
        u.get_partitioner()->is_ghost_entry(probe[1]))
      uy[1] = u(probe[1]);
    for (auto &x : uy)
      x = Utilities::MPI::max(x, MPI_COMM_WORLD);
    const double kappa = 2. * (uy[0] - uy[1]) / (d * d);
    const double exact = 1.5 * (1. + nu) * e0 / (2. * t);
    deallog << "bi-metal, " << tria.n_global_active_cells()
            << " cells: curvature " << kappa << " 1/m, Timoshenko " << exact
            << " 1/m, error " << std::abs(kappa / exact - 1.)
            << "; CG iterations " << report.iterations[0] << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(4);
  deallog.depth_file(1); // not CG's own lines

  for (const unsigned int r : {3u, 4u, 5u})
    eshelby(r);
  for (const unsigned int r : {1u, 2u, 3u})
    bimetal(r);
}
