#include <grainshear/physics/state_records.h>

#include <istream>
#include <ostream>

namespace GrainShear
{
  namespace Physics
  {
    namespace
    {
      // Plain binary I/O of sizes, numbers and strings (checkpoints are read
      // back on the same kind of machine: native byte order).
      template <typename T>
      void
      write_raw(std::ostream &out, const T &value)
      {
        out.write(reinterpret_cast<const char *>(&value), sizeof(T));
      }
      void
      write_raw(std::ostream &out, const std::string &text)
      {
        write_raw(out, std::uint64_t(text.size()));
        out.write(text.data(), text.size());
      }

      template <typename T>
      T
      take(std::istream &in, const std::string &what)
      {
        T value;
        if (!in.read(reinterpret_cast<char *>(&value), sizeof(T)))
          throw CheckpointError(what + " is truncated");
        return value;
      }
      std::string
      take_text(std::istream &in, const std::string &what)
      {
        const auto  n = take<std::uint64_t>(in, what);
        if (n > (std::uint64_t(1) << 40))
          throw CheckpointError(what + " is damaged (a length of " +
                                std::to_string(n) + ")");
        std::string text(n, '\0');
        if (!in.read(text.data(), n))
          throw CheckpointError(what + " is truncated");
        return text;
      }

      constexpr std::uint64_t magic = 0x31534b4843534721ull; // "!GSCHKS1"
    } // namespace

    StateRecords::Key
    StateRecords::cell_key(const dealii::CellId &id)
    {
      const auto b = id.to_binary<2>();
      return Key{{(std::uint64_t(b[0]) << 32) | b[1],
                  (std::uint64_t(b[2]) << 32) | b[3]}};
    }

    void
    StateRecords::put(const Key &key, const dealii::ArrayView<const double> &v)
    {
      const auto found = lookup.find(key);
      if (found != lookup.end())
        {
          data[found->second].assign(v.begin(), v.end());
          return;
        }
      lookup.emplace(key, keys.size());
      keys.push_back(key);
      data.emplace_back(v.begin(), v.end());
    }

    const std::vector<double> &
    StateRecords::get(const Key &key, const std::size_t n_values) const
    {
      const auto found = lookup.find(key);
      if (found == lookup.end())
        throw CheckpointError("the checkpoint's section '" + name +
                              "' has no record " + std::to_string(key[0]) +
                              "/" + std::to_string(key[1]) +
                              ": it was saved from another mesh or setup");
      const auto &v = data[found->second];
      if (v.size() != n_values)
        throw CheckpointError("the checkpoint's section '" + name +
                              "' holds " + std::to_string(v.size()) +
                              " values per record where this run has " +
                              std::to_string(n_values));
      return v;
    }

    double
    StateRecords::get_sum(const std::string &sum_name) const
    {
      const auto found = sums.find(sum_name);
      if (found == sums.end())
        throw CheckpointError("the checkpoint's section '" + name +
                              "' has no '" + sum_name + "'");
      return found->second;
    }

    const std::string &
    StateRecords::value_bytes(const std::string &value_name,
                              const std::size_t  size) const
    {
      const auto found = values.find(value_name);
      if (found == values.end())
        throw CheckpointError("the checkpoint's section '" + name +
                              "' has no '" + value_name + "'");
      if (size > 0 && found->second.size() != size)
        throw CheckpointError("the checkpoint's value '" + value_name +
                              "' in section '" + name +
                              "' has the wrong size");
      return found->second;
    }

    void
    StateRecords::put_file_list(
      const std::string                                 &list_name,
      const std::vector<std::pair<double, std::string>> &list)
    {
      std::vector<double> times;
      std::string         names;
      for (const auto &entry : list)
        {
          times.push_back(entry.first);
          names += entry.second + '\n';
        }
      put_value(list_name + " times", times);
      put_value(list_name + " files", names);
    }

