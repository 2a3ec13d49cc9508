// Expected (reference: the point law CohesiveTriangular::update() evaluated
// by hand, and closed forms): a two-grain periodic polycrystal (seeds (0, 5)
// and (10, 5) µm in a 20 x 10 µm specimen: grain A = [0, 5] u [15, 20] welded
// across x = 0/L, grain B = [5, 15]; grain boundaries x = 5 and x = 15, each
// 10 µm), refined twice, on 1 and 2 ranks with the same output. Grains own
// their vertices, so no cell across a grain boundary is a ghost: on 2 ranks
// the partners come only through CohesiveForce::collect()'s exchange.
// Displacement: A fixed, B u = (a, b) (15 µm − x)/10 µm, so the jump is
// (a, b) on x = 5 (n = +x from A to B whichever side is side 0) and 0 on
// x = 15; a = 0.2 δ_n, b = 0.1 δ_n (λ = 0.2236, softening).
// Checks: every facet found exactly once globally, n_facets and the total
// length = the tessellation's grain-boundary length (20 µm); the force on
// grain B = −(T_n, T_t)·10 µm with T from update() for that jump (and T from
// the closed form of Eqs. 1-2), the force on A its opposite, Σ f = 0;
// stored energy = ψ·10 µm, dissipated = D·10 µm; the stiffness limit with
// unit masses: ω² = 2 k_n l (l the facet length, all equal here, k_t = k_n
// for ξ = r = 1) and k_n h/E = T_max²/(2 λ_cr G_IC) h/E.
// Last, CohesiveForce with a law it does not know, given through the
// Materials::CohesiveLaw interface (a linear spring T = k [[u]] with k
// proportional to the facet's T_max, defined here): force on B = −k (a, b) H
// (closed form), stored energy ½ k |[[u]]|² H, nothing dissipated; the
// stiffness limit ω² = 2 k l with unit masses.

#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_tools.h>

#include <grainshear/geometry/grain_boundaries.h>
#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/stack.h>
#include <grainshear/physics/cohesive_force.h>

#include <set>

#include "test_meshes.h"
#include "tests.h"

using namespace dealii;
using namespace GrainShear;

namespace
{
  /// A reversible linear spring, T = k [[u]], k = T_max per 1 nm: no
  /// damage, one history value (the largest opening seen, to check that the
  /// physics keeps the law's own history).
  class LinearSpring : public Materials::CohesiveLaw
  {
  public:
    std::string
    description() const override
    {
      return "linear spring";
    }
    Activation
    activation() const override
    {
      return Activation::intrinsic;
    }
    Facet
    facet(const Materials::FacetStrength &strength) const override
    {
      return {strength.max_traction, 1e-9, 1., false};
    }
    double
    fracture_energy(const double) const override
    {
      return 0.;
    }
    Stiffness
    initial_stiffness(const Facet &facet) const override
    {
      return {facet.max_traction / facet.critical_opening,
              facet.max_traction / facet.critical_opening};
    }
    unsigned int
    n_state_variables() const override
    {
      return 1;
    }
    void
    initialize_state(double *state) const override
    {
      state[0] = 0.;
    }
    void
    update(const Facet  &facet,
           const Input  &in,
           const double *old,
           double       *now,
           Output       &out,
           const double) const override
    {
      const double k          = initial_stiffness(facet).normal;
      now[0]                  = std::max(old[0], in.opening);
      out                     = Output();
      out.normal_traction     = k * in.opening;
      out.tangential_traction = k * in.slip;
      out.stored_energy =
        0.5 * k * (in.opening * in.opening + in.slip * in.slip);
    }
    bool
    failed(const double *) const override
    {
      return false;
    }
    PointSummary
    summary(const Facet &, const double *state) const override
    {
      return {0., state[0], Status::intact};
    }
    void
    mark_failed(const Input &, double *) const override
    {}
  };
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog();
  const MPI_Comm     comm = MPI_COMM_WORLD;
  const unsigned int rank = Utilities::MPI::this_mpi_process(comm);

