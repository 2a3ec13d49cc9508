// Extrinsic grain boundaries (Activation = extrinsic) on a bonded two-grain
// bar: grain 0 = [0, 2] x [0, 1] um, grain 1 = [0, 2] x [1, 2] um, each with
// its own vertices, periodic in x, 8 x 4 cells of h = 0.25 um per grain,
// isotropic ceramic (E = 380 GPa, nu = 0.22, rho = 3980: P-wave modulus
// M = 433.8 GPa, c1 = 10440 m/s), grain boundary y = 1 um (8 facets, 16
// points), explicit central differences at the bulk step 0.5 h/c1, the
// ties of Physics::GrainBoundaryTies, no cohesive spring anywhere.
// References:
// (1) Momentum: free flight from a velocity field that differs on the two
//     sides of the boundary (amplitude 1 m/s: no facet releases): the ties
//     average it once (mass-weighted) and then the total momentum stays
//     what it was to round-off (bulk forces and ties both sum to zero), and
//     the tied nodes move as one (jump / max |u| at round-off).
// (2) Release and softening: the faces y = 0 and y = 2 um are driven
//     apart at +-V(t) d (V ramped to 0.5 m/s over 5 ns), d = (0, 1) mode I,
//     (1, 0) mode II, (1, 1)/sqrt(2) mixed. The layer is uniform (periodic)
//     and the loading slow (the stress at the boundary lags the driven faces
//     by a bar transit, about 2 % of T_max at this rate; the cells along the
//     boundary lag it by half a cell, 0.1 %), so the boundary traction is
//     the Cauchy stress of the two rows of cells along it, sigma n, an
//     independent measure (the bulk's, not the ties'). Its effective value
//     P_eff = sqrt(<P_n>^2 + (r P_t/xi)^2) (CohesiveExtrinsic) must peak at
//     T_max within 1 %, i.e. at T_max in mode I and xi T_max / r in mode II
//     (xi = 0.7, r = delta_t/delta_n = 1 here). With T_max = 1 GPa and
//     K_IC = 5 MPa m^1/2 (G_IC = 51.2 J/m^2 >> the bar's elastic energy
//     2.3e-3 J/m^2 at T_max) the softening is stable and resolved in time,
//     so the work the boundary forces do, integrated independently by the
//     trapezoidal rule over the steps (sum of -f_coh . du), must equal
//     G_IC x width within 1 % once every point has failed, as must the
//     law's closed-form dissipation; the run stays stable at the bulk step.
// (3) The paper's defaults (T_max = 5 GPa, K_IC = 1.7 MPa m^1/2, xi = 1),
//     mode I: brittle (the boundary fails within a few steps of release);
//     the peak is T_max within 1 % and the closed-form dissipation G_IC x
//     width once failed.
// (4) Minimum critical opening floors delta_n (closed form, see below).
// Same output on 1 and 2 ranks (the ties' clusters then cross ranks).

#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_tools.h>

#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/stack.h>
#include <grainshear/materials/cohesive_extrinsic.h>
#include <grainshear/materials/law_table.h>
#include <grainshear/physics/bulk_force.h>
#include <grainshear/physics/cohesive_force.h>
#include <grainshear/physics/grain_boundary_ties.h>
#include <grainshear/physics/lumped_mass.h>

#include "test_meshes.h"
#include "tests.h"

using namespace dealii;
using namespace GrainShear;

namespace
{
  constexpr double W = 2e-6, H = 1e-6;

