// ContactInterfaces on a distributed mesh: 1-D elastic impact of two equal
// steel blocks (L = 4 um periodic in x, H = 40 um each, h = 1 um, matching
// meshes), the upper one moving down at v0 = 20 m/s across a gap g = 0.05 um;
// the upper block (specimen, material id 1) is two grains with their own
// vertices at x = L/2, tied here rigidly (equal accelerations) so that a grain
// boundary meets the contact surface. The surface "flyer" (ids 7, 8) does
// not exist: that interface stays inactive. References (kinematics and 1-D
// elastic impact, impedance matching):
// - first contact in the step n = floor(g / (v0 dt)) + 1 (the blocks move
//   rigidly, stress free, until then);
// - total momentum conserved to round-off (relative 1e-12) every step;
// - penetration left <= 1e-6 h every step (kernel tolerance);
// - mean normal traction over the middle 60 % of the contact duration 2H/c1
//   equals rho c1 v0 / 2 (c1 = sqrt((lambda + 2 mu)/rho)) to 2 %;
// - after the release wave returns (t > t_c + 2H/c1) the blocks separate:
//   the lower one moves at -v0 and the upper one is at rest (to 3 %), and
//   the interface carries no traction.
// Identical output on 1 and 2 ranks.
#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_tools.h>

#include <grainshear/materials/law_table.h>
#include <grainshear/physics/bulk_force.h>
#include <grainshear/physics/contact_interfaces.h>
#include <grainshear/physics/lumped_mass.h>

#include "test_meshes.h"
#include "tests.h"

using namespace dealii;
using namespace GrainShear;

