#ifndef grainshear_parameters_run_parameters_h
#define grainshear_parameters_run_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/roughness.h>
#include <grainshear/geometry/stack.h>
#include <grainshear/materials/cohesive_triangular.h>
#include <grainshear/materials/facet_strength.h>
#include <grainshear/materials/law_table.h>
#include <grainshear/physics/contact.h>
#include <grainshear/output/field_output.h>
#include <grainshear/physics/heat_conduction.h>
#include <grainshear/physics/loading.h>
#include <grainshear/solver/mesh_refinement.h>
#include <grainshear/solver/residual_stress.h>
#include <grainshear/solver/time_stepping.h>

#include <array>
#include <stdexcept>
#include <string>

namespace GrainShear
{
  namespace Parameters
  {
    /**
     * All parameters of a run. Each part is declared by the layer that uses
     * it (in the paper's units); this struct only gathers them so that one
     * ParameterHandler reads one file.
     */
    struct RunParameters
    {
      Geometry::StackParameters      stack;
      Geometry::PolycrystalParameters polycrystal;
      /// Per surface, in the order of Geometry::contact_surfaces.
      std::array<Geometry::RoughnessParameters, 4> roughness;
      /// Subsection "Materials/Grain boundaries": the cohesive law and the
      /// per-facet strengths (read after parsing, see parse_remaining()).
      Materials::CohesiveTriangular::Parameters   cohesive;
      Materials::FacetStrengthSampler::Parameters facet_strength;
      Physics::ContactParameters                  contact;
      Materials::SteelParameters     steel;
      Materials::CeramicParameters   ceramic;
      Physics::LoadingParameters     loading;
      Physics::HeatParameters        heat;
      Solver::TimeSteppingParameters time_stepping;
      Solver::MeshRefinementParameters mesh_refinement;
      Solver::ResidualStressParameters residual_stress;
      Output::OutputParameters       output;

      /// Declare every entry in @p prm, bound to the members above.
      void
      declare(dealii::ParameterHandler &prm);

      /// Read the parts declared with declare_entry (not bound to members)
      /// and run the cross-checks; after parsing.
      void
      parse_remaining(dealii::ParameterHandler &prm);
    };

    /// The "additional information" of a deal.II exception (what an
    /// ExcMessage says), without the source location: for the user.
    std::string
    user_message(const dealii::ExceptionBase &e);

    /// A problem with the input, with a message meant for the user.
    class InputError : public std::runtime_error
    {
    public:
      using std::runtime_error::runtime_error;
    };

    /**
     * Read @p filename into @p run (through @p prm, which must be fresh).
     * Unknown entries, values out of range, unbalanced subsections and
     * failed cross-checks throw InputError naming the file, the line and the
     * parameter.
     */
    void
    read_parameter_file(const std::string        &filename,
                        dealii::ParameterHandler &prm,
                        RunParameters            &run);

    /// The same from a string (tests); @p name stands in for the file name.
    void
    read_parameter_string(const std::string        &text,
                          dealii::ParameterHandler &prm,
                          RunParameters            &run);
  } // namespace Parameters
} // namespace GrainShear

#endif
