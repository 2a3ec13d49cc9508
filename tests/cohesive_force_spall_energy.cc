// Expected (reference: closed forms of the triangular law, Eqs. 1-2, as in
// materials/cohesive_triangular.h): on the two-grain polycrystal of
// cohesive_force_two_grains (grain boundaries x = 5 and x = 15 µm, H = 10 µm
// each), the jump on x = 5 µm is driven monotonically, mixed mode
// (u_t = u_n/2), through λ = 0.005, 0.5, 0.9, 1.2 (x = 15 µm stays closed).
// At each step the summed dissipated energy is D(λ) H with
// D = G_IC (λ − λ_cr)/(1 − λ_cr) (0 below λ_cr, G_IC at and beyond 1), the
// softening / failed lengths are 0 or H, the facet counts 0 or 8 (of 16);
// at failure the dissipated energy is G_IC × failed length and, with μ = 0
// and an open boundary, the force on grain B vanishes. The crack pattern
// written after each step has 16 line elements, 8 of them failed at the
// end, and the PVD lists the 4 files. Same output on 1 and 2 ranks (the VTU
// files themselves are identical too; not checked here).

#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_tools.h>

#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/stack.h>
#include <grainshear/physics/cohesive_force.h>

#include <sstream>

#include "test_meshes.h"
#include "tests.h"

using namespace dealii;
using namespace GrainShear;

namespace
{
  unsigned int
  count(const std::string &text, const std::string &what)
  {
    unsigned int n = 0;
    for (auto p = text.find(what); p != std::string::npos;
         p      = text.find(what, p + what.size()))
      ++n;
    return n;
  }

  /// The values of the DataArray called @p name in VTU text @p s.
  std::vector<double>
  data_array(const std::string &s, const std::string &name)
  {
    const auto begin = s.find('\n', s.find("Name=\"" + name + "\"")) + 1;
    const auto end   = s.find("</DataArray>", begin);
    std::istringstream  in(s.substr(begin, end - begin));
    std::vector<double> values;
    double              x;
    while (in >> x)
      values.push_back(x);
    return values;
  }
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

  Physics::DofTables dofs(tria, 2);
  dofs.reinit([&](const DoFHandler<2>::cell_iterator &a,
                  const DoFHandler<2>::cell_iterator &b) {
    return grain[a->index()] == grain[b->index()];
  });
  Physics::CohesiveForce cohesive;
  dofs.add_ghost_indices(cohesive.collect(dofs, grain));
  Materials::CohesiveTriangular::Parameters   law_prm;
  Materials::FacetStrengthSampler::Parameters strength;
  strength.distribution = Materials::FacetStrengthSampler::Distribution::fixed;
  cohesive.reinit(dofs, law_prm, strength);

  const Materials::CohesiveTriangular law(law_prm);
  const auto   facet = law.facet({strength.max_traction, strength.fracture_toughness});
  const double delta_n = facet.critical_opening, lambda_cr = facet.lambda_cr;
  const double G_IC = 0.5 * facet.max_traction * delta_n, H = 10e-6;
  const unsigned int B = tess.seeds[0][0] > 5e-6 ? 0 : 1;
  deallog << "facets " << cohesive.n_facets() << ", G_IC "
          << G_IC << " J/m^2, delta_n " << delta_n * 1e9 << " nm" << std::endl;

  Physics::VectorType u, f;
  dofs.initialize_vector(u);
  dofs.initialize_vector(f);
  const unsigned int n_owned = dofs.locally_owned.n_elements();
  std::vector<int>   grain_of_local(u.locally_owned_size() +
                                    dofs.partitioner->n_ghost_indices(),
                                  -1);
  std::vector<double> profile(grain_of_local.size(), 0.); // (15 µm − x)/10 µm
  for (unsigned int k = 0; k < dofs.active_cells.size(); ++k)
    {
      auto c0 = Triangulation<2>::cell_iterator(dofs.active_cells[k]);
      while (c0->level() > 0)
        c0 = c0->parent();
      for (unsigned int v = 0; v < 4; ++v)
        for (unsigned int c = 0; c < 2; ++c)
          {
            const unsigned int i = dofs.index(k, v, c);
            grain_of_local[i]    = grain[c0->index()];
            if (grain_of_local[i] == int(B))
              profile[i] = (15e-6 - dofs.active_cells[k]->vertex(v)[0]) / 10e-6;
          }
    }

