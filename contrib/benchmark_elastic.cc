// Benchmark: element-steps per second per core of the elastic explicit step,
// for the internal-force kernel alone and for the whole step (kernel, ghost
// exchange, compress, velocity/displacement updates), each with the batched
// and the scalar bulk kernel (Physics::BulkForce::Kernel) in the same run,
// and the memory per element. A fixed case: a 50 x 150 um stack of random anisotropic alumina
// grains between steel layers, h = 0.5 um (30 000 cells), absorbing top and
// bottom. Run with 1 and 2 ranks (contrib/benchmark_elastic.sh). Prints
// figures; it is not a test.
//
// Usage: benchmark_elastic [steps = 300] [full | F-bar: steel kinematics]
//                          [elastic | thermo-viscoplastic: steel model]
//                          [width (um) = 50: 600 cells per um of width]
// (the steel model's default here is elastic; thermo-viscoplastic times the
// J2 law's lane-parallel elastic branch instead, the steel staying below
// yield in this case.)
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <grainshear/parameters/run_parameters.h>
#include <grainshear/solver/time_loop.h>

#include <algorithm>
#include <chrono>
#include <iostream>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                           comm = MPI_COMM_WORLD;
  const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
  const bool         root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  const unsigned int n_steps = argc > 1 ? std::stoi(argv[1]) : 300;
  // Kinematics of the steel layers (a third of the cells): the default, or
  // "full" / "F-bar" to compare.
  const std::string kinematics =
    argc > 2 ? std::string("  set Kinematics = ") + argv[2] + "\n" : "";
  const std::string model = argc > 3 ? argv[3] : "elastic";
  const std::string width = argc > 4 ? argv[4] : "50";

  const std::string prm_text =
    "subsection Geometry\n subsection Stack\n  set Width = " + width +
    "\n  set Specimen height = 100\n"
    "  set Anvil layer height = 25\n  set Element size = 1\n  set Maximum element size = 1\n"
    "  set Global refinements = 1\n end\nend\n"
    "subsection Materials\n subsection Steel\n  set Model = " + model + "\n" +
    kinematics + " end\nend\n"
    "subsection Output\n set Directory = benchmark_output\n set Field format = none\n"
    " set Progress interval = 0\n set Print timings = false\nend\n";
  dealii::ParameterHandler              prm;
  GrainShear::Parameters::RunParameters run;
  GrainShear::Parameters::read_parameter_string(prm_text, prm, run);

  dealii::Utilities::System::MemoryStats before, after;
  dealii::Utilities::System::get_memory_stats(before);
  std::ostringstream           quiet;
  GrainShear::Solver::TimeLoop loop(run, comm, quiet);
  loop.setup();
  dealii::Utilities::System::get_memory_stats(after);

  auto seconds = [&](const auto &work) {
    MPI_Barrier(comm);
    const auto start = std::chrono::steady_clock::now();
    for (unsigned int s = 0; s < n_steps; ++s)
      work();
    MPI_Barrier(comm);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start)
      .count();
  };
  for (unsigned int s = 0; s < 20; ++s) // warm up caches and the allocator
    loop.advance();
  // The kernel alone, batched (the default) and scalar
  // (Physics::BulkForce::Kernel), alternating so that both see the same
  // state of a shared machine; each the best of three repetitions.
  using Kernel = GrainShear::Physics::BulkForce::Kernel;
  double kernel = 1e300, kernel_scalar = 1e300;
  for (unsigned int r = 0; r < 3; ++r)
    {
      loop.bulk_force().set_kernel(Kernel::batched);
      kernel = std::min(kernel, seconds([&]() { loop.evaluate_bulk_kernel(); }));
      loop.bulk_force().set_kernel(Kernel::scalar);
      kernel_scalar =
        std::min(kernel_scalar, seconds([&]() { loop.evaluate_bulk_kernel(); }));
    }
  loop.bulk_force().set_kernel(Kernel::scalar);
  const double whole_scalar = seconds([&]() { loop.advance(); });
  loop.bulk_force().set_kernel(Kernel::batched);
  const double whole = seconds([&]() { loop.advance(); });

  const double cells = loop.n_cells();
  const double rss_per_cell =
    dealii::Utilities::MPI::sum(1024. * (after.VmRSS - before.VmRSS), comm) /
    cells;
  // Where the resident memory is: deal.II's own objects, per element.
  const auto  &dof_handler = loop.dof_tables().dof_handler;
  const double tria_bytes =
    dealii::Utilities::MPI::sum(
      double(dof_handler.get_triangulation().memory_consumption()), comm) /
    cells;
  const double dof_handler_bytes =
    dealii::Utilities::MPI::sum(double(dof_handler.memory_consumption()),
                                comm) /
    cells;
  const double table_bytes =
    dealii::Utilities::MPI::sum(double(loop.bulk_force().memory_consumption()),
                                comm) /
    cells;
  if (root)
    std::cout << "ranks " << n_ranks << ", cells " << cells << ", steps "
              << n_steps << ", steel " << model << "\n"
              << "  kernel, batched (" << GrainShear::Lanes::width
              << " lanes): " << cells * n_steps / kernel / n_ranks / 1e6
              << " M element-steps/s per core\n"
              << "  kernel, scalar:  "
              << cells * n_steps / kernel_scalar / n_ranks / 1e6
              << " M element-steps/s per core\n"
              << "  kernel ratio batched/scalar: " << kernel_scalar / kernel
              << "\n"
              << "  whole step, batched: " << cells * n_steps / whole / n_ranks / 1e6
              << " M element-steps/s per core\n"
              << "  whole step, scalar:  "
              << cells * n_steps / whole_scalar / n_ranks / 1e6
              << " M element-steps/s per core\n"
              << "  memory:     " << rss_per_cell
              << " bytes/element resident (setup), " << table_bytes
              << " bytes/element in the bulk tables\n"
              << "  of which deal.II: triangulation " << tria_bytes
              << ", displacement DoFHandler " << dof_handler_bytes
              << " bytes/element\n";
}
