// Crack faces (Physics::CrackFaceContact): two grains whose boundary has
// failed slide past each other under compression by more than three facet
// lengths. Bicrystal bar periodic in x: grain 0 = [0, 2] x [0, 1] um, grain
// 1 = [0, 2] x [1, 2] um, each with its own vertices, 8 x 4 cells of
// h = 0.25 um per grain (8 facets of h on the boundary y = 1 um, which
// crosses x = 0/L), isotropic ceramic (E = 380 GPa, nu = 0.22, rho = 3980,
// P-wave modulus M = 433.8 GPa, G = 155.7 GPa), intrinsic cohesive law of
// negligible strength (T_max = 10 MPa, K_IC = 0.01 MPa m^1/2, k0 =
// 1e3 GPa/um: every facet fails within 100 steps of shear). The bottom face
// is held, the top face driven at (V_t, -V_n) = (50, -2) m/s ramped over
// t_r = 2 ns, to 25 ns: the top grain slides by about V_t (t - t_r/2) =
// 1.2 um = 4.8 facets, crossing the periodic boundary, pressed on the other
// by a strain V_n (t - t_r/2)/(2H) of up to 2.4 % (10 GPa). Explicit central
// differences, Delta t = 0.5 x 2/sqrt(w_bulk^2 + w_coh^2), the correction
// after the prediction as in the time loop. References and checks:
// (1) Impenetrability: the penetration of every boundary node of one grain
//     below the current boundary polyline of the other (a geometric measure
//     of the test's own, not the kernel's), sampled every 10 steps once all
//     facets have failed, below 1e-4 h (the kernel's tolerance is 1e-6 of
//     the shortest segment, but the crack faces keep a step's initial
//     depth; measured 1.7e-5 h with friction, 5e-5 h on the kinks of (7)).
// (2) Work: frictionless contact never does positive work (the kernel's
//     design, doc/contact_kernel.md): the accumulated crack-contact work is
//     at most 1e-8 of the drive work W_d at every sample on the flat
//     boundary, 1e-5 on the kinked one of (7) (0 up to the sweeps'
//     convergence: Gauss-Seidel residuals of 1e-9 h times impulses of
//     sigma h dt allow 5e-5 W_d over the run; measured <= 0 here, 4e-6 in
//     (7), where the crack faces keep the depth a step begins with instead
//     of shifting it out, ContactParameters::position_correction), and
//     above -1e-6 W_d at the end (a frictionless persistent
//     contact dissipates nothing). W_d = the
//     driven nodes' kinetic energy minus the work of the internal forces on
//     them (trapezoidal), their velocities being set exactly.
// (3) Sliding: mean x displacement of grain 1's boundary nodes minus that
//     of grain 0's, over h: above 3 (reference V_t (t - t_r/2)/h = 4.8).
// (4) The same output on 1 and 2 ranks (the grains are then on different
//     ranks: every contact is across the partition).
// (5) The check (1) can fail: with the failed points' forces removed but the
//     correction skipped (the feature broken) the top grain sinks into the
//     bottom one by the imposed shortening V_n (t - t_r/2) = 0.192 h (above
//     the Penetration stop 0.1 h). Crack face contact = false (the failed
//     points keep the penalty on their original node pair): on this flat
//     boundary the original pairs stay on one straight line however far they
//     slide, so the penalty holds too, with its compliance sigma/k_n =
//     0.035 h (printed; the case it cannot hold, a kinked boundary, is
//     doc/cohesive.md's).
// (6) Coulomb mu = 0.3 on the crack faces: the dissipation -W_crack against
//     mu W V_t int sigma_n dt with the quasi-static sigma_n = M V_n (t -
//     t_r/2)/(2H), within 5 % (the elastic shear compliance lowers the slip
//     rate by mu M V_n/G = 3 % of V_t; measured 0.992); less sliding.
// (7) A kinked boundary: the same bar with the boundary a triangle wave of
//     amplitude 0.02 um (kinks at x = 0 and W/2, facets at 2.3 deg), the
//     top sliding over 2.4 of its 4-facet flanks. With the contact: (1),
//     (2) (the faces riding over the kinks now lose 1e-3 W_d, printed) and
//     (3). With Crack face contact = false the
//     original pairs push along the lines of their facets only, and the
//     faces that meet past a kink have no pair: the penetration exceeds
//     the Penetration stop 0.1 h and 3 x the penalty's compliance of the
//     flat case (measured 0.139 h): the failure this class removes.
// (8) Energy: E_kin - E_half-kick + E_bulk + psi_coh + D_coh + L_crack -
//     W_d (L_crack the energy the crack contact removed), E_half-kick =
//     sum 1/2 m |dv|^2 of the last half kick as the nodes keep it (after the
//     projection; 1/8 dt^2 f^2/m without it)
//     (as the time loop counts it, doc/contact_kernel.md), within 1e-5 W_d
//     in every variant (measured <= 3e-6). Without that term the contact
//     runs show +2 % of W_d: the half kick 1/2 dt f/m (about 80 m/s here)
//     that the nodes pressed into contact carry at the full step.
// (9) With the end-of-step velocity projection (Physics/Contact/Velocity
//     projection, the time loop's default), printed with the checks that
//     hold: penetration, sliding, balance within 1e-4 W_d. Measured, to
//     know: on the zigzag its frictionless work is positive (largest
//     +2.6e-4 W_d, where the correction alone stays <= 4e-6), and the
//     Coulomb dissipation of (6) is 0.936 of the reference (0.992 without).
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_tools.h>

