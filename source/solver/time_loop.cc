#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <grainshear/geometry/grain_boundaries.h>
#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/stack.h>
#include <grainshear/output/progress.h>
#include <grainshear/output/run_summary.h>
#include <grainshear/physics/exchange_volume.h>
#include <grainshear/physics/lumped_mass.h>
#include <grainshear/solver/checkpoint.h>
#include <grainshear/solver/time_loop.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>

namespace GrainShear
{
  namespace Solver
  {
    using namespace dealii;

    TimeLoop::TimeLoop(const Parameters::RunParameters &run,
                       const MPI_Comm                   comm,
                       std::ostream                    &screen)
      : run_parameters(run)
      , comm(comm)
      , pcout(screen, Utilities::MPI::this_mpi_process(comm) == 0)
      , timer(comm,
              pcout,
              run.output.print_timings ? TimerOutput::summary :
                                         TimerOutput::never,
              TimerOutput::wall_times)
      , triangulation(comm)
      , dofs(triangulation, 2)
      , temperature_dofs(triangulation, 1)
      , laws(run.steel,
             run.ceramic,
             run.heat.thermal_expansion ?
               std::optional<double>(run.heat.initial_temperature) :
               std::nullopt)
    {}

    void
    TimeLoop::setup()
    {
      TimerOutput::Scope scope(timer, "Setup - mesh, tables, initial state");
      if (run_parameters.residual_stress.enabled)
        laws.set_residual_cooling(
          run_parameters.heat.initial_temperature -
          run_parameters.residual_stress.stress_free_temperature);
      build_mesh();
      setup_offline_data();
      initialize_state();
      print_setup_report();
    }

    void
    TimeLoop::build_mesh()
    {
      const Geometry::StackMesh mesh =
        Geometry::make_stack_mesh(triangulation,
                                  run_parameters.stack,
                                  run_parameters.polycrystal,
                                  run_parameters.roughness);
      mesh_report          = mesh.report;
      grain_label          = mesh.grain_label;
      grain_of_coarse_cell = mesh.grain_of_coarse_cell;
      coarse_cell_numbering = mesh.coarse_cell_numbering;
    }

    void
    TimeLoop::setup_offline_data()
    {
      const auto &stack   = run_parameters.stack;
      const auto &loading = run_parameters.loading;

      // In a polycrystal only cells of the same grain (or of the same steel
      // body) are welded across x = 0/L; different grains meet there at a
      // grain boundary. A structured specimen is welded everywhere.
      const auto &grain_of_coarse = grain_of_coarse_cell;
      const bool  polycrystal = stack.specimen_mesh == "polycrystal";
      const auto  weld = [&](const DoFHandler<2>::cell_iterator &a,
                            const DoFHandler<2>::cell_iterator &b) {
        return !polycrystal ||
               grain_of_coarse[a->index()] == grain_of_coarse[b->index()];
      };
      dofs.reinit(weld);
      temperature_dofs.reinit(weld);

      setup_couplings(grain_of_coarse);

      // Laws and densities per owned cell.
      laws.set_grain_labels(grain_label);
      const unsigned int n_owned = dofs.active_cells.size();
      grain_of_cell.assign(n_owned, numbers::invalid_unsigned_int);
      law_of_cell.resize(n_owned);
      density_of_cell.resize(n_owned);
      for (unsigned int c = 0; c < n_owned; ++c)
        {
          const auto &cell    = dofs.active_cells[c];
          const bool specimen = cell->material_id() == Geometry::Body::specimen;
          if (specimen)
            grain_of_cell[c] =
              grain_of_coarse[Geometry::coarse_cell_index(cell)];
          law_of_cell[c] = laws.law_index(specimen, grain_of_cell[c]);
          density_of_cell[c] = laws.law(law_of_cell[c]).density();
        }
      bulk.reinit(dofs, laws, law_of_cell);

      // Temperature: every body, Table 3 data; the laws read it at their
      // points and the plastic heating feeds it (Sec. 2.2).
      std::vector<double> heat_capacity(n_owned), conductivity(n_owned);
      for (unsigned int c = 0; c < n_owned; ++c)
        {
          const auto &thermal = laws.thermal(law_of_cell[c]);
          heat_capacity[c]    = thermal.density * thermal.specific_heat;
          conductivity[c]     = thermal.conductivity;
        }
      heat.reinit(temperature_dofs, heat_capacity, conductivity);
      bulk.couple_temperature(temperature_dofs);
      temperature_dofs.initialize_vector(temperature);
      temperature_dofs.initialize_vector(heat_power);
      if (interface_heat)
        {
          VectorType capacity(heat.capacity);
          capacity.update_ghost_values();
          grain_boundary_heat.reinit(temperature_dofs, capacity);
          contact_heat = Physics::ContactConduction();
          if (with_contact)
            contact_heat.reinit(temperature_dofs,
                                contact,
                                dofs.n_components,
                                capacity,
                                run_parameters.heat.contact_conductance);
          temperature_dofs.initialize_vector(interface_power);
          grain_boundary_heat_synced = false;
        }

      Physics::assemble_lumped_mass(dofs, density_of_cell, mass);
      mass.update_ghost_values();
      if (with_contact)
        contact.reinit(dofs, run_parameters.contact, mass);
      if (with_crack)
        {
          // The kernel's numerics, the grain boundaries' friction.
          Physics::ContactParameters crack_parameters = run_parameters.contact;
          crack_parameters.friction_coefficient =
            run_parameters.cohesive.friction_coefficient;
          crack.reinit(dofs, crack_parameters, mass);
        }
      dofs.initialize_vector(inverse_mass);
      velocity_before_kick.assign(inverse_mass.locally_owned_size(), 0.);
      for (unsigned int i = 0; i < mass.locally_owned_size(); ++i)
        inverse_mass.local_element(i) =
          mass.local_element(i) > 0 ? 1. / mass.local_element(i) : 0.;

      // Far-field boundaries: the steel's plane-wave impedances (Eqs. 8-11).
      const Materials::BulkLaw &steel = laws.law(0);
      const double              rho   = steel.density();
      const double              c1    = steel.max_wave_speed();
      const double              cs =
        std::sqrt(1e9 * run_parameters.steel.youngs_modulus_GPa /
                  (2. * (1. + run_parameters.steel.poisson_ratio)) / rho);
      std::vector<Physics::AbsorbingBoundary::Side> sides;
      if (loading.bottom_boundary == "absorbing")
        sides.push_back(
          {Geometry::BoundaryId::bottom, rho * c1, rho * cs, Tensor<1, 2>()});
      if (loading.top_boundary == "absorbing")
        {
          // The top is the flyer (steel), or without a flyer the specimen:
          // its isotropic constants, or for anisotropic grains the
          // Voigt-Reuss-Hill average of Table 1 (E = 473.1 GPa, ν = 0.178).
          const auto  &ceramic = run_parameters.ceramic;
          const bool   iso     = ceramic.model == "isotropic";
          const double E  = stack.with_flyer ?
                              1e9 * run_parameters.steel.youngs_modulus_GPa :
                              (iso ? 1e9 * ceramic.youngs_modulus_GPa : 473.1e9);
          const double nu = stack.with_flyer ?
                              run_parameters.steel.poisson_ratio :
                              (iso ? ceramic.poisson_ratio : 0.178);
          const double rho_top = stack.with_flyer ? rho : ceramic.density;
          const double lambda  = E * nu / ((1. + nu) * (1. - 2. * nu));
          const double mu      = E / (2. * (1. + nu));
          sides.push_back({Geometry::BoundaryId::top,
                           std::sqrt(rho_top * (lambda + 2. * mu)),
                           std::sqrt(rho_top * mu),
                           loading.flyer_velocity()});
        }
      boundaries.reinit(dofs, sides);
      damped_dofs.clear();
      for (unsigned int i = 0; i < boundaries.damping.locally_owned_size(); ++i)
        if (boundaries.damping.local_element(i) > 0)
          damped_dofs.push_back(i);
      Physics::assemble_boundary_weights(dofs,
                                         Geometry::BoundaryId::bottom,
                                         rear_weights);
      component_of_dof.assign(mass.locally_owned_size(), 0);
      for (unsigned int c = 0; c < n_owned; ++c)
        for (unsigned int a = 0; a < 4; ++a)
          if (dofs.index(c, a, 1) < component_of_dof.size())
            component_of_dof[dofs.index(c, a, 1)] = 1;

      // Specimen cells on a bonded target interface: the interface traction
      // is the force they exert on the shared nodes.
      interface_cells.clear();
      interface_nodes.clear();
      for (unsigned int c = 0; c < n_owned; ++c)
        if (dofs.active_cells[c]->material_id() == Geometry::Body::specimen)
          {
            const auto   &cell = dofs.active_cells[c];
            unsigned char mask = 0;
            for (const unsigned int f : cell->face_indices())
              if (!cell->at_boundary(f) &&
                  cell->neighbor(f)->material_id() == Geometry::Body::target)
                for (const unsigned int v : {0u, 1u})
                  mask |= (1u << GeometryInfo<2>::face_to_cell_vertices(f, v));
            if (mask)
              {
                interface_cells.push_back(c);
                interface_nodes.push_back(mask);
              }
          }

      // Stable time step: the smallest element transit time of the fastest
      // wave.
      wave_speed_of_cell.resize(n_owned);
      for (unsigned int c = 0; c < n_owned; ++c)
        wave_speed_of_cell[c] = laws.law(law_of_cell[c]).max_wave_speed();
      stable_step        = smallest_transit_time(nullptr);
      stable_step.safety = run_parameters.time_stepping.safety_factor;
      stable_step.dt     = stable_step.safety * stable_step.transit;
      // The cohesive springs add to the highest frequency: with the bulk's
      // ω_b = 2/transit, Δt = safety · 2/√(ω_b² + ω_coh²).
      Physics::CohesiveForce::StiffnessLimit &springs = cohesive_springs;
      springs                  = Physics::CohesiveForce::StiffnessLimit();
      bulk_time_step           = stable_step.dt;
      intrinsic_time_step      = bulk_time_step;
      if (with_cohesive)
        {
          springs = cohesive.stiffness_limit(
            mass,
            1e-6 * run_parameters.polycrystal.element_size_um,
            run_parameters.cohesive.youngs_modulus);
          // (Tied extrinsic boundaries have no springs in the step.)
          cohesive_omega_squared = with_ties ? 0. : springs.omega_squared;
          const double omega_b   = 2. / stable_step.transit;
          const double dt      = stable_step.safety * 2. /
                            std::sqrt(omega_b * omega_b + springs.omega_squared);
          intrinsic_time_step = dt;
          if (!with_ties && dt < stable_step.dt)
            {
              stable_step.dt               = dt;
              stable_step.cohesive_limited = true;

              stable_step.where            = springs.where;
              stable_step.body             = Geometry::Body::specimen;
            }
        }
      // Explicit conduction must be stable with the same step; it nearly
      // always is by orders of magnitude (ρ c h² / k ≫ h / c_1).
      // The interfaces' links add to the conduction's largest eigenvalue:
      // Δt_T = 2/(λ_bulk + λ_interfaces).
      const bool conduct = run_parameters.heat.model == "conduction";
      const double interface_lambda =
        interface_heat ? grain_boundary_heat.eigenvalue_bound() +
                           contact_heat.eigenvalue_bound() :
                         0.;
      interface_heat_step = interface_lambda > 0 ?
                              2. / interface_lambda :
                              std::numeric_limits<double>::infinity();
      // (Without interface links exactly the bulk step, not 2/(2/Δt).)
      const double heat_step =
        interface_lambda > 0 ?
          2. / (2. / heat.stable_time_step() + interface_lambda) :
          heat.stable_time_step();
      if (conduct && heat_step < stable_step.dt)
        {
          stable_step.dt              = heat_step;
          stable_step.heat_limited = true;
        }

      // Extrinsic grain boundaries: tied from the start, at this step.
      if (with_ties)
        {
          ties.reinit(dofs,
                      run_parameters.cohesive,
                      run_parameters.facet_strength,
                      mass,
                      stable_step.dt,
                      grain_label);
          ties.set_damping(boundaries.damping);
        }
      dofs.initialize_vector(u);
      dofs.initialize_vector(v);
      dofs.initialize_vector(f);
    }

