#include <deal.II/base/utilities.h>

#include <grainshear/solver/checkpoint.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace GrainShear
{
  namespace Solver
  {
    namespace fs = std::filesystem;
    using Physics::CheckpointError;
    using Physics::StateRecords;

    namespace
    {
      const std::string prefix = "checkpoint-";

      std::string
      rank_file(const std::string &directory, const unsigned int rank)
      {
        return directory + "/rank-" + dealii::Utilities::int_to_string(rank, 4) +
               ".bin";
      }

      /// Complete checkpoints (those with checkpoint.txt), oldest first.
      std::vector<fs::path>
      complete_checkpoints(const std::string &output_directory)
      {
        std::vector<fs::path> found;
        std::error_code       error;
        for (const auto &entry : fs::directory_iterator(output_directory, error))
          {
            const std::string name = entry.path().filename().string();
            if (entry.is_directory(error) && name.rfind(prefix, 0) == 0 &&
                name.find(".part") == std::string::npos &&
                fs::exists(entry.path() / "checkpoint.txt", error))
              found.push_back(entry.path());
          }
        // Names carry the step with leading zeros: they sort by step.
        std::sort(found.begin(), found.end());
        return found;
      }

      /// Throw on every rank if any rank failed, with the first message.
      void
      agree(const std::string &problem, const MPI_Comm comm)
      {
        const auto all = dealii::Utilities::MPI::all_gather(comm, problem);
        for (const auto &p : all)
          if (!p.empty())
            throw CheckpointError(p);
      }
    } // namespace

    void
    write_checkpoint(const std::string               &output_directory,
                     const unsigned int               step,
                     const double                     time,
                     const std::vector<StateRecords> &sections,
                     const MPI_Comm                   comm,
                     const unsigned int               keep,
                     const std::function<void(const std::string &)> &write_more)
    {
      const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(comm);
      const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
      const std::string  name =
        prefix + dealii::Utilities::int_to_string(step, 10);
      const std::string final_dir = output_directory + "/" + name;
      const std::string part_dir  = final_dir + ".part";
      std::string       problem;
      std::error_code   error;
      if (rank == 0)
        {
          fs::remove_all(part_dir, error);
          fs::create_directories(part_dir, error);
          if (error)
            problem = "Cannot create the checkpoint directory " + part_dir +
                      " (" + error.message() + ")";
        }
      agree(problem, comm);
      if (write_more)
        write_more(part_dir);

      {
        const std::string file = rank_file(part_dir, rank);
        std::ofstream     out(file, std::ios::binary);
        const std::uint64_t n = sections.size();
        out.write(reinterpret_cast<const char *>(&n), sizeof(n));
        for (const auto &section : sections)
          section.write(out);
        out.close();
        if (!out)
          problem = "Cannot write the checkpoint file " + file +
                    " (disk full?)";
      }
      agree(problem, comm);

      if (rank == 0)
        {
          {
            std::ofstream info(part_dir + "/checkpoint.txt");
            info << std::setprecision(17) << "step " << step << "\ntime "
                 << time << "\nranks " << n_ranks << '\n';
            info.close();
            if (!info)
              problem = "Cannot write " + part_dir + "/checkpoint.txt";
          }
          if (problem.empty())
            {
              fs::remove_all(final_dir, error);
              fs::rename(part_dir, final_dir, error);
              if (error)
                problem = "Cannot rename " + part_dir + " to " + final_dir +
                          " (" + error.message() + ")";
            }
          if (problem.empty())
            {
              const auto all = complete_checkpoints(output_directory);
              for (std::size_t i = 0; i + keep < all.size(); ++i)
                fs::remove_all(all[i], error);
            }
        }
      agree(problem, comm);
    }

    std::string
    latest_checkpoint(const std::string &output_directory)
    {
      const auto all = complete_checkpoints(output_directory);
      return all.empty() ? std::string() : all.back().string();
    }

    std::map<std::string, StateRecords>
    read_checkpoint(const std::string &checkpoint, const MPI_Comm comm)
    {
      const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(comm);
      const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
      std::ifstream      info(checkpoint + "/checkpoint.txt");
      std::string        word;
      unsigned int       saved_ranks = 0;
      while (info >> word)
        if (word == "ranks")
          info >> saved_ranks;
      if (saved_ranks == 0)
        throw CheckpointError(checkpoint +
                              "/checkpoint.txt is missing or damaged");

      // Per section name, the pieces of every saving rank, in rank order.
      std::map<std::string, std::vector<StateRecords>> pieces;
      std::vector<std::string>                         order;
      for (unsigned int r = 0; r < saved_ranks; ++r)
        {
          const std::string file = rank_file(checkpoint, r);
          std::ifstream     in(file, std::ios::binary);
          if (!in)
            throw CheckpointError("The checkpoint file " + file +
                                  " is missing");
          std::uint64_t n = 0;
          if (!in.read(reinterpret_cast<char *>(&n), sizeof(n)) || n > 1000)
            throw CheckpointError("The checkpoint file " + file +
                                  " is damaged");
          for (std::uint64_t s = 0; s < n; ++s)
            {
              StateRecords section;
              section.read(in, "The checkpoint file " + file);
              if (r == 0)
                order.push_back(section.name);
              pieces[section.name].push_back(std::move(section));
            }
        }
      std::map<std::string, StateRecords> merged;
      for (const auto &name : order)
        {
          if (pieces[name].size() != saved_ranks)
            throw CheckpointError("The checkpoint " + checkpoint +
                                  " lacks section '" + name +
                                  "' on some ranks");
          merged[name] = StateRecords::merge(pieces[name], rank, n_ranks, name);
        }
      return merged;
    }
  } // namespace Solver
} // namespace GrainShear