#include <grainshear/geometry/grain_boundaries.h>
#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/stack.h>
#include <grainshear/materials/law_table.h>
#include <grainshear/physics/bulk_force.h>
#include <grainshear/physics/cohesive_force.h>
#include <grainshear/physics/crack_face_contact.h>
#include <grainshear/physics/lumped_mass.h>

#include <algorithm>
#include <map>

#include "test_meshes.h"
#include "tests.h"

using namespace dealii;
using namespace GrainShear;

namespace
{
  constexpr double W = 2e-6, H = 1e-6, h = 0.25e-6;

  /// The bar; with @p zigzag > 0 the boundary is the triangle wave
  /// y = H + zigzag (1 - 4 |x/W - 1/2|) (kinks at x = 0 and W/2), the
  /// vertices shifted by it times (1 - |y - H|/H).
  void
  make_bicrystal(parallel::distributed::Triangulation<2> &tria,
                 std::vector<unsigned int>               &grain,
                 const double                             zigzag)
  {
    std::vector<Point<2>>    vertices;
    std::vector<CellData<2>> cells;
    GrainShearTests::add_block(vertices, cells, 0, W, 8, 0, H, 4, Geometry::Body::specimen);
    GrainShearTests::add_block(vertices, cells, 0, W, 8, H, 2 * H, 4, Geometry::Body::specimen);
    for (auto &X : vertices)
      X[1] += zigzag * (1 - 4 * std::abs(X[0] / W - 0.5)) *
              (1 - std::abs(X[1] - H) / H);
    tria.create_triangulation(vertices, cells, SubCellData());
    grain.assign(tria.n_cells(0), 0);
    for (const auto &cell : tria.cell_iterators_on_level(0))
      {
        grain[cell->index()] = cell->center()[1] > H ? 1 : 0; // |zigzag| << h/2
        for (const unsigned int f : cell->face_indices())
          if (cell->at_boundary(f))
            {
              const Point<2> c = cell->face(f)->center();
              cell->face(f)->set_boundary_id(
                c[0] < 1e-12         ? Geometry::BoundaryId::left :
                c[0] > W - 1e-12     ? Geometry::BoundaryId::right :
                c[1] < 1e-12         ? Geometry::BoundaryId::bottom :
                c[1] > 2 * H - 1e-12 ? Geometry::BoundaryId::top :
                                       Geometry::grain_boundary_id);
            }
      }
    std::vector<GridTools::PeriodicFacePair<Triangulation<2>::cell_iterator>> periodic;
    GridTools::collect_periodic_faces(
      tria, Geometry::BoundaryId::left, Geometry::BoundaryId::right, 0, periodic);
    tria.add_periodicity(periodic);
  }

  enum class Variant
  {
    contact,   ///< Crack face contact = true
    broken,    ///< failed points free, correction skipped
    pair_only, ///< Crack face contact = false: the original pair's penalty
  };

  struct Figures
  {
    double penetration = 0, sliding = 0, work = 0, loss = 0, drive = 0,
           balance = 0, largest_work = -1e300;
    unsigned int failed = 0, steps = 0;
  };

