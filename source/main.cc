// grainshear: the command-line driver. Reads a parameter file (paper units),
// runs the explicit simulation and reports clear errors with exit codes:
//   0 success, 1 unexpected error, 2 bad input, 3 simulation went unstable.
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <grainshear/parameters/run_parameters.h>
#include <grainshear/solver/time_loop.h>

#include <filesystem>
#include <iostream>
#include <string>

namespace
{
  void
  print_usage(std::ostream &out)
  {
    out
      << "Usage: grainshear FILE.prm\n"
         "       grainshear --print-parameters   every parameter, its default and\n"
         "                                       documentation, as a parameter file\n"
         "       grainshear --help               this text and the parameters\n"
         "Units in parameter files are the paper's: um, us, GPa, m/s, K, degrees.\n"
         "Output goes to Output/Directory: histories.csv, fields (VTU/PVD or\n"
         "HDF5/XDMF) and parameters.prm, the parameters actually used.\n";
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

  const std::string arg = argc > 1 ? argv[1] : "";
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
      if (root)
        std::cerr << "grainshear: error in the input: " << e.what()
                  << std::endl;
      return 2;
    }

  try
    {
      if (root)
        {
          std::filesystem::create_directories(run.output.directory);
          prm.print_parameters(run.output.directory + "/parameters.prm",
                               dealii::ParameterHandler::ShortPRM);
          std::cout << "GrainShear: " << arg << " -> " << run.output.directory
                    << "/" << std::endl;
        }
      GrainShear::Solver::TimeLoop simulation(run, comm, std::cout);
      // What setup refuses (a roughness or a polycrystal it cannot mesh, a
      // profile or seeds file with an error) is a problem with the input.
      try
        {
          simulation.setup();
        }
      catch (const dealii::ExceptionBase &e)
        {
          simulation.disable_timing_output();
          if (root)
            std::cerr << "grainshear: error in the input (building the mesh "
                         "and tables): "
                      << GrainShear::Parameters::user_message(e) << std::endl;
          return 2;
        }
      // Caught here, with the simulation still alive: its timer must not be
      // destroyed while an exception is in flight (deal.II then prints an
      // MPI warning banner instead of the diagnostic).
      try
        {
          simulation.run();
        }
      catch (const GrainShear::Solver::SimulationUnstable &e)
        {
          simulation.disable_timing_output();
          if (root)
            std::cerr << "grainshear: " << e.what() << std::endl;
          return 3;
        }
    }
  catch (const std::exception &e)
    {
      std::cerr << "grainshear: unexpected error: " << e.what() << std::endl;
      return 1;
    }
  return 0;
}