  void
  make_bar(parallel::distributed::Triangulation<2> &tria,
           std::vector<unsigned int>               &grain)
  {
    std::vector<Point<2>>    vertices;
    std::vector<CellData<2>> cells;
    GrainShearTests::add_block(vertices, cells, 0, W, 8, 0, H, 4, Geometry::Body::specimen);
    GrainShearTests::add_block(vertices, cells, 0, W, 8, H, 2 * H, 4, Geometry::Body::specimen);
    tria.create_triangulation(vertices, cells, SubCellData());
    grain.assign(tria.n_cells(0), 0);
    for (const auto &cell : tria.cell_iterators_on_level(0))
      {
        grain[cell->index()] = cell->center()[1] > H ? 1 : 0;
        for (const unsigned int f : cell->face_indices())
          if (cell->at_boundary(f))
            {
              const Point<2> c = cell->face(f)->center();
              cell->face(f)->set_boundary_id(
                c[0] < 1e-12       ? Geometry::BoundaryId::left :
                c[0] > W - 1e-12   ? Geometry::BoundaryId::right :
                c[1] < 1e-12       ? Geometry::BoundaryId::bottom :
                c[1] > 2 * H - 1e-12 ? Geometry::BoundaryId::top :
                                       Geometry::grain_boundary_id);
            }
      }
    std::vector<GridTools::PeriodicFacePair<Triangulation<2>::cell_iterator>> periodic;
    GridTools::collect_periodic_faces(
      tria, Geometry::BoundaryId::left, Geometry::BoundaryId::right, 0, periodic);
    tria.add_periodicity(periodic);
  }

  /// The bar with its tables, fields and one explicit step.
  struct Bar
  {
    Bar(const Materials::CohesiveTriangular::Parameters   &law,
        const Materials::FacetStrengthSampler::Parameters &strength)
      : tria(MPI_COMM_WORLD)
      , dofs(tria, 2)
    {
      make_bar(tria, grain);
      dofs.reinit([&](const DoFHandler<2>::cell_iterator &a,
                      const DoFHandler<2>::cell_iterator &b) {
        return grain[a->index()] == grain[b->index()];
      });
      auto extra = cohesive.collect(dofs, grain);
      const auto more = ties.collect(dofs, cohesive);
      extra.insert(extra.end(), more.begin(), more.end());
      dofs.add_ghost_indices(extra);
      cohesive.reinit(dofs, law, strength);

      Materials::SteelParameters   steel;
      Materials::CeramicParameters ceramic;
      ceramic.model = "isotropic";
      laws          = std::make_unique<Materials::LawTable>(steel, ceramic);
      const unsigned int  n = dofs.active_cells.size();
      std::vector<unsigned int> law_of_cell(n);
      std::vector<double>       density(n);
      double                    h = 1;
      for (unsigned int k = 0; k < n; ++k)
        {
          law_of_cell[k] = laws->law_index(true, 0);
          density[k]     = laws->law(law_of_cell[k]).density();
          h = std::min(h, dofs.active_cells[k]->minimum_vertex_distance());
        }
      bulk.reinit(dofs, *laws, law_of_cell);
      Physics::assemble_lumped_mass(dofs, density, mass);
      mass.update_ghost_values();
      const double c1 = laws->law(law_of_cell[0]).max_wave_speed();
      dt = 0.5 * Utilities::MPI::min(h, MPI_COMM_WORLD) / c1;
      ties.reinit(dofs, law, strength, mass, dt);
      for (auto *x : {&u, &v, &f, &f_coh, &f_coh_old})
        dofs.initialize_vector(*x);
      du.assign(u.locally_owned_size(), 0.);
      // The two rows of cells along the boundary (8 each).
      for (unsigned int k = 0; k < n; ++k)
        if (std::abs(std::abs(dofs.active_cells[k]->center()[1] - H) - 0.125e-6) <
            1e-12)
          interface_cells.push_back(k);
      // Driven nodes: owned DoFs on y = 0 (sign -1) and y = 2H (+1).
      std::vector<bool> seen(u.locally_owned_size(), false);
      for (unsigned int k = 0; k < n; ++k)
        for (unsigned int a = 0; a < 4; ++a)
          {
            const double y = dofs.active_cells[k]->vertex(a)[1];
            for (unsigned int c = 0; c < 2; ++c)
              {
                const unsigned int i = dofs.index(k, a, c);
                if (i >= seen.size() || seen[i] || mass.local_element(i) == 0)
                  continue;
                seen[i] = true;
                if (y < 1e-12)
                  driven.push_back({i, c, -1});
                else if (y > 2 * H - 1e-12)
                  driven.push_back({i, c, +1});
              }
          }
    }