using GrainShearTests::add_block;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(4);
  const MPI_Comm comm = MPI_COMM_WORLD;

  const double       L = 4e-6, H = 40e-6, g = 0.05e-6, h = 1e-6, v0 = 20.;
  const unsigned int nx = 4, ny = 40;
  std::vector<Point<2>>    vertices;
  std::vector<CellData<2>> cells;
  add_block(vertices, cells, 0, L, nx, 0, H, ny, 0);
  add_block(vertices, cells, 0, L / 2, nx / 2, H + g, 2 * H + g, ny, 1);
  add_block(vertices, cells, L / 2, L, nx / 2, H + g, 2 * H + g, ny, 1);

  parallel::distributed::Triangulation<2> tria(comm);
  tria.create_triangulation(vertices, cells, SubCellData());
  const double eps = 1e-3 * h;
  for (const auto &cell : tria.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary())
        {
          const Point<2> c = cell->face(f)->center();
          auto           b = cell->face(f);
          if (std::abs(c[0]) < eps)
            b->set_boundary_id(0);
          else if (std::abs(c[0] - L) < eps)
            b->set_boundary_id(1);
          else if (std::abs(c[0] - L / 2) < eps)
            b->set_boundary_id(4); // grain boundary, not a contact surface
          else if (cell->material_id() == 0 && std::abs(c[1] - H) < eps)
            b->set_boundary_id(5); // target_top
          else if (cell->material_id() == 1 && std::abs(c[1] - H - g) < eps)
            b->set_boundary_id(6); // specimen_bottom
          else
            b->set_boundary_id(c[1] < H ? 2 : 3);
        }
  std::vector<GridTools::PeriodicFacePair<
    parallel::distributed::Triangulation<2>::cell_iterator>>
    periodic;
  GridTools::collect_periodic_faces(tria, 0, 1, 0, periodic);
  tria.add_periodicity(periodic);

  Physics::DofTables dofs(tria, 2);
  dofs.reinit();
  Physics::ContactInterfaces contact;
  auto extra = contact.collect(dofs, {{"target", 5, 6}, {"flyer", 7, 8}}, L);

  // The grain-boundary node pairs of the test's rigid tie, on every rank:
  // (y, side, dof x, dof y) from the owned cells, gathered and sorted.
  std::vector<double> local_gb;
  for (const auto &cell : dofs.dof_handler.active_cell_iterators())
    if (cell->is_locally_owned() && cell->material_id() == 1)
      for (const unsigned int v : cell->vertex_indices())
        if (std::abs(cell->vertex(v)[0] - L / 2) < eps)
          local_gb.insert(local_gb.end(),
                          {cell->vertex(v)[1],
                           double(cell->center()[0] > L / 2),
                           double(dofs.master(cell->vertex_dof_index(v, 0))),
                           double(dofs.master(cell->vertex_dof_index(v, 1)))});
  std::vector<std::array<double, 4>> gb;
  for (const auto &chunk : Utilities::MPI::all_gather(comm, local_gb))
    for (unsigned int r = 0; r < chunk.size(); r += 4)
      gb.push_back({{chunk[r], chunk[r + 1], chunk[r + 2], chunk[r + 3]}});
  std::sort(gb.begin(), gb.end());
  gb.erase(std::unique(gb.begin(), gb.end()), gb.end());
  AssertThrow(gb.size() == 2 * (ny + 1), ExcInternalError());
  for (const auto &e : gb)
    {
      extra.push_back(types::global_dof_index(e[2]));
      extra.push_back(types::global_dof_index(e[3]));
    }
  dofs.add_ghost_indices(extra);

  std::vector<double>       density(dofs.active_cells.size(), 7861.);
  std::vector<unsigned int> law_of_cell(dofs.active_cells.size(), 0);
  Materials::SteelParameters steel;
  steel.model = "elastic";
  Materials::CeramicParameters ceramic;
  ceramic.model = "isotropic";
  Materials::LawTable laws(steel, ceramic);
  Physics::BulkForce  bulk;
  bulk.reinit(dofs, laws, law_of_cell);

  Physics::VectorType u, v, f, a, mass;
  for (auto *x : {&u, &v, &f, &a, &mass})
    dofs.initialize_vector(*x);
  Physics::assemble_lumped_mass(dofs, density, mass);
  mass.update_ghost_values();
  Physics::ContactParameters prm;
  contact.reinit(dofs, prm, mass);

  const unsigned int n_owned = dofs.locally_owned.n_elements();
  std::vector<int>   component(n_owned, -1);
  for (unsigned int k = 0; k < dofs.active_cells.size(); ++k)
    for (unsigned int n = 0; n < 4; ++n)
      for (unsigned int c = 0; c < 2; ++c)
        {
          const unsigned int i = dofs.index(k, n, c);
          if (i < n_owned)
            component[i] = c;
          if (dofs.active_cells[k]->material_id() == 1 && c == 1)
            v.local_element(i) = -v0;
        }
  // Mean y velocity of a body from the lumped momentum.
  std::vector<int> body(n_owned, -1);
  for (unsigned int k = 0; k < dofs.active_cells.size(); ++k)
    for (unsigned int n = 0; n < 4; ++n)
      if (dofs.index(k, n, 1) < n_owned)
        body[dofs.index(k, n, 1)] = dofs.active_cells[k]->material_id();
  const auto momentum_y = [&](const int b, double &mass_of_body) {
    double p = 0, m = 0;
    for (unsigned int i = 0; i < n_owned; ++i)
      if (component[i] == 1 && (b < 0 || body[i] == b))
        {
          p += mass.local_element(i) * v.local_element(i);
          m += mass.local_element(i);
        }
    mass_of_body = Utilities::MPI::sum(m, comm);
    return Utilities::MPI::sum(p, comm);
  };

  const double E = 214.3e9, nu = 0.299, rho = 7861.;
  const double c1 =
    std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho);
  const double dt = 3e-11;

  std::vector<unsigned int> gb_local;
  for (const auto &e : gb)
    for (unsigned int c = 0; c < 2; ++c)
      gb_local.push_back(dofs.local_index(types::global_dof_index(e[2 + c])));
  double       stored = 0;
  const auto   accelerations = [&]() {
    f = 0;
    stored = Utilities::MPI::sum(bulk.add_internal_forces(u, f, dt).stored_energy,
                                 comm);
    bulk.commit_state();
    f.compress(VectorOperation::add);
    for (unsigned int i = 0; i < n_owned; ++i)
      a.local_element(i) =
        mass.local_element(i) > 0 ? f.local_element(i) / mass.local_element(i) : 0.;
    // Rigid tie of the grain-boundary pairs: one acceleration per pair.
    f.update_ghost_values();
    for (unsigned int p = 0; p < gb_local.size(); p += 4)
      for (unsigned int c = 0; c < 2; ++c)
        {
          const unsigned int i = gb_local[p + c], j = gb_local[p + 2 + c];
          const double       acc = (f.local_element(i) + f.local_element(j)) /
                             (mass.local_element(i) + mass.local_element(j));
          for (const unsigned int k : {i, j})
            if (k < n_owned)
              a.local_element(k) = acc;
        }
  };

  double       M;
  const double P0 = momentum_y(-1, M);
  double       E0 = 0;
  for (unsigned int i = 0; i < n_owned; ++i)
    E0 += 0.5 * mass.local_element(i) * v.local_element(i) * v.local_element(i);
  E0 = Utilities::MPI::sum(E0, comm);

  const unsigned int n_expected = std::floor(g / (v0 * dt)) + 1;
  const double       duration   = 2 * H / c1;
  const unsigned int n_steps    = n_expected + std::ceil(1.3 * duration / dt);
  unsigned int       first_contact = 0;
  double             worst_momentum = 0, worst_penetration = 0;
  double             sum_sigma = 0;
  unsigned int       n_sigma = 0;
  bool               exceeded = false, flyer_zero = true;
  u.update_ghost_values();
  accelerations();
  for (unsigned int n = 1; n <= n_steps; ++n)
    {
      for (unsigned int i = 0; i < n_owned; ++i)
        {
          v.local_element(i) += 0.5 * dt * a.local_element(i);
          u.local_element(i) += dt * v.local_element(i);
        }
      contact.correct(u, v, f, dt);
      accelerations();
      for (unsigned int i = 0; i < n_owned; ++i)
        v.local_element(i) += 0.5 * dt * a.local_element(i);

      const auto measures = contact.measure(u);
      if (first_contact == 0 && contact.result().n_contacts > 0)
        first_contact = n;
      worst_penetration =
        std::max(worst_penetration, contact.result().max_penetration);
      exceeded = exceeded || contact.penetration_exceeded(1e-6 * h);
      flyer_zero = flyer_zero && measures[1].normal_traction == 0. &&
                   measures[1].contact_area_fraction == 0.;
      double m;
      worst_momentum =
        std::max(worst_momentum, std::abs(momentum_y(-1, m) - P0) / std::abs(P0));
      const double t_rel = (n - n_expected) * dt / duration;
      if (t_rel > 0.2 && t_rel < 0.8)
        {
          sum_sigma += measures[0].normal_traction;
          ++n_sigma;
        }
    }
  const auto   measures = contact.measure(u);
  double       M_lower, M_upper;
  const double v_lower = momentum_y(0, M_lower) / M_lower;
  const double v_upper = momentum_y(1, M_upper) / M_upper;
  double       Ek      = 0;
  for (unsigned int i = 0; i < n_owned; ++i)
    Ek += 0.5 * mass.local_element(i) * v.local_element(i) * v.local_element(i);
  Ek                = Utilities::MPI::sum(Ek, comm);
  const double sigma = sum_sigma / n_sigma / (rho * c1 * v0 / 2);

  deallog << "kernel nodes " << contact.n_nodes()
          << " (4 target, 4 specimen: one of them the 2 vertices at x = L/2)"
          << std::endl;
  deallog << "first contact at step floor(g/(v0 dt)) + 1 = " << n_expected
          << ": " << (first_contact == n_expected) << std::endl;
  deallog << "momentum conserved to 1e-12: " << (worst_momentum < 1e-12)
          << std::endl;
  deallog << "penetration <= 1e-6 h every step: "
          << (worst_penetration <= 1e-6 * h && !exceeded) << std::endl;
  deallog << "mean sigma_n / (rho c1 v0 / 2) = " << sigma
          << ", within 2 %: " << (std::abs(sigma - 1) < 0.02) << std::endl;
  deallog << "after release: v_lower / -v0 = " << -v_lower / v0
          << ", |v_upper| / v0 < 0.03: " << (std::abs(v_upper) / v0 < 0.03)
          << ", no contact: " << (measures[0].contact_area_fraction == 0.)
          << std::endl;
  deallog << "inactive interface '" << contact.interfaces()[1].name
          << "' reports zeros: " << flyer_zero << std::endl;
  const double loss = contact.loss(comm); // collective
  if (Utilities::MPI::this_mpi_process(comm) == 0)
    std::cout << "worst momentum " << worst_momentum << " penetration "
              << worst_penetration << " sigma ratio " << sigma << " v_lower "
              << v_lower << " v_upper " << v_upper << " (Ek+Es)/E0 "
              << (Ek + stored) / E0 << " contact work / E0 "
              << contact.work() / E0 << " loss / E0 "
              << loss / E0 << std::endl;
}