    void
    TimeLoop::initialize_state()
    {
      const auto &loading = run_parameters.loading;
      temperature = run_parameters.heat.initial_temperature;
      temperature.update_ghost_values();

      // The specimen and the flyer move at v0, the target rests.
      u = 0.;
      if (run_parameters.residual_stress.enabled)
        cool_specimen();
      const Tensor<1, 2> v0 = loading.flyer_velocity();
      Physics::initial_velocity(
        dofs,
        density_of_cell,
        [&](const unsigned int c) {
          return dofs.active_cells[c]->material_id() == Geometry::Body::target ?
                   Tensor<1, 2>() :
                   v0;
        },
        mass,
        v);
      v.update_ghost_values();
      dofs.distribute_hanging(v);
      if (with_ties)
        ties.tie_velocities(v,
                            nullptr,
                            stable_step.dt,
                            Physics::GrainBoundaryTies::Stage::initial);

      // The step counter and the outputs must stay meaningful.
      const double n_steps =
        1e-6 * run_parameters.time_stepping.end_time_us / stable_step.dt;
      if (!(n_steps < 2e9) && run_parameters.time_stepping.max_steps == 0)
        {
          std::ostringstream m;
          m << std::setprecision(3) << "Solver/Time stepping/End time = "
            << run_parameters.time_stepping.end_time_us << " us needs about "
            << n_steps << " steps of " << 1e9 * stable_step.dt
            << " ns, more than a run can count (2e9); shorten it or set "
               "Maximum steps.";
          AssertThrow(false, ExcMessage(m.str()));
        }
      initial_time_step  = stable_step.dt;
      reported_time_step = stable_step.dt;
      current_time  = 0;
      step          = 0;
      boundary_work = 0;
      plastic_work  = 0;
      thermal_expansion_work = 0;
      compute_internal_forces(0.);
      // Facets cracked in the cooling pre-step come in failed with their
      // G_IC booked by the law: energy of the cooling, not of this run.
      cooling_dissipation =
        with_cohesive ?
          Utilities::MPI::sum(cohesive_sums.dissipated_energy, comm) :
          0.;
      boundary_power = 0;
      half_kick_energy         = 0.;
      largest_crack_face_depth = 0.;
      for (unsigned int i = 0; i < f.locally_owned_size(); ++i)
        half_kick_energy += 0.125 * stable_step.dt * stable_step.dt *
                            f.local_element(i) * f.local_element(i) *
                            inverse_mass.local_element(i);
      history_rows.clear();
      initial_energy                 = 0;
      const Output::HistoryRow first = measure();
      initial_energy = first.kinetic_energy - first.half_kick_energy +
                       first.stored_energy + first.cohesive_stored_energy;

    }

    void
    TimeLoop::print_setup_report()
    {
      for (const auto &line : mesh_report)
        pcout << line << "\n";
      pcout << "Mesh: " << triangulation.n_global_active_cells() << " cells, "
            << dofs.dof_handler.n_dofs() << " displacement DoFs, "
            << Utilities::MPI::n_mpi_processes(comm) << " MPI rank(s)\n"
            << "Materials: steel " << laws.law(0).description() << "\n"
            << "           specimen: " << run_parameters.ceramic.model;
      if (run_parameters.ceramic.model == "isotropic")
        pcout << ", " << laws.law(1).description();
      pcout << "\nTime step: " << std::setprecision(4) << 1e9 * stable_step.dt
            << " ns ("
            << (stable_step.cohesive_limited ?
                  "set by the cohesive springs, safety factor " :
                  "safety factor ")
            << stable_step.safety << (stable_step.cohesive_limited ? "; " : " x ")
            << "smallest transit time " << 1e9 * stable_step.transit
            << " ns; limiting point in the "
            << Geometry::body_name(stable_step.body) << " at ("
            << 1e6 * stable_step.where[0] << ", " << 1e6 * stable_step.where[1]
            << ") um)"
            << (stable_step.heat_limited ? ", limited by conduction" : "")
            << "\nHeat: " << run_parameters.heat.model
            << ", stable conduction step " << 1e9 * heat.stable_time_step()
            << " ns" << std::endl;
      if (interface_heat)
        {
          pcout << "Heat across interfaces:";
          if (grain_boundary_heat.active())
            {
              const auto gb = grain_boundary_heat.statistics();
              pcout << " grain boundaries "
                    << (grain_boundary_heat.is_perfect() ?
                          std::string("perfect") :
                          run_parameters.heat.grain_boundary_conductance +
                            " W/(m^2 K)")
                    << " (" << gb.n_points << " points";
              if (grain_boundary_heat.is_perfect())
                pcout << ", " << gb.n_clusters << " node clusters, "
                      << gb.n_uncoupled << " non-coincident points uncoupled";
              pcout << ");";
            }
          if (contact_heat.active())
            pcout << " contact conductance "
                  << run_parameters.heat.contact_conductance << " W/(m^2 K);";
          pcout << " stable step of the interface links "
                << 1e9 * interface_heat_step << " ns" << std::endl;
        }
      if (with_cohesive)
        pcout << "Grain boundaries: " << cohesive.n_facets() << " facets, "
              << 1e6 * cohesive.total_length()
              << " µm; initial stiffness k_n up to "
              << 1e-15 * cohesive_springs.normal_stiffness
              << " GPa/µm, stiffness ratio k_n h/E up to "
              << cohesive_springs.stiffness_ratio << " (lambda_cr "
              << (run_parameters.cohesive.initial_stiffness > 0 ?
                    "from the fixed initial stiffness" :
                    std::to_string(run_parameters.cohesive.lambda_cr))
              << ")" << std::endl;
      // What the intrinsic springs cost, in either activation.
      if (with_cohesive && !with_ties)
        pcout << "Grain boundaries, intrinsic activation: the springs limit "
              << "dt to " << 1e9 * intrinsic_time_step << " ns, "
              << bulk_time_step / intrinsic_time_step << " x below the bulk step "
              << 1e9 * bulk_time_step << " ns (Activation = extrinsic has no spring "
              << "limit)" << std::endl;
      if (with_ties)
        {
          const auto stats = ties.statistics();
          pcout << "Grain boundaries, extrinsic activation: " << stats.n_points
                << " points tied in " << stats.n_clusters
                << " clusters of coincident nodes (up to "
                << stats.max_cluster_size << " nodes); no spring limits dt "
                << "(bulk step " << 1e9 * bulk_time_step
                << " ns; intrinsic springs would limit it to "
                << 1e9 * intrinsic_time_step << " ns, " << bulk_time_step / intrinsic_time_step
                << " x below); released points' penalty "
                << 1e-15 * stats.min_penalty << " to "
                << 1e-15 * stats.max_penalty << " GPa/um" << std::endl;
        }
      if (with_crack)
        pcout << "Grain boundaries: crack-face contact on failed facets, "
              << "friction coefficient "
              << run_parameters.cohesive.friction_coefficient << std::endl;
      if (with_contact)
        pcout << "Contact: " << contact.interfaces().size()
              << " interface(s), "
              << contact.n_nodes() << " surface nodes, friction coefficient "
              << run_parameters.contact.friction_coefficient
              << (contact.banded() ? "; ghost band of the surfaces per rank" : "")
              << std::endl;
      {
        // Per rank: bytes a step moves through the displacement ghost
        // exchanges (received + sent, 8 per entry), with the couplings'
        // extra ghosts and for the cell neighbourhood alone, and the bytes
        // received in the couplings' setup exchanges.
        const unsigned int n_ex = exchanges_per_step();
        const auto all = Utilities::MPI::gather(comm, exchange_volume, 0);
        pcout << "Ghost exchange: " << n_ex
              << " exchanges of the displacement vector per step; per rank "
                 "bytes per step (received + sent) with couplings / cell "
                 "neighbourhood only / with the grain boundaries' extras only "
                 "/ setup exchange bytes received:";
        for (const auto &r : all)
          pcout << " " << 8 * n_ex * (r[0] + r[1]) << "/"
                << 8 * n_ex * (r[2] + r[3]) << "/" << 8 * n_ex * (r[5] + r[6])
                << "/" << r[4];
        pcout << std::endl;
      }
      if (run_parameters.residual_stress.enabled)
        {
          pcout << "Residual stress (cooling pre-step, "
                << "doc/residual_stress.md):";
          for (const auto &[name, value] : residual_stress_figures())
            pcout << "\n  " << name.substr(name.find(':') + 2) << ": "
                  << value;
          pcout << std::endl;
        }
    }

