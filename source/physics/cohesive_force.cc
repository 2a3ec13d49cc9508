#include <deal.II/base/exceptions.h>
#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>

#include <grainshear/physics/exchange_volume.h>
#include <grainshear/geometry/grain_boundaries.h>
#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/stack.h>
#include <grainshear/physics/cohesive_force.h>
#include <grainshear/materials/cohesive_extrinsic.h>
#include <grainshear/physics/facet_kinematics.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>

namespace GrainShear
{
  namespace Physics
  {
    namespace
    {
      using Materials::CohesiveLaw;

      using Geometry::CoarseFace;
      using CoarsePair = Geometry::CoarseGrainBoundaryPair;

      /// The coarse pairs, numbered as find_grain_boundary_face_pairs()
      /// numbers them (collect() checks the facet ids against it).
      std::vector<CoarsePair>
      match_coarse_faces(const Triangulation<2>          &tria,
                         const std::vector<unsigned int> &grain_of_coarse_cell,
                         const std::vector<unsigned int> &numbering)
      {
        unsigned int n_welded = 0;
        return Geometry::match_coarse_grain_boundary_faces(tria,
                                                           grain_of_coarse_cell,
                                                           n_welded,
                                                           numbering);
      }

      /// Parameter of x along the segment v0 -> v1.
      double
      parameter(const Point<2> &x, const Point<2> &v0, const Point<2> &v1)
      {
        const Tensor<1, 2> t = v1 - v0;
        return (x - v0) * t / (t * t);
      }

      /// Doubles per face record of the exchange in collect().
      constexpr unsigned int record_size = 8;

      struct Face
      {
        unsigned int                            rank;
        double                                  t0, t1;
        std::array<types::global_dof_index, 4> dofs; // [node][component]
      };
    } // namespace