  Figures
  run(const Variant variant,
      const double  mu,
      const double  zigzag     = 0,
      const bool    projection = false)
  {
    const MPI_Comm                          comm = MPI_COMM_WORLD;
    parallel::distributed::Triangulation<2> tria(comm);
    std::vector<unsigned int>               grain;
    make_bicrystal(tria, grain, zigzag);
    Physics::DofTables dofs(tria, 2);
    dofs.reinit([&](const DoFHandler<2>::cell_iterator &a,
                    const DoFHandler<2>::cell_iterator &b) {
      return grain[a->index()] == grain[b->index()];
    });
    Physics::CohesiveForce cohesive;
    dofs.add_ghost_indices(cohesive.collect(dofs, grain));
    Materials::CohesiveTriangular::Parameters law;
    law.initial_stiffness    = 1e18; // 1e3 GPa/um
    law.friction_coefficient = mu;
    Materials::FacetStrengthSampler::Parameters strength;
    strength.distribution       = Materials::FacetStrengthSampler::Distribution::fixed;
    strength.max_traction       = 1e7;
    strength.fracture_toughness = 1e4;
    cohesive.reinit(dofs, law, strength);
    const bool with_crack = variant != Variant::pair_only;
    cohesive.set_failed_points_free(with_crack);
    Physics::CrackFaceContact crack;
    crack.collect(cohesive, W, comm);

    Materials::SteelParameters   steel;
    Materials::CeramicParameters ceramic;
    ceramic.model = "isotropic";
    Materials::LawTable       laws(steel, ceramic);
    const unsigned int        n = dofs.active_cells.size();
    std::vector<unsigned int> law_of_cell(n, laws.law_index(true, 0));
    std::vector<double>       density(n, laws.law(law_of_cell[0]).density());
    Physics::BulkForce        bulk;
    bulk.reinit(dofs, laws, law_of_cell);
    Physics::VectorType mass, u, v, f;
    Physics::assemble_lumped_mass(dofs, density, mass);
    mass.update_ghost_values();
    for (auto *x : {&u, &v, &f})
      dofs.initialize_vector(*x);
    Physics::ContactParameters contact;
    contact.friction_coefficient = mu;
    contact.velocity_projection  = projection;
    crack.reinit(dofs, contact, mass);

    const double c1      = laws.law(law_of_cell[0]).max_wave_speed();
    const double omega_b = 2 * c1 / h;
    const double omega_c2 =
      cohesive.stiffness_limit(mass, h, ceramic.youngs_modulus_GPa * 1e9).omega_squared;
    const double dt = 0.5 * 2 / std::sqrt(omega_b * omega_b + omega_c2);

    // Per owned DoF: component, driven face (-1 bottom, +1 top, 0 none),
    // and the owned boundary nodes of each grain (reference x, local x/y).
    const unsigned int n_owned = u.locally_owned_size();
    std::vector<int>   component(n_owned, -1), face(n_owned, 0);
    struct BoundaryNode
    {
      unsigned int grain;
      double       X, Y;
      unsigned int ix, iy;
    };
    std::map<std::pair<unsigned int, unsigned int>, BoundaryNode> boundary;
    for (unsigned int k = 0; k < n; ++k)
      for (unsigned int a = 0; a < 4; ++a)
        {
          const Point<2>     X  = dofs.active_cells[k]->vertex(a);
          const unsigned int ix = dofs.index(k, a, 0), iy = dofs.index(k, a, 1);
          if (ix >= n_owned)
            continue;
          component[ix] = 0;
          component[iy] = 1;
          const int side = X[1] < 1e-12 ? -1 : (X[1] > 2 * H - 1e-12 ? 1 : 0);
          face[ix] = face[iy] = side;
          const unsigned int g = grain[Geometry::coarse_cell_index(dofs.active_cells[k])];
          if (std::abs(X[1] - H - zigzag * (1 - 4 * std::abs(X[0] / W - 0.5))) < 1e-12)
            boundary[{g, ix}] = {g, X[0] >= W - 1e-12 ? 0. : X[0], X[1], ix, iy};
        }

    const double V_t = 50, V_n = 2, t_ramp = 2e-9, t_end = 25e-9;
    const auto   drive = [&](const double t) {
      const double r = std::min(t / t_ramp, 1.);
      for (unsigned int i = 0; i < n_owned; ++i)
        if (face[i] != 0 && mass.local_element(i) > 0)
          v.local_element(i) =
            face[i] < 0 ? 0. : r * (component[i] == 0 ? V_t : -V_n);
    };
    // Work of the internal forces on the driven DoFs over the step,
    // trapezoidal: the drive's work is the driven nodes' kinetic energy
    // minus it (their velocities, ramped linearly, are set exactly).
    std::vector<double> du(n_owned, 0.);
    // The second half kick as the nodes keep it (after the projection).
    std::vector<double> v_before_kick(n_owned, 0.), last_kick(n_owned, 0.);
    const auto          force_work = [&]() {
      double w = 0;
      for (unsigned int i = 0; i < n_owned; ++i)
        if (face[i] != 0)
          w += 0.5 * f.local_element(i) * du[i];
      return w;
    };
    double stored = 0;
    Physics::CohesiveForce::Sums sums;
    const auto forces = [&]() {
      u.update_ghost_values();
      std::fill(f.begin(),
                f.begin() + f.locally_owned_size() +
                  f.get_partitioner()->n_ghost_indices(),
                0.);
      stored = bulk.add_internal_forces(u, f, dt).stored_energy;
      sums   = cohesive.add_forces(u, f);
      f.compress(VectorOperation::add);
      bulk.commit_state();
      cohesive.commit_state();
    };
    const auto kick = [&]() {
      for (unsigned int i = 0; i < n_owned; ++i)
        if (mass.local_element(i) > 0)
          v.local_element(i) += 0.5 * dt * f.local_element(i) / mass.local_element(i);
    };

    // Penetration of each grain's boundary nodes below the other's
    // polyline (periodic in x; the boundary stays a graph y(x) here).
    const auto penetration = [&]() {
      std::vector<double> mine;
      for (const auto &[key, b] : boundary)
        mine.insert(mine.end(),
                    {double(b.grain), b.X, b.X + u.local_element(b.ix),
                     b.Y + u.local_element(b.iy)});
      std::vector<std::vector<std::pair<double, double>>> line(2);
      for (const auto &part : Utilities::MPI::all_gather(comm, mine))
        for (unsigned int i = 0; i < part.size(); i += 4)
          line[int(part[i])].emplace_back(part[i + 2], part[i + 3]);
      // Sort each grain's nodes by their current x (wrapped to [0, W)).
      for (auto &l : line)
        {
          for (auto &p : l)
            p.first -= W * std::floor(p.first / W);
          std::sort(l.begin(), l.end());
        }
      const auto height = [&](const std::vector<std::pair<double, double>> &l,
                              const double x) {
        for (unsigned int i = 0; i < l.size(); ++i)
          {
            auto a = l[i], b = l[(i + 1) % l.size()];
            if (i + 1 == l.size())
              b.first += W;
            double xx = x;
            if (xx < l[0].first)
              xx += W;
            if (xx >= a.first && xx <= b.first)
              return a.second + (b.second - a.second) * (xx - a.first) /
                                  (b.first - a.first);
          }
        return l[0].second;
      };
      double worst = 0;
      for (const auto &p : line[1])
        worst = std::max(worst, height(line[0], p.first) - p.second);
      for (const auto &p : line[0])
        worst = std::max(worst, p.second - height(line[1], p.first));
      return worst;
    };
    const auto sliding = [&]() {
      double local[4] = {0, 0, 0, 0};
      for (const auto &[key, b] : boundary)
        {
          local[b.grain] += u.local_element(b.ix);
          local[2 + b.grain] += 1;
        }
      double global[4];
      Utilities::MPI::sum(ArrayView<const double>(local, 4), comm, ArrayView<double>(global, 4));
      return global[1] / global[3] - global[0] / global[2];
    };

    Figures      out;
    double       injected = 0, t = 0, kernel_worst = 0;
    std::vector<std::uint64_t> failures;
    forces();
    for (; t < t_end - 0.5 * dt; ++out.steps)
      {
        kick();
        drive(t + 0.5 * dt);
        for (unsigned int i = 0; i < n_owned; ++i)
          {
            du[i] = dt * v.local_element(i);
            u.local_element(i) += du[i];
          }
        injected -= force_work();
        if (variant == Variant::contact)
          {
            u.update_ghost_values();
            v.update_ghost_values();
            failures.clear();
            cohesive.append_new_failures(failures);
            crack.correct(u, v, f, dt, failures);
            kernel_worst = std::max(kernel_worst, crack.result().max_penetration);
          }
        forces();
        injected -= force_work();
        for (unsigned int i = 0; i < n_owned; ++i)
          v_before_kick[i] = v.local_element(i);
        kick();
        drive(t + dt);
        if (variant == Variant::contact)
          crack.project_velocities(u, v, dt);
        for (unsigned int i = 0; i < n_owned; ++i)
          last_kick[i] = v.local_element(i) - v_before_kick[i];
        t += dt;
        // Penetration of crack faces: once every facet has failed (the
        // intact springs overlap by sigma/k_n before).
        if (out.steps % 10 == 0)
          {
            if (Utilities::MPI::sum(sums.n_failed, comm) == 8)
              out.penetration = std::max(out.penetration, penetration());
            double kinetic_driven = 0;
            for (unsigned int i = 0; i < n_owned; ++i)
              if (face[i] != 0)
                kinetic_driven += 0.5 * mass.local_element(i) *
                                  v.local_element(i) * v.local_element(i);
            const double wd =
              Utilities::MPI::sum(injected + kinetic_driven, comm);
            out.largest_work = std::max(out.largest_work, crack.work() / wd);

          }
      }
    // Kinetic energy less the last half kick's, as the time loop counts it
    // (the energy velocity Verlet conserves; doc/contact_kernel.md).
    double kinetic = 0;
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        kinetic += 0.5 * mass.local_element(i) * v.local_element(i) * v.local_element(i);
        if (face[i] == 0)
          kinetic -= 0.5 * mass.local_element(i) * last_kick[i] * last_kick[i];
        if (face[i] != 0)
          injected += 0.5 * mass.local_element(i) * v.local_element(i) * v.local_element(i);
      }
    std::cout << "kernel's largest penetration left / h " << kernel_worst / h
              << ", unconverged steps " << crack.n_unconverged_steps() << std::endl;
    const double local[5] = {kinetic, stored, sums.stored_energy,
                             sums.dissipated_energy + sums.friction_work, injected};
    double       global[5];
    Utilities::MPI::sum(ArrayView<const double>(local, 5), comm, ArrayView<double>(global, 5));
    out.penetration = std::max(out.penetration, penetration());
    out.sliding = sliding();
    out.work        = crack.work();
    out.loss        = crack.loss();
    out.drive       = global[4];
    out.balance = global[0] + global[1] + global[2] + global[3] + out.loss -
                  out.drive;
    out.failed = Utilities::MPI::sum(sums.n_failed, comm);
    return out;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(4);
  const auto r = [](const double x, const int digits = 3) {
    std::ostringstream s;
    s << std::setprecision(digits) << (std::abs(x) < 1e-30 ? 0. : x);
    return s.str();
  };

