#ifndef grainshear_solver_checkpoint_h
#define grainshear_solver_checkpoint_h

#include <deal.II/base/mpi.h>

#include <grainshear/physics/state_records.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace GrainShear
{
  namespace Solver
  {
    /**
     * Checkpoint files (doc/user_guide.md, "Checkpoints"). A checkpoint is
     * a directory Output/Directory/checkpoint-STEP/ with one file per rank
     * of the saving run, rank-K.bin (that rank's sections,
     * Physics::StateRecords, in a partition-independent form), and
     * checkpoint.txt (step, time, number of ranks), written last. The
     * directory is written as checkpoint-STEP.part/ and renamed when every
     * rank has closed its file, so a run killed while writing leaves the
     * previous checkpoint intact; the newest @p keep are kept. If given,
     * @p write_more(directory) is called on every rank (collective) to add
     * files of its own (the refined mesh of an adapted run).
     */
    void
    write_checkpoint(const std::string                        &output_directory,
                     const unsigned int                        step,
                     const double                              time,
                     const std::vector<Physics::StateRecords> &sections,
                     const MPI_Comm                            comm,
                     const unsigned int                        keep = 2,
                     const std::function<void(const std::string &)>
                       &write_more = {});

    /// The newest complete checkpoint directory in @p output_directory
    /// (empty if there is none).
    std::string
    latest_checkpoint(const std::string &output_directory);

    /**
     * Read every rank file of @p checkpoint (collective: every rank reads
     * them all, so a checkpoint of any number of ranks resumes on any
     * other) and merge each section for this rank
     * (Physics::StateRecords::merge()). Throws Physics::CheckpointError
     * with the file if a piece is missing or damaged.
     */
    std::map<std::string, Physics::StateRecords>
    read_checkpoint(const std::string &checkpoint, const MPI_Comm comm);
  } // namespace Solver
} // namespace GrainShear

#endif