    std::vector<types::global_dof_index>
    CohesiveForce::collect(const DofTables                 &dofs,
                           const std::vector<unsigned int> &grain_of_coarse_cell,
                           const std::vector<unsigned int> &numbering)
    {
      AssertThrow(dofs.n_components == 2,
                  ExcMessage("CohesiveForce needs the displacement DofTables "
                             "(2 components)."));
      const Triangulation<2> &tria = dofs.dof_handler.get_triangulation();
      const MPI_Comm          comm = dofs.dof_handler.get_communicator();
      const unsigned int      me   = Utilities::MPI::this_mpi_process(comm);
      AssertThrow(grain_of_coarse_cell.size() == tria.n_cells(0),
                  ExcMessage("CohesiveForce::collect: one grain id per "
                             "coarse cell expected."));

      const std::vector<CoarsePair> coarse =
        match_coarse_faces(tria, grain_of_coarse_cell, numbering);
      std::vector<int> slot(4 * tria.n_cells(0), -1);
      for (unsigned int p = 0; p < coarse.size(); ++p)
        for (unsigned int s = 0; s < 2; ++s)
          slot[4 * coarse[p].side[s].cell + coarse[p].side[s].face] = 2 * p + s;

      // 1. Records of the locally owned active grain-boundary faces:
      // p, s, t0, t1, then the dofs of the node at t0 and at t1 (x, y),
      // resolved to masters here, where the constraints are known.
      std::vector<double> mine;
      std::vector<types::global_dof_index> cell_dofs(dofs.fe.n_dofs_per_cell());
      for (const auto &cell : dofs.dof_handler.active_cell_iterators())
        {
          if (!cell->is_locally_owned())
            continue;
          bool dofs_read = false;
          for (const unsigned int f : cell->face_indices())
            {
              if (!cell->at_boundary(f))
                continue;
              // Isotropic refinement: boundary face f of a child lies in
              // face f of its parent.
              const int s =
                slot[4 * Geometry::coarse_cell_index(cell) + f];
              if (s < 0)
                continue;
              if (!dofs_read)
                {
                  cell->get_dof_indices(cell_dofs);
                  dofs_read = true;
                }
              const CoarsePair  &cp   = coarse[s / 2];
              const Tensor<1, 2> back = (s % 2 == 1) ? cp.shift : Tensor<1, 2>();
              std::array<double, 2>                  t;
              std::array<types::global_dof_index, 4> d;
              for (unsigned int v = 0; v < 2; ++v)
                {
                  t[v] = parameter(cell->face(f)->vertex(v) - back,
                                   cp.side[0].v0,
                                   cp.side[0].v1);
                  const unsigned int a =
                    GeometryInfo<2>::face_to_cell_vertices(f, v);
                  for (unsigned int c = 0; c < 2; ++c)
                    d[2 * v + c] = dofs.master(
                      cell_dofs[dofs.fe.component_to_system_index(c, a)]);
                }
              if (t[1] < t[0])
                {
                  std::swap(t[0], t[1]);
                  std::swap(d[0], d[2]);
                  std::swap(d[1], d[3]);
                }
              mine.insert(mine.end(),
                          {double(s / 2),
                           double(s % 2),
                           t[0],
                           t[1],
                           double(d[0]),
                           double(d[1]),
                           double(d[2]),
                           double(d[3])});
            }
        }

      // 2. Side-1 records go only to the ranks that own side-0 faces of the
      // same coarse pair (they build its facets): which ranks those are,
      // every rank learns from a gather of the pair numbers alone (one
      // unsigned int per pair and rank, not 8 doubles per face); the
      // records themselves travel point to point (some_to_some).
      std::vector<unsigned int> side0_pairs, side1_pairs;
      for (unsigned int i = 0; i < mine.size(); i += record_size)
        (mine[i + 1] == 0. ? side0_pairs : side1_pairs)
          .push_back(static_cast<unsigned int>(mine[i]));
      for (auto *list : {&side0_pairs, &side1_pairs})
        {
          std::sort(list->begin(), list->end());
          list->erase(std::unique(list->begin(), list->end()), list->end());
        }
      const std::vector<std::vector<unsigned int>> side0_of_rank =
        Utilities::MPI::all_gather(comm, side0_pairs);
      ExchangeVolume::count(side0_of_rank);
      std::map<unsigned int, std::vector<unsigned int>> homes; // pair -> ranks
      for (unsigned int r = 0; r < side0_of_rank.size(); ++r)
        if (r != me)
          for (const unsigned int p : side0_of_rank[r])
            if (std::binary_search(side1_pairs.begin(), side1_pairs.end(), p))
              homes[p].push_back(r);
      std::map<unsigned int, std::vector<double>> to_send;
      for (unsigned int i = 0; i < mine.size(); i += record_size)
        if (mine[i + 1] == 1.)
          {
            const auto it = homes.find(static_cast<unsigned int>(mine[i]));
            if (it != homes.end())
              for (const unsigned int r : it->second)
                to_send[r].insert(to_send[r].end(),
                                  mine.begin() + i,
                                  mine.begin() + i + record_size);
          }
      std::map<unsigned int, std::vector<double>> received =
        Utilities::MPI::some_to_some(comm, to_send);
      ExchangeVolume::count(received);
      received[me] = mine;

      // 3. Per coarse pair where this rank owns side-0 faces: its side-0
      // faces and all side-1 faces, swept by overlap as in
      // find_grain_boundary_face_pairs() (the sweep over two sorted lists
      // of disjoint intervals finds every overlap, gaps or not).
      std::map<unsigned int, std::array<std::vector<Face>, 2>> lists;
      for (const unsigned int p : side0_pairs)
        lists[p];
      for (const auto &[r, records] : received)
        for (unsigned int i = 0; i < records.size(); i += record_size)
          {
            const double *x  = &records[i];
            const auto    it = lists.find(static_cast<unsigned int>(x[0]));
            if (it == lists.end())
              continue;
            Face face{r, x[2], x[3], {}};
            for (unsigned int j = 0; j < 4; ++j)
              face.dofs[j] = static_cast<types::global_dof_index>(x[4 + j]);
            it->second[static_cast<unsigned int>(x[1])].push_back(face);
          }

      facets.clear();
      const double eps = 1e-9;
      for (auto &[p, AB] : lists)
        {
          const CoarsePair &cp = coarse[p];
          auto             &A = AB[0], &B = AB[1];
          for (auto *list : {&A, &B})
            std::sort(list->begin(), list->end(), [](const Face &a, const Face &b) {
              return a.t0 < b.t0;
            });
          const double       coarse_length = cp.side[0].v0.distance(cp.side[0].v1);
          const Tensor<1, 2> T             = cp.side[0].v1 - cp.side[0].v0;
          const Tensor<1, 2> normal = Geometry::reference_normal(tria, cp);
          for (unsigned int i = 0, j = 0; i < A.size() && j < B.size();)
            {
              const double lo = std::max(A[i].t0, B[j].t0);
              const double hi = std::min(A[i].t1, B[j].t1);
              if (hi - lo > eps && A[i].rank == me)
                {
                  FacetRecord rec;
                  rec.facet_id =
                    (static_cast<std::uint64_t>(p) << 21) +
                    static_cast<std::uint64_t>(std::llround(lo * (1 << 20)));
                  const Face *side[2] = {&A[i], &B[j]};
                  for (unsigned int s = 0; s < 2; ++s)
                    {
                      for (unsigned int a = 0; a < 2; ++a)
                        for (unsigned int c = 0; c < 2; ++c)
                          rec.dofs[s][a][c] = side[s]->dofs[2 * a + c];
                      const double q0 = side[s]->t0, q1 = side[s]->t1;
                      for (unsigned int e = 0; e < 2; ++e)
                        {
                          const double r = ((e == 0 ? lo : hi) - q0) / (q1 - q0);
                          rec.shape[e][s][0] = 1. - r;
                          rec.shape[e][s][1] = r;
                        }
                      rec.grain[s] = grain_of_coarse_cell[cp.side[s].cell];
                    }
                  rec.point  = {{cp.side[0].v0 + lo * T, cp.side[0].v0 + hi * T}};
                  rec.normal = normal;
                  rec.length = (hi - lo) * coarse_length;
                  facets.push_back(rec);
                }
              if (A[i].t1 < B[j].t1 - eps)
                ++i;
              else if (B[j].t1 < A[i].t1 - eps)
                ++j;
              else
                {
                  ++i;
                  ++j;
                }
            }
        }
      std::sort(facets.begin(),
                facets.end(),
                [](const FacetRecord &a, const FacetRecord &b) {
                  return a.facet_id < b.facet_id;
                });

      // 4. Same facets as the geometry module wherever it sees both sides.
      {
        const Geometry::GrainBoundaryTable table =
          Geometry::find_grain_boundary_face_pairs(tria,
                                                   grain_of_coarse_cell,
                                                   numbering);
        for (const auto &pair : table.pairs)
          if (pair.cell[0]->is_locally_owned())
            {
              const auto it = std::lower_bound(
                facets.begin(),
                facets.end(),
                pair.facet_id,
                [](const FacetRecord &a, const std::uint64_t id) {
                  return a.facet_id < id;
                });
              AssertThrow(it != facets.end() && it->facet_id == pair.facet_id &&
                            std::abs(it->length - pair.length) <=
                              1e-9 * pair.length,
                          ExcMessage("CohesiveForce::collect: facet " +
                                     std::to_string(pair.facet_id) +
                                     " of find_grain_boundary_face_pairs() "
                                     "was not found by the exchange."));
            }
      }

      double length = 0;
      for (const auto &rec : facets)
        length += rec.length;
      n_global_facets = Utilities::MPI::sum<unsigned int>(facets.size(), comm);
      global_length   = Utilities::MPI::sum(length, comm);

      std::vector<types::global_dof_index> extra;
      for (const auto &rec : facets)
        for (unsigned int a = 0; a < 2; ++a)
          for (unsigned int c = 0; c < 2; ++c)
            extra.push_back(rec.dofs[1][a][c]);
      std::sort(extra.begin(), extra.end());
      extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
      return extra;
    }