  const Figures a = run(Variant::contact, 0.);
  deallog << "contact, mu = 0: failed facets " << a.failed << " of 8; sliding / h "
          << r(a.sliding / h) << " (> 3: " << (a.sliding > 3 * h) << ")" << std::endl;
  deallog << "contact, mu = 0: largest penetration / h below 1e-4: "
          << (a.penetration < 1e-4 * h)
          << "; crack contact work never above 1e-8 W_d: " << (a.largest_work <= 1e-8)
          << ", at the end / W_d above -1e-6: " << (a.work > -1e-6 * a.drive)
          << std::endl;
  deallog << "contact, mu = 0: energy balance error / W_d within 1e-5: "
          << (std::abs(a.balance) < 1e-5 * a.drive) << std::endl;
  std::cout << "contact: penetration/h " << a.penetration / h << " sliding/h "
            << a.sliding / h << " work/Wd " << a.work / a.drive << " loss/Wd "
            << a.loss / a.drive << " balance/Wd " << a.balance / a.drive << " Wd "
            << a.drive << " steps " << a.steps << std::endl;

  const double sunk = 2. * (25e-9 - 1e-9); // V_n (t_end - t_ramp/2)
  const Figures b = run(Variant::broken, 0.);
  deallog << "no correction (failed points free): penetration / h "
          << r(b.penetration / h) << ", V_n (t - t_ramp/2) / h " << r(sunk / h)
          << ", above the Penetration stop 0.1: " << (b.penetration > 0.1 * h)
          << "; energy balance error / W_d within 1e-5: "
          << (std::abs(b.balance) < 1e-5 * b.drive) << std::endl;

