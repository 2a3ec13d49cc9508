// The batched (lane-parallel) bulk kernel against the scalar one
// (Physics::BulkForce::Kernel, materials/lanes.h). Reference: the scalar
// kernel, which evaluates the same formulas one point at a time with the
// library's log, atanh and sqrt; the two differ only by round-off (an ulp
// of the logarithm, fused multiply-adds, the series of atanh(x)/x), so the
// nodal forces must agree to 1e-13 of the largest force, the energy and
// plastic power sums to 1e-13 relative, and the history (ε^p) and heat
// power to 1e-13 of their largest values.
//
// Mesh: 7 x 5 distorted cells (35, not a multiple of the 8 lanes, so the
// last batch is partial). Laws: steel in the left 2 columns (law 0), the
// rest a specimen of 5 grains, each its own anisotropic Hencky law with a
// random orientation (or one isotropic Hencky law); the steel cells'
// batches straddle the steel/specimen boundary and the specimen's batches
// mix grains. Cases:
// - elastic steel (isotropic Hencky) with the anisotropic specimen, full and
//   F-bar steel, at a random small-strain state (|H| ~ 1e-2) and at a large
//   shear (principal stretches differing by more than 13 %, where the
//   batched Hencky strain hands lanes to std::atanh);
// - elastic steel and isotropic specimen (full: one lane run of two laws);
// - J2 thermo-viscoplastic steel, full and F-bar, coupled to a random
//   temperature field (293 to 900 K), 6 steps of a growing random
//   displacement with the history committed after each: the right part of
//   the steel yields, the left stays elastic (the test checks both kinds
//   of points are there), so the lane-parallel elastic branch and the
//   scalar plastic branch of Materials::J2Thermoviscoplastic::update_lanes()
//   are both compared, the plastic heating too.
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/tria_description.h>

#include <grainshear/materials/law_table.h>
#include <grainshear/physics/bulk_force.h>

#include "test_meshes.h"
#include "tests.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace GrainShear;
using Kernel = Physics::BulkForce::Kernel;

namespace
{
  constexpr double     h  = 1e-6; // cell size (m)
  constexpr unsigned   nx = 7, ny = 5;
  constexpr double     bound = 1e-13;

  void
  make_distorted_block(dealii::parallel::distributed::Triangulation<2> &tria)
  {
    std::vector<dealii::Point<2>>    vertices;
    std::vector<dealii::CellData<2>> cells;
    GrainShearTests::add_block(vertices, cells, 0, nx * h, nx, 0, ny * h, ny, 0);
    for (unsigned int i = 0; i < vertices.size(); ++i)
      {
        vertices[i][0] += 0.2 * h * std::sin(1.7 * i + 0.3);
        vertices[i][1] += 0.2 * h * std::cos(2.3 * i + 0.1);
      }
    tria.create_triangulation(vertices, cells, dealii::SubCellData());
    for (const auto &face : tria.active_face_iterators())
      if (face->at_boundary())
        face->set_boundary_id(9); // not 0/1, which DofTables makes periodic
  }

  /// "yes" or "no".
  std::string
  yes(const bool b)
  {
    return b ? "yes" : "no";
  }

  /// The order of magnitude of @p x (a power of ten at or above it).
  double
  order(const double x)
  {
    return std::pow(10., std::ceil(std::log10(std::max(x, 1e-18))));
  }

  /// max_i |a_i − b_i| / max_i |b_i| over the locally owned entries.
  double
  relative_difference(const Physics::VectorType &a, const Physics::VectorType &b)
  {
    double diff = 0, scale = 0;
    for (unsigned int i = 0; i < a.locally_owned_size(); ++i)
      {
        diff  = std::max(diff, std::abs(a.local_element(i) - b.local_element(i)));
        scale = std::max(scale, std::abs(b.local_element(i)));
      }
    return scale > 0 ? diff / scale : diff;
  }

  double
  relative(const double a, const double b)
  {
    return b != 0 ? std::abs(a - b) / std::abs(b) : std::abs(a - b);
  }

  /// One law table and two kernels on it, batched and scalar.
  struct Pair
  {
    Materials::LawTable laws;
    Physics::BulkForce  batched, scalar;

