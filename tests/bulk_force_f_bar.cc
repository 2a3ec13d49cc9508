// The F-bar kinematics of the bulk kernel (Physics::BulkForce, physics/f_bar.h)
// on a 3 x 2 block of distorted (non-parallelogram) Q1 cells.
// References, each exact:
// - homogeneous deformation: F is the same at every point of every cell, so
//   F̄ = F and, because Σ_q JxW_q ∇N_a(X_q) = A ∇N_a(X_0) on any Q1 cell
//   (doc/model.md), the F-bar forces equal the full ones to round-off (1e-12
//   of the largest force), for the elastic steel and for 10 steps of plastic
//   flow of the thermo-viscoplastic steel (history included);
// - a non-homogeneous field: the F-bar force is minus the derivative of the
//   F-bar stored energy Σ_q W(F̄_q) JxW_q (central differences of the kernel's
//   own energy sum, relative error < 1e-6 of the largest force), for the
//   elastic steel and for the J2 steel below yield; the same check passes for
//   full kinematics, and the two force fields differ by more than 1 %, so the
//   check sees F-bar's own terms;
// - no hourglass modes: the stiffness of one distorted F-bar cell (finite
//   differences of the force) has exactly the 3 rigid-body zero eigenvalues;
// - stable step: its highest frequency (lumped mass) does not exceed the full
//   cell's, because the F-bar stiffness at the reference state is the full one
//   with the volumetric term integrated at the centre only (doc/model.md);
// - energy: free vibration of the block (elastic steel, F-bar, free
//   boundaries, a non-uniform initial velocity of 50 m/s) by velocity Verlet
//   conserves E_kin + Σ_q W(F̄_q) JxW_q up to the scheme's O(Δt²) error:
//   below 1e-2 of E_0 at Δt = 0.5 h_min/c_1 over 400 steps (measured 6.4e-3:
//   the initial field excites the block's highest modes), and the error falls
//   by a factor in [3, 5] at Δt/2 (measured 4.0); a force that is not the
//   derivative of the energy would leave an error that does not fall.
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/tria_description.h>
#include <deal.II/lac/lapack_full_matrix.h>

#include <grainshear/materials/law_table.h>
#include <grainshear/physics/bulk_force.h>
#include <grainshear/physics/lumped_mass.h>

#include "test_meshes.h"
#include "tests.h"

#include <algorithm>
#include <cmath>
#include <vector>

using namespace GrainShear;
using dealii::Tensor;

namespace
{
  constexpr double h = 1e-6; // cell size (m)

  // A block of nx x ny cells of size h, every vertex moved by up to 0.2 h.
  void
  make_distorted_block(dealii::parallel::distributed::Triangulation<2> &tria,
                       const unsigned int                               nx,
                       const unsigned int                               ny)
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

  struct Kernel
  {
    Materials::LawTable laws;
    Physics::BulkForce  bulk;
    Kernel(const std::string &model, const std::string &kinematics,
           const Physics::DofTables &dofs)
      : laws(
          [&]() {
            Materials::SteelParameters s;
            s.model      = model;
            s.kinematics = kinematics;
            return s;
          }(),
          Materials::CeramicParameters())
    {
      bulk.reinit(dofs, laws,
                  std::vector<unsigned int>(dofs.active_cells.size(), 0));
    }
  };

  // u = (F - I) X at every node.
  void
  set_affine(const Physics::DofTables &dofs, const Tensor<2, 2> &F,
             Physics::VectorType &u)
  {
    for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
      for (unsigned int a = 0; a < 4; ++a)
        {
          const auto X = dofs.active_cells[c]->vertex(a);
          for (unsigned int d = 0; d < 2; ++d)
            u.local_element(dofs.index(c, a, d)) =
              (F[d][0] - (d == 0)) * X[0] + (F[d][1] - (d == 1)) * X[1];
        }
  }