  const std::vector<double> lambdas = {0.005, 0.5, 0.9, 1.2};
  Physics::CohesiveForce::Sums sums;
  for (unsigned int step = 0; step < lambdas.size(); ++step)
    {
      const double lambda = lambdas[step];
      const double a      = lambda * delta_n / std::sqrt(1.25), b = 0.5 * a;
      for (unsigned int k = 0; k < dofs.active_cells.size(); ++k)
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int c = 0; c < 2; ++c)
            {
              const unsigned int i = dofs.index(k, v, c);
              if (i < n_owned)
                u.local_element(i) = profile[i] * (c == 0 ? a : b);
            }
      u.update_ghost_values();
      f = 0.;
      sums = cohesive.add_forces(u, f);
      f.compress(VectorOperation::add);
      cohesive.commit_state();
      cohesive.write_crack_pattern(".", step, step * 1e-9, u);

      Tensor<1, 2>      F_B;
      std::vector<bool> seen(n_owned, false);
      for (unsigned int k = 0; k < dofs.active_cells.size(); ++k)
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int c = 0; c < 2; ++c)
            {
              const unsigned int i = dofs.index(k, v, c);
              if (i < n_owned && !seen[i] && grain_of_local[i] == int(B))
                {
                  seen[i] = true;
                  F_B[c] += f.local_element(i);
                }
            }
      F_B = Utilities::MPI::sum(F_B, comm);
      const double dissipated = Utilities::MPI::sum(sums.dissipated_energy, comm);
      const double softening  = Utilities::MPI::sum(sums.softening_length, comm);
      const double failed     = Utilities::MPI::sum(sums.failed_length, comm);
      const unsigned int n_softening = Utilities::MPI::sum(sums.n_softening, comm);
      const unsigned int n_failed    = Utilities::MPI::sum(sums.n_failed, comm);
      const double D = lambda <= lambda_cr ? 0. :
                       lambda >= 1.        ? G_IC :
                                             G_IC * (lambda - lambda_cr) /
                                        (1 - lambda_cr);
      deallog << "lambda " << lambda << ": dissipated "
              << (D == 0 ? std::to_string(dissipated) :
                           "/ (D H) = " + std::to_string(dissipated / (D * H)))
              << ", softening length / H " << softening / H
              << ", failed length / H " << failed / H << ", facets softening "
              << n_softening << ", failed " << n_failed << std::endl;
      if (lambda >= 1.)
        deallog << "  dissipated = G_IC x failed length "
                << (std::abs(dissipated - G_IC * failed) < 1e-12 * G_IC * H)
                << ", force on B " << F_B.norm() << " N/m" << std::endl;
    }

  if (rank == 0)
    {
      std::ifstream      in("cohesive-00003.vtu");
      std::ostringstream text;
      text << in.rdbuf();
      const std::string s     = text.str();
      unsigned int n_status[3] = {0, 0, 0}, n_lines = 0;
      for (const double x : data_array(s, "status"))
        ++n_status[static_cast<unsigned int>(x)];
      for (const double x : data_array(s, "types"))
        n_lines += (x == 3); // VTK_LINE
      std::ifstream      pvd_in("cohesive.pvd");
      std::ostringstream pvd;
      pvd << pvd_in.rdbuf();
      deallog << "crack pattern: " << n_lines << " line elements, status "
              << "intact/softening/failed " << n_status[0] << '/' << n_status[1]
              << '/' << n_status[2] << ", pvd lists "
              << count(pvd.str(), "<DataSet") << " files" << std::endl;
    }
  deallog << "OK" << std::endl;
}