    Pair(const std::string        &steel_model,
         const std::string        &kinematics,
         const std::string        &ceramic_model,
         const Physics::DofTables &dofs,
         const Physics::DofTables *temperature_dofs)
      : laws(
          [&]() {
            Materials::SteelParameters s;
            s.model      = steel_model;
            s.kinematics = kinematics;
            return s;
          }(),
          [&]() {
            Materials::CeramicParameters c;
            c.model = ceramic_model;
            c.seed  = 7;
            return c;
          }())
    {
      // Steel: the left two columns; specimen: 5 grains scattered over the
      // rest, so that kernel order (by law) differs from mesh order.
      std::vector<unsigned int> law_of_cell(dofs.active_cells.size());
      for (unsigned int c = 0; c < law_of_cell.size(); ++c)
        {
          const auto         centre = dofs.active_cells[c]->center();
          const bool         steel  = centre[0] < 2 * h;
          const unsigned int grain  = (3 * c + c / 4) % 5;
          law_of_cell[c]            = laws.law_index(!steel, grain);
        }
      batched.reinit(dofs, laws, law_of_cell);
      scalar.reinit(dofs, laws, law_of_cell);
      batched.set_kernel(Kernel::batched);
      scalar.set_kernel(Kernel::scalar);
      if (temperature_dofs != nullptr)
        {
          batched.couple_temperature(*temperature_dofs);
          scalar.couple_temperature(*temperature_dofs);
        }
    }
  };

  /// What one comparison found (maxima over the steps).
  struct Differences
  {
    double force = 0, sums = 0, history = 0, heat = 0;
    unsigned int n_plastic = 0, n_elastic = 0, n_failed = 0;

    void
    print(const std::string &name, const bool with_history) const
    {
      const double worst = std::max(std::max(force, sums), std::max(history, heat));
      dealii::deallog << name << ": max rel diff < 1e-13: " << yes(worst < bound)
                      << " (forces " << order(force) << ", sums " << order(sums);
      if (with_history)
        dealii::deallog << ", eps_p " << order(history) << ", heat "
                        << order(heat);
      dealii::deallog << ")" << std::endl;
      if (with_history)
        dealii::deallog << name << ": points plastic and elastic both present: "
                        << yes(n_plastic > 0 && n_elastic > 0)
                        << ", failed points: " << n_failed << std::endl;
    }
  };

  /// Evaluate both kernels of @p pair at @p u (and temperature @p T),
  /// compare, commit; add to @p d.
  void
  compare(Pair                      &pair,
          const Physics::DofTables  &dofs,
          Physics::VectorType       &u,
          Physics::VectorType       *T,
          Physics::VectorType       *heat_template,
          const double               dt,
          Differences               &d)
  {
    Physics::VectorType f_b, f_s, q_b, q_s;
    f_b.reinit(u);
    f_s.reinit(u);
    u.update_ghost_values();
    if (T != nullptr)
      {
        T->update_ghost_values();
        q_b.reinit(*heat_template);
        q_s.reinit(*heat_template);
      }
    const auto sb = pair.batched.add_internal_forces(u, f_b, dt, T, T ? &q_b : nullptr);
    const auto ss = pair.scalar.add_internal_forces(u, f_s, dt, T, T ? &q_s : nullptr);
    f_b.compress(dealii::VectorOperation::add);
    f_s.compress(dealii::VectorOperation::add);
    d.force = std::max(d.force, relative_difference(f_b, f_s));
    d.sums  = std::max(d.sums, relative(sb.stored_energy, ss.stored_energy));
    if (ss.plastic_power != 0 || sb.plastic_power != 0)
      d.sums = std::max(d.sums, relative(sb.plastic_power, ss.plastic_power));
    d.n_failed += sb.n_failed + ss.n_failed;
    if (T != nullptr)
      {
        q_b.compress(dealii::VectorOperation::add);
        q_s.compress(dealii::VectorOperation::add);
        d.heat = std::max(d.heat, relative_difference(q_b, q_s));
      }
    double ep_diff = 0, ep_max = 0;
    for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
      {
        const double eb = pair.batched.cell_plastic_strain(c).first;
        const double es = pair.scalar.cell_plastic_strain(c).first;
        ep_diff         = std::max(ep_diff, std::abs(eb - es));
        ep_max          = std::max(ep_max, std::abs(es));
        if (dofs.active_cells[c]->center()[0] < 2 * h) // steel
          {
            if (pair.scalar.max_plastic_strain_rate(c) > 0)
              ++d.n_plastic;
            else
              ++d.n_elastic;
          }
      }
    d.history = std::max(d.history, ep_max > 0 ? ep_diff / ep_max : ep_diff);
    pair.batched.commit_state();
    pair.scalar.commit_state();
  }

