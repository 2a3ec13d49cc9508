// Minimal test harness in the spirit of deal.II's tests/tests.h (which is not
// installed by Debian): deallog goes to the file "output" that the deal.II
// test scripts compare with NAME.output by numdiff.
#ifndef grainshear_tests_h
#define grainshear_tests_h

#include <deal.II/base/logstream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/utilities.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

namespace GrainShearTests
{
  /// The vector (a, b).
  inline dealii::Tensor<1, 2>
  vec(const double a, const double b)
  {
    dealii::Tensor<1, 2> t;
    t[0] = a;
    t[1] = b;
    return t;
  }

  /// The whole content of file @p name (empty if it cannot be read).
  inline std::string
  read_file(const std::string &name)
  {
    std::ifstream     in(name, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  inline std::ofstream &
  logfile()
  {
    static std::ofstream file;
    return file;
  }

  /// Send deallog to "output" with a fixed number of digits; on MPI runs only
  /// rank 0 writes, so the file does not depend on the number of ranks.
  inline void
  initlog(const unsigned int precision = 6)
  {
    const bool root =
      !dealii::Utilities::MPI::job_supports_mpi() ||
      dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
    if (root)
      {
        logfile().open("output");
        logfile() << std::setprecision(precision);
        dealii::deallog.attach(logfile(), /*print_job_id=*/false);
      }
    dealii::deallog.depth_console(0);
    dealii::deallog.precision(precision);
  }

  /// @p text with every run of white space replaced by one space: deal.II
  /// wraps exception messages, so tests compare them in this form.
  inline std::string
  collapse_white_space(const std::string &text)
  {
    std::string out;
    for (const char c : text)
      if (!std::isspace(static_cast<unsigned char>(c)))
        out += c;
      else if (!out.empty() && out.back() != ' ')
        out += ' ';
    return out;
  }

  /// The message @p f throws (white space collapsed), or "accepted".
  template <typename F>
  std::string
  refusal(const F &f)
  {
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        return collapse_white_space(e.what());
      }
    return "accepted";
  }
} // namespace GrainShearTests

#endif