  // A smooth non-homogeneous field of amplitude @p amplitude (m) at the nodes.
  void
  set_wavy(const Physics::DofTables &dofs, const double amplitude,
           Physics::VectorType &u)
  {
    for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
      for (unsigned int a = 0; a < 4; ++a)
        {
          const auto X = dofs.active_cells[c]->vertex(a) / h;
          u.local_element(dofs.index(c, a, 0)) =
            amplitude * (std::sin(1.3 * X[0] + 0.7 * X[1]) + 0.4 * X[1] * X[1]);
          u.local_element(dofs.index(c, a, 1)) =
            amplitude * (std::cos(0.9 * X[0] * X[1]) - 0.5 * X[0]);
        }
  }

  double
  forces(Physics::BulkForce &bulk, Physics::VectorType &u,
         Physics::VectorType &f, const double dt = 1e-10)
  {
    u.update_ghost_values();
    f = 0.;
    const auto sums = bulk.add_internal_forces(u, f, dt);
    f.compress(dealii::VectorOperation::add);
    AssertThrow(sums.n_failed == 0, dealii::ExcInternalError());
    return sums.stored_energy;
  }

  // max_i |f_i + dΠ/du_i| / max_i |f_i|, central differences of Π.
  double
  derivative_error(Physics::BulkForce &bulk, Physics::VectorType u)
  {
    Physics::VectorType f, g;
    f.reinit(u);
    g.reinit(u);
    forces(bulk, u, f);
    const double eps = 1e-6 * h;
    double       error = 0;
    for (unsigned int i = 0; i < u.locally_owned_size(); ++i)
      {
        const double u0     = u.local_element(i);
        u.local_element(i)  = u0 + eps;
        const double plus   = forces(bulk, u, g);
        u.local_element(i)  = u0 - eps;
        const double minus  = forces(bulk, u, g);
        u.local_element(i)  = u0;
        error = std::max(error, std::abs(f.local_element(i) +
                                         (plus - minus) / (2 * eps)));
      }
    return error / f.linfty_norm();
  }