  parallel::distributed::Triangulation<2> tria(comm);
  const GrainShearTests::TwoGrains two = GrainShearTests::make_two_grains(tria);
  const Geometry::Tessellation    &tess = two.tessellation;
  const Geometry::PolycrystalMesh &mesh = two.mesh;
  const auto &grain = mesh.grain_of_cell;
  deallog << "grains " << tess.n_grains << ", grain-boundary length "
          << 1e6 * tess.grain_boundary_length << " um" << std::endl;

  Physics::DofTables dofs(tria, 2);
  dofs.reinit([&](const DoFHandler<2>::cell_iterator &a,
                  const DoFHandler<2>::cell_iterator &b) {
    return grain[a->index()] == grain[b->index()];
  });
  const Geometry::GrainBoundaryTable table =
    Geometry::find_grain_boundary_face_pairs(tria, grain);
  const double unmatched = Utilities::MPI::sum(table.unmatched_length, comm);

  Physics::CohesiveForce cohesive;
  const auto             extra = cohesive.collect(dofs, grain);
  dofs.add_ghost_indices(extra);
  Materials::CohesiveTriangular::Parameters   law_prm;
  Materials::FacetStrengthSampler::Parameters strength;
  strength.distribution = Materials::FacetStrengthSampler::Distribution::fixed;
  cohesive.reinit(dofs, law_prm, strength);
  if (rank == 0) // not in the output: differs between 1 and 2 ranks
    std::cout << "grain-boundary length without a ghost partner (m): "
              << unmatched << ", extra ghosts on rank 0: " << extra.size()
              << std::endl;

  // 1. Each facet once.
  {
    const auto ids     = cohesive.local_facet_ids();
    const auto all_ids = Utilities::MPI::all_gather(comm, ids);
    std::set<std::uint64_t> distinct;
    unsigned int            n = 0;
    for (const auto &v : all_ids)
      {
        n += v.size();
        distinct.insert(v.begin(), v.end());
      }
    deallog << "facets " << cohesive.n_facets() << ", each once "
            << (distinct.size() == n && n == cohesive.n_facets())
            << ", total length = tessellation's "
            << (std::abs(cohesive.total_length() - tess.grain_boundary_length) <
                1e-12 * tess.grain_boundary_length)
            << std::endl;
  }

  // 2. Imposed displacement and forces.
  const Materials::CohesiveTriangular law(law_prm);
  const auto facet = law.facet({strength.max_traction, strength.fracture_toughness});
  const double delta_n = facet.critical_opening;
  const double a = 0.2 * delta_n, b = 0.1 * delta_n;
  Physics::VectorType u, f;
  dofs.initialize_vector(u);
  dofs.initialize_vector(f);
  const unsigned int n_owned = dofs.locally_owned.n_elements();
  // grain B is the one whose seed is at x = 10 µm
  const unsigned int B = tess.seeds[0][0] > 5e-6 ? 0 : 1;
  std::vector<int>   grain_of_local(u.locally_owned_size() +
                                    dofs.partitioner->n_ghost_indices(),
                                  -1);
  for (unsigned int k = 0; k < dofs.active_cells.size(); ++k)
    {
      auto c0 = Triangulation<2>::cell_iterator(dofs.active_cells[k]);
      while (c0->level() > 0)
        c0 = c0->parent();
      const unsigned int g = grain[c0->index()];
      for (unsigned int v = 0; v < 4; ++v)
        {
          const double x = dofs.active_cells[k]->vertex(v)[0];
          for (unsigned int c = 0; c < 2; ++c)
            {
              const unsigned int i = dofs.index(k, v, c);
              grain_of_local[i]    = g;
              if (i < n_owned)
                u.local_element(i) =
                  (g == B ? 1. : 0.) * (c == 0 ? a : b) *
                  (15e-6 - x) / 10e-6;
            }
        }
    }
  u.update_ghost_values();
  const Physics::CohesiveForce::Sums sums = cohesive.add_forces(u, f);
  f.compress(VectorOperation::add);

