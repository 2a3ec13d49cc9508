// Heat across interfaces (Physics::GrainBoundaryConduction,
// Physics::ContactConduction) against the 1-D closed forms of two
// half-spaces brought together at t = 0 (Carslaw & Jaeger, Conduction of
// Heat in Solids, 1959, Secs. 2.15 and 2.7), with the bulk conduction of
// Physics::HeatConduction (lumped, explicit, 0.5 x the stable step).
//
// (a) Intact grain boundary, perfect conductance: the two-grain periodic
// polycrystal of test_meshes.h (grain A = [0, 5] u [15, 20] um at T1 = 393 K
// with steel's Table 3 data, grain B = [5, 15] um at T2 = 293 K with the
// ceramic's: rho = 3980 kg/m^3, c = 880 J/kg/K, k = 26 W/m/K), refined to
// 0.3125 um cells, t = 0.1 us (2 sqrt(kappa t) <= 2.0 um, so the boundary
// 10 um away and the far ends do not matter). Analytic, x from the
// boundary at 5 um:
//   T = T_i + (T_side - T_i) erf(|x| / (2 sqrt(kappa_side t))),
//   T_i = (e1 T1 + e2 T2) / (e1 + e2),  e = sqrt(k rho c).
// (b) Contact interface in full contact, finite conductance h = 1e7
// W/(m^2 K), steel on steel: a target (y < 20 um, T1) and a specimen
// (y > 20 um, T2) of the stack mesh with a contact target interface,
// 0.5 um cells, t = 0.4 us. The contact is closed every step by pushing
// the specimen down at 1 m/s through ContactInterfaces::correct() (the
// kernel's contacts are the conduction links). Each body is a half-space
// cooled / heated through H = 2h/k towards the mean T_m (the interface's
// symmetry plane), theta = T - T_m, theta0 = (T1 - T2)/2 on the target:
//   theta/theta0 = erf(xi) + exp(H x + H^2 kappa t) erfc(xi + H sqrt(kappa t)),
//   xi = x / (2 sqrt(kappa t)).
// (a') The same boundary with a finite conductance h = 1e7 W/(m^2 K),
// steel in both grains: the Robin solution of (b) below. (a'') Perfect,
// every facet marked failed: nothing crosses, both sides keep T1, T2.
// Printed: computed and analytic temperatures at the interface and a few
// distances on both sides, with the error relative to the initial jump
// T1 - T2, and the relative change of the heat content (round-off); (b)
// with the kernel's symmetric passes (each node a slave once) and with one
// pass (one surface's nodes slaves, the other's halves through their
// masters' links), which must agree. The
// same on 1 and 2 ranks (partners on the other rank, contact redundant).
#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria.h>

#include <grainshear/geometry/stack.h>
#include <grainshear/physics/cohesive_force.h>
#include <grainshear/physics/contact_conduction.h>
#include <grainshear/physics/contact_interfaces.h>
#include <grainshear/physics/grain_boundary_conduction.h>
#include <grainshear/physics/heat_conduction.h>
#include <grainshear/physics/lumped_mass.h>

#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>

#include "test_meshes.h"
#include "tests.h"

using namespace dealii;
using namespace GrainShear;

namespace
{
  const double T1 = 393., T2 = 293.;

  /// Temperature at the node at reference point @p p of the cells with
  /// @p in_side (global: max over ranks; −∞ if none).
  template <typename Predicate>
  double
  nodal_value(const Physics::DofTables &dofs,
              const Physics::VectorType &T,
              const Point<2>           &p,
              const Predicate          &in_side)
  {
    double value = -std::numeric_limits<double>::infinity();
    for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
      if (in_side(dofs.active_cells[c]))
        for (unsigned int a = 0; a < 4; ++a)
          if (dofs.active_cells[c]->vertex(a).distance(p) < 1e-12)
            value = T.local_element(dofs.index(c, a));
    return Utilities::MPI::max(value, MPI_COMM_WORLD);
  }

  void
  print_row(const std::string &where, const double computed, const double analytic)
  {
    std::ostringstream line;
    line << std::setprecision(4) << where << ": T = " << computed
         << " K, analytic " << analytic << " K, error / (T1 - T2) = "
         << std::setprecision(2) << std::abs(computed - analytic) / (T1 - T2);
    deallog << line.str() << std::endl;
  }

