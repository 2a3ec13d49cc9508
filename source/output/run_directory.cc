#include <deal.II/base/mpi.templates.h>

#include <grainshear/output/run_directory.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace GrainShear
{
  namespace Output
  {
    namespace
    {
      bool
      starts_with(const std::string &s, const std::string &prefix)
      {
        return s.compare(0, prefix.size(), prefix) == 0;
      }

      bool
      ends_with(const std::string &s, const std::string &suffix)
      {
        return s.size() >= suffix.size() &&
               s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
      }

      /// Whether @p name is a file this program writes into the directory.
      bool
      is_run_file(const std::string &name, const OutputParameters &parameters)
      {
        if (name == "histories.csv" || name == "parameters.prm" ||
            name == "contact_log.csv" ||
            (!parameters.summary_file.empty() &&
             name == parameters.summary_file) ||
            ends_with(name, ".part"))
          return true;
        for (const char *prefix : {"fields", "cohesive"})
          if (starts_with(name, prefix))
            for (const char *kind : {".vtu", ".pvtu", ".pvd", ".h5", ".xdmf"})
              if (ends_with(name, kind))
                return true;
        return false;
      }
    } // namespace

    std::vector<std::string>
    earlier_run_files(const OutputParameters &parameters)
    {
      namespace fs = std::filesystem;
      std::vector<std::string> files;
      std::error_code          error;
      if (!fs::is_directory(parameters.directory, error))
        return files;
      for (const auto &entry : fs::directory_iterator(parameters.directory, error))
        {
          const std::string name = entry.path().filename().string();
          if ((entry.is_regular_file(error) && is_run_file(name, parameters)) ||
              (entry.is_directory(error) && starts_with(name, "checkpoint-")))
            files.push_back(entry.path().string());
        }
      std::sort(files.begin(), files.end());
      return files;
    }

    void
    prepare_run_directory(const OutputParameters &parameters,
                          const MPI_Comm          comm)
    {
      namespace fs = std::filesystem;
      std::string problem;
      if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        {
          const std::string &dir = parameters.directory;
          std::error_code    error;
          fs::create_directories(dir, error);
          if (error || !fs::is_directory(dir))
            problem = "Output/Directory = " + dir +
                      ": cannot create the directory (" + error.message() +
                      ").";
          const auto earlier = problem.empty() ? earlier_run_files(parameters) :
                                                 std::vector<std::string>();
          // Named by its histories if it has them.
          std::string named = earlier.empty() ? "" : earlier.front();
          for (const auto &file : earlier)
            if (fs::path(file).filename() == "histories.csv")
              named = file;
          if (!earlier.empty() && !parameters.overwrite)
            problem = "Output/Directory = " + dir +
                      " holds an earlier run (" +
                      fs::path(named).filename().string() + " and " +
                      std::to_string(earlier.size() - 1) +
                      " more of its files). Choose another directory, or set "
                      "Output/Overwrite = true (or run grainshear "
                      "--overwrite) to replace that run.";
          for (const auto &file : earlier)
            if (problem.empty() && fs::remove_all(file, error) == 0)
              problem = "Output/Directory = " + dir + ": cannot remove " +
                        file + " of the earlier run (" + error.message() + ").";
          // Writable? (a read-only directory fails here, not after setup)
          const std::string probe = dir + "/.grainshear_write_test";
          if (problem.empty())
            {
              std::ofstream out(probe);
              if (!(out << "x"))
                problem = "Output/Directory = " + dir + ": cannot write into it.";
            }
          fs::remove(probe, error);
        }
      problem = dealii::Utilities::MPI::broadcast(comm, problem, 0);
      if (!problem.empty())
        throw OutputDirectoryError(problem);
    }

    void
    write_atomically(const std::string                         &path,
                     const std::function<void(std::ostream &)> &write)
    {
      const std::string part = path + ".part";
      {
        std::ofstream out(part);
        if (out)
          write(out);
        out.flush();
        if (!out)
          throw OutputDirectoryError("Cannot write " + part + ".");
      }
      std::error_code error;
      std::filesystem::rename(part, path, error);
      if (error)
        throw OutputDirectoryError("Cannot rename " + part + " to " + path +
                                   " (" + error.message() + ").");
    }
  } // namespace Output
} // namespace GrainShear