  Tensor<1, 2> force[2], total; // by grain id
  // components by owned-cell tables (each owned DoF once)
  std::vector<bool> seen(n_owned, false);
  for (unsigned int k = 0; k < dofs.active_cells.size(); ++k)
    for (unsigned int v = 0; v < 4; ++v)
      for (unsigned int c = 0; c < 2; ++c)
        {
          const unsigned int i = dofs.index(k, v, c);
          if (i < n_owned && !seen[i])
            {
              seen[i] = true;
              force[grain_of_local[i]][c] +=
                f.local_element(i);
              total[c] += f.local_element(i);
            }
        }
  for (auto &F : force)
    F = Utilities::MPI::sum(F, comm);
  total = Utilities::MPI::sum(total, comm);
  const Tensor<1, 2> F_B = force[B], F_A = force[1 - B];

  Materials::CohesiveTriangular::State  old, now;
  Materials::CohesiveTriangular::Input  in;
  Materials::CohesiveTriangular::Output out;
  in.opening = a;
  in.slip    = b;
  law.update(facet, in, old, now, out);
  const double H = 10e-6;
  // closed form, Eqs. 1-2 with ξ = r = 1 (α = 1): secant T_max T(λ)/λ
  const double lambda = std::sqrt(0.2 * 0.2 + 0.1 * 0.1);
  const double secant = facet.max_traction * (1 - lambda) /
                        ((1 - facet.lambda_cr) * lambda);
  const double Tn = secant * a / delta_n, Tt = secant * b / delta_n;
  const double G  = 0.5 * facet.max_traction * delta_n;
  deallog << "point law = closed form: "
          << (std::abs(out.normal_traction - Tn) < 1e-12 * Tn &&
              std::abs(out.tangential_traction - Tt) < 1e-12 * Tt)
          << ", T_n = " << out.normal_traction / 1e9
          << " GPa, T_t = " << out.tangential_traction / 1e9 << " GPa"
          << std::endl;
  const double scale = out.normal_traction * H;
  deallog << "force on B / (T_n H): " << F_B[0] / scale << ' '
          << F_B[1] / scale << " (expected -1 "
          << -out.tangential_traction / out.normal_traction << ")"
          << std::endl;
  deallog << "force on B = -(T_n, T_t) H: "
          << (std::abs(F_B[0] + out.normal_traction * H) < 1e-10 * scale &&
              std::abs(F_B[1] + out.tangential_traction * H) < 1e-10 * scale)
          << ", on A = opposite " << ((F_A + F_B).norm() < 1e-10 * scale)
          << ", sum f = 0 " << (total.norm() < 1e-10 * scale) << std::endl;

  const double stored    = Utilities::MPI::sum(sums.stored_energy, comm);
  const double dissipated = Utilities::MPI::sum(sums.dissipated_energy, comm);
  const double softening = Utilities::MPI::sum(sums.softening_length, comm);
  const unsigned int n_softening = Utilities::MPI::sum(sums.n_softening, comm);
  deallog << "stored energy / (psi H) " << stored / (out.stored_energy * H)
          << ", dissipated / (D H) "
          << dissipated / (out.dissipated_energy * H)
          << ", softening length / H " << softening / H << ", facets softening "
          << n_softening << " of " << cohesive.n_facets() << std::endl;