    StableTimeStep
    TimeLoop::smallest_transit_time(const VectorType *displacement) const
    {
      // Per owned cell: shortest distance between two of its vertices (edge
      // or diagonal) over the fastest wave speed of its material; in the
      // current configuration X + u when @p displacement is given.
      std::pair<double, unsigned int> local_min{
        std::numeric_limits<double>::max(), 0};
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        {
          const auto &cell = dofs.active_cells[c];
          double      h;
          if (displacement == nullptr)
            h = cell->minimum_vertex_distance();
          else
            {
              Point<2> x[4];
              for (unsigned int a = 0; a < 4; ++a)
                for (unsigned int d = 0; d < 2; ++d)
                  x[a][d] = cell->vertex(a)[d] +
                            displacement->local_element(dofs.index(c, a, d));
              h = std::numeric_limits<double>::max();
              for (unsigned int a = 0; a < 4; ++a)
                for (unsigned int b = a + 1; b < 4; ++b)
                  h = std::min(h, x[a].distance(x[b]));
            }
          const double t = h / wave_speed_of_cell[c];
          if (t < local_min.first)
            local_min = {t, c};
        }
      const bool have = !dofs.active_cells.empty();
      const auto all  = Utilities::MPI::all_gather(
        comm,
        std::make_tuple(
          local_min.first,
          have ? dofs.active_cells[local_min.second]->center() : Point<2>(),
          have ? dofs.active_cells[local_min.second]->material_id() : 0u));
      const auto best =
        *std::min_element(all.begin(),
                          all.end(),
                          [](const auto &a, const auto &b) {
                            return std::get<0>(a) < std::get<0>(b);
                          });
      StableTimeStep result;
      result.transit = std::get<0>(best);
      result.where   = std::get<1>(best);
      result.body    = std::get<2>(best);
      return result;
    }

    void
    TimeLoop::update_time_step()
    {
      // The bulk limit in the current configuration (cells flattened or
      // stretched since the start), with the cohesive springs as at setup
      // and never above the setup step (nor the conduction limit in it).
      u.update_ghost_values();
      const StableTimeStep now = smallest_transit_time(&u);
      const double omega_b = 2. / now.transit;
      double       dt      = stable_step.safety * 2. /
                  std::sqrt(omega_b * omega_b + cohesive_omega_squared);
      dt = std::min(dt, initial_time_step);
      // Changes below 5 % are left alone (the safety factor has that
      // margin): elastic strains then never alter a run's steps.
      if (std::abs(dt - stable_step.dt) <= 0.05 * stable_step.dt)
        return;
      stable_step.dt      = dt;
      stable_step.transit = now.transit;
      stable_step.where   = now.where;
      stable_step.body    = now.body;
      if (std::abs(dt - reported_time_step) > 0.1 * reported_time_step)
        {
          pcout << "Time step at t = " << std::setprecision(4)
                << 1e6 * current_time << " us (step " << step
                << "): " << 1e9 * dt << " ns (was " << 1e9 * reported_time_step
                << " ns); smallest current transit time " << 1e9 * now.transit
                << " ns in the " << Geometry::body_name(now.body)
                << " cell at (" << 1e6 * now.where[0] << ", "
                << 1e6 * now.where[1] << ") um (reference)" << std::endl;
          reported_time_step = dt;
        }
    }

    void
    TimeLoop::setup_couplings(const std::vector<unsigned int> &grain_of_coarse)
    {
      // Couplings beyond the cell neighbourhood read their partner DoFs as
      // extra ghosts: the other side of every grain boundary, and both
      // surfaces of every contact interface on every rank.
      const auto &stack = run_parameters.stack;
      with_cohesive     = stack.specimen_mesh == "polycrystal";
      std::vector<Physics::ContactInterfaces::InterfaceSpec> specs;
      contact_slot.clear();
      if (stack.target_interface == "contact")
        {
          specs.push_back({"target",
                           Geometry::BoundaryId::target_top,
                           Geometry::BoundaryId::specimen_bottom});
          contact_slot.push_back(0);
        }
      if (stack.with_flyer && stack.flyer_interface == "contact")
        {
          specs.push_back({"flyer",
                           Geometry::BoundaryId::specimen_top,
                           Geometry::BoundaryId::flyer_bottom});
          contact_slot.push_back(1);
        }
      with_contact = !specs.empty();
      Physics::ExchangeVolume::setup_bytes() = 0;
      exchange_volume[2] = dofs.partitioner->n_ghost_indices();
      exchange_volume[3] = dofs.partitioner->n_import_indices();
      std::vector<types::global_dof_index> extra;
      if (with_cohesive)
        extra = cohesive.collect(dofs, grain_of_coarse, coarse_cell_numbering);
      // Extrinsic grain boundaries: the tie homes read their clusters' DoFs.
      with_ties = with_cohesive && run_parameters.cohesive.activation ==
                                     Materials::CohesiveTriangular::Activation::extrinsic;
      if (with_ties)
        {
          const auto more = ties.collect(dofs, cohesive);
          extra.insert(extra.end(), more.begin(), more.end());
        }
      // The grain boundaries' extras first, to count what each coupling adds.
      dofs.add_ghost_indices(extra);
      exchange_volume[5] = dofs.partitioner->n_ghost_indices();
      exchange_volume[6] = dofs.partitioner->n_import_indices();
      extra.clear();
      if (with_contact)
        {
          // Ghost band (doc/contact_kernel.md, "Ghost band"): the surfaces
          // slide against each other by at most the run's displacement,
          // bounded by twice the impact speed times the end time.
          const double sliding =
            2. * run_parameters.loading.flyer_velocity().norm() * 1e-6 *
            run_parameters.time_stepping.end_time_us;
          const auto more =
            contact.collect(dofs, specs, 1e-6 * stack.width_um, sliding);
          extra.insert(extra.end(), more.begin(), more.end());
        }
      dofs.add_ghost_indices(extra);

      // Heat across interfaces: the partner temperatures as extra ghosts,
      // found through the displacement DoFs of the same vertices.
      const auto &heat_parameters = run_parameters.heat;
      const bool  conduct         = heat_parameters.model == "conduction";
      // (Parsed always, so that a misspelt value is refused in any run.)
      const double gb_value = heat_parameters.grain_boundary_conductance_value();
      const double gb_conductance = conduct && with_cohesive ? gb_value : 0.;
      const double contact_conductance =
        conduct && with_contact ? heat_parameters.contact_conductance : 0.;
      interface_heat = gb_conductance != 0. || contact_conductance > 0.;
      std::vector<types::global_dof_index> temperature_extra;
      if (with_cohesive)
        temperature_extra = grain_boundary_heat.collect(cohesive,
                                                        dofs.n_components,
                                                        temperature_dofs,
                                                        gb_conductance);
      if (contact_conductance > 0.)
        {
          const auto more = Physics::ContactConduction::ghost_dofs(contact, dofs.n_components);
          temperature_extra.insert(temperature_extra.end(), more.begin(), more.end());
        }
      if (interface_heat)
        {
          Physics::check_matching_numbering(dofs, temperature_dofs);
          temperature_dofs.add_ghost_indices(temperature_extra);
        }
      if (with_cohesive)
        cohesive.reinit(dofs,
                        run_parameters.cohesive,
                        run_parameters.facet_strength,
                        grain_label);
      // Failed facets: their faces join the crack-face contact, their
      // points carry nothing (doc/cohesive.md, "Crack faces").
      with_crack = with_cohesive && run_parameters.cohesive.crack_face_contact;
      if (with_crack)
        crack.collect(cohesive, 1e-6 * stack.width_um, comm, with_ties ? &ties : nullptr);
      cohesive.set_failed_points_free(with_crack);
      ties.set_failed_points_free(with_crack);
      exchange_volume[0] = dofs.partitioner->n_ghost_indices();
      exchange_volume[1] = dofs.partitioner->n_import_indices();
      exchange_volume[4] = Physics::ExchangeVolume::setup_bytes();
    }

