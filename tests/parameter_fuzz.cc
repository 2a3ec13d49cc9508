// Fuzzing the grainshear executable with malformed and hostile parameter
// files, as a new user might write them. The reference is the program's
// contract (README, "Exit codes"): every run ends with exit code 0 (the value
// is valid and the short run completes), 2 (bad input, with a message on
// stderr that starts with "grainshear:") or 3 (the run went unstable, with
// such a message), within a time limit; never a crash (a signal, exit 1, an
// uncaught exception), a hang, or a refusal without a message. A refusal
// (exit 2) must also leave no output directory behind.
// Cases, generated from `grainshear --print-parameters` (so new parameters
// are fuzzed without editing this test):
// - every numeric parameter in turn set to one of 0, -1, 1e300, nan and
//   1e-300 (cycling through the list, deterministically), into a short
//   valid base run (the default case for 0.5 ns, no field output);
// - syntax: a missing "end", an unknown subsection, a "set" without "=",
//   an empty value, a non-number, binary junk, a file that includes itself,
//   an empty file;
// - bad auxiliary files: a roughness profile file and a seeds file that do
//   not exist, an empty one, one with a single point;
// - unusable output paths: a Directory that is an existing file, one below
//   a file;
// - a few of them again on 2 ranks (the ranks must agree and all end).
// Printed: the number of cases per outcome (regression figures: a change
// says a validation moved) and every case that broke the contract (none;
// the first version of this test found a segmentation fault for a file that
// includes itself, now refused with its include chain). About 2 minutes.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests.h"

namespace
{
  using GrainShearTests::read_file;
  struct Outcome
  {
    int         code;    ///< exit code, -1 for a signal, 124 for the time limit
    std::string message; ///< stderr
  };

  Outcome
  run(const std::string &launcher, const std::string &file)
  {
    const std::string command = "timeout 120 " + launcher +
                                std::string(GRAINSHEAR_EXECUTABLE) + " " +
                                file + " > fuzz_stdout 2> fuzz_stderr";
    const int status = std::system(command.c_str());
    Outcome   o;
    o.code    = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.message = read_file("fuzz_stderr");
    return o;
  }

  /// The base run: short, no fields, its own directory per case.
  std::string
  base(const std::string &directory)
  {
    return "subsection Output\n  set Directory = " + directory +
           "\n  set Field format = none\n  set Progress interval = 0\n"
           "  set Print timings = false\nend\n"
           "subsection Solver\n  subsection Time stepping\n"
           "    set End time = 0.0005\n  end\nend\n";
  }

  /// "subsection A / subsection B / set N = V / end / end" text for the
  /// parameter at @p path (subsections) with @p value.
  std::string
  setting(const std::vector<std::string> &path,
          const std::string              &name,
          const std::string              &value)
  {
    std::string s;
    for (const auto &p : path)
      s += "subsection " + p + "\n";
    s += "set " + name + " = " + value + "\n";
    for (unsigned int i = 0; i < path.size(); ++i)
      s += "end\n";
    return s;
  }

  struct Parameter
  {
    std::vector<std::string> path;
    std::string              name, value;
  };

  /// Every parameter of --print-parameters with its subsection path.
  std::vector<Parameter>
  parameters()
  {
    std::system((std::string(GRAINSHEAR_EXECUTABLE) +
                 " --print-parameters > fuzz_all.prm")
                  .c_str());
    std::ifstream            in("fuzz_all.prm");
    std::vector<std::string> path;
    std::vector<Parameter>   list;
    std::string              line;
    while (std::getline(in, line))
      {
        const auto first = line.find_first_not_of(' ');
        if (first == std::string::npos || line[first] == '#')
          continue;
        line = line.substr(first);
        if (line.rfind("subsection ", 0) == 0)
          path.push_back(line.substr(11));
        else if (line == "end")
          path.pop_back();
        else if (line.rfind("set ", 0) == 0)
          {
            const auto eq = line.find('=');
            std::string name = line.substr(4, eq - 4);
            name.erase(name.find_last_not_of(' ') + 1);
            std::string value = line.substr(eq + 1);
            value.erase(0, value.find_first_not_of(' '));
            list.push_back({path, name, value});
          }
      }
    return list;
  }

  bool
  is_number(const std::string &s)
  {
    char *end = nullptr;
    std::strtod(s.c_str(), &end);
    return !s.empty() && end != nullptr && *end == '\0';
  }
} // namespace

