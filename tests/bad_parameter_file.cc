// Bad input to the grainshear executable: an unknown entry, a value out of
// range, a selection typo, a failed cross-check and a missing file must each
// give exit code 2 and a message naming the file, the line and the parameter
// (the expected text below is deal.II's ParameterHandler wording, reduced to
// its "additional information"), and must not create the output directory
// (nothing half-written). The cross-checks of the stack layout (a gap on a
// bonded interface, a polycrystal between bonded anvils) are refused the same
// way. What only mesh building can find (a roughness the width cannot carry,
// a rough upper surface on a bonded interface) also exits with 2 and a message
// naming the subsection; setup errors write nothing either (the directory
// setup_errors is not created). Values that parse but make no physical or practical
// sense (a melting point below the reference temperature, sizes that would
// ask for 1e11 cells or more, an initial temperature above melting, an end
// time of 1e300 us) are refused the same way. A used output directory: a
// short valid run into used_dir succeeds; the same run again exits 2 naming
// Output/Directory and Output/Overwrite, and leaves the earlier histories
// alone; with --overwrite it succeeds, removes the earlier run's files (a
// stale field piece planted there) and keeps the user's other files (a
// notes.txt), and histories.csv starts with the provenance line ("#
// GrainShear", the revision and the parameters' hash). --print-parameters
// and --help must exit 0.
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
  std::filesystem::remove_all("setup_errors");
  std::filesystem::remove_all("used_dir");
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
                  << std::filesystem::exists("must_not_exist")
                  << ", by setup errors: "
                  << std::filesystem::exists("setup_errors") << std::endl;

  // A used directory.
  {
    std::ofstream prm("short_run.prm");
    prm << "subsection Output\n  set Directory = used_dir\n"
           "  set Field format = none\n  set Progress interval = 0\n"
           "  set Print timings = false\nend\n"
           "subsection Solver\n  subsection Time stepping\n"
           "    set End time = 0.0005\n  end\nend\n";
  }
  dealii::deallog << "short run: exit code " << run("short_run.prm", message)
                  << std::endl;
  const auto size = std::filesystem::file_size("used_dir/histories.csv");
  std::ofstream("used_dir/fields_99999.0.vtu") << "stale";
  std::ofstream("used_dir/notes.txt") << "mine";
  dealii::deallog << "again: exit code " << run("short_run.prm", message)
                  << std::endl
                  << message;
  dealii::deallog << "earlier histories kept: "
                  << (std::filesystem::file_size("used_dir/histories.csv") ==
                      size)
                  << std::endl;
  dealii::deallog << "with --overwrite: exit code "
                  << run("--overwrite short_run.prm", message) << std::endl;
  std::string first_line;
  std::getline(std::ifstream("used_dir/histories.csv") >> std::ws, first_line);
  dealii::deallog << "stale piece removed: "
                  << !std::filesystem::exists("used_dir/fields_99999.0.vtu")
                  << ", notes.txt kept: "
                  << std::filesystem::exists("used_dir/notes.txt")
                  << ", provenance line: "
                  << (first_line.rfind("# GrainShear ", 0) == 0 &&
                      first_line.find("revision") != std::string::npos &&
                      first_line.find("hash 0x") != std::string::npos)
                  << std::endl;
  dealii::deallog << "--print-parameters: exit code "
                  << run("--print-parameters", message) << std::endl;
  dealii::deallog << "--help: exit code " << run("--help", message)
                  << std::endl;
  dealii::deallog << "no argument: exit code " << run("", message) << std::endl;
  dealii::deallog << "OK" << std::endl;
}
