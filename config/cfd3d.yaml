# 3-D rotating-frame CFD sweeps (seed Figs. 6-7), per fidelity level.
# Used by `python -m monocopter.cfd3d.sweep3d list|case|collect|run --fidelity LEVEL`.
#
# A case is a hover-type state: spin rate about the CFD z axis (= Omega), coning and
# feather [deg] of Omega in the body frame (frames.omega_body); at zero coning the
# geometric angle of attack of an untwisted wing is the feather angle.
# mesh: tiny | coarse | medium | fine (plate wing, no layers) | fam1 | fam2 | fam3 (the mesh
#   family: thick wing with wall layers, every cell 1.5x smaller from one to the next;
#   cfd3d/mesh3d.py LEVELS, docs/cfd3d.md)
# revolutions: simulated time; the last average_revolutions are averaged, and the
#   mean of the window before must agree to within drift_tol (relative |F|), else
#   the case is 'unconverged'.
# max_co: Courant number at the vehicle's smallest cells moving at Omega r_max; the
#   absolute-velocity solvers take that as a fixed step (at most 1/40 revolution);
#   PIMPLE with 2 outer correctors.
# solver (per level, else the file's): rotatingFramePimpleFoam-absolute (the project's
#   solver, openfoam_cases/solvers/, for the absolute velocity in the rotating frame:
#   the discrete equations of pimpleFoam + MRF, byte-identical fields in
#   tests/test_cfd3d.py, with Omega(t) possible), pimpleFoam-MRF (stock pimpleFoam, MRF
#   over every cell), rotatingFramePimpleFoam (the project's, relative velocity, Omega(t)
#   with the Euler term) or SRFPimpleFoam (stock, relative velocity); the same equations
#   at constant RPM.  The relative-velocity forms drift on these meshes (docs/cfd3d.md).
# pivot_r_m: spin axis through this reference-frame point instead of the CM; the
#   flat-wing rotates about the samarai's CM axis (docs/cfd3d.md), not its own mid-span.
solver: rotatingFramePimpleFoam-absolute
fidelities:
  quick:            # a check that the whole chain works, on the tiny mesh (~2k cells): NOT resolved
    mesh: tiny
    revolutions: 6
    average_revolutions: 1
    drift_tol: 0.02
    max_co: 0.9
    nprocs: 2
    sweeps:
      rpm:          # seed Fig. 6: lift vs RPM at a fixed small angle of attack
        vehicle: samarai
        coning_deg: 0
        feather_deg: 5
        rpm: [100, 200, 400, 700, 1000, 1500]
      feather:      # seed Fig. 7: forces and moments vs feather at 600 RPM
        vehicle: samarai
        rpm: 600
        coning_deg: 0
        feather_deg: [-40, -30, -20, -10, 0, 10, 20]
      flat_rpm:     # the seed's wing-only geometry (Figs. 4-5), spun about the samarai's axis
        vehicle: flat-wing
        pivot_r_m: [0.00219, 0.05445, -0.00074]
        coning_deg: 0
        feather_deg: 5
        rpm: [100, 200, 400, 700, 1000, 1500]
  coarse:           # a mesh check between quick and default: coarse mesh (~21k cells), a subset of states
    solver: pimpleFoam-MRF   # what the shipped cfd3d_coarse table ran
    mesh: coarse
    revolutions: 6
    average_revolutions: 1
    drift_tol: 0.02
    max_co: 0.9
    nprocs: 1
    sweeps:
      rpm:
        vehicle: samarai
        coning_deg: 0
        feather_deg: 5
        rpm: [200, 400, 700, 1000]
      feather:
        vehicle: samarai
        rpm: 600
        coning_deg: 0
        feather_deg: [-30, -10, 0, 10, 20]
  default:          # the family's coarsest level (fam1, ~62k cells), at Courant 2.7: at 600 RPM,
                    # feather 5 deg each revolution's mean lift agrees with Courant 0.9's to
                    # 0.2 % (docs/cfd3d.md "Time step"), at a third of the cost: ~190 steps per
                    # revolution, ~700 CPU s a case, so the 13 states take ~1.5 h on 2 cores;
                    # the paper level has the full sweeps at Courant 0.7.
    mesh: fam1
    revolutions: 8
    average_revolutions: 1
    drift_tol: 0.02
    max_co: 2.7
    nprocs: 2
    # Each state is solved steady first (SIMPLE, cfd3d/steady3d.py): at 600 RPM, feather 5 deg
    # on fam1 its lift settles by ~600 iterations to within 0.25 % of the 8-revolution
    # transient's; at 20 deg it creeps (0.6 % from iterations 700-1100 to 1100-1500), hence 2,500
    # iterations (~500 CPU s, against 692 for the transient); a state whose loads do not settle (drift or swing over
    # these tolerances) runs the transient above instead, and its row says which ran.
    # checked every 250 iterations, a state that has settled at two checks in a row stops there:
    # on the first fam1 states that saves ~40 % at 0.05-0.3 % from the 2,500-iteration value
    steady: {iterations: 2500, window: 100, average_windows: 4, drift_tol: 0.005, range_tol: 0.02, check_every: 250}
    # where SIMPLE does not settle the transient starts from its flow, for 4 revolutions: at 600 RPM,
    # 20 deg it is periodic by revolution 3-4 (drift 0.04 %, Fz 0.3894 N), where the 8 revolutions
    # from rest still fall 1 % per revolution (0.4033 N at 8; docs/cfd3d.md)
    revolutions_from_steady: 4
    sweeps:
      rpm:
        vehicle: samarai
        coning_deg: 0
        feather_deg: 5
        rpm: [100, 200, 400, 600, 1000, 1500]
      feather:
        vehicle: samarai
        rpm: 600
        coning_deg: 0
        feather_deg: [-40, -30, -20, -10, 0, 10, 20]
  gci:              # the GCI anchors on the family's finer levels, run with --mesh fam2|fam3 (the
                    # `gci` block below): the default level's settings, but SIMPLE gets longer (on fam2
                    # at 600 RPM, feather 5 deg it still crept 0.6 % per 400 iterations at 2,500) and
                    # the transient a smaller step (fam2 diverged at Courant 2.7; docs/cfd3d.md)
    mesh: fam2
    revolutions: 8
    average_revolutions: 1
    drift_tol: 0.02
    max_co: 1.35
    nprocs: 2
    steady: {iterations: 6000, window: 100, average_windows: 4, drift_tol: 0.005, range_tol: 0.02, check_every: 250}
    revolutions_from_steady: 4   # an unsettled SIMPLE solve starts the transient (the steadystart check below)
    sweeps:
      anchors:
        vehicle: samarai
        rpm: 600
        coning_deg: 0
        feather_deg: [5, 20]
  steadystart:      # the check of revolutions_from_steady: the default level at 600 RPM, feather 20 deg
                    # with its transient started from the SIMPLE flow for 4 revolutions, against 8
                    # revolutions from rest (tables/cfd3d/method_study/); SIMPLE's drift_tol is set
                    # tight so that the transient runs (at 2,500 iterations SIMPLE passes 0.5 % there:
                    # 0.39 %, Fz 0.3835 N)
    mesh: fam1
    revolutions: 8
    average_revolutions: 1
    drift_tol: 0.02
    max_co: 2.7
    nprocs: 1
    steady: {iterations: 2500, window: 100, average_windows: 4, drift_tol: 0.001, range_tol: 0.02, check_every: 250}
    revolutions_from_steady: 4
    sweeps:
      feather:
        vehicle: samarai
        rpm: 600
        coning_deg: 0
        feather_deg: [20]
  paper:            # the family's finest level, long runs (cluster)
    mesh: fam3
    revolutions: 12
    average_revolutions: 2
    drift_tol: 0.01
    max_co: 0.7
    nprocs: 16
    sweeps:
      rpm:
        vehicle: samarai
        coning_deg: 0
        feather_deg: 5
        rpm: [100, 150, 200, 300, 400, 500, 600, 700, 800, 1000, 1250, 1500]
      feather:
        vehicle: samarai
        rpm: 600
        coning_deg: 0
        feather_deg: [-45, -40, -35, -30, -27.5, -25, -22.5, -20, -15, -10, -5, 0, 5, 10, 15, 20, 30]
      flat_rpm:
        vehicle: flat-wing
        pivot_r_m: [0.00219, 0.05445, -0.00074]
        coning_deg: 0
        feather_deg: 5
        rpm: [100, 150, 200, 300, 400, 500, 600, 700, 800, 1000, 1250, 1500]