    unsigned int
    TimeLoop::exchanges_per_step() const
    {
      // As advance() does them: the contact correction updates the ghosts
      // of u and v, the bulk forces those of u and compress f, the velocity
      // projection updates v; the ties, per stage, update v and compress
      // their correction.
      unsigned int n = 2;
      // With the contact's ghost band, the correction updates u and v
      // again after it, the projection v.
      if (with_contact)
        n += (2 + (run_parameters.contact.velocity_projection ? 1 : 0)) *
             (contact.banded() ? 2 : 1);
      if (with_ties)
        n += 4;
      return n;
    }

    void
    TimeLoop::conduct_across_interfaces(const double dt)
    {
      if (grain_boundary_heat.active())
        {
          // The facets failed before a mesh change or restart, then each
          // step's new failures (the crack-face contact has collected them
          // already this step if it runs).
          if (!grain_boundary_heat_synced)
            {
              std::vector<std::uint64_t> failed;
              if (with_ties)
                ties.append_failed(failed);
              else
                cohesive.append_failed(failed);
              grain_boundary_heat.mark_failed(failed);
              grain_boundary_heat_synced = true;
            }
          if (!with_crack)
            {
              new_failures.clear();
              if (with_ties)
                ties.append_new_failures(new_failures);
              else
                cohesive.append_new_failures(new_failures);
            }
          grain_boundary_heat.mark_failed(new_failures);
        }
      interface_power = 0.;
      if (grain_boundary_heat.active() && !grain_boundary_heat.is_perfect())
        {
          interface_power.zero_out_ghost_values();
          grain_boundary_heat.add_power(temperature, interface_power);
          interface_power.compress(VectorOperation::add);
        }
      if (contact_heat.active())
        {
          // With the contact's ghost band each link's heat is added once,
          // by one rank, to both sides' entries: the ghost ones go to their
          // owners (the ghost entries are zero here).
          contact_heat.add_power(contact.result(), temperature, interface_power);
          if (contact_heat.needs_compress())
            interface_power.compress(VectorOperation::add);
        }
      heat.advance(dt, heat_power, interface_power, temperature);
      grain_boundary_heat.equalize(temperature);
    }

    void
    TimeLoop::correct_crack_faces(const double dt)
    {
      TimerOutput::Scope scope(timer, "Grain boundaries - crack-face contact");
      new_failures.clear();
      if (with_ties)
        ties.append_new_failures(new_failures);
      else
        cohesive.append_new_failures(new_failures);
      largest_crack_face_depth = std::max(
        largest_crack_face_depth, crack.correct(u, v, f, dt, new_failures));
      const double tolerance = run_parameters.contact.penetration_stop * 1e-6 *
                               run_parameters.polycrystal.element_size_um;
      if (crack.penetration_exceeded(tolerance))
        {
          current_time += dt;
          ++step;
          write_fields();
          throw SimulationUnstable(
            "Crack-face penetration beyond the tolerance (" +
            std::to_string(1e6 * tolerance) + " µm) at t = " +
            std::to_string(1e6 * current_time) + " us (step " +
            std::to_string(step) + "): " + crack.penetration_diagnostic() +
            ". Fields up to here are in " + run_parameters.output.directory +
            "/.");
        }
    }

    void
    TimeLoop::compute_internal_forces(const double dt)
    {
      // The ghost exchange of u runs while the cells that read no ghost
      // value compute their forces; the others follow it.
      u.update_ghost_values_start();
      // Zero the owned and the ghost entries: the cell loop adds into both.
      for (VectorType *v : {&f, &heat_power})
        std::fill(v->begin(),
                  v->begin() + v->locally_owned_size() +
                    v->get_partitioner()->n_ghost_indices(),
                  0.);
      using Cells = Physics::BulkForce::Cells;
      auto sums   = bulk.add_internal_forces(
        u, f, dt, &temperature, &heat_power, Cells::interior);
      u.update_ghost_values_finish();
      dofs.distribute_hanging(u);
      {
        const auto boundary = bulk.add_internal_forces(
          u, f, dt, &temperature, &heat_power, Cells::boundary);
        sums.stored_energy += boundary.stored_energy;
        sums.plastic_power += boundary.plastic_power;
        sums.thermal_expansion_work += boundary.thermal_expansion_work;
        if (sums.n_failed == 0)
          sums.failed_cell = boundary.failed_cell;
        sums.n_failed += boundary.n_failed;
      }
      if (with_cohesive)
        {
          // Nested in "Bulk - internal forces" when called from advance().
          TimerOutput::Scope scope(timer, "Grain boundaries - cohesive forces");
          cohesive_sums =
            with_ties ? ties.add_forces(u, f) : cohesive.add_forces(u, f);
        }
      stored_energy = sums.stored_energy;
      plastic_power = sums.plastic_power;
      thermal_expansion_work += sums.thermal_expansion_work;
      const unsigned int n_failed = Utilities::MPI::sum(sums.n_failed, comm);
      if (n_failed > 0)
        {
          // Say where (the first rank with a failed point), keep what there
          // is: the fields of the state the law could not advance.
          const auto reports = Utilities::MPI::all_gather(
            comm,
            sums.n_failed > 0 ? cell_description(sums.failed_cell) :
                                std::string());
          const auto causes = Utilities::MPI::all_gather(
            comm,
            sums.n_failed > 0 ? law_failure_cause(sums.failed_cell) :
                                std::string());
          std::string where;
          for (unsigned int r = 0; r < reports.size(); ++r)
            if (!reports[r].empty())
              {
                where = ", one in the " + reports[r] + " (" + causes[r] + ")";
                break;
              }
          write_fields();
          throw SimulationUnstable(
            "A material law could not update " + std::to_string(n_failed) +
            " points at t = " + std::to_string(1e6 * (current_time + dt)) +
            " us (step " + std::to_string(step + 1) + ")" + where +
            ". Fields and histories up to the step before are in " +
            run_parameters.output.directory + "/.");
        }
      dofs.condense(f);
      temperature_dofs.condense(heat_power);
      f.compress(VectorOperation::add);
      heat_power.compress(VectorOperation::add);
      bulk.commit_state();
      if (with_ties)
        ties.commit_state();
      else if (with_cohesive)
        cohesive.commit_state();
    }

    void
    TimeLoop::evaluate_bulk_kernel()
    {
      bulk.add_internal_forces(u, f, stable_step.dt, &temperature, &heat_power);
    }