    /// Internal forces at u: bulk into f, grain boundaries into f_coh, f +=
    /// f_coh; histories committed.
    Physics::CohesiveForce::Sums
    forces()
    {
      u.update_ghost_values();
      for (auto *x : {&f, &f_coh})
        std::fill(x->begin(),
                  x->begin() + x->locally_owned_size() +
                    x->get_partitioner()->n_ghost_indices(),
                  0.);
      bulk.add_internal_forces(u, f, dt);
      const auto sums = ties.add_forces(u, f_coh);
      f.compress(VectorOperation::add);
      f_coh.compress(VectorOperation::add);
      bulk.commit_state();
      ties.commit_state();
      for (unsigned int i = 0; i < f.locally_owned_size(); ++i)
        f.local_element(i) += f_coh.local_element(i);
      return sums;
    }

    struct Driven
    {
      unsigned int index, component;
      int          sign;
    };

    std::vector<unsigned int>                 grain;
    parallel::distributed::Triangulation<2>   tria;
    Physics::DofTables                        dofs;
    Physics::CohesiveForce                    cohesive;
    Physics::GrainBoundaryTies                ties;
    std::unique_ptr<Materials::LawTable>      laws;
    Physics::BulkForce                        bulk;
    Physics::VectorType                       mass, u, v, f, f_coh, f_coh_old;
    std::vector<double>                       du;
    std::vector<Driven>                       driven;
    std::vector<unsigned int>                 interface_cells;
    double                                    dt = 0;
  };

  /// Σ m v over the owned DoFs, summed over the ranks.
  Tensor<1, 2>
  momentum(const Bar &bar)
  {
    Tensor<1, 2>     p;
    std::vector<int> comp(bar.u.locally_owned_size(), -1);
    for (unsigned int k = 0; k < bar.dofs.active_cells.size(); ++k)
      for (unsigned int a = 0; a < 4; ++a)
        for (unsigned int c = 0; c < 2; ++c)
          if (bar.dofs.index(k, a, c) < comp.size())
            comp[bar.dofs.index(k, a, c)] = c;
    for (unsigned int i = 0; i < comp.size(); ++i)
      if (comp[i] >= 0)
        p[comp[i]] += bar.mass.local_element(i) * bar.v.local_element(i);
    return Utilities::MPI::sum(p, MPI_COMM_WORLD);
  }

  /// Largest |jump| over the points of the facets computed here (all ranks).
  double
  max_jump(Bar &bar)
  {
    bar.u.update_ghost_values();
    double worst = 0;
    for (const auto &rec : bar.cohesive.facet_records())
      for (unsigned int e = 0; e < 2; ++e)
        {
          const unsigned int a0 = rec.shape[e][0][0] > 0.5 ? 0 : 1;
          const unsigned int a1 = rec.shape[e][1][0] > 0.5 ? 0 : 1;
          for (unsigned int c = 0; c < 2; ++c)
            worst = std::max(
              worst,
              std::abs(bar.u[rec.dofs[1][a1][c]] - bar.u[rec.dofs[0][a0][c]]));
        }
    return Utilities::MPI::max(worst, MPI_COMM_WORLD);
  }

  /// v += ½Δt f/m on the owned DoFs with mass.
  void
  kick(Bar &bar)
  {
    for (unsigned int i = 0; i < bar.v.locally_owned_size(); ++i)
      if (bar.mass.local_element(i) > 0)
        bar.v.local_element(i) +=
          0.5 * bar.dt * bar.f.local_element(i) / bar.mass.local_element(i);
  }

  using Stage = Physics::GrainBoundaryTies::Stage;