  double
  content(const Physics::HeatConduction &heat, const Physics::VectorType &T)
  {
    return Utilities::MPI::sum(heat.heat_content(T, 0.), MPI_COMM_WORLD);
  }

  /// Carslaw-Jaeger: a half-space at theta0 cooled through H towards 0,
  /// theta/theta0 at depth x after t.
  double
  robin(const double x, const double H, const double kappa, const double t)
  {
    const double root = std::sqrt(kappa * t), xi = x / (2 * root);
    return std::erf(xi) + std::exp(H * x + H * H * kappa * t) * std::erfc(xi + H * root);
  }

  /// (a) perfect: steel and ceramic, erfc; (a') finite h: steel on both
  /// sides, Robin; (a'') perfect with every facet failed: no conduction.
  void
  grain_boundary(const double h, const bool failed)
  {
    const bool perfect = h < 0;
    deallog << "(a) intact grain boundary, "
            << (perfect ? std::string("perfect conductance") :
                          "conductance h = 1e7 W/(m^2 K)")
            << (failed ? ", every facet failed" : "") << std::endl;
    parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
    const GrainShearTests::TwoGrains two = GrainShearTests::make_two_grains(tria);
    tria.refine_global(2);
    const auto &grain = two.mesh.grain_of_cell;
    const auto  weld  = [&](const DoFHandler<2>::cell_iterator &a,
                          const DoFHandler<2>::cell_iterator &b) {
      return grain[a->index()] == grain[b->index()];
    };
    Physics::DofTables dofs(tria, 2), temperature_dofs(tria, 1);
    dofs.reinit(weld);
    temperature_dofs.reinit(weld);
    Physics::CohesiveForce cohesive;
    dofs.add_ghost_indices(cohesive.collect(dofs, grain));

    Physics::GrainBoundaryConduction conduction;
    temperature_dofs.add_ghost_indices(conduction.collect(cohesive, 2, temperature_dofs, h));

    // Grain A steel; grain B the ceramic (perfect) or steel too (finite h).
    const double rho_c[2] = {7861. * 477., perfect ? 3980. * 880. : 7861. * 477.},
                 k[2]     = {38., perfect ? 26. : 38.};
    const unsigned int n = temperature_dofs.active_cells.size();
    std::vector<double> capacity_of(n), conductivity_of(n);
    std::vector<unsigned int> side_of(n); // 0: grain A, 1: grain B
    for (unsigned int c = 0; c < n; ++c)
      {
        const double x = temperature_dofs.active_cells[c]->center()[0];
        side_of[c]         = (x > 5e-6 && x < 15e-6) ? 1 : 0;
        capacity_of[c]     = rho_c[side_of[c]];
        conductivity_of[c] = k[side_of[c]];
      }
    Physics::HeatConduction heat;
    heat.reinit(temperature_dofs, capacity_of, conductivity_of);
    Physics::VectorType capacity(heat.capacity), T, Q, P;
    capacity.update_ghost_values();
    conduction.reinit(temperature_dofs, capacity);
    if (failed)
      {
        const auto ids = cohesive.local_facet_ids();
        conduction.mark_failed(std::vector<std::uint64_t>(ids.begin(), ids.end()));
      }
    const auto stats = conduction.statistics();
    deallog << "points " << stats.n_points << ", clusters " << stats.n_clusters
            << ", uncoupled " << stats.n_uncoupled << ", failed facets "
            << stats.n_failed << std::endl;
    if (!perfect)
      std::cout << "(a') bulk step " << heat.stable_time_step() << " s, links "
                << 2. / conduction.eigenvalue_bound() << " s" << std::endl;

    temperature_dofs.initialize_vector(T);
    temperature_dofs.initialize_vector(Q);
    temperature_dofs.initialize_vector(P);
    for (unsigned int c = 0; c < n; ++c)
      for (unsigned int a = 0; a < 4; ++a)
        T.local_element(temperature_dofs.index(c, a)) = side_of[c] == 0 ? T1 : T2;
    T.update_ghost_values();
    const double content0 = content(heat, T);

    const double end = 0.1e-6,
                 dt  = 0.5 * 2. / (2. / heat.stable_time_step() + conduction.eigenvalue_bound());
    double t = 0;
    while (t < end - 1e-3 * dt)
      {
        const double step = std::min(dt, end - t);
        P = 0.;
        P.zero_out_ghost_values();
        conduction.add_power(T, P);
        P.compress(VectorOperation::add);
        heat.advance(step, Q, P, T);
        conduction.equalize(T);
        t += step;
      }

    const double e[2] = {std::sqrt(k[0] * rho_c[0]), std::sqrt(k[1] * rho_c[1])};
    const double Ti   = (e[0] * T1 + e[1] * T2) / (e[0] + e[1]);
    const double y    = 5e-6;
    const auto   analytic = [&](const unsigned int s, const double d) {
      const double T_side = s == 0 ? T1 : T2;
      if (failed)
        return T_side;
      if (perfect)
        return Ti + (T_side - Ti) * std::erf(d / (2 * std::sqrt(k[s] / rho_c[s] * t)));
      return 0.5 * (T1 + T2) +
             0.5 * (T_side - (s == 0 ? T2 : T1)) * robin(d, 2 * h / k[s], k[s] / rho_c[s], t);
    };
    const auto on_side = [&](const unsigned int s) {
      return [&, s](const DoFHandler<2>::active_cell_iterator &cell) {
        const double x = cell->center()[0];
        return ((x > 5e-6 && x < 15e-6) ? 1u : 0u) == s;
      };
    };
    for (const double d : {0., 0.625e-6, 1.25e-6, 2.5e-6})
      for (unsigned int s = 0; s < 2; ++s)
        {
          std::ostringstream where;
          where << (s == 0 ? "grain A, " : "grain B, ") << 1e6 * d << " um";
          print_row(where.str(),
                    nodal_value(temperature_dofs,
                                T,
                                Point<2>(5e-6 + (s == 0 ? -d : d), y),
                                on_side(s)),
                    analytic(s, d));
        }
    const double change = content(heat, T) / content0 - 1.;
    deallog << "heat content change relative below 1e-13: "
            << (std::abs(change) < 1e-13) << std::endl;
    std::cout << "(a) heat content change " << change << std::endl;
  }

