// Bad input to the grainshear executable: an unknown entry, a value out of
// range, a selection typo, a failed cross-check and a missing file must each
// give exit code 2 and a message naming the file, the line and the parameter
// (the expected text below is deal.II's ParameterHandler wording, reduced to
// its "additional information"), and must not create the output directory
// (nothing half-written). The cross-checks of the stack layout (a gap on a
// bonded interface, a polycrystal between bonded anvils) are refused the same
// way. What only mesh building can find (a roughness the width cannot carry,
// a rough upper surface on a bonded interface) also exits with 2 and a message
// naming the subsection; it comes after the output directory exists, so those
// cases write elsewhere. Values that parse but make no physical or practical
// sense (a melting point below the reference temperature, sizes that would
// ask for 1e11 cells or more, an initial temperature above melting, an end
// time of 1e300 us) are refused the same way. A correct file followed by --print-parameters and
// --help must exit 0.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests.h"

namespace
{
  int
  run(const std::string &arguments, std::string &message)
  {
    const int status = std::system((std::string(GRAINSHEAR_EXECUTABLE) + " " +
                                    arguments + " > stdout_run 2> stderr_run")
                                     .c_str());
    std::ifstream     in("stderr_run");
    std::stringstream s;
    s << in.rdbuf();
    message = s.str();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  void
  check(const std::string &name, const std::string &content)
  {
    {
      std::ofstream prm(name);
      prm << content;
    }
    std::string message;
    const int   code = run(name, message);
    dealii::deallog << name << ": exit code " << code << std::endl << message;
  }
} // namespace

int
main()
{
  GrainShearTests::initlog();
  std::filesystem::remove_all("must_not_exist");
  check(
    "unknown_entry.prm",
    "subsection Output\n  set Directory = must_not_exist\n  set Histroy interval = 1\nend\n");
  check("out_of_range.prm",
        "subsection Output\n  set Directory = must_not_exist\nend\n"
        "subsection Loading\n  set Pressure-shear angle = 95\nend\n");
  check("bad_selection.prm",
        "subsection Output\n  set Directory = must_not_exist\nend\n"
        "subsection Loading\n  set Top boundary = absorbent\nend\n");
  check(
    "cross_check.prm",
    "subsection Output\n  set Directory = must_not_exist\nend\n"
    "subsection Geometry\n  subsection Stack\n    set Element size = 3\n  end\nend\n");
  check("gap_bonded.prm",
        "subsection Output\n  set Directory = must_not_exist\nend\n"
        "subsection Geometry\n  subsection Stack\n    set Gap = 1\n  end\nend\n");
  check("polycrystal_bonded.prm",
        "subsection Output\n  set Directory = must_not_exist\nend\n"
        "subsection Geometry\n  subsection Stack\n"
        "    set Specimen mesh = polycrystal\n  end\nend\n");
  // Values that parse but make no sense: a law constant the law refuses,
  // sizes that would allocate the machine away (once a segmentation fault
  // and an out-of-memory death), the anvils starting molten.
  check("melting_below_reference.prm",
        "subsection Output\n  set Directory = must_not_exist\nend\n"
        "subsection Materials\n  subsection Steel\n"
        "    set Melting temperature = 200\n  end\nend\n");
  check("huge_width.prm",
        "subsection Output\n  set Directory = must_not_exist\nend\n"
        "subsection Geometry\n  subsection Stack\n    set Width = 1e300\n"
        "  end\nend\n");
  check("tiny_element.prm",
        "subsection Output\n  set Directory = must_not_exist\nend\n"
        "subsection Geometry\n  subsection Stack\n    set Element size = 0.001\n"
        "    set Maximum element size = 0.001\n  end\nend\n");
  check("molten_start.prm",
        "subsection Output\n  set Directory = must_not_exist\nend\n"
        "subsection Physics\n  subsection Heat\n"
        "    set Initial temperature = 5000\n  end\nend\n");
  // Found once the step is known, after the output directory exists.
  check("endless_run.prm",
        "subsection Output\n  set Directory = setup_errors\nend\n"
        "subsection Solver\n  subsection Time stepping\n"
        "    set End time = 1e300\n  end\nend\n");
  // λ = 15 µm on a 50 µm wide cell: 50/3 and 50/4 are both more than 10 %
  // off (doc/roughness.md).
  check("roughness_width.prm",
        "subsection Output\n  set Directory = setup_errors\nend\n"
        "subsection Geometry\n  subsection Stack\n    set Width = 50\n"
        "    set Target interface = contact\n  end\n"
        "  subsection Roughness\n    subsection Target top\n"
        "      set Model = generated\n    end\n  end\nend\n");
  check("roughness_bonded_upper.prm",
        "subsection Output\n  set Directory = setup_errors\nend\n"
        "subsection Geometry\n  subsection Roughness\n"
        "    subsection Specimen bottom\n      set Model = generated\n"
        "      set Mean peak spacing = 20\n    end\n  end\nend\n");
  std::string message;
  dealii::deallog << "missing file: exit code "
                  << run("no_such_file.prm", message) << std::endl
                  << message;
  dealii::deallog << "output directory created: "
                  << std::filesystem::exists("must_not_exist") << std::endl;
  dealii::deallog << "--print-parameters: exit code "
                  << run("--print-parameters", message) << std::endl;
  dealii::deallog << "--help: exit code " << run("--help", message)
                  << std::endl;
  dealii::deallog << "no argument: exit code " << run("", message) << std::endl;
  dealii::deallog << "OK" << std::endl;
}