  /// u = (F − I) X + noise · min(X/(2h), 1)^p (noise uniform in ±amplitude,
  /// seeded): for p > 0 the noise grows across the steel columns.
  void
  set_state(const Physics::DofTables &dofs,
            const dealii::Tensor<2, 2> &F,
            const double              amplitude,
            const double              power,
            std::mt19937             &random,
            Physics::VectorType      &u)
  {
    std::uniform_real_distribution<double> noise(-amplitude, amplitude);
    for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
      for (unsigned int a = 0; a < 4; ++a)
        {
          const auto   X     = dofs.active_cells[c]->vertex(a);
          const double scale = std::pow(std::min(X[0] / (2 * h), 1.), power);
          for (unsigned int d = 0; d < 2; ++d)
            u.local_element(dofs.index(c, a, d)) =
              (F[d][0] - (d == 0)) * X[0] + (F[d][1] - (d == 1)) * X[1] +
              scale * noise(random);
        }
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog();

  dealii::parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
  make_distorted_block(tria);
  Physics::DofTables dofs(tria, 2), temperature_dofs(tria, 1);
  dofs.reinit();
  temperature_dofs.reinit();
  const unsigned int n_cells = dofs.active_cells.size();
  dealii::deallog << "cells: " << n_cells << ", lanes: " << Lanes::width
                  << ", cells in the last batch: " << n_cells % Lanes::width
                  << std::endl;

  Physics::VectorType u, temperature, heat;
  dofs.initialize_vector(u);
  temperature_dofs.initialize_vector(temperature);
  temperature_dofs.initialize_vector(heat);
  std::mt19937 random(20261214);

  dealii::Tensor<2, 2> F_small, F_shear;
  F_small[0][0] = 1.004, F_small[0][1] = 0.003, F_small[1][0] = -0.002,
  F_small[1][1] = 0.997;
  // Below yield at 900 K (σ̄ ≈ 0.25 GPa), for the J2 steel.
  dealii::Tensor<2, 2> F_j2 = dealii::unit_symmetric_tensor<2>();
  F_j2[0][0] += 0.001, F_j2[0][1] += 0.0005, F_j2[1][0] += 0.0002,
    F_j2[1][1] -= 0.001;
  F_shear[0][0] = 1.02, F_shear[0][1] = 0.32, F_shear[1][0] = 0.05,
  F_shear[1][1] = 0.96;

  // Elastic laws, one evaluation each at a small and a large strain state.
  for (const std::string ceramic : {"anisotropic", "isotropic"})
    for (const std::string kinematics : {"full", "F-bar"})
      {
        if (ceramic == "isotropic" && kinematics == "F-bar")
          continue;
        Pair        pair("elastic", kinematics, ceramic, dofs, nullptr);
        Differences small, large;
        set_state(dofs, F_small, 0.01 * h, 0., random, u);
        compare(pair, dofs, u, nullptr, nullptr, 1e-10, small);
        set_state(dofs, F_shear, 0.02 * h, 0., random, u);
        compare(pair, dofs, u, nullptr, nullptr, 1e-10, large);
        const std::string name = "elastic steel (" + kinematics + "), " + ceramic +
                                 " specimen";
        small.print(name + ", small strain", false);
        large.print(name + ", large shear", false);
      }

  // J2 steel, coupled to a random temperature, 6 steps of growing strain.
  for (const std::string kinematics : {"full", "F-bar"})
    {
      Pair pair("thermo-viscoplastic", kinematics, "anisotropic", dofs,
                &temperature_dofs);
      std::uniform_real_distribution<double> T_random(293., 900.);
      for (unsigned int i = 0; i < temperature.locally_owned_size(); ++i)
        temperature.local_element(i) = T_random(random);
      Differences d;
      for (unsigned int s = 1; s <= 6; ++s)
        {
          // Noise that grows to the right: the left cells stay elastic.
          set_state(dofs, F_j2, 0.004 * s * h, 3., random, u);
          compare(pair, dofs, u, &temperature, &heat, 1e-8, d);
        }
      d.print("J2 steel (" + kinematics + "), anisotropic specimen", true);
    }
  dealii::deallog << "OK" << std::endl;
}