  const Figures c = run(Variant::pair_only, 0.);
  deallog << "Crack face contact = false: penetration / h " << r(c.penetration / h, 2)
          << " (sigma/k_n of the pair penalty), sliding / h " << r(c.sliding / h)
          << "; energy balance error / W_d within 1e-5: "
          << (std::abs(c.balance) < 1e-5 * c.drive) << std::endl;

  // Coulomb dissipation, quasi-static uniaxial strain: sigma_n = M V_n
  // (t - t_ramp/2)/(2H) (M = 433.8 GPa), slip rate V_t: mu W V_t int
  // sigma_n dt = mu W V_t M V_n (t_end - t_ramp/2)^2/(4H).
  const double M = 380e9 * 0.78 / (1.22 * 0.56), tt = 25e-9 - 1e-9;
  const double dissipation = 0.3 * W * 50 * M * 2 * tt * tt / (4 * H);
  const Figures d = run(Variant::contact, 0.3);
  deallog << "contact, mu = 0.3: -crack contact work / (mu W V_t int sigma_n dt) "
          << r(-d.work / dissipation) << ", within 5 %: "
          << (std::abs(-d.work / dissipation - 1) < 0.05) << std::endl;
  deallog << "contact, mu = 0.3: crack contact work / W_d " << r(d.work / d.drive)
          << " (< 0: " << (d.work < 0) << "), sliding / h " << r(d.sliding / h)
          << " (below the frictionless one: " << (d.sliding < a.sliding)
          << "); penetration / h below 1e-4: " << (d.penetration < 1e-4 * h)
          << "; energy balance error / W_d within 1e-5: "
          << (std::abs(d.balance) < 1e-5 * d.drive) << std::endl;
  std::cout << "mu 0.3: penetration/h " << d.penetration / h << " balance/Wd "
            << d.balance / d.drive << " loss/Wd " << d.loss / d.drive << std::endl;
  const double  zigzag = 0.02e-6;
  const Figures e      = run(Variant::contact, 0., zigzag);