    void
    TimeLoop::advance()
    {
      const double        dt   = stable_step.dt;
      const double        half = 0.5 * dt;
      const unsigned int  n    = u.locally_owned_size();
      double *const       uu   = u.begin();
      double *const       vv   = v.begin();
      const double *const ff   = f.begin();
      const double *const mi   = inverse_mass.begin();
      const double *const c    = boundaries.damping.begin();
      const double *const cv   = boundaries.damped_far_field.begin();

      {
        TimerOutput::Scope scope(timer, "Solver - update");
        for (unsigned int i = 0; i < n; ++i)
          {
            vv[i] += half * mi[i] * (ff[i] - c[i] * vv[i] + cv[i]);
            uu[i] += dt * vv[i];
          }
      }
      if (with_contact)
        {
          TimerOutput::Scope scope(timer, "Contact - search and correction");
          contact.correct(u, v, f, dt);
          if (contact_log)
            contact.write_log(*contact_log, step + 1, current_time + dt);
          const double tolerance =
            run_parameters.contact.penetration_stop *
            1e-6 * run_parameters.stack.element_size_um;
          if (contact.penetration_exceeded(tolerance))
            {
              current_time += dt;
              ++step;
              write_fields();
              throw SimulationUnstable(
                "Contact penetration beyond the tolerance (" +
                std::to_string(1e6 * tolerance) + " µm) at t = " +
                std::to_string(1e6 * current_time) + " us (step " +
                std::to_string(step) + "): " +
                contact.penetration_diagnostic() +
                ". Fields up to here are in " +
                run_parameters.output.directory + "/.");
            }
        }
      if (with_crack)
        correct_crack_faces(dt);
      if (with_ties)
        {
          TimerOutput::Scope scope(timer, "Grain boundaries - ties");
          ties.tie_velocities(v,
                              &u,
                              dt,
                              Physics::GrainBoundaryTies::Stage::after_prediction);
        }
      {
        TimerOutput::Scope scope(timer, "Bulk - internal forces");
        compute_internal_forces(dt);
      }
      // The law's Ẇ^p is the rate over the step: ΔW^p = Ẇ^p Δt exactly.
      plastic_work += dt * plastic_power;
      if (run_parameters.heat.model != "off")
        {
          TimerOutput::Scope scope(timer, "Heat - conduction and heating");
          if (interface_heat)
            conduct_across_interfaces(dt);
          else
            heat.advance(dt,
                         heat_power,
                         run_parameters.heat.model == "conduction",
                         temperature);
        }
      {
        TimerOutput::Scope scope(timer, "Solver - update");
        double *const v0 = velocity_before_kick.data();
        for (unsigned int i = 0; i < n; ++i)
          {
            v0[i] = vv[i];
            vv[i] = (vv[i] + half * mi[i] * (ff[i] + cv[i])) /
                    (1. + half * mi[i] * c[i]);
          }
        if (with_ties)
          ties.tie_velocities(v,
                              nullptr,
                              dt,
                              Physics::GrainBoundaryTies::Stage::after_correction);
      }
      if (with_contact)
        {
          TimerOutput::Scope scope(timer, "Contact - search and correction");
          contact.project_velocities(u, v, dt);
        }
      if (with_crack)
        {
          TimerOutput::Scope scope(timer, "Grain boundaries - crack-face contact");
          crack.project_velocities(u, v, dt);
        }
      {
        TimerOutput::Scope scope(timer, "Solver - update");
        // The kick as the nodes keep it: averaged over tied groups (their
        // internal forces cancel), without the normal part a contact
        // projection took back (that part is in the contact's reversible
        // term, which its loss() leaves out).
        half_kick_energy = 0.;
        for (unsigned int i = 0; i < n; ++i)
          if (mi[i] > 0.)
            {
              const double kick = vv[i] - velocity_before_kick[i];
              half_kick_energy += 0.5 * kick * kick / mi[i];
            }
        // Power of the boundary tractions t = −C (v − v∞), trapezoidal in time.
        double power = 0;
        for (const unsigned int i : damped_dofs)
          power += (cv[i] - c[i] * vv[i]) * vv[i];
        boundary_work += half * (boundary_power + power);
        boundary_power = power;
      }
      current_time += dt;
      ++step;
    }

    Output::HistoryRow
    TimeLoop::measure()
    {
      Output::HistoryRow row;
      row.step       = step;
      row.time       = current_time;
      const double L = 1e-6 * run_parameters.stack.width_um;

      // Sums: rear velocities, energies, interface force.
      enum
      {
        normal,
        transverse,
        kinetic,
        stored,
        boundary,
        plastic,
        thermal_expansion,
        heat_content,
        force_x,
        force_y,
        coh_stored,
        coh_dissipated,
        coh_friction,
        coh_softening,
        coh_failed,
        coh_n_failed,
        half_kick,
        cells_target,
        cells_specimen,
        cells_flyer,
        n_sums
      };
      double local[n_sums] = {};
      for (unsigned int i = 0; i < v.locally_owned_size(); ++i)
        {
          const double w = rear_weights.local_element(i) * v.local_element(i);
          if (component_of_dof[i] == 0)
            local[transverse] += w;
          else
            local[normal] -= w;
          local[kinetic] +=
            0.5 * mass.local_element(i) * v.local_element(i) * v.local_element(i);
        }
      for (const auto &cell : dofs.active_cells)
        local[cells_target + cell->material_id()] += 1.;
      local[stored]    = stored_energy;
      local[half_kick] = half_kick_energy;
      local[boundary] = boundary_work;
      local[plastic]  = plastic_work;
      local[thermal_expansion] = thermal_expansion_work;
      local[heat_content] =
        heat.heat_content(temperature, run_parameters.heat.initial_temperature);
      u.update_ghost_values();
      const Tensor<1, 2> F =
        bulk.force_on_nodes(u, interface_cells, interface_nodes);
      local[force_x] = F[0];
      local[force_y] = F[1];
      if (with_cohesive)
        {
          local[coh_stored]     = cohesive_sums.stored_energy;
          local[coh_dissipated] = cohesive_sums.dissipated_energy;
          local[coh_friction]   = cohesive_sums.friction_work;
          local[coh_softening]  = cohesive_sums.softening_length;
          local[coh_failed]     = cohesive_sums.failed_length;
          local[coh_n_failed]   = cohesive_sums.n_failed;
        }
      double global[n_sums];
      Utilities::MPI::sum(ArrayView<const double>(local, n_sums),
                          comm,
                          ArrayView<double>(global, n_sums));

      // Maxima per body: nodal temperature, point plastic strain rate, and
      // −Q_shape and −Q_shape Q_size of the cells in the current
      // configuration (minima).
      double maxima[12] = {0, 0, 0, 0, 0, 0, -1, -1, -1, -1, -1, -1};
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        {
          const auto        &cell = dofs.active_cells[c];
          const unsigned int body = cell->material_id();
          std::array<Point<2>, 4> x;
          for (unsigned int a = 0; a < 4; ++a)
            {
              maxima[body] =
                std::max(maxima[body],
                         temperature.local_element(temperature_dofs.index(c, a)));
              x[a] = cell->vertex(a);
              for (unsigned int d = 0; d < 2; ++d)
                x[a][d] += u.local_element(dofs.index(c, a, d));
            }
          maxima[3 + body] =
            std::max(maxima[3 + body], bulk.max_plastic_strain_rate(c));
          const double q_shape = Geometry::quad_shape_quality(x);
          maxima[6 + body]     = std::max(maxima[6 + body], -q_shape);
          maxima[9 + body] =
            std::max(maxima[9 + body],
                     -q_shape * size_quality(quad_size(x), target_size(c)));
        }
      Utilities::MPI::max(ArrayView<const double>(maxima, 12),
                          comm,
                          ArrayView<double>(maxima, 12));

      row.normal_velocity_rear      = global[normal] / L;
      row.transverse_velocity_rear  = global[transverse] / L;
      row.kinetic_energy            = global[kinetic];
      row.stored_energy             = global[stored];
      row.boundary_work             = global[boundary];
      row.plastic_work              = global[plastic];
      row.thermal_expansion_work    = global[thermal_expansion];
      row.heat_content              = global[heat_content];
      row.interface_shear_traction  = global[force_x] / L;
      row.interface_normal_traction = -global[force_y] / L;
      if (with_cohesive)
        {
          row.cohesive_stored_energy       = global[coh_stored];
          row.cohesive_dissipated_energy =
            global[coh_dissipated] - cooling_dissipation;
          row.grain_boundary_friction_work = global[coh_friction];
          row.cracked_fraction_softening =
            global[coh_softening] / cohesive.total_length();
          row.cracked_fraction_failed =
            global[coh_failed] / cohesive.total_length();
          row.n_failed_facets = std::lround(global[coh_n_failed]);
        }
      if (with_contact)
        {
          const auto measures = contact.measure(u);
          for (unsigned int i = 0; i < measures.size(); ++i)
            {
              auto &m                = row.contact[contact_slot[i]];
              m.area_fraction        = measures[i].contact_area_fraction;
              m.normal_traction      = measures[i].normal_traction;
              m.shear_traction       = measures[i].shear_traction;
              m.friction_coefficient = measures[i].friction_coefficient;
              m.sliding              = measures[i].sliding;
            }
          row.contact_work              = contact.work();
          row.contact_loss              = contact.loss(comm);
          row.contact_unconverged_steps = contact.n_unconverged_steps();
          // A contact target interface: its traction is the contact's. The
          // contact's τ is the force on the specimen; the interface columns
          // are the specimen's traction on the target: the opposite.
          if (run_parameters.stack.target_interface == "contact")
            {
              row.interface_normal_traction = row.contact[0].normal_traction;
              row.interface_shear_traction  = -row.contact[0].shear_traction;
            }
        }
      if (with_crack)
        {
          row.crack_contact_work = crack.work();
          row.crack_contact_loss = crack.loss();
          row.crack_face_depth   = largest_crack_face_depth;
        }
      row.half_kick_energy = global[half_kick];
      row.energy_balance_error =
        row.kinetic_energy - row.half_kick_energy + row.stored_energy +
        row.cohesive_stored_energy +
        row.plastic_work + row.cohesive_dissipated_energy +
        row.grain_boundary_friction_work + row.contact_loss +
        row.crack_contact_loss - initial_energy - row.boundary_work -
        row.thermal_expansion_work - remeshing_energy;
      row.remeshing_energy = remeshing_energy;
      for (unsigned int b = 0; b < 3; ++b)
        {
          row.max_temperature[b]         = maxima[b];
          row.max_plastic_strain_rate[b] = maxima[3 + b];
          row.min_shape_quality[b]       = -maxima[6 + b];
          row.min_element_quality[b]     = -maxima[9 + b];
          row.n_cells[b] = std::lround(global[cells_target + b]);
        }
      return row;
    }