  void
  contact_with_conductance(const bool symmetric)
  {
    deallog << "(b) contact interface, conductance h = 1e7 W/(m^2 K), "
            << (symmetric ? "symmetric passes" : "one pass") << std::endl;
    Geometry::StackParameters stack;
    stack.width_um            = 2;
    stack.specimen_height_um  = 20;
    stack.anvil_height_um     = 20;
    stack.element_size_um     = 0.5;
    stack.max_element_size_um = 0.5;
    stack.with_flyer          = false;
    stack.target_interface    = "contact";
    parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
    Geometry::make_stack_mesh(tria, stack);
    Physics::DofTables dofs(tria, 2), temperature_dofs(tria, 1);
    dofs.reinit();
    temperature_dofs.reinit();
    Physics::check_matching_numbering(dofs, temperature_dofs);
    Physics::ContactInterfaces contact;
    dofs.add_ghost_indices(contact.collect(dofs,
                                           {{"target",
                                             Geometry::BoundaryId::target_top,
                                             Geometry::BoundaryId::specimen_bottom}},
                                           2e-6));
    temperature_dofs.add_ghost_indices(Physics::ContactConduction::ghost_dofs(contact, 2));

    const double rho = 7861., c = 477., k = 38., kappa = k / (rho * c), h = 1e7;
    Physics::VectorType mass, u, v, f;
    Physics::assemble_lumped_mass(dofs, std::vector<double>(dofs.active_cells.size(), rho), mass);
    mass.update_ghost_values();
    Physics::ContactParameters contact_parameters;
    contact_parameters.symmetric = symmetric;
    contact.reinit(dofs, contact_parameters, mass);
    dofs.initialize_vector(u);
    dofs.initialize_vector(v);
    dofs.initialize_vector(f);

    const unsigned int n = temperature_dofs.active_cells.size();
    Physics::HeatConduction heat;
    heat.reinit(temperature_dofs, std::vector<double>(n, rho * c), std::vector<double>(n, k));
    Physics::VectorType capacity(heat.capacity), T, Q, P;
    capacity.update_ghost_values();
    Physics::ContactConduction conduction;
    conduction.reinit(temperature_dofs, contact, 2, capacity, h);
    const double dt_heat = 2. / (2. / heat.stable_time_step() + conduction.eigenvalue_bound());
    deallog << "stable step of the contact links above the bulk's: "
            << (2. / conduction.eigenvalue_bound() > heat.stable_time_step()) << std::endl;
    std::cout << "(b) bulk step " << heat.stable_time_step() << " s, links "
              << 2. / conduction.eigenvalue_bound() << " s" << std::endl;

    temperature_dofs.initialize_vector(T);
    temperature_dofs.initialize_vector(Q);
    temperature_dofs.initialize_vector(P);
    const auto is_target = [](const DoFHandler<2>::active_cell_iterator &cell) {
      return cell->material_id() == Geometry::Body::target;
    };
    const auto is_specimen = [](const DoFHandler<2>::active_cell_iterator &cell) {
      return cell->material_id() == Geometry::Body::specimen;
    };
    for (unsigned int k_c = 0; k_c < n; ++k_c)
      for (unsigned int a = 0; a < 4; ++a)
        T.local_element(temperature_dofs.index(k_c, a)) =
          is_target(temperature_dofs.active_cells[k_c]) ? T1 : T2;
    T.update_ghost_values();
    const double content0 = content(heat, T);

    // The push that keeps the contact closed: the specimen at −1 m/s over a
    // mechanical step of 0.1 ns, from the reference configuration each time.
    const double dt_contact = 1e-10;
    const auto   push = [&]() {
      for (unsigned int k_c = 0; k_c < dofs.active_cells.size(); ++k_c)
        for (unsigned int a = 0; a < 4; ++a)
          {
            const bool   moving = is_specimen(dofs.active_cells[k_c]);
            const unsigned int iy = dofs.index(k_c, a, 1), ix = dofs.index(k_c, a, 0);
            if (iy < v.locally_owned_size())
              {
                v.local_element(iy) = moving ? -1. : 0.;
                u.local_element(iy) = dt_contact * v.local_element(iy);
              }
            if (ix < v.locally_owned_size())
              v.local_element(ix) = u.local_element(ix) = 0.;
          }
      contact.correct(u, v, f, dt_contact);
    };

    const double end = 0.4e-6, dt = 0.5 * dt_heat;
    double       t   = 0;
    // Symmetric passes: the reverse pass finds what the first left at
    // round-off depth, so 4 to 8 links (rank-dependent); one pass: 4.
    unsigned int fewest_links = std::numeric_limits<unsigned int>::max(),
                 most_links   = 0;
    while (t < end - 1e-3 * dt)
      {
        const double step = std::min(dt, end - t);
        push();
        fewest_links = std::min<unsigned int>(fewest_links, contact.result().links.size());
        most_links   = std::max<unsigned int>(most_links, contact.result().links.size());
        P = 0.;
        conduction.add_power(contact.result(), T, P);
        heat.advance(step, Q, P, T);
        t += step;
      }
    deallog << "every step 4 to " << (symmetric ? 8 : 4)
            << " contact links (4 nodes per surface): "
            << (fewest_links >= 4 && most_links <= (symmetric ? 8u : 4u)) << std::endl;

    const double Tm = 0.5 * (T1 + T2), theta0 = 0.5 * (T1 - T2), H = 2 * h / k;
    for (const double d : {0., 1e-6, 2e-6, 4e-6})
      for (unsigned int s = 0; s < 2; ++s)
        {
          const double analytic = Tm + (s == 0 ? 1. : -1.) * theta0 * robin(d, H, kappa, t);
          std::ostringstream where;
          where << (s == 0 ? "target, " : "specimen, ") << 1e6 * d << " um";
          print_row(where.str(),
                    nodal_value(temperature_dofs,
                                T,
                                Point<2>(1e-6, 20e-6 + (s == 0 ? -d : d)),
                                s == 0 ? std::function<bool(const DoFHandler<2>::active_cell_iterator &)>(is_target) :
                                         std::function<bool(const DoFHandler<2>::active_cell_iterator &)>(is_specimen)),
                    analytic);
        }
    const double change = content(heat, T) / content0 - 1.;
    deallog << "heat content change relative below 1e-13: "
            << (std::abs(change) < 1e-13) << std::endl;
    std::cout << "(b) heat content change " << change << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog();
  grain_boundary(Physics::GrainBoundaryConduction::perfect, false);
  grain_boundary(1e7, false);
  grain_boundary(Physics::GrainBoundaryConduction::perfect, true);
  contact_with_conductance(true);
  contact_with_conductance(false);
  deallog << "OK" << std::endl;
}