  /// (1): free flight, tied.
  void
  check_momentum()
  {
    Materials::CohesiveTriangular::Parameters law;
    law.activation = Materials::CohesiveTriangular::Activation::extrinsic;
    Materials::FacetStrengthSampler::Parameters strength;
    strength.distribution = Materials::FacetStrengthSampler::Distribution::fixed;
    Bar bar(law, strength);
    for (unsigned int k = 0; k < bar.dofs.active_cells.size(); ++k)
      {
        const auto        &cell = bar.dofs.active_cells[k];
        const double       g    = bar.grain[cell->index()];
        for (unsigned int a = 0; a < 4; ++a)
          {
            const Point<2> x = cell->vertex(a);
            for (unsigned int c = 0; c < 2; ++c)
              {
                const unsigned int i = bar.dofs.index(k, a, c);
                if (i < bar.v.locally_owned_size())
                  bar.v.local_element(i) =
                    std::sin(2 * M_PI * x[0] / W + 1.3 * x[1] / H + c) +
                    0.5 * (1 - 2 * g) * (c + 1);
              }
          }
      }
    const Tensor<1, 2> p_free = momentum(bar);
    bar.ties.tie_velocities(bar.v, nullptr, bar.dt, Stage::initial);
    const Tensor<1, 2> p0 = momentum(bar);
    double scale = 0; // Σ m |v|
    for (unsigned int i = 0; i < bar.v.locally_owned_size(); ++i)
      scale += bar.mass.local_element(i) * std::abs(bar.v.local_element(i));
    scale = Utilities::MPI::sum(scale, MPI_COMM_WORLD);
    bar.forces();
    double       drift = 0, u_max = 0;
    unsigned int released = 0;
    for (unsigned int step = 0; step < 400; ++step)
      {
        kick(bar);
        for (unsigned int i = 0; i < bar.u.locally_owned_size(); ++i)
          bar.u.local_element(i) += bar.dt * bar.v.local_element(i);
        bar.ties.tie_velocities(bar.v, &bar.u, bar.dt, Stage::after_prediction);
        const auto sums = bar.forces();
        released += Utilities::MPI::sum(sums.n_softening + sums.n_failed,
                                        MPI_COMM_WORLD);
        kick(bar);
        bar.ties.tie_velocities(bar.v, nullptr, bar.dt, Stage::after_correction);
        drift = std::max(drift, (momentum(bar) - p0).norm() / scale);
      }
    u_max = bar.u.linfty_norm();
    deallog << "momentum: the initial tie keeps sum m v: "
            << ((p_free - p0).norm() < 1e-14 * scale)
            << ", drift over 400 tied steps below 1e-13 of sum m |v|: "
            << (drift < 1e-13) << ", points released " << released
            << ", jump / max |u| below 1e-12: "
            << (max_jump(bar) < 1e-12 * u_max) << std::endl;
    std::cout << "momentum drift " << drift << " jump " << max_jump(bar)
              << " u_max " << u_max << std::endl;
  }

