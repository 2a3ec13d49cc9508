#include <grainshear/materials/law_table.h>
#include <grainshear/parameters/run_parameters.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace GrainShear
{
  namespace Parameters
  {
    using namespace dealii;

    void
    RunParameters::declare(ParameterHandler &prm)
    {
      stack.declare(prm);
      polycrystal.declare(prm);
      for (unsigned int s = 0; s < roughness.size(); ++s)
        roughness[s].declare(prm,
                             std::string("Geometry/Roughness/") +
                               Geometry::surface_name(s));
      steel.declare(prm);
      ceramic.declare(prm);
      loading.declare(prm);
      heat.declare(prm);
      time_stepping.declare(prm);
      mesh_refinement.declare(prm);
      residual_stress.declare(prm);
      output.declare(prm);
      contact.declare(prm);
      prm.enter_subsection("Materials");
      prm.enter_subsection("Grain boundaries");
      Materials::CohesiveTriangular::Parameters::declare_parameters(prm);
      Materials::FacetStrengthSampler::Parameters::declare_parameters(prm);
      prm.leave_subsection();
      prm.leave_subsection();
    }

    void
    RunParameters::parse_remaining(ParameterHandler &prm)
    {
      prm.enter_subsection("Materials");
      prm.enter_subsection("Grain boundaries");
      cohesive.parse_parameters(prm);
      facet_strength.parse_parameters(prm);
      prm.leave_subsection();
      prm.leave_subsection();
      // The laws check their own constants: built once here, so that a bad
      // constant is an input error before anything is written.
      const Materials::CohesiveTriangular law(cohesive);
      (void)law;
      const Materials::LawTable laws(steel, ceramic);
      (void)laws;
      if (residual_stress.enabled)
        {
          const std::string where = "Solver/Residual stress/Enabled = true";
          AssertThrow(ceramic.model == "anisotropic",
                      ExcMessage(where + " needs Materials/Ceramic/Model = "
                                         "anisotropic (isotropic grains have "
                                         "no thermal mismatch)."));
          AssertThrow(stack.target_interface == "contact" &&
                        (!stack.with_flyer || stack.flyer_interface == "contact"),
                      ExcMessage(where + " needs Geometry/Stack/Target "
                                         "interface = contact and, with a "
                                         "flyer, Flyer interface = contact: "
                                         "the specimen is cooled on its own, "
                                         "not bonded to the anvils."));
        }
      AssertThrow(heat.initial_temperature < steel.melting_temperature,
                  ExcMessage("Physics/Heat/Initial temperature (" +
                             std::to_string(int(heat.initial_temperature)) +
                             " K) must be below Materials/Steel/Melting "
                             "temperature (" +
                             std::to_string(int(steel.melting_temperature)) +
                             " K): the anvils would start molten."));
      stack.check();
      if (stack.specimen_mesh == "polycrystal")
        polycrystal.check();
      AssertThrow(ceramic.orientation != "file" ||
                    ceramic.model != "anisotropic" ||
                    (stack.specimen_mesh == "polycrystal" &&
                     !polycrystal.microstructure_file.empty()),
                  ExcMessage("Materials/Ceramic/Orientation = file names "
                             "grains by their labels in a microstructure "
                             "file: set Geometry/Stack/Specimen mesh = "
                             "polycrystal and Geometry/Polycrystal/"
                             "Microstructure file, or choose random or "
                             "fixed."));
      for (const auto &r : roughness)
        r.check();
    }

    // deal.II's exceptions carry a long header (source file, function,
    // condition); the user needs the "additional information" only.
    std::string
    user_message(const ExceptionBase &e)
    {
      std::ostringstream s;
      e.print_info(s);
      std::string m = s.str();
      while (!m.empty() && (m.back() == '\n' || m.back() == ' '))
        m.pop_back();
      const std::string prefix = "    ";
      if (m.compare(0, prefix.size(), prefix) == 0)
        m.erase(0, prefix.size());
      return m;
    }

    namespace
    {
      template <typename Parse>
      void
      parse_and_check(const Parse      &parse,
                      ParameterHandler &prm,
                      RunParameters    &run)
      {
        try
          {
            parse();
            run.parse_remaining(prm);
          }
        catch (const ExceptionBase &e)
          {
            throw InputError(user_message(e));
          }
      }
    } // namespace

    namespace
    {
      /// Follow the include directives of @p filename (deal.II's
      /// ParameterHandler opens them relative to the working directory):
      /// an include cycle would recurse without end, a missing file is
      /// named with the line that asks for it.
      void
      check_includes(const std::string &filename, std::vector<std::string> &chain)
      {
        namespace fs = std::filesystem;
        std::error_code error;
        const std::string canonical = fs::weakly_canonical(filename, error).string();
        if (std::find(chain.begin(), chain.end(), canonical) != chain.end() ||
            chain.size() > 32)
          throw InputError("The parameter file <" + filename +
                           "> includes itself (through " +
                           std::to_string(chain.size()) + " include line(s)).");
        chain.push_back(canonical);
        std::ifstream in(filename);
        std::string   line;
        for (unsigned int n = 1; std::getline(in, line); ++n)
          {
            const auto first = line.find_first_not_of(" \t");
            if (first == std::string::npos ||
                line.compare(first, 8, "include ") != 0)
              continue;
            std::string name = line.substr(first + 8);
            name.erase(0, name.find_first_not_of(" \t"));
            name.erase(name.find_last_not_of(" \t\r") + 1);
            if (!std::ifstream(name))
              throw InputError("Line <" + std::to_string(n) + "> of file <" +
                               filename + ">: cannot open the included file <" +
                               name + ">.");
            check_includes(name, chain);
          }
        chain.pop_back();
      }
    } // namespace

    void
    read_parameter_file(const std::string &filename,
                        ParameterHandler  &prm,
                        RunParameters     &run)
    {
      {
        std::ifstream test(filename);
        if (!test)
          throw InputError("Cannot open the parameter file <" + filename +
                           ">.");
      }
      std::vector<std::string> chain;
      check_includes(filename, chain);
      run.declare(prm);
      parse_and_check([&]() { prm.parse_input(filename); }, prm, run);
    }

    void
    read_parameter_string(const std::string &text,
                          ParameterHandler  &prm,
                          RunParameters     &run)
    {
      run.declare(prm);
      parse_and_check([&]() { prm.parse_input_from_string(text); }, prm, run);
    }
  } // namespace Parameters
} // namespace GrainShear
