#ifndef grainshear_output_run_directory_h
#define grainshear_output_run_directory_h

#include <deal.II/base/mpi.h>

#include <grainshear/output/field_output.h>

#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace GrainShear
{
  namespace Output
  {
    /// The output directory cannot take the run (a used directory without
    /// Output/Overwrite, a path that cannot be created or written).
    class OutputDirectoryError : public std::runtime_error
    {
    public:
      using std::runtime_error::runtime_error;
    };

    /**
     * The files of an earlier run in Output/Directory, by the names this
     * program writes: histories.csv, the summary, parameters.prm,
     * contact_log.csv, field files (fields*.vtu/pvtu/pvd/h5/xdmf, the
     * crack pattern cohesive-*.vtu and cohesive.pvd), unfinished *.part
     * files and the checkpoint directories checkpoint-*. Empty if the
     * directory does not exist.
     */
    std::vector<std::string>
    earlier_run_files(const OutputParameters &parameters);

    /**
     * Make Output/Directory ready for a new run (collective): create it;
     * if it holds an earlier run, throw OutputDirectoryError (naming the
     * directory, a file and the way out) unless Output/Overwrite, then
     * remove that run's files. Rank 0 does the filesystem work and every
     * rank throws the same error, so no rank waits for one that stopped.
     */
    void
    prepare_run_directory(const OutputParameters &parameters,
                          const MPI_Comm          comm);

    /**
     * Write @p path atomically: into @p path + ".part", then rename, so a
     * run killed while writing never leaves a truncated file under the
     * final name. Throws OutputDirectoryError if it cannot be written.
     */
    void
    write_atomically(const std::string                         &path,
                     const std::function<void(std::ostream &)> &write);
  } // namespace Output
} // namespace GrainShear

#endif