    void
    CohesiveForce::reinit(
      const DofTables                                   &dofs,
      const Materials::CohesiveTriangular::Parameters   &law,
      const Materials::FacetStrengthSampler::Parameters &strength,
      const std::vector<std::uint64_t>                  &grain_label)
    {
      reinit(dofs, Materials::make_cohesive_law(law), strength, grain_label);
    }

    void
    CohesiveForce::reinit(
      const DofTables                                   &dofs,
      std::shared_ptr<const Materials::CohesiveLaw>      law,
      const Materials::FacetStrengthSampler::Parameters &strength,
      const std::vector<std::uint64_t>                  &grain_label)
    {
      dof_tables   = &dofs;
      cohesive_law = std::move(law);
      const Materials::FacetStrengthSampler sampler(strength);
      const unsigned int                    n = facets.size();
      facet_law.resize(n);
      indices.resize(8 * n);
      shape.resize(8 * n);
      geometry.resize(7 * n);
      for (unsigned int k = 0; k < n; ++k)
        {
          const FacetRecord &rec = facets[k];
          facet_law[k] = cohesive_law->facet(
            sampler.sample(rec.facet_id, strength_labels(rec.grain, grain_label)));
          for (unsigned int s = 0; s < 2; ++s)
            for (unsigned int a = 0; a < 2; ++a)
              for (unsigned int c = 0; c < 2; ++c)
                indices[8 * k + 4 * s + 2 * a + c] =
                  dofs.local_index(rec.dofs[s][a][c]);
          for (unsigned int e = 0; e < 2; ++e)
            for (unsigned int s = 0; s < 2; ++s)
              for (unsigned int a = 0; a < 2; ++a)
                shape[8 * k + 4 * e + 2 * s + a] = rec.shape[e][s][a];
          double *geo = &geometry[7 * k];
          geo[0]      = rec.point[0][0];
          geo[1]      = rec.point[0][1];
          geo[2]      = rec.point[1][0];
          geo[3]      = rec.point[1][1];
          geo[4]      = rec.normal[0];
          geo[5]      = rec.normal[1];
          geo[6]      = 0.5 * rec.length; // Lobatto weight
        }
      n_state = cohesive_law->n_state_variables();
      state_old.resize(2 * n * n_state);
      for (unsigned int q = 0; q < 2 * n; ++q)
        cohesive_law->initialize_state(&state_old[n_state * q]);
      state_new = state_old;
    }

