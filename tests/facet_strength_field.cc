// The grain-boundary strength field and the mesh (Materials/Grain
// boundaries/Strength field): the polycrystal specimen of
// tests/polycrystal_runs.h (40 Voronoi grains of 2 um, Weibull T_max with
// T0 = 5 GPa, m = 3, seed 1) meshed at polycrystal element size h = 1 um
// and h/2 = 0.5 um. References (by construction of the two fields):
// - Strength field = grain boundary: every facet between the same two
//   grains has the same T_max, and each boundary keeps its T_max from h to
//   h/2 (0 boundaries differ), so the field the cracks see is the same on
//   both meshes. The boundaries are matched by the labels of their grains
//   (their Voronoi seeds; the grain ids are numbered along the mesh). The
//   coarse mesh collapses grain-boundary edges shorter than h (Geometry/
//   Polycrystal/Minimum edge length = 1 h), so it lacks 16
//   short boundaries the fine one has (84 against 100), and its
//   length-weighted mean T_max differs by that (measured 1.2 %);
// - Strength field = facet (the default): a boundary has several draws (one
//   per facet), different at h and h/2: the field changes with the mesh
//   (most boundaries differ), though its length-weighted mean stays near the
//   Weibull mean T0 Gamma(1 + 1/m) = 4.465 GPa.
// Printed: facets, boundaries, boundaries with more than one T_max,
// boundaries whose T_max set differs between h and h/2, the weighted means.
#include <algorithm>
#include <map>
#include <set>

#include "polycrystal_runs.h"
#include "tests.h"

namespace
{
  /// A grain boundary: the unordered pair of its grains' labels (the
  /// grain ids are numbered along the mesh and change with h).
  using Boundary = std::pair<std::uint64_t, std::uint64_t>;

  struct Field
  {
    unsigned int                          n_facets = 0;
    std::map<Boundary, std::set<double>>  strengths;
    double                                weighted_mean = 0;
  };

  Field
  strength_field(const std::string &field, const double element_size)
  {
    const std::string text =
      GrainShearTests::polycrystal_run(
        "polycrystal", 50, 5, 10000, "absorbing", 0.001, "unused",
        "  set Strength distribution = Weibull\n"
        "  set Strength field = " + field + "\n") +
      "subsection Geometry\n subsection Polycrystal\n  set Element size = " +
      std::to_string(element_size) + "\n end\nend\n";
    dealii::ParameterHandler              prm;
    GrainShear::Parameters::RunParameters run;
    GrainShear::Parameters::read_parameter_string(text, prm, run);
    std::ofstream                log("/dev/null");
    GrainShear::Solver::TimeLoop loop(run, MPI_COMM_WORLD, log);
    loop.setup();
    loop.disable_timing_output();
    const auto &cohesive = loop.cohesive_force();
    Field       result;
    double      length = 0;
    for (unsigned int k = 0; k < cohesive.facet_records().size(); ++k)
      {
        const auto  &rec = cohesive.facet_records()[k];
        const double T   = cohesive.facet_laws()[k].max_traction;
        const auto a = loop.grain_labels().at(rec.grain[0]);
        const auto b = loop.grain_labels().at(rec.grain[1]);
        result.strengths[{std::min(a, b), std::max(a, b)}].insert(T);
        result.weighted_mean += T * rec.length;
        length += rec.length;
        ++result.n_facets;
      }
    result.weighted_mean /= length;
    return result;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog();
  using dealii::deallog;
  for (const std::string field : {"grain boundary", "facet"})
    {
      const Field coarse = strength_field(field, 1.0);
      const Field fine   = strength_field(field, 0.5);
      unsigned int several = 0, changed = 0, common = 0;
      for (const auto &[boundary, values] : coarse.strengths)
        {
          several += values.size() > 1;
          const auto other = fine.strengths.find(boundary);
          if (other != fine.strengths.end())
            {
              ++common;
              changed += other->second != values;
            }
        }
      for (const auto &[boundary, values] : fine.strengths)
        several += values.size() > 1;

      deallog << "Strength field = " << field << ": facets " << coarse.n_facets
              << " (h) and " << fine.n_facets << " (h/2), boundaries "
              << coarse.strengths.size() << " and " << fine.strengths.size()
              << " (" << common << " in both)" << std::endl
              << "  boundaries with more than one T_max (both meshes): "
              << several << "; boundaries whose T_max differ between h and "
              << "h/2: " << changed << std::endl
              << std::setprecision(4)
              << "  length-weighted mean T_max: " << 1e-9 * coarse.weighted_mean
              << " GPa (h), " << 1e-9 * fine.weighted_mean << " GPa (h/2)"
              << std::setprecision(6) << std::endl;
    }
}
