#include <deal.II/base/exceptions.h>

#include <grainshear/materials/cohesive_extrinsic.h>

#include <algorithm>
#include <cmath>

namespace GrainShear
{
  namespace Materials
  {
    CohesiveExtrinsic::CohesiveExtrinsic(const CohesiveTriangular &law)
      : law(law)
    {}

    double
    CohesiveExtrinsic::effective_traction(const double normal_traction,
                                          const double tangential_traction) const
    {
      const double a = std::max(normal_traction, 0.);
      const double b = law.parameters.critical_slip_ratio / law.parameters.xi *
                       tangential_traction;
      return std::sqrt(a * a + b * b);
    }

    double
    CohesiveExtrinsic::regularization(const CohesiveTriangular::Facet &facet) const
    {
      return std::min(facet.lambda_cr, law.parameters.lambda_cr);
    }

    double
    CohesiveExtrinsic::strength(const CohesiveTriangular::Facet &facet,
                                const State                     &s) const
    {
      return facet.max_traction * std::max(1. - s.lambda_max, 0.);
    }

    double
    CohesiveExtrinsic::dissipated_energy(const double fracture_energy,
                                         const double lambda_max)
    {
      const double l = std::min(lambda_max, 1.);
      return fracture_energy * (2. * l - l * l);
    }

    bool
    CohesiveExtrinsic::release(const CohesiveTriangular::Facet &facet,
                               const CohesiveTriangular::Input &jump,
                               const double                     normal_traction,
                               const double tangential_traction,
                               State       &s) const
    {
      if (s.mode != Mode::tied)
        return false;
      const double T_eff =
        effective_traction(normal_traction, tangential_traction);
      if (!(T_eff >= strength(facet, s)) || T_eff <= 0.)
        return false;
      s.mode              = Mode::opening;
      s.episode_start     = s.lambda_max;
      s.reference_opening = jump.opening;
      s.reference_slip    = jump.slip;
      s.direction_a       = std::max(normal_traction, 0.) / T_eff;
      s.direction_b       = law.parameters.critical_slip_ratio /
                      law.parameters.xi * tangential_traction / T_eff;
      return true;
    }

    // Eqs. 1-2 with λ_cr → 0 from the episode's reference, the secant
    // unloading of Fig. 2 where the step resolves it, rigid unloading where
    // not, and the intrinsic law's failed branch with the penalty stiffness;
    // see the class documentation.
    void
    CohesiveExtrinsic::update(const CohesiveTriangular::Facet &facet,
                              const CohesiveTriangular::Input &in,
                              const State                     &old,
                              State                           &now,
                              CohesiveTriangular::Output      &out,
                              const double penalty_stiffness) const
    {
      Assert(penalty_stiffness > 0., dealii::ExcMessage("need k_p > 0"));
      const double T_max   = facet.max_traction;
      const double delta_n = facet.critical_opening;
      const double delta_t = law.parameters.critical_slip_ratio * delta_n;
      const double xi      = law.parameters.xi;
      const double G_IC    = 0.5 * T_max * delta_n;
      const double compression = std::min(in.opening, 0.);
      const double T_contact   = penalty_stiffness * compression;
      const double psi_contact = 0.5 * penalty_stiffness * compression * compression;

      now = old;
      out = CohesiveTriangular::Output();
      // Recoverable energy of the secant at the episode's maximum, where the
      // secant is an explicit spring stable at this step (else 0).
      double elastic_at_max = 0.;
      if (old.mode == Mode::opening)
        {
          // z: the scaled jump since release plus the virtual offset
          // λ_cr d (the intrinsic peak along the release direction).
          const double r     = law.parameters.critical_slip_ratio;
          const double rho_0 = regularization(facet);
          const double z_a =
            std::max(in.opening - old.reference_opening, 0.) / delta_n +
            rho_0 * old.direction_a;
          const double z_b =
            xi * (in.slip - old.reference_slip) / delta_t + rho_0 * old.direction_b;
          const double z     = std::sqrt(z_a * z_a + z_b * z_b);
          const double z_max = old.lambda_max - old.episode_start + rho_0;
          const double T_old = T_max * (1. - old.lambda_max);
          // The secant T/|z|_max per unit λ, stable as an explicit spring if
          // its largest slope (normal or tangential) is below k_p.
          const auto stable = [&](const double T, const double zm) {
            return T / zm / delta_n * std::max(1., xi * xi / (r * r)) <=
                   penalty_stiffness;
          };
          if (z < z_max && stable(T_old, z_max))
            {
              // Fig. 2: unloading towards the origin of the episode.
              const double S          = T_old / z_max;
              out.normal_traction     = S * z_a + T_contact;
              out.tangential_traction = xi / r * S * z_b;
              elastic_at_max = 0.5 * S * delta_n * (z_max * z_max - rho_0 * rho_0);
              out.stored_energy =
                psi_contact + 0.5 * S * delta_n * (z * z - rho_0 * rho_0);
            }
          else if (z < z_max - rho_0)
            {
              // Unloaded by more than the band with a secant too stiff for
              // the step: rigid from here. The plateau gave back
              // T (z_max − z) δ_n of the work absorbed.
              now.mode = Mode::tied;
              now.returned_energy += T_old * (z_max - z) * delta_n;
            }
          else
            {
              now.lambda_max =
                std::max(old.lambda_max, old.episode_start + z - rho_0);
              if (now.lambda_max >= 1.)
                now.mode = Mode::failed;
              else
                {
                  const double T = T_max * (1. - now.lambda_max);
                  const double z_top = now.lambda_max - old.episode_start + rho_0;
                  out.normal_traction = T * z_a / z + T_contact;
                  out.tangential_traction = xi / r * T * z_b / z;
                  if (stable(T, z_top))
                    elastic_at_max =
                      0.5 * T / z_top * delta_n * (z_top * z_top - rho_0 * rho_0);
                  // The secant's energy on the envelope, or the plateau's
                  // potential (≤ 0) inside the band.
                  out.stored_energy = psi_contact + elastic_at_max +
                                      T * delta_n * (z - z_top);
                }
            }
        }
      if (now.mode == Mode::failed)
        {
          // Friction starts at failure with unstretched sticking faces.
          const double k_t   = penalty_stiffness;
          const double s_old =
            old.mode == Mode::failed ? old.friction_slip : in.slip;
          const auto   fr  = law.friction_return(k_t, in.slip, s_old, T_contact);
          const double T_t = fr.traction, s = fr.slip;
          out.normal_traction     = T_contact;
          out.tangential_traction = T_t;
          out.stored_energy       = psi_contact + 0.5 * T_t * T_t / k_t;
          now.friction_slip       = s;
          now.friction_work =
            old.friction_work + std::abs(T_t) * std::abs(s - s_old);
        }

      out.dissipated_energy = dissipated_energy(G_IC, now.lambda_max) -
                              now.returned_energy - elastic_at_max;
      out.friction_work     = now.friction_work;
      out.damage            = out.dissipated_energy / G_IC;
      out.status            = now.mode == Mode::failed ?
                                CohesiveTriangular::Status::failed :
                                (now.lambda_max > 0. ?
                                   CohesiveTriangular::Status::softening :
                                   CohesiveTriangular::Status::intact);
    }

