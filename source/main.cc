// grainshear: the command-line driver. Reads a parameter file (paper units),
// runs the explicit simulation and reports clear errors with exit codes:
//   0 success, 1 unexpected error, 2 bad input, 3 simulation went unstable.
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <grainshear/output/run_directory.h>
#include <grainshear/parameters/run_parameters.h>
#include <grainshear/solver/checkpoint.h>
#include <grainshear/solver/time_loop.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

namespace
{
  void
  print_usage(std::ostream &out)
  {
    out
      << "Usage: grainshear [--overwrite] FILE.prm\n"
         "         --overwrite: replace an earlier run in Output/Directory\n"
         "         (the same as Output/Overwrite = true)\n"
         "       grainshear --resume DIR  continue the run in DIR from its\n"
         "                                newest checkpoint (Output/Checkpoint\n"
         "                                interval), with DIR/parameters.prm,\n"
         "                                on any number of MPI ranks\n"
         "       grainshear --print-parameters   every parameter, its default and\n"
         "                                       documentation, as a parameter file\n"
         "       grainshear --help               this text and the parameters\n"
         "Units in parameter files are the paper's: um, us, GPa, m/s, K, degrees.\n"
         "Output goes to Output/Directory: histories.csv, fields (VTU/PVD or\n"
         "HDF5/XDMF) and parameters.prm, the parameters actually used.\n";
  }

  /// Code version and revision, the file and a 64-bit FNV-1a hash of the
  /// parameters used (all of them, defaults included): the histories'
  /// first line, so that a result file says what made it.
  std::string
  provenance(const std::string &file, const dealii::ParameterHandler &prm)
  {
    std::ostringstream text;
    prm.print_parameters(text, dealii::ParameterHandler::ShortPRM);
    std::uint64_t hash = 14695981039346656037ull;
    for (const unsigned char c : text.str())
      hash = (hash ^ c) * 1099511628211ull;
    std::ostringstream s;
    s << "GrainShear " << GRAINSHEAR_VERSION << " (revision "
      << GRAINSHEAR_REVISION << "); parameters " << file << ", hash 0x"
      << std::hex << std::setw(16) << std::setfill('0') << hash;
    return s.str();
  }

