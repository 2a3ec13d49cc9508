#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <grainshear/materials/cohesive_triangular.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace GrainShear
{
  namespace Materials
  {
    void
    CohesiveTriangular::Parameters::declare_parameters(
      dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Activation",
        "intrinsic",
        dealii::Patterns::Selection("intrinsic|extrinsic"),
        "intrinsic: every facet is an elastic spring of initial slope "
        "T_max/(lambda_cr delta_n) from the start (Eqs. 1-2 as printed; the "
        "springs lower the stable time step, reported at start-up). "
        "extrinsic: coincident grain-boundary nodes are tied (rigid, "
        "momentum-exact) until the effective traction sqrt(<T_n>^2 + "
        "(delta_t/delta_n T_t/xi)^2) of a facet point reaches T_max; it then "
        "softens from T_max to zero over delta_n (Eqs. 1-2 with lambda_cr -> "
        "0, same G_IC), unloads along the secant of Fig. 2 where the time "
        "step resolves it and rigidly where not, and no spring limits the "
        "time step. Critical lambda (or the per-facet lambda_cr of Initial "
        "stiffness, whichever is smaller) then only sets a regularization "
        "length (doc/cohesive.md).");
      prm.declare_entry("Young's modulus for toughness",
                        "473.1",
                        dealii::Patterns::Double(0.),
                        "E (GPa) in G_IC = K_IC^2 (1 - nu^2)/E (plane strain). "
                        "Default: Voigt-Reuss-Hill average of Table 1.");
      prm.declare_entry("Poisson ratio for toughness",
                        "0.178",
                        dealii::Patterns::Double(-1., 0.5),
                        "nu in G_IC = K_IC^2 (1 - nu^2)/E. Default: "
                        "Voigt-Reuss-Hill average of Table 1.");
      prm.declare_entry("Mixity xi",
                        "1",
                        dealii::Patterns::Double(0.),
                        "xi in lambda = sqrt((u_n/delta_n)^2 + "
                        "xi^2 (u_t/delta_t)^2), Eqs. 1-2; the peak shear "
                        "traction is xi (delta_n/delta_t) T_max.");
      prm.declare_entry("Critical slip ratio",
                        "1",
                        dealii::Patterns::Double(0.),
                        "delta_t/delta_n, Eqs. 1-2; the critical slip in "
                        "mode II is delta_t/xi.");
      prm.declare_entry("Critical lambda",
                        "0.01",
                        dealii::Patterns::Double(0., 1.),
                        "lambda_cr, the lambda of peak traction (Fig. 2); "
                        "sets the initial stiffness T_max/(lambda_cr delta_n). "
                        "Ignored if Initial stiffness > 0.");
      prm.declare_entry("Initial stiffness",
                        "0",
                        dealii::Patterns::Double(0.),
                        "k0 (GPa/um): if > 0, every facet gets the initial "
                        "normal slope k0 and lambda_cr = T_max/(k0 delta_n).");
      prm.declare_entry("Maximum critical lambda",
                        "0.5",
                        dealii::Patterns::Double(0., 1.),
                        "Cap on the per-facet lambda_cr when Initial "
                        "stiffness > 0 (capped facets are stiffer than k0).");
      prm.declare_entry("Friction coefficient",
                        "0",
                        dealii::Patterns::Double(0.),
                        "Coulomb mu on failed facets (0: frictionless): of "
                        "the crack-face contact with Crack face contact = "
                        "true, else of the failed points' return mapping.");
      prm.declare_entry(
        "Crack face contact",
        "true",
        dealii::Patterns::Bool(),
        "true (default): once a point of a facet has failed, the faces of "
        "the facet join a node-to-segment contact (the Physics/Contact "
        "kernel, Coulomb with the Friction coefficient of this subsection) "
        "against the crack faces of the grains they meet, however far they "
        "slide (the paper's impenetrability condition at large "
        "displacements, Secs. 2.3-2.4), and failed points carry no force. "
        "false: failed points keep the compressive penalty and friction on "
        "their original node pair only, which holds only while the faces "
        "stay within a facet of each other (doc/cohesive.md, "
        "\"Crack faces\").");
      prm.declare_entry(
        "Minimum critical opening",
        "0",
        dealii::Patterns::Double(0.),
        "delta_min (nm): floor on delta_n = 2 G_IC/T_max; a facet below it "
        "gets delta_n = delta_min (G_IC raised, T_max kept). 0: the draws as "
        "they come. Independent Weibull T_max and K_IC (m = 3, Sec. 4) put "
        "2 % of the facets below 0.2 nm, an interatomic distance "
        "(doc/cohesive.md).");
    }

    void
    CohesiveTriangular::Parameters::parse_parameters(
      dealii::ParameterHandler &prm)
    {
      activation     = prm.get("Activation") == "extrinsic" ?
                         Activation::extrinsic :
                         Activation::intrinsic;
      youngs_modulus = prm.get_double("Young's modulus for toughness") * 1e9;
      poisson_ratio  = prm.get_double("Poisson ratio for toughness");
      xi             = prm.get_double("Mixity xi");
      critical_slip_ratio = prm.get_double("Critical slip ratio");
      lambda_cr           = prm.get_double("Critical lambda");
      // GPa/µm = 1e9 Pa / 1e-6 m.
      initial_stiffness    = prm.get_double("Initial stiffness") * 1e15;
      max_lambda_cr        = prm.get_double("Maximum critical lambda");
      friction_coefficient = prm.get_double("Friction coefficient");
      crack_face_contact   = prm.get_bool("Crack face contact");
      minimum_critical_opening =
        prm.get_double("Minimum critical opening") * 1e-9;
    }

    CohesiveTriangular::CohesiveTriangular(const Parameters &parameters)
      : parameters(parameters)
      , alpha(parameters.xi * parameters.xi / parameters.critical_slip_ratio)
    {
      AssertThrow(parameters.youngs_modulus > 0. &&
                    parameters.poisson_ratio > -1. &&
                    parameters.poisson_ratio < 0.5,
                  dealii::ExcMessage(
                    "CohesiveTriangular: need E > 0 and -1 < nu < 0.5."));
      AssertThrow(parameters.xi > 0. && parameters.critical_slip_ratio > 0.,
                  dealii::ExcMessage("CohesiveTriangular: need xi > 0 and "
                                     "delta_t/delta_n > 0."));
      AssertThrow(parameters.lambda_cr > 0. && parameters.lambda_cr < 1.,
                  dealii::ExcMessage(
                    "CohesiveTriangular: need 0 < lambda_cr < 1."));
      AssertThrow(parameters.initial_stiffness >= 0. &&
                    parameters.max_lambda_cr > 0. &&
                    parameters.max_lambda_cr < 1.,
                  dealii::ExcMessage("CohesiveTriangular: need k0 >= 0 and "
                                     "0 < maximum lambda_cr < 1."));
      AssertThrow(parameters.friction_coefficient >= 0.,
                  dealii::ExcMessage("CohesiveTriangular: need mu >= 0."));
    }

    double
    CohesiveTriangular::fracture_energy(const double fracture_toughness) const
    {
      const double nu = parameters.poisson_ratio;
      return fracture_toughness * fracture_toughness * (1. - nu * nu) /
             parameters.youngs_modulus;
    }

    CohesiveTriangular::Facet
    CohesiveTriangular::facet(const FacetStrength &strength) const
    {
      AssertThrow(strength.max_traction > 0. &&
                    strength.fracture_toughness > 0.,
                  dealii::ExcMessage(
                    "CohesiveTriangular: facet T_max and K_IC must be > 0."));
      Facet f;
      f.max_traction = strength.max_traction;
      // Area of the triangle of Fig. 2, ½ T_max δ_n, equals G_IC.
      f.critical_opening =
        std::max(2. * fracture_energy(strength.fracture_toughness) /
                   f.max_traction,
                 parameters.minimum_critical_opening);
      f.lambda_cr         = parameters.lambda_cr;
      f.stiffness_limited = false;
      if (parameters.initial_stiffness > 0.)
        {
          f.lambda_cr = f.max_traction /
                        (parameters.initial_stiffness * f.critical_opening);
          if (f.lambda_cr > parameters.max_lambda_cr)
            {
              f.lambda_cr         = parameters.max_lambda_cr;
              f.stiffness_limited = true;
            }
        }
      return f;
    }

    CohesiveTriangular::Stiffness
    CohesiveTriangular::initial_stiffness(const Facet &facet) const
    {
      const double k_n =
        facet.max_traction / (facet.lambda_cr * facet.critical_opening);
      // α T_max/(λ_cr δ_t) = (α/r) k_n.
      return {k_n, alpha / parameters.critical_slip_ratio * k_n};
    }

    double
    CohesiveTriangular::peak_shear_traction(const Facet &facet) const
    {
      return parameters.xi / parameters.critical_slip_ratio *
             facet.max_traction;
    }

    double
    CohesiveTriangular::critical_slip(const Facet &facet) const
    {
      return parameters.critical_slip_ratio * facet.critical_opening /
             parameters.xi;
    }

    double
    CohesiveTriangular::effective_opening(const Facet &facet,
                                          const Input &in) const
    {
      const double a = std::max(in.opening, 0.) / facet.critical_opening;
      const double b =
        parameters.xi * in.slip /
        (parameters.critical_slip_ratio * facet.critical_opening);
      return std::sqrt(a * a + b * b);
    }

    double
    CohesiveTriangular::envelope(const double lambda, const double lambda_cr)
    {
      if (lambda <= lambda_cr)
        return lambda / lambda_cr;
      if (lambda < 1.)
        return (1. - lambda) / (1. - lambda_cr);
      return 0.;
    }

    // The law of Fig. 2 through its secant S = T(λ̂)/λ̂ (Eqs. 1-2 on loading,
    // the line to the origin below λ_d), the compressive penalty, and the
    // friction return mapping on failed faces; see the class documentation.
    void
    CohesiveTriangular::update(const Facet &facet,
                               const Input &in,
                               const State &old,
                               State       &now,
                               Output      &out) const
    {
      const double T_max     = facet.max_traction;
      const double delta_n   = facet.critical_opening;
      const double delta_t   = parameters.critical_slip_ratio * delta_n;
      const double lambda_cr = facet.lambda_cr;
      const double k_n       = T_max / (lambda_cr * delta_n);
      const double G_IC      = 0.5 * T_max * delta_n;

      const double lambda      = effective_opening(facet, in);
      const double lambda_max  = std::max(old.lambda_max, lambda);
      const double compression = std::min(in.opening, 0.);
      const double T_n_contact = k_n * compression;
      const double psi_contact = 0.5 * k_n * compression * compression;
      const bool   failed_now  = lambda_max >= 1.;
      const bool   failed_old  = old.lambda_max >= 1.;
      now.lambda_max           = lambda_max;

      if (!failed_now)
        {
          const double lambda_hat = std::max(lambda_max, lambda_cr);
          const double secant =
            T_max * envelope(lambda_hat, lambda_cr) / lambda_hat;
          out.normal_traction =
            in.opening >= 0. ? secant * in.opening / delta_n : T_n_contact;
          out.tangential_traction = alpha * secant * in.slip / delta_t;
          out.stored_energy =
            0.5 * secant * delta_n * lambda * lambda + psi_contact;
          now.dissipated_energy =
            lambda_max > lambda_cr ?
              G_IC * (lambda_max - lambda_cr) / (1. - lambda_cr) :
              0.;
          now.friction_slip = in.slip;
          now.friction_work = old.friction_work;
          out.status =
            lambda_max > lambda_cr ? Status::softening : Status::intact;
        }
      else
        {
          // Friction starts at failure with unstretched sticking faces.
          const double k_t   = initial_stiffness(facet).tangential;
          const double s_old = failed_old ? old.friction_slip : in.slip;
          const Friction fr  = friction_return(k_t, in.slip, s_old, T_n_contact);
          const double   T_t = fr.traction, s = fr.slip;
          out.normal_traction     = T_n_contact;
          out.tangential_traction = T_t;
          out.stored_energy       = psi_contact + 0.5 * T_t * T_t / k_t;
          now.dissipated_energy   = G_IC;
          now.friction_slip       = s;
          now.friction_work =
            old.friction_work + std::abs(T_t) * std::abs(s - s_old);
          out.status = Status::failed;
        }

      out.damage            = now.dissipated_energy / G_IC;
      out.dissipated_energy = now.dissipated_energy;
      out.friction_work     = now.friction_work;
    }

    CohesiveTriangular::Friction
    CohesiveTriangular::friction_return(const double sticking_stiffness,
                                        const double slip,
                                        const double friction_slip,
                                        const double normal_traction) const
    {
      const double trial = sticking_stiffness * (slip - friction_slip);
      const double limit =
        parameters.friction_coefficient * std::max(-normal_traction, 0.);
      if (std::abs(trial) <= limit)
        return {trial, friction_slip};
      // Return to the Coulomb cone |T_t| = μ ⟨−T_n⟩.
      const double T_t = limit > 0. ? std::copysign(limit, trial) : 0.;
      return {T_t, slip - T_t / sticking_stiffness};
    }

    std::string
    CohesiveTriangular::description() const
    {
      std::ostringstream s;
      s << "triangular cohesive law (Eqs. 1-2): xi = " << parameters.xi
        << ", delta_t/delta_n = " << parameters.critical_slip_ratio
        << ", alpha = " << alpha << ", ";
      if (parameters.initial_stiffness > 0.)
        s << "k0 = " << parameters.initial_stiffness / 1e15
          << " GPa/um (lambda_cr <= " << parameters.max_lambda_cr << ")";
      else
        s << "lambda_cr = " << parameters.lambda_cr;
      if (parameters.minimum_critical_opening > 0.)
        s << ", delta_n >= " << parameters.minimum_critical_opening * 1e9 << " nm";
      s << ", activation "
        << (parameters.activation == Activation::extrinsic ? "extrinsic" :
                                                              "intrinsic");
      s << ", mu (failed facets) = " << parameters.friction_coefficient
        << ", G_IC from E = " << parameters.youngs_modulus / 1e9
        << " GPa, nu = " << parameters.poisson_ratio;
      return s.str();
    }

    void
    CohesiveTriangular::update(const Facet  &facet,
                               const Input  &in,
                               const double *old,
                               double       *now,
                               Output       &out,
                               const double  penalty_stiffness) const
    {
      (void)penalty_stiffness;
      State next;
      update(facet, in, load<State>(old), next, out);
      store(next, now);
    }

    bool
    CohesiveTriangular::failed(const double *state) const
    {
      return load<State>(state).lambda_max >= 1.;
    }

    CohesiveLaw::PointSummary
    CohesiveTriangular::summary(const Facet &facet, const double *state) const
    {
      const State  s    = load<State>(state);
      const double G_IC = 0.5 * facet.max_traction * facet.critical_opening;
      const Status status = s.lambda_max >= 1. ? Status::failed :
                            s.lambda_max > facet.lambda_cr ? Status::softening :
                                                             Status::intact;
      return {s.dissipated_energy / G_IC, s.lambda_max, status};
    }

    void
    CohesiveTriangular::mark_failed(const Input &jump, double *state) const
    {
      State s         = load<State>(state);
      s.lambda_max    = 1.;
      s.friction_slip = jump.slip;
      store(s, state);
    }
  } // namespace Materials
} // namespace GrainShear