    std::vector<std::uint64_t>
    CohesiveForce::local_facet_ids() const
    {
      std::vector<std::uint64_t> ids;
      for (const auto &rec : facets)
        ids.push_back(rec.facet_id);
      return ids;
    }

    CohesiveForce::Sums
    CohesiveForce::add_forces(const VectorType &u, VectorType &f)
    {
      AssertThrow(cohesive_law->activation() ==
                    Materials::CohesiveLaw::Activation::intrinsic,
                  ExcMessage("CohesiveForce carries intrinsic grain-boundary "
                             "laws; an extrinsic one is GrainBoundaryTies'."));
      Sums               sums;
      const unsigned int n = facet_law.size();
      double             uk[8];
      FacetKinematics    kin;
      for (unsigned int k = 0; k < n; ++k)
        {
          const unsigned int *idx = &indices[8 * k];
          for (unsigned int i = 0; i < 8; ++i)
            uk[i] = u.local_element(idx[i]);
          const double *N   = &shape[8 * k];
          const double *geo = &geometry[7 * k];
          facet_kinematics(uk, N, geo, kin);
          const double w      = geo[6];
          unsigned int status = 0;
          for (unsigned int e = 0; e < 2; ++e)
            {
              CohesiveLaw::Input in;
              in.opening = kin.jump[e] * kin.n;
              in.slip    = kin.jump[e] * kin.t;
              CohesiveLaw::Output out;
              const unsigned int  q = 2 * k + e;
              cohesive_law->update(facet_law[k],
                                   in,
                                   &state_old[n_state * q],
                                   &state_new[n_state * q],
                                   out,
                                   0.);
              // A failed point left to the crack-face contact carries
              // nothing: no penalty, no friction, nothing stored.
              const bool free =
                failed_points_free && out.status == CohesiveLaw::Status::failed;
              if (!free)
                {
                  const Tensor<1, 2> T = (out.normal_traction * w) * kin.n +
                                         (out.tangential_traction * w) * kin.t;
                  for (unsigned int a = 0; a < 2; ++a)
                    for (unsigned int c = 0; c < 2; ++c)
                      {
                        f.local_element(idx[2 * a + c]) += T[c] * N[4 * e + a];
                        f.local_element(idx[4 + 2 * a + c]) -=
                          T[c] * N[4 * e + 2 + a];
                      }
                  sums.stored_energy += out.stored_energy * w;
                  sums.friction_work += out.friction_work * w;
                }
              sums.dissipated_energy += out.dissipated_energy * w;
              if (out.status == CohesiveLaw::Status::softening)
                sums.softening_length += w;
              else if (out.status == CohesiveLaw::Status::failed)
                sums.failed_length += w;
              status = std::max(status, static_cast<unsigned int>(out.status));
            }
          sums.n_softening += (status == 1);
          sums.n_failed += (status == 2);
        }
      return sums;
    }

