#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>

#include <grainshear/physics/bulk_force.h>
#include <grainshear/physics/lumped_mass.h>
#include <grainshear/verification/flat_punch.h>

#include <algorithm>
#include <cmath>

namespace GrainShear
{
  namespace Verification
  {
    using namespace dealii;

    FlatPunch::Result
    FlatPunch::run() const
    {
      // SI: a = 1 mm; Table 2's elastic steel, nearly rate- and
      // hardening-free.
      const double       a = 1e-3, W = 3 * a, D = 2 * a;
      const unsigned int n = cells_per_half_width;
      Materials::SteelParameters steel;
      steel.reference_plastic_strain_rate = 1e7;
      steel.hardening_exponent            = 1e6;
      steel.yield_stress_GPa              = yield_stress_GPa;
      steel.kinematics = kinematics == Materials::Kinematics::full ? "full" : "F-bar";
      Materials::CeramicParameters ceramic;
      Materials::LawTable          laws(steel, ceramic);
      const double k = 1e9 * steel.yield_stress_GPa / std::sqrt(3.);

      parallel::distributed::Triangulation<2> tria(MPI_COMM_SELF);
      GridGenerator::subdivided_hyper_rectangle(tria,
                                                {3 * n, 2 * n},
                                                Point<2>(0, -D),
                                                Point<2>(W, 0));
      // Not 0/1: DofTables would pair those as periodic faces.
      for (const auto &face : tria.active_face_iterators())
        if (face->at_boundary())
          face->set_boundary_id(9);
      Physics::DofTables dofs(tria, 2);
      dofs.reinit();
      const unsigned int        n_cells = dofs.active_cells.size();
      std::vector<unsigned int> law_of_cell(n_cells, 0);
      Physics::BulkForce        bulk;
      bulk.reinit(dofs, laws, law_of_cell);

      Physics::VectorType mass, u, v, f;
      Physics::assemble_lumped_mass(dofs,
                                    std::vector<double>(n_cells, steel.density),
                                    mass);
      dofs.initialize_vector(u);
      dofs.initialize_vector(v);
      dofs.initialize_vector(f);

      // Constrained DoFs by position: held at zero, or moved by the punch.
      const double              tol = 1e-6 * a / n;
      std::vector<unsigned char> held(u.locally_owned_size(), 0);
      std::vector<unsigned int>  punch;
      for (unsigned int c = 0; c < n_cells; ++c)
        for (unsigned int v_ = 0; v_ < 4; ++v_)
          {
            const Point<2>     X  = dofs.active_cells[c]->vertex(v_);
            const unsigned int ix = dofs.index(c, v_, 0),
                               iy = dofs.index(c, v_, 1);
            if (X[0] < tol || X[0] > W - tol || X[1] < -D + tol)
              held[ix] = 1;
            if (X[1] < -D + tol)
              held[iy] = 1;
            if (X[1] > -tol && X[0] < a + tol && !held[iy])
              {
                held[iy] = 1;
                punch.push_back(iy);
              }
          }

      const double dt =
        0.5 * (a / n) / laws.law(0).max_wave_speed(); // safety 0.5
      const unsigned int n_steps =
        this->n_steps > 0 ? this->n_steps : 250 * n;
      const unsigned int n_ramp = n_steps / 10;
      // δ(t) = v t²/(2 t_r) on the ramp, then v (t − t_r/2).
      const double v_punch =
        final_indentation * a / (dt * (n_steps - 0.5 * n_ramp));
      // Mass-proportional damping, a fraction of the frequency π c_s / (2D)
      // of the lowest shear mode of the block.
      const double mu =
        1e9 * steel.youngs_modulus_GPa / (2 * (1 + steel.poisson_ratio));
      const double damping =
        damping_fraction * M_PI * std::sqrt(mu / steel.density) / (2 * D);

      Result       result;
      double       pressure_sum = 0;
      unsigned int n_sum        = 0;
      for (unsigned int step = 1; step <= n_steps; ++step)
        {
          const double t     = step * dt;
          const double t_r   = n_ramp * dt;
          const double speed = v_punch * std::min(1., t / t_r);
          const double delta = t < t_r ? v_punch * t * t / (2 * t_r) :
                                         v_punch * (t - 0.5 * t_r);
          for (unsigned int i = 0; i < u.locally_owned_size(); ++i)
            if (!held[i])
              {
                v.local_element(i) +=
                  0.5 * dt *
                  (f.local_element(i) / mass.local_element(i) -
                   damping * v.local_element(i));
                u.local_element(i) += dt * v.local_element(i);
              }
          for (const unsigned int i : punch)
            u.local_element(i) = -delta;
          u.update_ghost_values();
          f = 0.;
          result.n_failed += bulk.add_internal_forces(u, f, dt).n_failed;
          f.compress(VectorOperation::add);
          bulk.commit_state();
          for (unsigned int i = 0; i < u.locally_owned_size(); ++i)
            if (!held[i])
              v.local_element(i) =
                (v.local_element(i) +
                 0.5 * dt * f.local_element(i) / mass.local_element(i)) /
                (1. + 0.5 * dt * damping);
          for (const unsigned int i : punch)
            v.local_element(i) = -speed;

          // The block pushes the punch up with Σ f_y over its nodes (their
          // acceleration is zero after the ramp); half the punch, width a.
          double force = 0;
          for (const unsigned int i : punch)
            force += f.local_element(i);
          const double p = force / a / k;
          if (step > n_steps - n_steps / 10)
            {
              pressure_sum += p;
              ++n_sum;
            }
          if (step % (n_steps / 40) == 0)
            result.curve.emplace_back(delta / a, p);
        }
      result.final_pressure = pressure_sum / n_sum;
      return result;
    }
  } // namespace Verification
} // namespace GrainShear