  /// (2), (3): driven apart along @p d until every point has failed.
  void
  check_release(const std::string  &name,
                const Tensor<1, 2> &d,
                const double        T_max,
                const double        K_IC,
                const double        xi,
                const bool          check_work)
  {
    Materials::CohesiveTriangular::Parameters law;
    law.activation = Materials::CohesiveTriangular::Activation::extrinsic;
    law.xi         = xi;
    Materials::FacetStrengthSampler::Parameters strength;
    strength.distribution = Materials::FacetStrengthSampler::Distribution::fixed;
    strength.max_traction       = T_max;
    strength.fracture_toughness = K_IC;
    Bar bar(law, strength);
    const Materials::CohesiveTriangular tri(law);
    const Materials::CohesiveExtrinsic  extrinsic(tri);
    const double G_IC = tri.fracture_energy(K_IC);

    const double V0 = 0.5, t_ramp = 5e-9;
    const auto   V  = [&](const double t) { return V0 * std::min(t / t_ramp, 1.); };
    const auto   drive = [&](const double t) {
      for (const auto &x : bar.driven)
        bar.v.local_element(x.index) = x.sign * V(t) * d[x.component];
    };
    bar.forces();
    double       t = 0, work = 0, peak = 0, at_release = NAN, dissipated = 0;
    unsigned int step = 0, failed_at = 0, release_step = 0;
    for (; step < 60000; ++step)
      {
        kick(bar);
        drive(t + 0.5 * bar.dt);
        for (unsigned int i = 0; i < bar.u.locally_owned_size(); ++i)
          {
            bar.du[i] = bar.u.local_element(i);
            bar.u.local_element(i) += bar.dt * bar.v.local_element(i);
          }
        bar.ties.tie_velocities(bar.v, &bar.u, bar.dt, Stage::after_prediction);
        // The increment is what u did, tie shifts included.
        for (unsigned int i = 0; i < bar.u.locally_owned_size(); ++i)
          {
            bar.du[i] = bar.u.local_element(i) - bar.du[i];
            bar.f_coh_old.local_element(i) = bar.f_coh.local_element(i);
          }
        const auto sums = bar.forces();
        kick(bar);
        drive(t + bar.dt);
        bar.ties.tie_velocities(bar.v, nullptr, bar.dt, Stage::after_correction);
        t += bar.dt;

        // Boundary traction from the stress of the cells along it, work of
        // the boundary forces.
        double local[6] = {0, 0, 0, sums.failed_length,
                           double(sums.n_softening + sums.n_failed),
                           sums.dissipated_energy};
        for (const unsigned int k : bar.interface_cells)
          {
            const auto sigma = bar.bulk.cell_cauchy_stress(bar.u, k);
            local[0] += sigma[2] / (2 * 8); // σ_xy
            local[1] += sigma[1] / (2 * 8); // σ_yy
          }
        for (unsigned int i = 0; i < bar.u.locally_owned_size(); ++i)
          local[2] -= 0.5 *
                      (bar.f_coh_old.local_element(i) + bar.f_coh.local_element(i)) *
                      bar.du[i];
        double global[6];
        Utilities::MPI::sum(ArrayView<const double>(local, 6),
                            MPI_COMM_WORLD,
                            ArrayView<double>(global, 6));
        work += global[2];
        // n = +y from grain 0 to grain 1, t = (-n_y, n_x) = -x.
        const double P_eff = extrinsic.effective_traction(global[1], -global[0]);
        peak               = std::max(peak, P_eff);
        if (std::isnan(at_release) && global[4] > 0)
          {
            at_release   = P_eff;
            release_step = step;
          }
        dissipated = global[5];
        if (failed_at == 0 && global[3] >= W * (1 - 1e-12))
          failed_at = step;
        if (failed_at > 0 && step >= failed_at + 50)
          break;
      }
    const double ref = T_max;
    deallog << name << ": peak effective traction / T_max " << peak / ref
            << ", within 1 %: " << (std::abs(peak / ref - 1) < 0.01)
            << "; all points failed: " << (failed_at > 0)
            << "; closed-form dissipation / (G_IC W) " << dissipated / (G_IC * W);
    if (check_work)
      deallog << "; work of the boundary forces / (G_IC W) " << work / (G_IC * W)
              << ", within 1 %: " << (std::abs(work / (G_IC * W) - 1) < 0.01);
    deallog << std::endl;
    std::cout << name << ": peak " << peak << " at release " << at_release
              << " release step " << release_step << " failed step " << failed_at
              << " work " << work << " G W " << G_IC * W << " dt " << bar.dt
              << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(4);
  check_momentum();
  const double s = 1 / std::sqrt(2.);
  check_release("mode I", GrainShearTests::vec(0, 1), 1e9, 5e6, 0.7, true);
  check_release("mode II", GrainShearTests::vec(1, 0), 1e9, 5e6, 0.7, true);
  check_release("mixed", GrainShearTests::vec(s, s), 1e9, 5e6, 0.7, true);
  check_release("defaults, mode I", GrainShearTests::vec(0, 1), 5e9, 1.7e6, 1, false);
  {
    // (4) Minimum critical opening: T_max = 10 GPa with K_IC = 0.2 MPa m^1/2
    // (G_IC = 0.0818 J/m^2, delta_n = 0.0164 nm) floored at 0.2 nm: T_max
    // kept, G_IC = 1/2 T_max delta_min = 1 J/m^2; a facet above the floor
    // (the defaults, 2.37 nm) unchanged.
    Materials::CohesiveTriangular::Parameters law;
    law.minimum_critical_opening = 0.2e-9;
    const Materials::CohesiveTriangular floored(law), plain{
      Materials::CohesiveTriangular::Parameters()};
    const auto weak    = floored.facet({10e9, 0.2e6});
    const auto normal  = floored.facet({5e9, 1.7e6});
    const auto normal0 = plain.facet({5e9, 1.7e6});
    deallog << "floor: delta_n " << weak.critical_opening * 1e9
            << " nm (unfloored " << plain.facet({10e9, 0.2e6}).critical_opening * 1e9
            << "), G_IC " << 0.5 * weak.max_traction * weak.critical_opening
            << " J/m^2, T_max kept " << (weak.max_traction == 10e9)
            << ", defaults unchanged "
            << (normal.critical_opening == normal0.critical_opening) << std::endl;
  }
  deallog << "OK" << std::endl;
}