    void
    CohesiveForce::mark_failed(const std::vector<std::uint64_t> &facet_ids,
                               const VectorType                 &u)
    {
      double          uk[8];
      FacetKinematics kin;
      for (unsigned int k = 0; k < facet_law.size(); ++k)
        if (std::binary_search(facet_ids.begin(),
                               facet_ids.end(),
                               facets[k].facet_id))
          {
            for (unsigned int i = 0; i < 8; ++i)
              uk[i] = u.local_element(indices[8 * k + i]);
            facet_kinematics(uk, &shape[8 * k], &geometry[7 * k], kin);
            for (unsigned int e = 0; e < 2; ++e)
              {
                CohesiveLaw::Input jump;
                jump.opening    = kin.jump[e] * kin.n;
                jump.slip       = kin.jump[e] * kin.t;
                double *state   = &state_old[n_state * (2 * k + e)];
                cohesive_law->mark_failed(jump, state);
                std::copy(state, state + n_state, &state_new[n_state * (2 * k + e)]);
              }
          }
    }

    void
    CohesiveForce::append_new_failures(std::vector<std::uint64_t> &ids)
    {
      reported.resize(n_points(), 0);
      for (unsigned int q = 0; q < n_points(); ++q)
        if (!reported[q] && cohesive_law->failed(&state_old[n_state * q]))
          {
            reported[q] = 1;
            ids.push_back(facets[q / 2].facet_id);
          }
    }

    void
    CohesiveForce::append_failed(std::vector<std::uint64_t> &ids) const
    {
      for (unsigned int q = 0; q < n_points(); ++q)
        if (cohesive_law->failed(&state_old[n_state * q]))
          ids.push_back(facets[q / 2].facet_id);
    }

    void
    CohesiveForce::save_state(StateRecords &records) const
    {
      std::vector<double> values;
      for (unsigned int q = 0; q < n_points(); ++q)
        {
          values.assign(1, q < reported.size() ? reported[q] : 0);
          values.insert(values.end(),
                        &state_old[n_state * q],
                        &state_old[n_state * (q + 1)]);
          records.put(StateRecords::point_key(facets[q / 2].facet_id, q % 2),
                      values);
        }
      records.put_file_list("crack pattern files", pvd_entries);
    }

