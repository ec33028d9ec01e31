# 2-D section CFD sweeps (monocopter.cfd2d.sweep2d; docs/cfd2d.md).
# Non-dimensional cases: chord 1 m, U_inf 1 m/s, nu = 1/Re; times in c/U.
# Each fidelity level lists the sweep (sections, re, flaps, alphas, mesh level) and the
# run control (monocopter.cfd2d.run2d.RunControl fields) and solver settings
# (monocopter.cfd2d.case2d.SolverSettings fields).  Unknown keys are an error.
common:
  hinge_x: 0.75                 # flap hinge, chords from the leading edge (samarai: 25 % chord flap)
  solver:
    u_inf: 1.0
    chord: 1.0
    residual_p: 1.0e-5
    residual_u: 1.0e-6
    max_co: 6.0
    pimple_delta_t: 0.001
  mesh:                         # monocopter.cfd2d.mesh2d.MeshSpec at level 0 (levels refine by sqrt 2)
    n_around: 128
    n_radial: 56
    first_cell: 1.5e-3
    farfield: 25.0
envelope:                       # what the vehicle needs (cfd2d/envelope.py); a level's re, alphas_deg or
  vehicle: samarai              # flaps_deg set to "envelope" take it: Re root..tip at hover_rpm_guess
  margin: 0.25                  # with this margin both ways, log-spaced (neighbours <= max_ratio apart)
  max_ratio: 2.2
gci:                            # grid-convergence study (levels 0, 1, 2; sweep2d sweep --gci-only)
  section: naca4406
  re: 40000
  points:
    - {flap_deg: 0, alpha_deg: 0, attached: true}
    - {flap_deg: 0, alpha_deg: 4, attached: true}
    - {flap_deg: 0, alpha_deg: 8}     # laminar bubble / trailing-edge separation
    - {flap_deg: 0, alpha_deg: 12}    # stall
    - {flap_deg: 20, alpha_deg: 4}    # flap trailing edge down (the flaps first: attached, about
    - {flap_deg: -20, alpha_deg: 4}   # 1,100 CPU s each over the 3 levels; the shedding point 2,000)
    - {flap_deg: 0, alpha_deg: 20}    # post-stall shedding
    - {flap_deg: 0, alpha_deg: 14}    # stall (second point; runs last, the list is the run order)
  levels: [0, 1, 2]
  # a finer level where the three are not in the asymptotic range (alpha 4: the bubble
  # reattaches on level 2 only); run by `sweep --gci-only` after the study's own cases
  checks:
    - {flap_deg: 0, alpha_deg: 4, level: 3}
  # GCI cases override the fidelity's run control: records long enough that the averaging
  # uncertainty stays below the level-to-level differences
  solver: {simple_iterations: 3000}
  run: {pimple_t_min: 20.0, pimple_chunk: 10.0, pimple_t_max: 40.0, min_periods: 6, verify_steady_t: 10.0,
        wall_limit_s: 7200.0}