int
main()
{
  GrainShearTests::initlog();
  std::filesystem::remove_all("fuzz");
  std::filesystem::create_directories("fuzz");

  std::map<std::string, std::string> cases; // name -> file text
  const auto all = parameters();
  const std::vector<std::string> values = {"0", "-1", "1e300", "nan", "1e-300"};
  unsigned int                   k      = 0;
  for (const auto &p : all)
    if (is_number(p.value))
      {
        std::string name;
        for (const auto &s : p.path)
          name += s + "/";
        name += p.name + " = " + values[k % values.size()];
        cases[name] = setting(p.path, p.name, values[k % values.size()]);
        ++k;
      }
  cases["syntax: missing end"] = "subsection Output\n  set Print timings = false\n";
  cases["syntax: unknown subsection"] = "subsection Nowhere\nend\n";
  cases["syntax: set without ="] = "subsection Output\n  set Print timings\nend\n";
  cases["syntax: empty value"] =
    setting({"Geometry", "Stack"}, "Width", "");
  cases["syntax: not a number"] =
    setting({"Loading"}, "Impact velocity", "fast");
  cases["syntax: binary junk"] = std::string("\x01\x02\xff\xfe set = \x7f\n", 13);
  cases["syntax: empty file"]  = "";
  cases["aux: missing profile file"] =
    "subsection Geometry\n subsection Stack\n  set Target interface = contact\n"
    " end\n subsection Roughness\n  subsection Target top\n"
    "   set Model = file\n   set Profile file = no_such_profile.txt\n"
    "  end\n end\nend\n";
  cases["aux: empty profile file"] =
    "subsection Geometry\n subsection Stack\n  set Target interface = contact\n"
    " end\n subsection Roughness\n  subsection Target top\n"
    "   set Model = file\n   set Profile file = fuzz_empty.txt\n"
    "  end\n end\nend\n";
  cases["aux: missing seeds file"] =
    "subsection Geometry\n subsection Stack\n  set Specimen mesh = polycrystal\n"
    " end\n subsection Polycrystal\n  set Seeds file = no_such_seeds.txt\n"
    " end\nend\n";
  cases["aux: seeds file with one point"] =
    "subsection Geometry\n subsection Stack\n  set Specimen mesh = polycrystal\n"
    " end\n subsection Polycrystal\n  set Seeds file = fuzz_one_seed.txt\n"
    " end\nend\n";
  std::ofstream("fuzz_empty.txt");
  std::ofstream("fuzz_one_seed.txt") << "10 20\n";
  std::ofstream("fuzz_a_file") << "not a directory\n";

  unsigned int             n = 0;
  std::map<int, unsigned>  by_code;
  std::vector<std::string> broken;
  const auto check = [&](const std::string &name,
                         const std::string &text,
                         const std::string &launcher,
                         const std::string &directory_override) {
    const std::string directory =
      directory_override.empty() ? "fuzz/case_" + std::to_string(n) :
                                   directory_override;
    const std::string file = "fuzz/case_" + std::to_string(n) + ".prm";
    {
      std::ofstream out(file, std::ios::binary);
      // The base first: a case's own setting of the same entry wins.
      out << base(directory) << text;
    }
    ++n;
    const Outcome o = run(launcher, file);
    ++by_code[o.code];
    const bool message = o.message.find("grainshear:") != std::string::npos;
    std::string why;
    if (o.code != 0 && o.code != 2 && o.code != 3)
      why = o.code == 124 ? "time limit" :
            o.code < 0    ? "signal" :
                            "exit code " + std::to_string(o.code);
    else if (o.code != 0 && !message)
      why = "no message";
    else if (o.code == 2 && directory_override.empty() &&
             std::filesystem::exists(directory))
      why = "refused but wrote " + directory;
    if (!why.empty())
      broken.push_back(name + " (" + launcher + "): " + why + ": " +
                       o.message.substr(0, 300));
  };
  // The self-including file needs its own name.
  {
    const std::string file = "fuzz/self.prm";
    std::ofstream(file) << "include " << file << "\n";
    cases["syntax: includes itself"] = "include " + file + "\n";
  }
  for (const auto &[name, text] : cases)
    check(name, text, "", "");
  check("output: Directory is a file", "", "", "fuzz_a_file");
  check("output: Directory below a file", "", "", "fuzz_a_file/below");
  // On 2 ranks: a refusal at parse time, one at setup, an output error and
  // a valid run.
  const std::string two = "mpirun -np 2 ";
  check("2 ranks: not a number", cases["syntax: not a number"], two, "");
  check("2 ranks: seeds file with one point",
        cases["aux: seeds file with one point"],
        two,
        "");
  check("2 ranks: Directory is a file", "", two, "fuzz_a_file");
  check("2 ranks: valid", "", two, "");

  dealii::deallog << "cases: " << n << std::endl;
  for (const auto &[code, count] : by_code)
    dealii::deallog << "exit code " << code << ": " << count << std::endl;
  dealii::deallog << "broken: " << broken.size() << std::endl;
  for (const auto &b : broken)
    dealii::deallog << "  " << b << std::endl;
  std::filesystem::remove_all("fuzz");
  dealii::deallog << "OK" << std::endl;
}