  const Figures g      = run(Variant::pair_only, 0., zigzag);
  deallog << "zigzag, contact: sliding / h " << r(e.sliding / h) << " (> 3: "
          << (e.sliding > 3 * h) << "); largest penetration / h below 1e-4: "
          << (e.penetration < 1e-4 * h) << "; crack contact work never above 1e-5 W_d: "
          << (e.largest_work <= 1e-5) << ", at the end / W_d " << r(e.work / e.drive, 2)
          << std::endl;
  deallog << "zigzag, Crack face contact = false: penetration / h "
          << r(g.penetration / h) << ", above the Penetration stop 0.1 and 3 x "
          << "the flat case's sigma/k_n: "
          << (g.penetration > std::max(0.1 * h, 3 * c.penetration))
          << "; sliding / h " << r(g.sliding / h) << std::endl;
  std::cout << "zigzag contact: penetration/h " << e.penetration / h << " sliding/h "
            << e.sliding / h << " work/Wd " << e.work / e.drive << " balance/Wd "
            << e.balance / e.drive << "; pair penalty: penetration/h "
            << g.penetration / h << " sliding/h " << g.sliding / h << " largest work/Wd " << e.largest_work << std::endl;
  // The same with the end-of-step velocity projection (Physics/Contact/
  // Velocity projection, the time loop's default) after the final kick.
  const Figures pa = run(Variant::contact, 0., 0., true);
  const Figures pd = run(Variant::contact, 0.3, 0., true);
  const Figures pe = run(Variant::contact, 0., zigzag, true);
  for (const auto &[name, x] : {std::make_pair("flat, mu = 0", pa),
                                std::make_pair("flat, mu = 0.3", pd),
                                std::make_pair("zigzag, mu = 0", pe)})
    deallog << "projection, " << name << ": sliding / h " << r(x.sliding / h)
            << ", penetration / h below 1e-4: " << (x.penetration < 1e-4 * h)
            << "; crack contact work / W_d largest " << r(x.largest_work, 2)
            << ", at the end " << r(x.work / x.drive, 2) << "; loss / W_d "
            << r(x.loss / x.drive, 2) << "; energy balance error / W_d within 1e-4: "
            << (std::abs(x.balance) < 1e-4 * x.drive) << std::endl;
  deallog << "projection, flat, mu = 0.3: -crack contact work / (mu W V_t int sigma_n dt) "
          << r(-pd.work / dissipation) << std::endl;
  deallog << "OK" << std::endl;
}
