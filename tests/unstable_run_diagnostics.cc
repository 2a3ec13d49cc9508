// Runs that go wrong must stop cleanly and say where and when (README, "Exit
// codes"). Through the executable's test hook (GRAINSHEAR_TEST_HOOK, read by
// source/main.cc):
//  - "nan:10" puts a NaN into the velocity of one specimen node after step
//    10 of a short elastic run. Reference: the program's contract: exit 3;
//    the message names the time and step (the next history row, step 10
//    at t = 10 dt = 0.000479 us), the value, the node and its cell; the
//    fields of the state at the stop are written (fields.pvd lists the
//    initial state and the stop) and the run summary gives the reason. On
//    1 rank and on 2 ranks (one message, from rank 0).
//  - "setup-error:1" makes the setup fail on MPI rank 1 alone, while rank 0
//    goes on into the collective calls of the setup. Reference: no hang
//    (a 120 s limit; the program waits 10 s for the other ranks, then
//    aborts them), exit 2 on mpirun, the message with the rank, and no
//    output directory (nothing written).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests.h"

namespace
{
  using GrainShearTests::read_file;
  namespace fs = std::filesystem;

  /// The line of @p text that starts with "grainshear:", or "(none)".
  std::string
  program_message(const std::string &text)
  {
    std::istringstream in(text);
    std::string        line;
    while (std::getline(in, line))
      if (line.rfind("grainshear:", 0) == 0)
        return line;
    return "(none)";
  }

  int
  run(const std::string &command)
  {
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  /// Lines of @p file containing @p what.
  unsigned int
  count(const std::string &file, const std::string &what)
  {
    std::istringstream in(read_file(file));
    std::string        line;
    unsigned int       n = 0;
    while (std::getline(in, line))
      n += line.find(what) != std::string::npos;
    return n;
  }

  std::string
  parameters(const std::string &directory)
  {
    return "subsection Geometry\n  subsection Stack\n    set Width = 10\n"
           "    set Specimen height = 20\n    set Anvil layer height = 10\n"
           "    set Element size = 1\n    set Maximum element size = 1\n"
           "  end\nend\n"
           "subsection Materials\n  subsection Steel\n    set Model = elastic\n"
           "  end\n  subsection Ceramic\n    set Model = isotropic\n  end\nend\n"
           "subsection Solver\n  subsection Time stepping\n"
           "    set End time = 0.02\n  end\nend\n"
           "subsection Output\n  set Directory = " +
           directory +
           "\n  set Field format = vtu\n  set Progress interval = 0\n"
           "  set Print timings = false\nend\n";
  }
} // namespace

int
main()
{
  using dealii::deallog;
  GrainShearTests::initlog();
  const std::string exe = GRAINSHEAR_EXECUTABLE;

  for (const std::string launcher : {std::string(""), std::string("mpirun -np 2 ")})
    {
      const std::string name = launcher.empty() ? "nan_one_rank" : "nan_two_ranks";
      fs::remove_all(name);
      std::ofstream(name + ".prm") << parameters(name);
      const int code = run("GRAINSHEAR_TEST_HOOK=nan:10 timeout 120 " + launcher +
                           exe + " " + name + ".prm > " + name + ".log 2>&1");
      const std::string log = read_file(name + ".log");
      deallog << name << ": exit " << code << "; " << program_message(log)
              << std::endl
              << name << ": messages from grainshear: "
              << count(name + ".log", "grainshear:") << ", field outputs in "
              << "fields.pvd: " << count(name + "/fields.pvd", "<DataSet")
              << ", summary gives the reason: "
              << (read_file(name + "/summary.txt").find("went unstable") !=
                      std::string::npos ?
                    "yes" :
                    "no")
              << std::endl;
    }

  {
    const std::string name = "setup_error_one_rank";
    fs::remove_all(name);
    std::ofstream(name + ".prm") << parameters(name);
    const int code = run("GRAINSHEAR_TEST_HOOK=setup-error:1 timeout 120 "
                         "mpirun -np 2 " +
                         exe + " " + name + ".prm > " + name + ".log 2>&1");
    deallog << name << ": exit " << code << "; "
            << program_message(read_file(name + ".log")) << std::endl
            << name << ": output directory created: "
            << (fs::exists(name) ? "yes" : "no") << std::endl;
  }
}
