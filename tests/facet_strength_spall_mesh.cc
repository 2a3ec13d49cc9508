// The crack statistics do not depend on the element size when the strength
// field belongs to the grain boundaries (Materials/Grain boundaries/
// Strength field = grain boundary). The spall of polycrystal_extrinsic (b)
// (tests/polycrystal_runs.h: 8 x 20 um specimen of 40 Voronoi grains of
// d = 2 um on a 5 um elastic steel target, V0 = 50 m/s, free top and
// bottom, extrinsic grain boundaries, Weibull T_max and K_IC of modulus
// m = 3 and scales 0.5 GPa, 1.7 MPa m^1/2), run to 6 ns for an ensemble of
// strength seeds at the polycrystal element size h = 0.5 um and h/2 =
// 0.25 um (the same tessellation; the steel keeps 0.5 um).
// Reference: the ensemble. With n seeds, the two means of the failed
// fraction of the grain-boundary length differ by less than 2 standard
// errors of their difference, 2 sqrt((s_h^2 + s_h/2^2)/n), s the standard
// deviations over the seeds (a two-sample test at about 95 %; the seeds
// are fixed, so the outcome is reproducible). The same seeds with the
// strength drawn per facet (Strength field = facet, the per-mesh field) are
// printed beside it: there a boundary has more independent draws on the
// finer mesh, so a seed's h and h/2 runs crack different boundaries. Checked
// too: seed by seed, the grain-boundary field's h and h/2 runs agree better
// than the facet field's (mean |f_h - f_h/2| over the seeds; measured
// 0.0058 against 0.012), i.e. the same seed is the same specimen on both
// meshes.
// Only checks and 2-digit statistics are printed (the runs are serial).
#include <cmath>
#include <iostream>
#include <vector>

#include "polycrystal_runs.h"
#include "simulation.h"
#include "tests.h"

namespace
{
  using GrainShearTests::rounded;

  struct Ensemble
  {
    double mean = 0, sigma = 0;
  };

  Ensemble
  statistics(const std::vector<double> &x)
  {
    Ensemble e;
    for (const double v : x)
      e.mean += v / x.size();
    for (const double v : x)
      e.sigma += (v - e.mean) * (v - e.mean) / (x.size() - 1);
    e.sigma = std::sqrt(e.sigma);
    return e;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(5);
  const unsigned int n_seeds = 6;
  double             paired[2]; // grain boundary, facet
  for (const std::string field : {"grain boundary", "facet"})
    {
      std::vector<double> failed[2]; // h, h/2
      for (unsigned int seed = 1; seed <= n_seeds; ++seed)
        for (const unsigned int fine : {0u, 1u})
          {
            const std::string gb =
              "  set Activation = extrinsic\n"
              "  set Strength distribution = Weibull\n"
              "  set Strength field = " +
              field + "\n  set Seed = " + std::to_string(seed) + "\n";
            const std::string mesh =
              fine ? "subsection Geometry\n subsection Polycrystal\n"
                     "  set Element size = 0.25\n end\nend\n" :
                     "";
            const auto rows = GrainShearTests::run_simulation(
              GrainShearTests::polycrystal_run(
                "polycrystal", 50, 0.5, 2e4, "free", 0.006, "out_spall", gb) +
              mesh);
            failed[fine].push_back(rows.back().cracked_fraction_failed);
            std::cout << field << ", seed " << seed << (fine ? ", h/2" : ", h")
                      << ": failed " << rows.back().cracked_fraction_failed
                      << ", facets " << rows.back().n_failed_facets << std::endl;
          }
      const Ensemble h = statistics(failed[0]), h2 = statistics(failed[1]);
      const double   tolerance =
        2 * std::sqrt((h.sigma * h.sigma + h2.sigma * h2.sigma) / n_seeds);
      // The facet field's statistics are not printed: one of its runs
      // (seed 5, h/2) fails 37 facets, but which 37 (failed fraction 0.0758
      // or 0.0773) depends on round-off that changes with the process's
      // memory layout (the same binary, run from two directories); its
      // means then round to 0.09 or 0.089.
      if (field == "grain boundary")
        dealii::deallog << "Strength field = " << field
                        << ": failed fraction over " << n_seeds
                        << " seeds, h: mean " << rounded(h.mean, 2) << " sigma "
                        << rounded(h.sigma, 1) << "; h/2: mean "
                        << rounded(h2.mean, 2) << " sigma "
                        << rounded(h2.sigma, 1) << std::endl;
      else
        dealii::deallog << "Strength field = " << field << ": over " << n_seeds
                        << " seeds" << std::endl;
      dealii::deallog << "  means within 2 standard errors of their "
                         "difference: "
                      << (std::abs(h.mean - h2.mean) < tolerance) << std::endl;
      double &pair = paired[field == "facet"];
      pair         = 0;
      for (unsigned int k = 0; k < n_seeds; ++k)
        pair += std::abs(failed[0][k] - failed[1][k]) / n_seeds;
      dealii::deallog << "  seed by seed, mean |f_h - f_h/2| "
                      << rounded(pair, 2) << std::endl;
      std::cout << field << ": difference " << h2.mean - h.mean
                << ", tolerance " << tolerance << std::endl;
    }
  dealii::deallog << "grain-boundary field closer seed by seed than the "
                     "facet field: "
                  << (paired[0] < paired[1]) << std::endl;
  dealii::deallog << "OK" << std::endl;
}
