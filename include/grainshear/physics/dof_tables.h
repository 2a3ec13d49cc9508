#ifndef grainshear_physics_dof_tables_h
#define grainshear_physics_dof_tables_h

#include <deal.II/base/partitioner.h>

#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <array>
#include <functional>
#include <memory>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    using namespace dealii;
    using VectorType = LinearAlgebra::distributed::Vector<double>;

    /**
     * Everything about the DoFs of one field that is fixed until the mesh
     * changes (the "offline data" of step-69): FE_Q(1)^n (n = 2 for the
     * displacement, 1 for the temperature), the periodicity constraints, the
     * MPI partitioner and, per locally owned cell, the local vector indices
     * of its 4 nodes x n components with periodic slaves
     * already replaced by their masters. The hot loops use these indices
     * directly, so they never touch AffineConstraints.
     *
     * Hanging nodes (an adaptively refined mesh; also a periodic face pair
     * of two refinement levels) keep their own entries in the vectors and
     * in the cell tables; their constraints x_h = Σ_j w_j x_j are applied
     * around the explicit update as step-48 does for the lumped mass:
     *  - condense(): a vector of nodal forces (or masses, momenta, heat
     *    powers) before its compress(add): f_j += w_j f_h, f_h = 0, so that
     *    the masters carry M = Cᵀ M C lumped by rows and fᵀ = Cᵀ f;
     *  - distribute_hanging(): x_h = Σ w_j x_j on all local entries after
     *    the ghost values of the masters are current.
     * A hanging DoF has zero condensed mass, so the update leaves it alone
     * and distribute_hanging() sets it. Cells with a hanging DoF are among
     * those that read ghosts (cell_reads_ghosts()), so the bulk kernel runs
     * them after the ghost exchange and the distribution.
     */
    class DofTables
    {
    public:
      DofTables(const parallel::distributed::Triangulation<2> &tria,
                const unsigned int                             n_components);

      /// Decides whether a pair of coarse cells facing each other across
      /// x = 0 / x = L is welded by periodicity constraints (true) or stays
      /// two free faces (false: a grain boundary between different grains,
      /// which the cohesive law joins instead).
      using WeldPredicate =
        std::function<bool(const DoFHandler<2>::cell_iterator &,
                           const DoFHandler<2>::cell_iterator &)>;

      /// (Re)distribute DoFs, build constraints, partitioner and cell index
      /// tables. Every periodic face pair is welded unless @p weld says no.
      void
      reinit(const WeldPredicate &weld = {});

      /**
       * Make @p extra (global DoF indices; each must be a periodic master or
       * unconstrained, see master(), because the constraints are only known
       * on the locally relevant DoFs) ghosts of this rank in addition to the locally
       * relevant ones, and rebuild the partitioner and the cell tables. For
       * couplings that reach beyond the cell neighbourhood (the partner side
       * of a grain boundary, contact surfaces gathered on every rank). Call
       * before any vector is initialized; may be called several times.
       */
      void
      add_ghost_indices(const std::vector<types::global_dof_index> &extra);

      /// The periodic master of locally relevant global DoF @p i (@p i itself
      /// if unconstrained): what another rank must be told to read @p i.
      types::global_dof_index
      master(const types::global_dof_index i) const;

      /// Local vector index of global DoF @p i, periodic slaves resolved to
      /// their masters; @p i (or its master) must be owned or a ghost.
      unsigned int
      local_index(const types::global_dof_index i) const
      {
        return resolved_local_index(i);
      }

      /// Number of hanging DoFs among this rank's locally relevant ones.
      unsigned int
      n_hanging() const
      {
        return hanging_dof.size();
      }

      /// Whether any rank has a hanging DoF (collective at reinit()).
      bool
      has_hanging_nodes() const
      {
        return any_hanging;
      }

      /// f_j += w_j f_h, f_h = 0 for every locally relevant hanging DoF h,
      /// on the local entries (owned and ghost) of @p f before its
      /// compress(VectorOperation::add): condensation is linear, so each
      /// rank can condense its own partial sums.
      void
      condense(VectorType &f) const;

      /// x_h = Σ_j w_j x_j on every local entry (owned and ghost) of a
      /// hanging DoF; the ghost values of @p x must be current.
      void
      distribute_hanging(VectorType &x) const;

      /// Whether owned cell @p k reads a ghost DoF or a hanging DoF (whose
      /// value distribute_hanging() sets after the ghost exchange).
      bool
      cell_reads_ghosts(const unsigned int k) const;

      /// A distributed vector with the ghost layer the cell loops need.
      void
      initialize_vector(VectorType &v) const;

      /// Copy master values into periodic slaves (for output only).
      void
      distribute_slaves(VectorType &v) const;

      /// Node a (0..3, deal.II vertex order), component c (0: x, 1: y) of
      /// locally owned cell number k (in active_cells order).
      unsigned int
      index(const unsigned int k,
            const unsigned int a,
            const unsigned int c = 0) const
      {
        return cell_indices[n_components * (4 * k + a) + c];
      }

      const unsigned int                                 n_components;
      FESystem<2>                                        fe;
      DoFHandler<2>                                      dof_handler;
      AffineConstraints<double>                          constraints;
      IndexSet                                           locally_owned;
      IndexSet                                           locally_relevant;
      /// The ghost set of the vectors: locally relevant plus the extras.
      IndexSet                                           ghosts;
      std::shared_ptr<const Utilities::MPI::Partitioner> partitioner;
      /// The locally owned cells, in the order all cell tables use.
      std::vector<typename DoFHandler<2>::active_cell_iterator> active_cells;
      /// 4 n local indices per owned cell: [node][component], slaves resolved.
      std::vector<unsigned int> cell_indices;

    private:
      /// Hanging DoFs (local indices) and their masters' local indices and
      /// weights, in compressed rows: masters of hanging_dof[i] are
      /// hanging_master[hanging_begin[i] ... hanging_begin[i+1] − 1].
      std::vector<unsigned int> hanging_dof;
      std::vector<unsigned int> hanging_begin;
      std::vector<unsigned int> hanging_master;
      std::vector<double>       hanging_weight;
      std::vector<bool>         hanging_flag; ///< per local index
      bool                      any_hanging = false;

      /// Partitioner on the ghost set, and the cell index tables.
      void
      build_tables();

      /// Local index of the master of a global DoF under an identity
      /// (periodic) constraint; a hanging DoF's own local index.
      unsigned int
      resolved_local_index(const types::global_dof_index i) const;
    };

    /**
     * The DoF of the 1-component table (the temperature) at the vertex
     * whose DoF of component c is @p vector_dof in an n-component table on
     * the same triangulation (the displacement): vector_dof / n. Why it
     * holds: deal.II numbers the vertex DoFs of FE_Q(1)^n and of FE_Q(1)
     * in the same order of vertices, n at a time, on every rank (no
     * renumbering here), and the periodicity constraints are the same per
     * component, so periodic masters correspond too. Couplings collected on
     * the displacement DoFs (grain-boundary facets, contact surfaces) reach
     * the temperature through it; check_matching_numbering() verifies it.
     */
    inline types::global_dof_index
    scalar_dof(const types::global_dof_index vector_dof,
               const unsigned int            n_components)
    {
      return vector_dof / n_components;
    }

    /// Throws unless scalar_dof() maps every vertex DoF of the owned cells
    /// of @p vector to that vertex's DoF in @p scalar (1 component).
    void
    check_matching_numbering(const DofTables &vector, const DofTables &scalar);
  } // namespace Physics
} // namespace GrainShear

#endif