    std::string
    CohesiveExtrinsic::description() const
    {
      return "extrinsic (tied until T_max, then Eqs. 1-2 with lambda_cr -> "
             "0): " +
             law.description();
    }

    void
    CohesiveExtrinsic::update(const Facet  &facet,
                              const Input  &in,
                              const double *old,
                              double       *now,
                              Output       &out,
                              const double  penalty_stiffness) const
    {
      State next;
      update(facet, in, load<State>(old), next, out, penalty_stiffness);
      store(next, now);
    }

    bool
    CohesiveExtrinsic::failed(const double *state) const
    {
      return load<State>(state).mode == Mode::failed;
    }

    bool
    CohesiveExtrinsic::tied(const double *state) const
    {
      return load<State>(state).mode == Mode::tied;
    }

    CohesiveLaw::PointSummary
    CohesiveExtrinsic::summary(const Facet &facet, const double *state) const
    {
      const State  s    = load<State>(state);
      const double G_IC = 0.5 * facet.max_traction * facet.critical_opening;
      return {(dissipated_energy(G_IC, s.lambda_max) - s.returned_energy) / G_IC,
              s.lambda_max,
              s.mode == Mode::failed ? Status::failed :
              s.lambda_max > 0.      ? Status::softening :
                                       Status::intact};
    }

    void
    CohesiveExtrinsic::mark_failed(const Input &jump, double *state) const
    {
      (void)jump;
      State s      = load<State>(state);
      s.lambda_max = 1.;
      s.mode       = Mode::failed;
      store(s, state);
    }

    bool
    CohesiveExtrinsic::release(const Facet  &facet,
                               const Input  &jump,
                               const double  normal_traction,
                               const double  tangential_traction,
                               double       *state) const
    {
      State      s        = load<State>(state);
      const bool released = release(
        facet, jump, normal_traction, tangential_traction, s);
      if (released)
        store(s, state);
      return released;
    }

    std::unique_ptr<const CohesiveLaw>
    make_cohesive_law(const CohesiveTriangular::Parameters &parameters)
    {
      const CohesiveTriangular intrinsic(parameters);
      if (parameters.activation == CohesiveLaw::Activation::extrinsic)
        return std::make_unique<const CohesiveExtrinsic>(intrinsic);
      return std::make_unique<const CohesiveTriangular>(intrinsic);
    }
  } // namespace Materials
} // namespace GrainShear