    void
    CohesiveForce::load_state(const StateRecords &records)
    {
      reported.assign(n_points(), 0);
      for (unsigned int q = 0; q < n_points(); ++q)
        {
          const double *from =
            records
              .get(StateRecords::point_key(facets[q / 2].facet_id, q % 2),
                   1 + n_state)
              .data();
          reported[q] = *from++ > 0;
          std::copy(from, from + n_state, &state_old[n_state * q]);
          std::copy(from, from + n_state, &state_new[n_state * q]);
        }
      pvd_entries = records.get_file_list("crack pattern files");
    }

    CohesiveForce::StiffnessLimit
    CohesiveForce::stiffness_limit(const VectorType &mass,
                                   const double      element_size,
                                   const double      youngs_modulus) const
    {
      Assert(dof_tables != nullptr, ExcMessage("Call reinit() first."));
      const MPI_Comm comm = dof_tables->dof_handler.get_communicator();
      VectorType     rows;
      rows.reinit(mass.get_partitioner());
      double k_n_max = 0;
      for (unsigned int k = 0; k < facet_law.size(); ++k)
        {
          const auto stiffness = cohesive_law->initial_stiffness(facet_law[k]);
          k_n_max              = std::max(k_n_max, stiffness.normal);
          const double K =
            std::max(stiffness.normal, stiffness.tangential) * geometry[7 * k + 6];
          const unsigned int *idx = &indices[8 * k];
          for (unsigned int e = 0; e < 2; ++e)
            for (unsigned int c = 0; c < 2; ++c)
              {
                // Σ_j |g_j|/√m_j over the 4 nodes of this point, component c
                double sum = 0;
                for (unsigned int s = 0; s < 2; ++s)
                  for (unsigned int a = 0; a < 2; ++a)
                    sum += std::abs(shape[8 * k + 4 * e + 2 * s + a]) /
                           std::sqrt(mass.local_element(idx[4 * s + 2 * a + c]));
                for (unsigned int s = 0; s < 2; ++s)
                  for (unsigned int a = 0; a < 2; ++a)
                    {
                      const unsigned int i = idx[4 * s + 2 * a + c];
                      rows.local_element(i) +=
                        K * std::abs(shape[8 * k + 4 * e + 2 * s + a]) /
                        std::sqrt(mass.local_element(i)) * sum;
                    }
              }
        }
      rows.compress(VectorOperation::add);

      double       local_max = 0;
      unsigned int local_arg = numbers::invalid_unsigned_int;
      for (unsigned int i = 0; i < rows.locally_owned_size(); ++i)
        if (rows.local_element(i) > local_max)
          {
            local_max = rows.local_element(i);
            local_arg = i;
          }
      Point<2> where;
      if (local_arg != numbers::invalid_unsigned_int)
        {
          // An owned DoF is a vertex of an owned cell.
          const types::global_dof_index global =
            rows.get_partitioner()->local_to_global(local_arg);
          std::vector<types::global_dof_index> d(dof_tables->fe.n_dofs_per_cell());
          bool found = false;
          for (const auto &cell : dof_tables->active_cells)
            {
              cell->get_dof_indices(d);
              for (unsigned int i = 0; i < d.size() && !found; ++i)
                if (d[i] == global)
                  {
                    where = cell->vertex(dof_tables->fe.system_to_component_index(i).second);
                    found = true;
                  }
              if (found)
                break;
            }
        }
      const auto   mma = Utilities::MPI::min_max_avg(local_max, comm);
      const bool   at_max = Utilities::MPI::this_mpi_process(comm) == mma.max_index;
      Tensor<1, 2> xy;
      if (at_max)
        xy = where;
      xy = Utilities::MPI::sum(xy, comm);

      StiffnessLimit limit;
      limit.omega_squared    = mma.max;
      limit.where            = Point<2>(xy[0], xy[1]);
      limit.normal_stiffness = Utilities::MPI::max(k_n_max, comm);
      limit.stiffness_ratio =
        limit.normal_stiffness * element_size / youngs_modulus;
      return limit;
    }