  // Symmetric stiffness K = -df/du at u = 0 by central differences.
  dealii::LAPACKFullMatrix<double>
  stiffness(Physics::BulkForce &bulk, const Physics::VectorType &mass,
            const bool mass_scaled)
  {
    Physics::VectorType u, fp, fm;
    u.reinit(mass);
    fp.reinit(mass);
    fm.reinit(mass);
    const unsigned int               n   = u.locally_owned_size();
    const double                     eps = 1e-7 * h;
    dealii::FullMatrix<double>       K(n, n);
    for (unsigned int j = 0; j < n; ++j)
      {
        u                  = 0.;
        u.local_element(j) = eps;
        forces(bulk, u, fp);
        u.local_element(j) = -eps;
        forces(bulk, u, fm);
        for (unsigned int i = 0; i < n; ++i)
          K(i, j) = -(fp.local_element(i) - fm.local_element(i)) / (2 * eps);
      }
    dealii::LAPACKFullMatrix<double> S(n, n);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          const double scale =
            mass_scaled ? 1. / std::sqrt(mass.local_element(i) *
                                         mass.local_element(j)) :
                          1.;
          S(i, j) = 0.5 * (K(i, j) + K(j, i)) * scale;
        }
    return S;
  }

  // max_n |E_n - E_0| / E_0 of a free vibration over @p duration (s) with
  // steps of @p dt, from the initial velocity v = (sin, cos) waves of 50 m/s.
  double
  energy_error(Physics::BulkForce &bulk, const Physics::DofTables &dofs,
               const Physics::VectorType &mass, const double dt,
               const double duration)
  {
    Physics::VectorType u, v, f;
    u.reinit(mass);
    v.reinit(mass);
    f.reinit(mass);
    for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
      for (unsigned int a = 0; a < 4; ++a)
        {
          const auto X = dofs.active_cells[c]->vertex(a) / h;
          v.local_element(dofs.index(c, a, 0)) = 50. * std::sin(1.1 * X[1] + 0.4 * X[0]);
          v.local_element(dofs.index(c, a, 1)) = 50. * std::cos(0.8 * X[0] - 0.3 * X[1]);
        }
    auto kinetic = [&]() {
      double e = 0;
      for (unsigned int i = 0; i < v.locally_owned_size(); ++i)
        e += 0.5 * mass.local_element(i) * v.local_element(i) * v.local_element(i);
      return e;
    };
    double       stored = forces(bulk, u, f);
    const double E0     = kinetic() + stored;
    double       error  = 0;
    const auto   n      = static_cast<unsigned int>(std::round(duration / dt));
    for (unsigned int s = 0; s < n; ++s)
      {
        for (unsigned int i = 0; i < u.locally_owned_size(); ++i)
          {
            v.local_element(i) += 0.5 * dt * f.local_element(i) / mass.local_element(i);
            u.local_element(i) += dt * v.local_element(i);
          }
        stored = forces(bulk, u, f);
        for (unsigned int i = 0; i < u.locally_owned_size(); ++i)
          v.local_element(i) += 0.5 * dt * f.local_element(i) / mass.local_element(i);
        error = std::max(error, std::abs(kinetic() + stored - E0) / E0);
      }
    return error;
  }

  std::vector<double>
  eigenvalues(dealii::LAPACKFullMatrix<double> S)
  {
    S.compute_eigenvalues();
    std::vector<double> lambda(S.m());
    for (unsigned int i = 0; i < S.m(); ++i)
      lambda[i] = S.eigenvalue(i).real();
    std::sort(lambda.begin(), lambda.end());
    return lambda;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog();

  dealii::parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
  make_distorted_block(tria, 3, 2);
  Physics::DofTables dofs(tria, 2);
  dofs.reinit();
  Physics::VectorType u, f_full, f_bar;
  dofs.initialize_vector(u);
  dofs.initialize_vector(f_full);
  dofs.initialize_vector(f_bar);

  // Homogeneous deformation: F-bar = full to round-off.
  Tensor<2, 2> F_end;
  F_end[0][0] = 1.03, F_end[0][1] = 0.3, F_end[1][0] = -0.05, F_end[1][1] = 0.97;
  for (const std::string model : {"elastic", "thermo-viscoplastic"})
    {
      Kernel       full(model, "full", dofs), bar(model, "F-bar", dofs);
      double       difference = 0, plastic_strain = 0;
      for (unsigned int s = 1; s <= 10; ++s)
        {
          const Tensor<2, 2> F =
            dealii::unit_symmetric_tensor<2>() +
            (0.1 * s) * (F_end - dealii::unit_symmetric_tensor<2>());
          set_affine(dofs, F, u);
          forces(full.bulk, u, f_full, 1e-8);
          forces(bar.bulk, u, f_bar, 1e-8);
          full.bulk.commit_state();
          bar.bulk.commit_state();
          f_bar -= f_full;
          difference = std::max(difference, f_bar.linfty_norm() / f_full.linfty_norm());
          plastic_strain = bar.bulk.cell_plastic_strain(0).first;
        }
      dealii::deallog << model << ", homogeneous F: F-bar forces = full forces to 1e-12: "
                      << (difference < 1e-12);
      if (model != "elastic")
        dealii::deallog << " (steel flows: eps_p > 0.05: " << (plastic_strain > 0.05) << ")";
      dealii::deallog << std::endl;
      std::cout << model << " homogeneous relative difference " << difference
                << ", eps_p " << plastic_strain << std::endl;
    }

  // Non-homogeneous field: forces are the derivative of the stored energy.
  for (const std::string model : {"elastic", "thermo-viscoplastic"})
    {
      // Strains ~ 5 % (elastic steel), ~ 0.05 % (J2 steel, below yield).
      const double amplitude = (model == "elastic" ? 0.03 : 3e-4) * h;
      Kernel       full(model, "full", dofs), bar(model, "F-bar", dofs);
      set_wavy(dofs, amplitude, u);
      const double error_bar  = derivative_error(bar.bulk, u);
      const double error_full = derivative_error(full.bulk, u);
      forces(full.bulk, u, f_full);
      forces(bar.bulk, u, f_bar);
      f_bar -= f_full;
      const double change = f_bar.linfty_norm() / f_full.linfty_norm();
      dealii::deallog << model << ", wavy u: f = -dPi/du to 1e-6: F-bar "
                      << (error_bar < 1e-6) << ", full " << (error_full < 1e-6)
                      << "; F-bar and full forces differ by > 1 %: "
                      << (change > 0.01) << std::endl;
      std::cout << model << " derivative errors F-bar " << error_bar << " full "
                << error_full << ", F-bar vs full " << change << std::endl;
    }

  // Free vibration with F-bar: energy conserved to O(dt^2).
  {
    Kernel              bar("elastic", "F-bar", dofs);
    Physics::VectorType mass;
    Physics::assemble_lumped_mass(
      dofs, std::vector<double>(dofs.active_cells.size(), 7861.), mass);
    double h_min = 1e300;
    for (const auto &cell : dofs.active_cells)
      for (unsigned int l = 0; l < 4; ++l)
        h_min = std::min(h_min, cell->line(l)->diameter());
    const double dt       = 0.5 * h_min / bar.laws.law(0).max_wave_speed();
    const double error    = energy_error(bar.bulk, dofs, mass, dt, 400 * dt);
    const double error_h2 = energy_error(bar.bulk, dofs, mass, 0.5 * dt, 400 * dt);
    dealii::deallog << "free vibration, F-bar: |E - E0| / E0 < 1e-2: " << (error < 1e-2)
                    << ", ratio dt : dt/2 in [3, 5]: "
                    << (error / error_h2 > 3 && error / error_h2 < 5) << std::endl;
    std::cout << "free vibration energy error " << error << " at dt, " << error_h2
              << " at dt/2" << std::endl;
  }

  // One distorted cell: hourglass modes and highest frequency.
  dealii::parallel::distributed::Triangulation<2> one(MPI_COMM_WORLD);
  make_distorted_block(one, 1, 1);
  Physics::DofTables cell_dofs(one, 2);
  cell_dofs.reinit();
  Physics::VectorType mass;
  Physics::assemble_lumped_mass(cell_dofs, {7861.}, mass);
  Kernel       full("elastic", "full", cell_dofs), bar("elastic", "F-bar", cell_dofs);
  const auto   lambda_bar  = eigenvalues(stiffness(bar.bulk, mass, false));
  const auto   lambda_full = eigenvalues(stiffness(full.bulk, mass, false));
  unsigned int zeros_bar = 0, zeros_full = 0;
  for (unsigned int i = 0; i < lambda_bar.size(); ++i)
    {
      zeros_bar += std::abs(lambda_bar[i]) < 1e-6 * lambda_bar.back();
      zeros_full += std::abs(lambda_full[i]) < 1e-6 * lambda_full.back();
    }
  const double omega2_bar  = eigenvalues(stiffness(bar.bulk, mass, true)).back();
  const double omega2_full = eigenvalues(stiffness(full.bulk, mass, true)).back();
  dealii::deallog << "one distorted cell: zero eigenvalues of K (rigid modes): F-bar "
                  << zeros_bar << ", full " << zeros_full
                  << "; highest frequency F-bar <= full: "
                  << (omega2_bar <= omega2_full * (1 + 1e-9)) << std::endl;
  std::cout << "smallest nonzero eigenvalue / largest: F-bar "
            << lambda_bar[3] / lambda_bar.back() << " full "
            << lambda_full[3] / lambda_full.back()
            << "; omega_max F-bar / full " << std::sqrt(omega2_bar / omega2_full)
            << std::endl;
  dealii::deallog << "OK" << std::endl;
}