    std::vector<Output::CellField>
    TimeLoop::cell_fields() const
    {
      const unsigned int             n_active = triangulation.n_active_cells();
      std::vector<Output::CellField> fields   = {
          {"body", Vector<float>(n_active)},
          {"grain", Vector<float>(n_active)},
          {"mpi_rank", Vector<float>(n_active)},
          {"sigma_xx_GPa", Vector<float>(n_active)},
          {"sigma_yy_GPa", Vector<float>(n_active)},
          {"sigma_xy_GPa", Vector<float>(n_active)},
          {"sigma_zz_GPa", Vector<float>(n_active)},
          {"plastic_strain", Vector<float>(n_active)},
          {"plastic_strain_rate_per_s", Vector<float>(n_active)},
          {"plastic_work_rate_W_per_m3", Vector<float>(n_active)},
          {"grain_axis_along_z", Vector<float>(n_active)},
          {"grain_angle_deg", Vector<float>(n_active)}};
      const bool anisotropic = run_parameters.ceramic.model != "isotropic";
      const float rank = Utilities::MPI::this_mpi_process(comm);
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        {
          const unsigned int i = dofs.active_cells[c]->active_cell_index();
          fields[0].second[i]  = dofs.active_cells[c]->material_id();
          fields[1].second[i] =
            grain_of_cell[c] == numbers::invalid_unsigned_int ?
              -1.f :
              grain_of_cell[c];
          fields[2].second[i] = rank;
          const auto sigma    = bulk.cell_cauchy_stress(u, c);
          for (unsigned int s = 0; s < 4; ++s)
            fields[3 + s].second[i] = 1e-9 * sigma[s];
          const auto plastic   = bulk.cell_plastic_strain(c);
          fields[7].second[i]  = plastic.first;
          fields[8].second[i]  = plastic.second;
          fields[9].second[i]  = bulk.cell_plastic_work_rate(c);
          // Grain orientation (doc/model.md): which crystal axis lies
          // along z, and the in-plane angle; -1 in steel and isotropic grains.
          const bool grain = anisotropic && grain_of_cell[c] !=
                                              numbers::invalid_unsigned_int;
          const auto &o = laws.orientation_of_law(law_of_cell[c]);
          fields[10].second[i] = grain ? o.axis_along_z : -1.f;
          fields[11].second[i] = grain ? o.angle * 180. / M_PI : -1.f;
        }
      return fields;
    }

    void
    TimeLoop::write_fields()
    {
      if (!field_writer) // a stop during setup(): nothing to write yet
        return;
      TimerOutput::Scope scope(timer, "Output - fields");
      VectorType         u_out(u), v_out(v), T_out(temperature);
      dofs.distribute_slaves(u_out);
      dofs.distribute_slaves(v_out);
      temperature_dofs.distribute_slaves(T_out);
      u.update_ghost_values();
      VectorType contact_state;
      if (with_contact)
        {
          dofs.initialize_vector(contact_state);
          contact.status_field(contact_state);
          dofs.distribute_slaves(contact_state);
        }
      field_writer->write(dofs.dof_handler,
                          u_out,
                          v_out,
                          temperature_dofs.dof_handler,
                          T_out,
                          cell_fields(),
                          current_time,
                          with_contact ? &contact_state : nullptr);
      // The crack pattern goes with the fields.
      if (with_cohesive && run_parameters.output.field_format != "none")
        {
          const auto statuses =
            with_ties ? ties.point_statuses() :
                        std::vector<Physics::CohesiveForce::PointStatus>();
          cohesive.write_crack_pattern(run_parameters.output.directory,
                                       field_outputs,
                                       current_time,
                                       u,
                                       with_ties ? &statuses : nullptr);
        }
      ++field_outputs;
    }

    std::string
    TimeLoop::cell_description(const unsigned int cell) const
    {
      const auto &c = dofs.active_cells[cell];
      return std::string(Geometry::body_name(c->material_id())) +
             " cell at (" + std::to_string(1e6 * c->center()[0]) + ", " +
             std::to_string(1e6 * c->center()[1]) + ") um (reference)";
    }

    std::string
    TimeLoop::law_failure_cause(const unsigned int cell) const
    {
      const std::array<Point<2>, 4> x = current_vertices(cell);
      for (const Point<2> &p : x)
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
          return "its nodes' displacements are not finite: the step before "
                 "was unstable";
      // The Jacobian of the bilinear map at each corner (deal.II's vertex
      // order 0 1 / 2 3): the cross product of the two edges leaving it.
      constexpr unsigned int next[4] = {1, 3, 0, 2}, previous[4] = {2, 0, 3, 1};
      for (unsigned int a = 0; a < 4; ++a)
        {
          const Tensor<1, 2> e1 = x[next[a]] - x[a], e2 = x[previous[a]] - x[a];
          if (e1[0] * e2[1] - e1[1] * e2[0] <= 0.)
            return "the cell is inverted in the current configuration";
        }
      return "the local solve did not converge";
    }

    std::string
    TimeLoop::non_finite_node() const
    {
      const std::pair<const char *, const VectorType *> fields[] = {
        {"displacement", &u}, {"velocity", &v}, {"force", &f}};
      // The quick answer first (this runs at every history row).
      bool all_finite = true;
      for (const VectorType *field : {&u, &v, &f, &temperature})
        for (unsigned int i = 0; i < field->locally_owned_size(); ++i)
          all_finite = all_finite && std::isfinite(field->local_element(i));
      if (all_finite)
        return "";
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        for (unsigned int a = 0; a < 4; ++a)
          {
            std::ostringstream what;
            for (const auto &[name, field] : fields)
              for (unsigned int comp = 0; comp < 2; ++comp)
                {
                  const unsigned int i = dofs.index(c, a, comp);
                  if (i < field->locally_owned_size() &&
                      !std::isfinite(field->local_element(i)))
                    what << name << (comp ? " y = " : " x = ")
                         << field->local_element(i);
                }
            const unsigned int t = temperature_dofs.index(c, a);
            if (t < temperature.locally_owned_size() &&
                !std::isfinite(temperature.local_element(t)))
              what << "temperature = " << temperature.local_element(t);
            if (!what.str().empty())
              {
                const auto &X = dofs.active_cells[c]->vertex(a);
                return what.str() + " at the node (" + std::to_string(1e6 * X[0]) +
                       ", " + std::to_string(1e6 * X[1]) + ") um of the " +
                       cell_description(c);
              }
          }
      return "";
    }

    void
    TimeLoop::inject_non_finite_value()
    {
      // The first specimen node of the lowest rank that has one.
      unsigned int first = numbers::invalid_unsigned_int;
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        if (dofs.active_cells[c]->material_id() == Geometry::Body::specimen &&
            dofs.index(c, 0, 0) < v.locally_owned_size())
          {
            first = c;
            break;
          }
      const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
      const unsigned int chosen = Utilities::MPI::min(
        first == numbers::invalid_unsigned_int ? numbers::invalid_unsigned_int :
                                                 rank,
        comm);
      if (rank == chosen)
        v.local_element(dofs.index(first, 0, 0)) =
          std::numeric_limits<double>::quiet_NaN();
    }

    void
    TimeLoop::check_stability(const bool with_history_row)
    {
      u.update_ghost_values();
      const auto local_J   = bulk.min_jacobian(u);
      const std::string local_non_finite = non_finite_node();
      const bool bad_local = !(local_J.first > 0) || !local_non_finite.empty();
      // Every column of the last history row (the sums of the whole state:
      // a NaN anywhere reaches one of them).
      std::string non_finite_column;
      if (with_history_row)
        {
          const auto values = Output::history_values(history_rows.back());
          for (unsigned int i = 0; i < values.size(); ++i)
            if (!std::isfinite(values[i]))
              {
                non_finite_column = Output::history_columns()[i];
                break;
              }
        }
      const bool finite = non_finite_column.empty();
      if (Utilities::MPI::logical_or(bad_local || !finite, comm) == false)
        return;

      // Say where: the first rank with a bad node or cell reports it.
      std::string where =
        "in a non-finite state (history column " + non_finite_column + ")";
      const auto  reports = Utilities::MPI::all_gather(
        comm,
        !local_non_finite.empty() ?
          "with a non-finite value: " + local_non_finite :
          (bad_local ? "with an inverted or non-finite element: " +
                         cell_description(local_J.second) +
                         ", det F = " + std::to_string(local_J.first) :
                       std::string()));
      for (const auto &r : reports)
        if (!r.empty())
          {
            where = r;
            if (!finite)
              where += " (history column " + non_finite_column + ")";
            break;
          }
      write_fields();
      std::ostringstream message;
      message << "The simulation went unstable at t = " << 1e6 * current_time
              << " us (step " << step << ") " << where
              << ". Fields and histories up to here are in "
              << run_parameters.output.directory << "/.";
      throw SimulationUnstable(message.str());
    }

