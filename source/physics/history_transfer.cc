#include <grainshear/physics/history_transfer.h>

#include <deal.II/base/exceptions.h>

#include <string>

namespace GrainShear
{
  namespace Physics
  {
    namespace HistoryTransfer
    {
      namespace
      {
        /// History doubles per point of a record of @p size values.
        unsigned int
        state_per_point(const std::size_t size)
        {
          AssertThrow(size >= n_fields * n_points &&
                        (size - n_fields * n_points) % n_points == 0,
                      dealii::ExcMessage("A cell history record of " +
                                         std::to_string(size) +
                                         " values is not one of 4 points."));
          return (size - n_fields * n_points) / n_points;
        }

        /// Copy point @p from of record @p source into point @p to of
        /// @p target (same layout).
        void
        copy_point(const std::vector<double> &source,
                   const unsigned int         from,
                   std::vector<double>       &target,
                   const unsigned int         to)
        {
          const unsigned int n_state = state_per_point(source.size());
          for (unsigned int i = 0; i < n_state; ++i)
            target[to * n_state + i] = source[from * n_state + i];
          const std::size_t fields = std::size_t(n_points) * n_state;
          for (unsigned int f = 0; f < n_fields; ++f)
            target[fields + f * n_points + to] =
              source[fields + f * n_points + from];
        }
      } // namespace

      std::vector<std::vector<double>>
      refine(const std::vector<double> &parent)
      {
        std::vector<std::vector<double>> children(n_points, parent);
        for (unsigned int child = 0; child < n_points; ++child)
          for (unsigned int q = 0; q < n_points; ++q)
            copy_point(parent, child, children[child], q);
        return children;
      }

      std::vector<double>
      coarsen(const std::vector<std::vector<double>> &children)
      {
        AssertThrow(children.size() == n_points,
                    dealii::ExcMessage("Coarsening needs four children."));
        std::vector<double> parent = children[0];
        for (unsigned int q = 0; q < n_points; ++q)
          {
            AssertThrow(children[q].size() == parent.size(),
                        dealii::ExcMessage(
                          "Children of one cell with different laws."));
            copy_point(children[q], q, parent, q);
          }
        return parent;
      }

      std::vector<double>
      coarsen_momenta(const std::vector<std::vector<double>> &children)
      {
        AssertThrow(children.size() == 4,
                    dealii::ExcMessage("Coarsening needs four children."));
        std::vector<double> parent(8, 0.);
        for (unsigned int child = 0; child < 4; ++child)
          {
            AssertThrow(children[child].size() == 8,
                        dealii::ExcMessage("A child's nodal momenta must be "
                                           "8 values."));
            for (unsigned int a = 0; a < 4; ++a)
              {
                // The child's node a in the parent's unit square.
                const double xi  = 0.5 * ((child % 2) + (a % 2));
                const double eta = 0.5 * ((child / 2) + (a / 2));
                for (unsigned int b = 0; b < 4; ++b)
                  {
                    const double N = ((b % 2) ? xi : 1. - xi) *
                                     ((b / 2) ? eta : 1. - eta);
                    for (unsigned int d = 0; d < 2; ++d)
                      parent[2 * b + d] += N * children[child][2 * a + d];
                  }
              }
          }
        return parent;
      }
    } // namespace HistoryTransfer
  }   // namespace Physics
} // namespace GrainShear
