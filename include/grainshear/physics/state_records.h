#ifndef grainshear_physics_state_records_h
#define grainshear_physics_state_records_h

#include <deal.II/base/array_view.h>
#include <deal.II/grid/cell_id.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <iosfwd>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /// A checkpoint that cannot be read back into this run (missing piece,
    /// other mesh, damaged file): the message says what and where.
    class CheckpointError : public std::runtime_error
    {
    public:
      using std::runtime_error::runtime_error;
    };

    /**
     * The state of one physics for a checkpoint (Solver::Checkpoint), in a
     * form that does not depend on how the mesh is partitioned, so that a
     * run saved on one number of ranks resumes on another:
     *  - records: per partition-independent key (a cell's CellId, a
     *    grain-boundary point's facet id and end) a few doubles;
     *  - sums: a rank's share of a total (an energy accumulated over owned
     *    DoFs). Resumed on the same number of ranks every rank gets its own
     *    share back (so the run continues bit for bit); on another number,
     *    rank 0 gets the total and the others 0;
     *  - values: the same on every rank (rank 0's is kept), any trivially
     *    copyable type or a vector of one.
     * Saving: each rank put()s what it holds. Resuming: merge() joins the
     * pieces every rank saved, and each rank get()s what it now holds.
     */
    class StateRecords
    {
    public:
      using Key = std::array<std::uint64_t, 2>;

      /// Key of a cell: its CellId (the same cell on any partition).
      static Key
      cell_key(const dealii::CellId &id);

      /// Key of a grain-boundary point: facet id and end (0, 1).
      static Key
      point_key(const std::uint64_t facet_id, const unsigned int end)
      {
        return Key{{facet_id, end}};
      }

      void
      put(const Key &key, const dealii::ArrayView<const double> &values);

      /// A plain-data object (a point law's history) appended to a record's
      /// doubles, and read back from @p from (which moves past it).
      template <typename T>
      static void
      append(std::vector<double> &values, const T &object)
      {
        static_assert(std::is_trivially_copyable<T>::value, "plain data only");
        const std::size_t n = values.size();
        values.resize(n + n_doubles<T>(), 0.);
        std::memcpy(values.data() + n, &object, sizeof(T));
      }
      template <typename T>
      static T
      extract(const double *&from)
      {
        T object;
        std::memcpy(&object, from, sizeof(T));
        from += n_doubles<T>();
        return object;
      }
      template <typename T>
      static constexpr std::size_t
      n_doubles()
      {
        return (sizeof(T) + sizeof(double) - 1) / sizeof(double);
      }

      /// The values saved for @p key; throws CheckpointError if there are
      /// none or not @p n_values of them.
      const std::vector<double> &
      get(const Key &key, const std::size_t n_values) const;

      bool
      contains(const Key &key) const
      {
        return lookup.find(key) != lookup.end();
      }

      void
      put_sum(const std::string &name, const double value)
      {
        sums[name] = value;
      }
      double
      get_sum(const std::string &name) const;

      template <typename T>
      void
      put_value(const std::string &name, const T &value)
      {
        static_assert(std::is_trivially_copyable<T>::value, "plain data only");
        std::string bytes(sizeof(T), '\0');
        std::memcpy(bytes.data(), &value, sizeof(T));
        values[name] = bytes;
      }
      template <typename T>
      void
      put_value(const std::string &name, const std::vector<T> &list)
      {
        static_assert(std::is_trivially_copyable<T>::value, "plain data only");
        std::string bytes(sizeof(T) * list.size(), '\0');
        if (!list.empty())
          std::memcpy(bytes.data(), list.data(), bytes.size());
        values[name] = bytes;
      }
      void
      put_value(const std::string &name, const std::string &text)
      {
        values[name] = text;
      }

      template <typename T>
      T
      get_value(const std::string &name) const
      {
        static_assert(std::is_trivially_copyable<T>::value, "plain data only");
        const std::string &bytes = value_bytes(name, sizeof(T));
        T                  value;
        std::memcpy(&value, bytes.data(), sizeof(T));
        return value;
      }
      template <typename T>
      std::vector<T>
      get_values(const std::string &name) const
      {
        static_assert(std::is_trivially_copyable<T>::value, "plain data only");
        const std::string &bytes = value_bytes(name, 0);
        if (bytes.size() % sizeof(T) != 0)
          throw CheckpointError("checkpoint value '" + name +
                                "' has the wrong size");
        std::vector<T> list(bytes.size() / sizeof(T));
        if (!list.empty())
          std::memcpy(list.data(), bytes.data(), bytes.size());
        return list;
      }
      std::string
      get_text(const std::string &name) const
      {
        return value_bytes(name, 0);
      }

      /// A list of (time, file name) of written output files (the entries of
      /// a .pvd index), as one value.
      void
      put_file_list(const std::string                                 &name,
                    const std::vector<std::pair<double, std::string>> &list);
      std::vector<std::pair<double, std::string>>
      get_file_list(const std::string &name) const;

      /// Binary form (for one rank's file).
      void
      write(std::ostream &out) const;
      /// Reads what write() wrote; @p what names the file in errors.
      void
      read(std::istream &in, const std::string &what);

      /// The pieces @p pieces saved by every rank of the saving run, as
      /// rank @p rank of @p n_ranks ranks now needs them (see the class
      /// documentation). @p name names the section in errors.
      static StateRecords
      merge(const std::vector<StateRecords> &pieces,
            const unsigned int               rank,
            const unsigned int               n_ranks,
            const std::string               &name);

      std::size_t
      n_records() const
      {
        return keys.size();
      }

      /// The section's name, for error messages.
      std::string name;

    private:
      struct KeyHash
      {
        std::size_t
        operator()(const Key &k) const
        {
          return std::hash<std::uint64_t>()(k[0] * 0x9e3779b97f4a7c15ull ^ k[1]);
        }
      };

      const std::string &
      value_bytes(const std::string &name, const std::size_t size) const;

      std::vector<Key>                         keys;
      std::vector<std::vector<double>>         data;
      std::unordered_map<Key, std::size_t, KeyHash> lookup;
      std::map<std::string, double>            sums;
      std::map<std::string, std::string>       values;
    };
  } // namespace Physics
} // namespace GrainShear

#endif