    void
    TimeLoop::run()
    {
      const auto  &out_prm  = run_parameters.output;
      const double end_time = 1e-6 * run_parameters.time_stepping.end_time_us;
      const unsigned int max_steps = run_parameters.time_stepping.max_steps ?
                                       run_parameters.time_stepping.max_steps :
                                       std::numeric_limits<unsigned int>::max();
      // The driver has prepared the directory (Output::prepare_run_directory,
      // after setup, so that a setup error writes nothing); a program that
      // runs the loop itself gets it created here.
      if (Utilities::MPI::this_mpi_process(comm) == 0)
        std::filesystem::create_directories(out_prm.directory);
      MPI_Barrier(comm);
      field_writer = std::make_unique<Output::FieldWriter>(out_prm, comm);
      if (resumed_field_state)
        field_writer->load_state(*resumed_field_state);
      const std::string history_file = out_prm.directory + "/histories.csv";
      Output::HistoryWriter history =
        resumed ?
          Output::HistoryWriter(history_file, comm, resumed_history_offset) :
          Output::HistoryWriter(history_file, comm, out_prm.provenance);
      Output::Progress      progress(pcout.get_stream(),
                                pcout.is_active() ?
                                       out_prm.progress_interval_s :
                                       0.,
                                end_time);
      if (with_crack)
        progress.set_note("a lower bound: the crack-face contact costs more "
                          "as facets fail, the progress lines follow it");

      const double history_dt    = 1e-6 * out_prm.history_interval_us;
      const double field_dt      = 1e-6 * out_prm.field_interval_us;
      const double checkpoint_dt = 1e-6 * out_prm.checkpoint_interval_us;
      const double checkpoint_wall_s = 60. * out_prm.checkpoint_wall_interval_min;
      if (!resumed)
        {
          next_history    = 0;
          next_field      = 0;
          last_field      = -1;
          next_checkpoint = checkpoint_dt;
        }
      Timer      since_checkpoint; // wall time, rank 0 decides
      const double eps = 1e-3 * stable_step.dt;
      const unsigned int step_interval =
        run_parameters.time_stepping.stable_step_interval;
      if (with_contact && run_parameters.contact.debug_log &&
          Utilities::MPI::this_mpi_process(comm) == 0)
        {
          contact_log = std::make_unique<std::ofstream>(
            out_prm.directory + "/contact_log.csv",
            resumed ? std::ios::app : std::ios::trunc);
          if (!resumed)
            *contact_log << Physics::ContactInterfaces::log_header << '\n';
          *contact_log << std::setprecision(8);
        }

      // Solver/Mesh refinement's surface layer, refined before the first
      // step (a resumed run has it in its checkpoint's mesh).
      const auto &refinement = run_parameters.mesh_refinement;
      if (!resumed)
        refine_surface_layer();
      if (resumed)
        pcout << "Continuing to t = " << 1e6 * end_time << " us (about "
              << static_cast<unsigned long>(
                   std::ceil((end_time - current_time) / stable_step.dt))
              << " more steps)" << std::endl;
      else
        pcout << "Running to t = " << 1e6 * end_time << " us (about "
              << static_cast<unsigned long>(std::ceil(end_time / stable_step.dt))
              << " steps)" << std::endl;
      // A run that stops unstable leaves its summary too, saying why.
      try
        {
          while (true)
            {
              if (current_time >= next_history - eps)
                {
                  TimerOutput::Scope scope(timer, "Output - histories");
                  history_rows.push_back(measure());
                  history.write(history_rows.back());
                  next_history += history_dt;
                  check_stability(true);
                }
              if (current_time >= next_field - eps)
                {
                  write_fields();
                  last_field = current_time;
                  // Field interval 0: the initial and the final state only.
                  next_field = field_dt > 0 ? next_field + field_dt :
                                              std::numeric_limits<double>::max();
                }
              if (current_time >= end_time - eps || step >= max_steps)
                break;
              // Checkpoints between steps, after the outputs of the state.
              bool checkpoint_now =
                checkpoint_dt > 0 && current_time >= next_checkpoint - eps;
              if (checkpoint_wall_s > 0 && step % 20 == 0)
                checkpoint_now =
                  Utilities::MPI::logical_or(
                    since_checkpoint.wall_time() >= checkpoint_wall_s, comm) ||
                  checkpoint_now;
              if (checkpoint_now)
                {
                  // (The next time first: a resumed run goes on from here.)
                  while (checkpoint_dt > 0 && next_checkpoint <= current_time + eps)
                    next_checkpoint += checkpoint_dt;
                  write_checkpoint(history.offset());
                  since_checkpoint.restart();
                }
              advance();
              if (step == inject_non_finite_at_step)
                inject_non_finite_value();
              progress.update(current_time, step);
              if (refinement.enabled && step % refinement.interval == 0)
                adapt_mesh();
              if (step_interval > 0 && step % step_interval == 0)
                {
                  check_stability(false);
                  update_time_step();
                }
            }
        }
      catch (const SimulationUnstable &stop)
        {
          write_summary(stop.what());
          throw;
        }
      if (last_field != current_time)
        write_fields();
      if (history_rows.back().step != step)
        {
          history_rows.push_back(measure());
          history.write(history_rows.back());
        }
      write_summary("");
      pcout << "Done: t = " << 1e6 * current_time << " us after " << step
            << " steps in " << std::setprecision(3) << progress.elapsed()
            << " s wall" << std::endl;
    }

    namespace
    {
      /// The local sums of the last force evaluation and the works
      /// accumulated over owned DoFs, by name (checkpoints).
      template <typename Sums>
      void
      for_each_sum(Sums &sums, const std::function<void(const char *, double &)> &f)
      {
        f("grain boundaries: stored energy", sums.stored_energy);
        f("grain boundaries: dissipated energy", sums.dissipated_energy);
        f("grain boundaries: friction work", sums.friction_work);
        f("grain boundaries: softening length", sums.softening_length);
        f("grain boundaries: failed length", sums.failed_length);
        double softening = sums.n_softening, failed = sums.n_failed;
        f("grain boundaries: softening facets", softening);
        f("grain boundaries: failed facets", failed);
        sums.n_softening = std::lround(softening);
        sums.n_failed    = std::lround(failed);
      }

      /// The sections of a checkpoint, one per physics (write_checkpoint()
      /// writes all of them, resume() requires all of them).
      enum CheckpointSection
      {
        solver_section,
        nodes_section,
        bulk_section,
        cohesive_section,
        ties_section,
        contact_section,
        crack_section,
        fields_section,
        n_sections
      };
      const char *const section_name[n_sections] = {"solver",
                                                    "nodes",
                                                    "bulk",
                                                    "grain boundaries",
                                                    "ties",
                                                    "contact",
                                                    "crack faces",
                                                    "fields"};
    } // namespace

    std::vector<TimeLoop::CouplingState>
    TimeLoop::coupling_states()
    {
      std::vector<CouplingState> list;
      if (with_ties)
        list.push_back({section_name[ties_section],
                        [this](Physics::StateRecords &r) { ties.save_state(r); },
                        [this](const Physics::StateRecords &r) {
                          ties.load_state(r);
                        }});
      if (with_cohesive)
        list.push_back({section_name[cohesive_section],
                        [this](Physics::StateRecords &r) {
                          cohesive.save_state(r);
                        },
                        [this](const Physics::StateRecords &r) {
                          cohesive.load_state(r);
                        }});
      if (with_contact)
        list.push_back({section_name[contact_section],
                        [this](Physics::StateRecords &r) {
                          contact.save_state(r);
                        },
                        [this](const Physics::StateRecords &r) {
                          contact.load_state(r);
                        }});
      if (with_crack)
        list.push_back({section_name[crack_section],
                        [this](Physics::StateRecords &r) { crack.save_state(r); },
                        [this](const Physics::StateRecords &r) {
                          crack.load_state(r);
                        }});
      return list;
    }