    void
    CohesiveForce::write_crack_pattern(const std::string &directory,
                                       const unsigned int output_number,
                                       const double       time,
                                       const VectorType  &u,
                                       const std::vector<PointStatus> *points) const
    {
      Assert(dof_tables != nullptr, ExcMessage("Call reinit() first."));
      const MPI_Comm comm = dof_tables->dof_handler.get_communicator();
      // Per facet: id, grain0, grain1, then per point X (2),
      // mid displacement (2), damage, lambda_d, u_n, u_t, status.
      constexpr unsigned int per_point = 9, per_facet = 3 + 2 * per_point;
      std::vector<double>    mine;
      mine.reserve(per_facet * facets.size());
      double     uk[8];
      FacetKinematics kin;
      for (unsigned int k = 0; k < facets.size(); ++k)
        {
          for (unsigned int i = 0; i < 8; ++i)
            uk[i] = u.local_element(indices[8 * k + i]);
          const double *geo = &geometry[7 * k];
          facet_kinematics(uk, &shape[8 * k], geo, kin);
          mine.push_back(double(facets[k].facet_id));
          mine.push_back(facets[k].grain[0]);
          mine.push_back(facets[k].grain[1]);
          for (unsigned int e = 0; e < 2; ++e)
            {
              const auto s = cohesive_law->summary(
                facet_law[k], &state_old[n_state * (2 * k + e)]);
              mine.insert(mine.end(),
                          {geo[2 * e],
                           geo[2 * e + 1],
                           kin.mid[e][0],
                           kin.mid[e][1],
                           s.damage,
                           s.lambda_max,
                           kin.jump[e] * kin.n,
                           kin.jump[e] * kin.t,
                           double(static_cast<unsigned int>(s.status))});
            }
        }
      std::vector<std::vector<double>> all =
        Utilities::MPI::gather(comm, mine, 0);
      // Histories kept elsewhere (extrinsic ties) replace the point data.
      std::vector<double> status_mine;
      if (points != nullptr)
        for (const auto &p : *points)
          status_mine.insert(status_mine.end(),
                             {double(p.facet_id),
                              double(p.point),
                              p.damage,
                              p.lambda_max,
                              double(p.status)});
      const std::vector<std::vector<double>> statuses =
        Utilities::MPI::gather(comm, status_mine, 0);
      if (Utilities::MPI::this_mpi_process(comm) != 0)
        return;

      std::vector<double *> rows;
      for (auto &v : all)
        for (unsigned int i = 0; i < v.size(); i += per_facet)
          rows.push_back(&v[i]);
      std::sort(rows.begin(), rows.end(), [](const double *a, const double *b) {
        return a[0] < b[0];
      });
      for (const auto &v : statuses)
        for (unsigned int i = 0; i < v.size(); i += 5)
          {
            const auto it = std::lower_bound(
              rows.begin(), rows.end(), v[i], [](const double *r, const double id) {
                return r[0] < id;
              });
            AssertThrow(it != rows.end() && (*it)[0] == v[i],
                        ExcMessage("write_crack_pattern: unknown facet."));
            double *r = *it + per_point * static_cast<unsigned int>(v[i + 1]);
            r[7]      = v[i + 2];
            r[8]      = v[i + 3];
            r[11]     = v[i + 4];
          }

      char name[32];
      std::snprintf(name, sizeof(name), "cohesive-%05u.vtu", output_number);
      // Written under .part, renamed when complete: a killed run leaves no
      // truncated file under the final name (as the field files).
      const std::string path = directory + "/" + name;
      std::ofstream     out(path + ".part");
      AssertThrow(out, ExcMessage("Cannot write " + path + ".part"));
      out << std::setprecision(10);
      const unsigned int n = rows.size();
      out << "<?xml version=\"1.0\"?>\n"
          << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
             "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n"
          << "<Piece NumberOfPoints=\"" << 2 * n << "\" NumberOfCells=\"" << n
          << "\">\n<Points>\n<DataArray type=\"Float64\" "
             "NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (const double *r : rows)
        for (unsigned int e = 0; e < 2; ++e)
          out << r[3 + per_point * e] << ' ' << r[4 + per_point * e] << " 0\n";
      out << "</DataArray>\n</Points>\n<Cells>\n"
          << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
      for (unsigned int k = 0; k < n; ++k)
        out << 2 * k << ' ' << 2 * k + 1 << '\n';
      out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" "
             "format=\"ascii\">\n";
      for (unsigned int k = 0; k < n; ++k)
        out << 2 * (k + 1) << '\n';
      out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" "
             "format=\"ascii\">\n";
      for (unsigned int k = 0; k < n; ++k)
        out << "3\n"; // VTK_LINE
      out << "</DataArray>\n</Cells>\n<PointData>\n";
      out << "<DataArray type=\"Float64\" Name=\"displacement\" "
             "NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (const double *r : rows)
        for (unsigned int e = 0; e < 2; ++e)
          out << r[5 + per_point * e] << ' ' << r[6 + per_point * e] << " 0\n";
      out << "</DataArray>\n";
      const char *point_names[4] = {"damage", "lambda_d", "opening", "slip"};
      for (unsigned int q = 0; q < 4; ++q)
        {
          out << "<DataArray type=\"Float64\" Name=\"" << point_names[q]
              << "\" format=\"ascii\">\n";
          for (const double *r : rows)
            out << r[7 + q] << ' ' << r[7 + q + per_point] << '\n';
          out << "</DataArray>\n";
        }
      out << "</PointData>\n<CellData>\n";
      const auto cell_array = [&](const char *array_name,
                                  const char *type,
                                  const auto &value) {
        out << "<DataArray type=\"" << type << "\" Name=\"" << array_name
            << "\" format=\"ascii\">\n";
        for (const double *r : rows)
          out << value(r) << '\n';
        out << "</DataArray>\n";
      };
      cell_array("damage", "Float64", [](const double *r) {
        return std::max(r[7], r[7 + per_point]);
      });
      cell_array("lambda_max", "Float64", [](const double *r) {
        return std::max(r[8], r[8 + per_point]);
      });
      cell_array("opening", "Float64", [](const double *r) {
        return 0.5 * (r[9] + r[9 + per_point]);
      });
      cell_array("slip", "Float64", [](const double *r) {
        return 0.5 * (r[10] + r[10 + per_point]);
      });
      cell_array("status", "UInt8", [](const double *r) {
        return static_cast<unsigned int>(std::max(r[11], r[11 + per_point]));
      });
      cell_array("grain0", "Int32", [](const double *r) {
        return static_cast<unsigned int>(r[1]);
      });
      cell_array("grain1", "Int32", [](const double *r) {
        return static_cast<unsigned int>(r[2]);
      });
      cell_array("facet_id", "Int64", [](const double *r) {
        return static_cast<std::uint64_t>(r[0]);
      });
      out << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
      out.close();
      AssertThrow(out, ExcMessage("Cannot write " + path + ".part"));
      std::filesystem::rename(path + ".part", path);

      // The PVD index of every file written so far (a rewrite replaces).
      auto it = std::find_if(pvd_entries.begin(),
                             pvd_entries.end(),
                             [&](const auto &e) { return e.second == name; });
      if (it != pvd_entries.end())
        it->first = time;
      else
        pvd_entries.emplace_back(time, name);
      const std::string index = directory + "/cohesive.pvd";
      std::ofstream     pvd(index + ".part");
      pvd << std::setprecision(12)
          << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" "
             "version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
      for (const auto &[t, file] : pvd_entries)
        pvd << "<DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\""
            << file << "\"/>\n";
      pvd << "</Collection>\n</VTKFile>\n";
      pvd.close();
      AssertThrow(pvd, ExcMessage("Cannot write " + index + ".part"));
      std::filesystem::rename(index + ".part", index);
    }
  } // namespace Physics
} // namespace GrainShear