  // 3. Objectivity of the current mid-surface frame: the same jump with the
  // whole specimen rotated rigidly by 30 degrees, u' = (R - I) X + R u(X):
  // same energy, force on B rotated by R.
  {
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    Physics::VectorType u_rot, f_rot;
    dofs.initialize_vector(u_rot);
    dofs.initialize_vector(f_rot);
    for (unsigned int k = 0; k < dofs.active_cells.size(); ++k)
      for (unsigned int v = 0; v < 4; ++v)
        {
          const Point<2> X = dofs.active_cells[k]->vertex(v);
          const unsigned int ix = dofs.index(k, v, 0), iy = dofs.index(k, v, 1);
          if (ix >= n_owned)
            continue;
          const double ux = u.local_element(ix), uy = u.local_element(iy);
          // not periodic: A's nodes on x = 0/L (masters and slaves share an
          // entry) get either value, but no facet touches them
          u_rot.local_element(ix) = (c - 1) * X[0] - s * X[1] + c * ux - s * uy;
          u_rot.local_element(iy) = s * X[0] + (c - 1) * X[1] + s * ux + c * uy;
        }
    u_rot.update_ghost_values();
    const auto rot_sums = cohesive.add_forces(u_rot, f_rot);
    f_rot.compress(VectorOperation::add);
    Tensor<1, 2>      F_rot;
    std::vector<bool> seen_rot(n_owned, false);
    for (unsigned int k = 0; k < dofs.active_cells.size(); ++k)
      for (unsigned int v = 0; v < 4; ++v)
        for (unsigned int d = 0; d < 2; ++d)
          {
            const unsigned int i = dofs.index(k, v, d);
            if (i < n_owned && !seen_rot[i] && grain_of_local[i] == int(B))
              {
                seen_rot[i] = true;
                F_rot[d] += f_rot.local_element(i);
              }
          }
    F_rot = Utilities::MPI::sum(F_rot, comm);
    Tensor<1, 2> RF;
    RF[0] = c * F_B[0] - s * F_B[1];
    RF[1] = s * F_B[0] + c * F_B[1];
    const double stored_rot = Utilities::MPI::sum(rot_sums.stored_energy, comm);
    deallog << "rotated 30 deg: energy unchanged "
            << (std::abs(stored_rot - stored) < 1e-8 * stored)
            << ", force on B = R (force unrotated) "
            << ((F_rot - RF).norm() < 1e-8 * F_B.norm()) << std::endl;
  }

  // 4. Time-step limit with unit masses.
  Physics::VectorType mass;
  dofs.initialize_vector(mass);
  mass = 1.;
  mass.update_ghost_values();
  const double h     = 1.25e-6;
  const auto   limit = cohesive.stiffness_limit(mass, h, law_prm.youngs_modulus);
  const double k_n   = facet.max_traction * facet.max_traction /
                     (2 * facet.lambda_cr * G);
  const double l = tess.grain_boundary_length / cohesive.n_facets();
  deallog << "omega^2 / (2 k_n l) " << limit.omega_squared / (2 * k_n * l)
          << ", at a grain boundary "
          << (std::abs(limit.where[0] - 5e-6) < 1e-12 ||
              std::abs(limit.where[0] - 15e-6) < 1e-12)
          << ", k_n h/E " << limit.stiffness_ratio << " (closed form "
          << k_n * h / law_prm.youngs_modulus << ")" << std::endl;

  // 5. A law CohesiveForce does not know, through Materials::CohesiveLaw.
  {
    Physics::CohesiveForce spring;
    spring.collect(dofs, grain);
    spring.reinit(dofs, std::make_shared<const LinearSpring>(), strength);
    Physics::VectorType f_spring;
    dofs.initialize_vector(f_spring);
    const auto spring_sums = spring.add_forces(u, f_spring);
    f_spring.compress(VectorOperation::add);
    Tensor<1, 2>      F;
    std::vector<bool> seen_spring(n_owned, false);
    for (unsigned int k = 0; k < dofs.active_cells.size(); ++k)
      for (unsigned int v = 0; v < 4; ++v)
        for (unsigned int d = 0; d < 2; ++d)
          {
            const unsigned int i = dofs.index(k, v, d);
            if (i < n_owned && !seen_spring[i] && grain_of_local[i] == int(B))
              {
                seen_spring[i] = true;
                F[d] += f_spring.local_element(i);
              }
          }
    F = Utilities::MPI::sum(F, comm);
    const double k_spring = strength.max_traction / 1e-9;
    const double stored_spring =
      Utilities::MPI::sum(spring_sums.stored_energy, comm);
    const auto spring_limit =
      spring.stiffness_limit(mass, h, law_prm.youngs_modulus);
    deallog << "linear spring law: force on B / (k a H) " << F[0] / (k_spring * a * H)
            << ' ' << F[1] / (k_spring * a * H) << " (expected -1 -0.5), "
            << "stored / (k |[[u]]|^2 H / 2) "
            << stored_spring / (0.5 * k_spring * (a * a + b * b) * H)
            << ", dissipated "
            << Utilities::MPI::sum(spring_sums.dissipated_energy, comm)
            << ", omega^2 / (2 k l) "
            << spring_limit.omega_squared / (2 * k_spring * l) << std::endl;
  }
  deallog << "OK" << std::endl;
}