    std::vector<std::pair<double, std::string>>
    StateRecords::get_file_list(const std::string &list_name) const
    {
      const auto  times = get_values<double>(list_name + " times");
      const auto  names = get_text(list_name + " files");
      std::vector<std::pair<double, std::string>> list;
      std::size_t begin = 0;
      for (const double t : times)
        {
          const std::size_t end = names.find('\n', begin);
          if (end == std::string::npos)
            throw CheckpointError("the checkpoint's file list '" + list_name +
                                  "' is damaged");
          list.emplace_back(t, names.substr(begin, end - begin));
          begin = end + 1;
        }
      return list;
    }

    void
    StateRecords::write(std::ostream &out) const
    {
      write_raw(out, magic);
      write_raw(out, name);
      write_raw(out, std::uint64_t(keys.size()));
      for (std::size_t i = 0; i < keys.size(); ++i)
        {
          write_raw(out, keys[i][0]);
          write_raw(out, keys[i][1]);
          write_raw(out, std::uint64_t(data[i].size()));
          out.write(reinterpret_cast<const char *>(data[i].data()),
                    sizeof(double) * data[i].size());
        }
      write_raw(out, std::uint64_t(sums.size()));
      for (const auto &s : sums)
        {
          write_raw(out, s.first);
          write_raw(out, s.second);
        }
      write_raw(out, std::uint64_t(values.size()));
      for (const auto &v : values)
        {
          write_raw(out, v.first);
          write_raw(out, v.second);
        }
    }

    void
    StateRecords::read(std::istream &in, const std::string &what)
    {
      if (take<std::uint64_t>(in, what) != magic)
        throw CheckpointError(what + " is not a GrainShear checkpoint piece "
                                     "(or is damaged)");
      name = take_text(in, what);
      const std::string where = what + " (section '" + name + "')";
      keys.clear();
      data.clear();
      lookup.clear();
      sums.clear();
      values.clear();
      const auto n = take<std::uint64_t>(in, where);
      keys.reserve(n);
      data.reserve(n);
      for (std::uint64_t i = 0; i < n; ++i)
        {
          Key key;
          key[0] = take<std::uint64_t>(in, where);
          key[1] = take<std::uint64_t>(in, where);
          const auto size = take<std::uint64_t>(in, where);
          if (size > (std::uint64_t(1) << 32))
            throw CheckpointError(where + " is damaged");
          std::vector<double> v(size);
          if (!in.read(reinterpret_cast<char *>(v.data()),
                       sizeof(double) * size))
            throw CheckpointError(where + " is truncated");
          lookup.emplace(key, keys.size());
          keys.push_back(key);
          data.push_back(std::move(v));
        }
      const auto n_sums = take<std::uint64_t>(in, where);
      for (std::uint64_t i = 0; i < n_sums; ++i)
        {
          const std::string s = take_text(in, where);
          sums[s]             = take<double>(in, where);
        }
      const auto n_values = take<std::uint64_t>(in, where);
      for (std::uint64_t i = 0; i < n_values; ++i)
        {
          const std::string s = take_text(in, where);
          values[s]           = take_text(in, where);
        }
    }

    StateRecords
    StateRecords::merge(const std::vector<StateRecords> &pieces,
                        const unsigned int               rank,
                        const unsigned int               n_ranks,
                        const std::string               &section)
    {
      StateRecords merged;
      merged.name = section;
      if (pieces.empty())
        throw CheckpointError("the checkpoint has no section '" + section + "'");
      for (const auto &piece : pieces)
        for (std::size_t i = 0; i < piece.keys.size(); ++i)
          merged.put(piece.keys[i], piece.data[i]);
      const bool same_ranks = pieces.size() == n_ranks;
      for (const auto &s : pieces[0].sums)
        {
          double value = 0;
          if (same_ranks)
            value = pieces[rank].get_sum(s.first);
          else if (rank == 0)
            for (const auto &piece : pieces)
              value += piece.get_sum(s.first);
          merged.sums[s.first] = value;
        }
      merged.values = pieces[0].values;
      return merged;
    }
  } // namespace Physics
} // namespace GrainShear