fidelity:
  quick:                        # a smoke test: a few angles, one flap, coarse, short averaging
    sections: [naca4406]
    re: [40000]
    flaps_deg: [0]
    alphas_deg: [-4, 0, 4, 8, 30]
    mesh_level: 0
    solver: {simple_iterations: 800}
    # a smoke test: no averaging tolerance (the u95 are still computed and recorded)
    run: {pimple_t_min: 8.0, pimple_chunk: 4.0, pimple_t_max: 12.0, min_periods: 1,
          u95_tol_cl: 1.0e+9, u95_tol_cd_rel: 1.0e+9, u95_tol_cm: 1.0e+9}
  default:                      # what fits 2 h on 2 cores (sweep --jobs 2; docs/cfd2d.md "Cost"), on
    sections: [naca4406]        # level 2, the coarsest level of the grid family that keeps the laminar
    re: [25000]                 # bubble reattached at 4 deg (the GCI study and its level-3 check): the
    flaps_deg: [0]              # envelope's middle Re at flap 0 in 2-deg steps over -8..20 first, then the
                                # vehicle's flap limits at that Re and the envelope's outer Re at flap 0
                                # at the working angles; 29 cases at the measured 430-460 CPU s per case.
                                # The rest of the envelope is the paper level's.
    # (3, 5, 7 deg would resolve the bubble's reattachment at Re 25,000, cl 0.58 -> 0.84 from 4 to
    # 6 deg and cd 0.044 -> 0.069 -> 0.062 at 8, which 2-deg steps leave to the spline: held-out
    # cd 20-35 % off. But the 29 cases measured 487 CPU s each, 1.96 h on 2 cores: 3 more would
    # pass 2 h, so they belong to the paper level, or in place of outer-Re cases)
    alphas_deg: [0, 4, 8, 12, 16, 20, -4, -8, 2, 6, 10, 14, 18, -2, -6]
    extra:
      - {re: [25000], flaps_deg: [-30, 30], alphas_deg: [0, 4, 8, -4]}
      - {re: [12000, 53000], flaps_deg: [0], alphas_deg: [0, 4, 8]}
    mesh_level: 2
    solver: {simple_iterations: 1500}
    # wall limit: a guard against a hung solver, not a cost cap: level-2 cases take 400-730 CPU s,
    # and with more jobs than cores (a 3-D case beside the sweep) flap -30 deg hit the default 1,800 s
    run: {pimple_t_min: 10.0, pimple_chunk: 5.0, pimple_t_max: 20.0, min_periods: 2, verify_steady_t: 6.0,
          wall_limit_s: 7200.0}
  paper:                        # the rest of the envelope (all flaps and angles, both sections; SLURM)
    sections: [naca4406, plate-t3]
    re: envelope
    flaps_deg: envelope
    alphas_deg: envelope
    mesh_level: 2                 # at least the default's level
    solver: {simple_iterations: 3000}
    run: {pimple_t_min: 20.0, pimple_chunk: 10.0, pimple_t_max: 60.0, min_periods: 5, verify_steady_t: 10.0}
  # Method validation (docs/cfd2d.md): the Eppler 387 of NASA TM 4062 at Re 1e5, laminar and
  # with the Langtry-Menter transition model, and a flat plate normal to the flow.  Their own
  # mesh (first cell for y+ ~ 1 at Re 1e5) and results folders: case names do not carry the model.
  validation-laminar:           # the calibration sweeps' method on the validation case (4 angles: costly)
    sections: [e387]
    re: [100000]
    flaps_deg: [0]
    alphas_deg: [4, 0, 8, 12]
    mesh_level: 1
    mesh: {first_cell: 4.0e-4, n_radial: 64, te_cluster: 50.0}   # L1: 2.8e-4 c, y+ ~ 1.5-2; checkMesh OK
    solver: {simple_iterations: 3000, flow_model: laminar}
    run: {pimple_t_min: 12.0, pimple_chunk: 4.0, pimple_t_max: 24.0, min_periods: 4, verify_steady_t: 6.0,
          wall_limit_s: 7200.0}
  validation-sstlm:
    sections: [e387]
    re: [100000]
    flaps_deg: [0]
    alphas_deg: [4, 0, 8, 12, 2, 6, 10, 14]   # the laminar angles first
    mesh_level: 1
    mesh: {first_cell: 4.0e-4, n_radial: 64, te_cluster: 50.0}   # L1: 2.8e-4 c, y+ ~ 1.5-2; checkMesh OK
    solver: {simple_iterations: 4000, flow_model: kOmegaSSTLM, turbulence_intensity: 0.001}
    # RANS: SIMPLE settles slowly (the transition equations), so no early give-up; a converged RANS
    # state is the model's answer (no PIMPLE check); unsettled ones go on in PIMPLE
    run: {simple_give_up_ptp: 100.0, verify_steady_t: 0.0, pimple_t_min: 10.0, pimple_chunk: 5.0,
          pimple_t_max: 20.0, min_periods: 4, wall_limit_s: 7200.0}
  validation-plate:             # a 3 % plate normal to the flow (alpha 90), both models
    sections: [plate-t3]
    re: [100000]
    flaps_deg: [0]
    alphas_deg: [90]
    mesh_level: 1
    solver: {simple_iterations: 1000}
    run: {pimple_t_min: 30.0, pimple_chunk: 10.0, pimple_t_max: 60.0, min_periods: 8, wall_limit_s: 7200.0}
  samara:                       # the maple seed's section (config/vehicles/maple-seed.yaml, docs/samara.md):
    sections: [plate-t3-c4]     # chord Re 700-2,800, below the other levels' floor; laminar and cheap,
    re: [700, 1400, 2800]       # so level 0 (its first cell, 1.5e-3 c, is < 1/20 of the Re-2,800
    flaps_deg: [0]              # boundary layer); no flap on a seed
    alphas_deg: [0, 8, 16, 4, 12, 20, 30, -4, 25, 40, -8]   # the working range first
    mesh_level: 0
    solver: {simple_iterations: 1000, flow_model: laminar}
    run: {pimple_t_min: 10.0, pimple_chunk: 5.0, pimple_t_max: 20.0, min_periods: 2, verify_steady_t: 4.0}