# The mesh-family GCI (python -m monocopter.cfd3d.gci_family, docs/cfd3d.md): the anchor
# states, and per level (coarse to fine) where their results are: the committed copies of the
# finished cases (tables/cfd3d_runs/, so that a fresh checkout re-makes the record), or a
# sweep3d results folder, or a force table CSV.  The finer levels' anchors run e.g. with
#   python -m monocopter.cfd3d.sweep3d case --fidelity gci --case anchors-00 --mesh fam2 --out results/cfd3d/gci/fam2
# and their result.json is copied to tables/cfd3d_runs/gci-fam2/anchors-00.json (the anchors
# are matched by state, so fam1's are the default sweep's rpm-03 and feather-06)
gci:
  anchors:
    - {vehicle: samarai, rpm: 600, coning_deg: 0, feather_deg: 5}
    - {vehicle: samarai, rpm: 600, coning_deg: 0, feather_deg: 20}
  levels:
    fam1: tables/cfd3d_runs/default
    fam2: tables/cfd3d_runs/gci-fam2
    fam3: tables/cfd3d_runs/gci-fam3
  # the banded levels (mesh3d.BAND_FAMILY) at the same anchors: each one's change against its
  # plain level is the section-mesh part of that level's uncertainty (cfd3d.uncertainty); run with
  #   python -m monocopter.cfd3d.sweep3d case --fidelity gci --case anchors-00 --mesh fam1-band --np 1 --out results/cfd3d/gci/fam1-band
  band_levels:
    fam1-band: tables/cfd3d_runs/gci-fam1-band