    void
    TimeLoop::write_checkpoint(const std::uint64_t history_offset)
    {
      TimerOutput::Scope scope(timer, "Output - checkpoints");
      std::vector<Physics::StateRecords> sections(n_sections);
      for (unsigned int i = 0; i < n_sections; ++i)
        sections[i].name = section_name[i];
      auto &solver = sections[solver_section];
      solver.put_value("cells", triangulation.n_global_active_cells());
      solver.put_value("displacement dofs", dofs.dof_handler.n_dofs());
      solver.put_value("time", current_time);
      solver.put_value("step", step);
      solver.put_value("stable step", stable_step);
      solver.put_value("initial time step", initial_time_step);
      solver.put_value("reported time step", reported_time_step);
      solver.put_value("initial energy", initial_energy);
      solver.put_value("remeshing energy", remeshing_energy);
      solver.put_value("largest crack-face depth", largest_crack_face_depth);
      solver.put_value("next history", next_history);
      solver.put_value("next field", next_field);
      solver.put_value("last field", last_field);
      solver.put_value("next checkpoint", next_checkpoint);
      solver.put_value("field outputs", field_outputs);
      solver.put_value("history offset", history_offset);
      solver.put_value("history rows", history_rows);
      solver.put_sum("boundary work", boundary_work);
      solver.put_sum("boundary power", boundary_power);
      solver.put_sum("plastic work", plastic_work);
      solver.put_sum("thermal expansion work", thermal_expansion_work);
      solver.put_sum("plastic power", plastic_power);
      solver.put_sum("stored energy", stored_energy);
      solver.put_sum("half-kick energy", half_kick_energy);
      Physics::CohesiveForce::Sums sums = cohesive_sums;
      for_each_sum(sums, [&](const char *name, double &value) {
        solver.put_sum(name, value);
      });

      // Nodal fields per cell, every DoF of the cell (ghosts made current
      // in copies: the run's own ghost entries stay as they are).
      auto &nodes = sections[nodes_section];
      {
        std::vector<VectorType> fields = {u, v, f, temperature, heat_power};
        for (auto &field : fields)
          field.update_ghost_values();
        std::vector<types::global_dof_index> d(8), t(4);
        std::vector<double>                  values(32);
        for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
          {
            dofs.active_cells[c]->get_dof_indices(d);
            temperature_dofs.active_cells[c]->get_dof_indices(t);
            for (unsigned int i = 0; i < 8; ++i)
              for (unsigned int k = 0; k < 3; ++k)
                values[8 * k + i] = fields[k](d[i]);
            for (unsigned int i = 0; i < 4; ++i)
              for (unsigned int k = 0; k < 2; ++k)
                values[24 + 4 * k + i] = fields[3 + k](t[i]);
            nodes.put(Physics::StateRecords::cell_key(
                        dofs.active_cells[c]->id()),
                      values);
          }
      }
      bulk.save_state(dofs, sections[bulk_section]);
      for (const auto &coupling : coupling_states())
        coupling.save(*std::find_if(sections.begin(),
                                    sections.end(),
                                    [&](const Physics::StateRecords &r) {
                                      return r.name == coupling.name;
                                    }));
      if (field_writer)
        field_writer->save_state(sections[fields_section]);

      // An adapted mesh: its refinement (p4est's forest) beside the state,
      // for resume() to rebuild the same cells.
      const bool adapted = triangulation.n_global_levels() > 1;
      Solver::write_checkpoint(run_parameters.output.directory,
                               step,
                               current_time,
                               sections,
                               comm,
                               2,
                               [&](const std::string &directory) {
                                 if (adapted)
                                   triangulation.save(directory + "/mesh");
                               });
      pcout << "Checkpoint at t = " << std::setprecision(4)
            << 1e6 * current_time << " us (step " << step << ") in "
            << run_parameters.output.directory << "/checkpoint-"
            << Utilities::int_to_string(step, 10) << "/" << std::endl;
    }

    void
    TimeLoop::resume(const std::string &checkpoint)
    {
      TimerOutput::Scope scope(timer, "Setup - resume from a checkpoint");
      auto sections = Solver::read_checkpoint(checkpoint, comm);
      // A checkpoint of an adapted mesh carries its refinement: refine the
      // initial mesh the same way (straight edges, as adapt_mesh() does),
      // then build the tables of that mesh; the state below is read by cell.
      if (std::filesystem::exists(checkpoint + "/mesh"))
        {
          triangulation.set_all_manifold_ids(numbers::flat_manifold_id);
          triangulation.load(checkpoint + "/mesh");
          setup_offline_data();
        }
      for (const char *name : section_name)
        if (sections.find(name) == sections.end())
          throw Physics::CheckpointError("The checkpoint " + checkpoint +
                                         " has no section '" + name + "'");
      const auto &solver = sections[section_name[solver_section]];
      const auto  cells  = solver.get_value<types::global_cell_index>("cells");
      const auto  n_dofs =
        solver.get_value<types::global_dof_index>("displacement dofs");
      if (cells != triangulation.n_global_active_cells() ||
          n_dofs != dofs.dof_handler.n_dofs())
        throw Physics::CheckpointError(
          "The checkpoint " + checkpoint + " is of a mesh of " +
          std::to_string(cells) + " cells and " + std::to_string(n_dofs) +
          " DoFs; these parameters make " +
          std::to_string(triangulation.n_global_active_cells()) + " and " +
          std::to_string(dofs.dof_handler.n_dofs()) +
          ": resume with the parameters.prm of the run that wrote it.");
      current_time             = solver.get_value<double>("time");
      step                     = solver.get_value<unsigned int>("step");
      stable_step              = solver.get_value<StableTimeStep>("stable step");
      initial_time_step        = solver.get_value<double>("initial time step");
      reported_time_step       = solver.get_value<double>("reported time step");
      initial_energy           = solver.get_value<double>("initial energy");
      remeshing_energy         = solver.get_value<double>("remeshing energy");
      largest_crack_face_depth = solver.get_value<double>("largest crack-face depth");
      next_history             = solver.get_value<double>("next history");
      next_field               = solver.get_value<double>("next field");
      last_field               = solver.get_value<double>("last field");
      next_checkpoint          = solver.get_value<double>("next checkpoint");
      field_outputs            = solver.get_value<unsigned int>("field outputs");
      resumed_history_offset = solver.get_value<std::uint64_t>("history offset");
      history_rows   = solver.get_values<Output::HistoryRow>("history rows");
      boundary_work  = solver.get_sum("boundary work");
      boundary_power = solver.get_sum("boundary power");
      plastic_work   = solver.get_sum("plastic work");
      thermal_expansion_work = solver.get_sum("thermal expansion work");
      plastic_power  = solver.get_sum("plastic power");
      stored_energy  = solver.get_sum("stored energy");
      half_kick_energy = solver.get_sum("half-kick energy");
      for_each_sum(cohesive_sums, [&](const char *name, double &value) {
        value = solver.get_sum(name);
      });

      // Nodal fields: each owned DoF from the record of a cell that has it.
      const auto &nodes = sections[section_name[nodes_section]];
      {
        std::vector<VectorType *> fields = {&u, &v, &f, &temperature, &heat_power};
        std::vector<types::global_dof_index> d(8), t(4);
        for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
          {
            const auto &values = nodes.get(
              Physics::StateRecords::cell_key(dofs.active_cells[c]->id()), 32);
            dofs.active_cells[c]->get_dof_indices(d);
            temperature_dofs.active_cells[c]->get_dof_indices(t);
            for (unsigned int i = 0; i < 8; ++i)
              if (dofs.locally_owned.is_element(d[i]))
                for (unsigned int k = 0; k < 3; ++k)
                  (*fields[k])(d[i]) = values[8 * k + i];
            for (unsigned int i = 0; i < 4; ++i)
              if (temperature_dofs.locally_owned.is_element(t[i]))
                for (unsigned int k = 0; k < 2; ++k)
                  (*fields[3 + k])(t[i]) = values[24 + 4 * k + i];
          }
        u.update_ghost_values();
        v.update_ghost_values();
        temperature.update_ghost_values();
      }
      bulk.load_state(dofs, sections[section_name[bulk_section]]);
      for (const auto &coupling : coupling_states())
        coupling.load(sections[coupling.name]);
      resumed_field_state =
        std::make_unique<Physics::StateRecords>(sections[section_name[fields_section]]);
      resumed = true;
      pcout << "Resuming from " << checkpoint << ": t = "
            << std::setprecision(4) << 1e6 * current_time << " us, step "
            << step << std::endl;
    }

    void
    TimeLoop::write_summary(const std::string &stop_reason) const
    {
      if (run_parameters.output.summary_file.empty() || history_rows.empty() ||
          Utilities::MPI::this_mpi_process(comm) != 0)
        return;
      const std::string name = run_parameters.output.directory + "/" +
                               run_parameters.output.summary_file;
      std::ofstream     summary(name);
      Output::write_run_summary(summary,
                                history_rows,
                                {initial_time_step,
                                 stable_step.dt,
                                 stop_reason,
                                 residual_stress_figures(),
                                 run_parameters.mesh_refinement.enabled});
      AssertThrow(summary.good(),
                  ExcMessage("Could not write the run summary " + name +
                             " (Output/Summary file)."));
    }
  } // namespace Solver
} // namespace GrainShear