  /**
   * End the program with @p code after an error, on every rank alike. An
   * error every rank meets (bad input: all read the same file) brings them
   * all here: then rank 0 prints @p message and all return @p code. An
   * error of one rank only leaves the others waiting in a collective call
   * it will never make: after 10 s it prints its own message and aborts
   * them all with @p code (mpirun then adds its abort notice), so nothing
   * hangs.
   */
  int
  fail(const MPI_Comm comm, const int code, const std::string &message)
  {
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
    if (dealii::Utilities::MPI::n_mpi_processes(comm) == 1)
      {
        std::cerr << message << std::endl;
        return code;
      }
    MPI_Request request;
    MPI_Ibarrier(comm, &request);
    int        all_here = 0;
    const auto start    = std::chrono::steady_clock::now();
    while (!all_here &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(10))
      {
        MPI_Test(&request, &all_here, MPI_STATUS_IGNORE);
        if (!all_here)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    if (all_here)
      {
        if (rank == 0)
          std::cerr << message << std::endl;
        return code;
      }
    std::cerr << message << " (on MPI rank " << rank
              << " only: stopping the other ranks)" << std::endl;
    MPI_Abort(comm, code);
    return code;
  }

  void
  print_parameters(std::ostream &out)
  {
    dealii::ParameterHandler              prm;
    GrainShear::Parameters::RunParameters run;
    run.declare(prm);
    prm.print_parameters(out, dealii::ParameterHandler::PRM);
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                           comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;

  // grainshear [--overwrite] FILE.prm | --resume DIR | --print-parameters
  // | --help
  const bool overwrite = argc == 3 && std::string(argv[1]) == "--overwrite";
  const bool resume    = argc == 3 && std::string(argv[1]) == "--resume";
  std::string resume_directory;
  if (overwrite || resume)
    {
      --argc;
      ++argv;
    }
  if (resume)
    {
      // The run's own parameters; its directory wherever it is now.
      resume_directory = argv[1];
      while (resume_directory.size() > 1 && resume_directory.back() == '/')
        resume_directory.pop_back();
      if (!std::filesystem::is_regular_file(resume_directory +
                                            "/parameters.prm"))
        {
          if (root)
            std::cerr << "grainshear: --resume " << resume_directory
                      << ": no parameters.prm there (not the output "
                         "directory of a run)."
                      << std::endl;
          return 2;
        }
    }
  const std::string arg =
    resume ? resume_directory + "/parameters.prm" : (argc > 1 ? argv[1] : "");
  if (argc != 2 || arg == "--help" || arg == "-h")
    {
      if (root)
        {
          print_usage(argc == 2 ? std::cout : std::cerr);
          if (argc == 2)
            {
              std::cout << "\nParameters:\n\n";
              print_parameters(std::cout);
            }
        }
      return argc == 2 ? 0 : 2;
    }
  if (arg == "--print-parameters")
    {
      if (root)
        print_parameters(std::cout);
      return 0;
    }

  GrainShear::Parameters::RunParameters run;
  dealii::ParameterHandler              prm;
  try
    {
      GrainShear::Parameters::read_parameter_file(arg, prm, run);
    }
  catch (const GrainShear::Parameters::InputError &e)
    {
      return fail(comm, 2, std::string("grainshear: error in the input: ") + e.what());
    }

  run.output.overwrite = run.output.overwrite || overwrite;
  run.output.provenance = provenance(arg, prm);
  if (resume)
    run.output.directory = resume_directory;

  if (root)
    std::cout << "GrainShear: " << arg << " -> " << run.output.directory << "/"
              << std::endl;
  GrainShear::Solver::TimeLoop simulation(run, comm, std::cout);
  // Every error ends all ranks with one code and message (fail()). Caught
  // with the simulation still alive: its timer must not be destroyed while
  // an exception is in flight (deal.II then prints an MPI warning banner
  // instead of the diagnostic).
  const auto stop = [&](const int code, const std::string &message) {
    simulation.disable_timing_output();
    return fail(comm, code, message);
  };
  const auto unexpected = [&](const std::exception &e) {
    return stop(1,
                "grainshear: unexpected error (rank " +
                  std::to_string(dealii::Utilities::MPI::this_mpi_process(comm)) +
                  "): " + e.what());
  };

  // Test hooks of the suite (tests/unstable_run_diagnostics.cc), from the
  // environment: GRAINSHEAR_TEST_HOOK = "nan:N" puts a NaN into the state
  // after step N; "setup-error:R" fails the setup on rank R alone.
  const char *const hook_text = std::getenv("GRAINSHEAR_TEST_HOOK");
  const std::string hook      = hook_text ? hook_text : "";
  const auto        hook_value = [&](const std::string &name) {
    return hook.rfind(name + ":", 0) == 0 ?
             static_cast<int>(
               std::strtol(hook.c_str() + name.size() + 1, nullptr, 10)) :
             -1;
  };
  if (hook_value("nan") >= 0)
    simulation.inject_non_finite_at(hook_value("nan"));

  // What setup refuses (a roughness or a polycrystal it cannot mesh, a
  // profile or seeds file with an error) is a problem with the input.
  try
    {
      AssertThrow(hook_value("setup-error") !=
                    int(dealii::Utilities::MPI::this_mpi_process(comm)),
                  dealii::ExcMessage("an error on this rank only (test hook "
                                     "GRAINSHEAR_TEST_HOOK)"));
      simulation.setup();
    }
  catch (const dealii::ExceptionBase &e)
    {
      return stop(2,
                  "grainshear: error in the input (building the mesh and "
                  "tables): " +
                    GrainShear::Parameters::user_message(e));
    }
  catch (const std::exception &e)
    {
      return unexpected(e);
    }

  // A resumed run continues in its directory from its newest checkpoint.
  if (resume)
    try
      {
        std::string checkpoint =
          root ? GrainShear::Solver::latest_checkpoint(resume_directory) : "";
        checkpoint = dealii::Utilities::MPI::broadcast(comm, checkpoint, 0);
        if (checkpoint.empty())
          throw GrainShear::Physics::CheckpointError(
            "no checkpoint in " + resume_directory +
            " (the run had Output/Checkpoint interval = 0, or was stopped "
            "before its first checkpoint)");
        simulation.resume(checkpoint);
      }
    catch (const GrainShear::Physics::CheckpointError &e)
      {
        return stop(2, std::string("grainshear: cannot resume: ") + e.what() + ".");
      }
    catch (const std::exception &e)
      {
        return unexpected(e);
      }

  // Nothing is written before the input has passed setup: then the
  // directory is checked (a used one is refused unless Output/Overwrite),
  // on every rank alike.
  try
    {
      if (!resume)
        {
          GrainShear::Output::prepare_run_directory(run.output, comm);
          if (root)
            GrainShear::Output::write_atomically(
              run.output.directory + "/parameters.prm", [&](std::ostream &out) {
                prm.print_parameters(out, dealii::ParameterHandler::ShortPRM);
              });
        }
    }
  catch (const GrainShear::Output::OutputDirectoryError &e)
    {
      return stop(2, std::string("grainshear: error in the output: ") + e.what());
    }
  catch (const std::exception &e)
    {
      return unexpected(e);
    }

  try
    {
      simulation.run();
    }
  catch (const GrainShear::Solver::SimulationUnstable &e)
    {
      return stop(3, std::string("grainshear: ") + e.what());
    }
  catch (const GrainShear::Physics::CheckpointError &e)
    {
      return stop(2, std::string("grainshear: error writing a checkpoint: ") +
                       e.what() + ".");
    }
  catch (const std::exception &e)
    {
      return unexpected(e);
    }
  return 0;
}
