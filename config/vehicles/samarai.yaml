# Samarai-class monocopter: the project's default vehicle.
#
# Where the numbers come from (see docs/vehicle-format.md for the schema):
# - Size: Lockheed Martin's Samarai demonstrators are single-wing vehicles
#   of roughly 20-30 cm overall span (seed, Sec. I: monocopters "typically less
#   than 20 cm in wingspan"); this wing is 24 cm from root to tip plus a 6 cm
#   disc at the root.
# - Chord and hover rate were chosen together so that at the hover rate (the
#   seed's 300-700 RPM band) the chord Reynolds number at 75 % span is
#   30,000-50,000 (seed Sec. I).  At 75 % span (y = 0.18 m in the reference
#   frame, about 0.126 m from the spin axis through the CM) the chord is
#   0.0675 m: Re = Omega r c / nu = 29,700 at the trim's 466 RPM (uncalibrated),
#   30,300 at 489 RPM (tests/test_vehicle.py checks it at hover_rpm_guess).
# - Section: a thin cambered NACA 4406 - thin, cambered sections work best at
#   Re ~ 4e4 (Mueller & DeLaurier, Annu. Rev. Fluid Mech. 2003).  Flights use
#   the shipped CFD table tables/naca4406.json (2-D laminar OpenFOAM, mesh level
#   2, Re 12,000-53,000, flaps -30..+30 deg; docs/cfd2d.md).  The design below
#   was set on the earlier table (level 0, Re 40,000 only) and re-checked on
#   this one; the figures are this table's.
# - Masses: total 27 g, the order of a Samarai-class micro-UAV: a balsa or foam
#   wing of ~ 0.35 kg/m^2 (6 g), a LiPo battery and avionics disc (14 g), a 5 g
#   coreless motor with a 3 cm propeller at the tip, a 2 g keel ballast.
# - Wing incidence 15 deg (twist_deg, relative to the reference x axis, so the
#   wing is pitched 15 deg against the disc, keel and propeller) and the keel
#   were set together with the linearised hover (flight/stability.py;
#   docs/dynamics.md "Hover stability").  What decides the stability is where
#   the outer sections work on the table's lift curve.  On the level-0 table
#   the lift curve had a laminar-separation-bubble plateau between 2 and 5 deg
#   (cl 0.42-0.53), and a design working there (the previous 10 g / 6.8 deg
#   one: 840 RPM, outer sections at 2.3-3.4 deg) had a growing precession
#   (+0.95/s).  This design trims with the outer five of 16 elements at
#   10.9-12.9 deg, on the steep branch above the bubble (cl up to 1.52, the
#   tip element lower), and every mode is damped, narrowly: least stable
#   -0.04/s uncalibrated (it was -0.24/s on the level-0 table).  The hover
#   feather is set by the inertia (eq. 16 below) far more than by the
#   incidence: more incidence mostly lowers the feather by the same amount.
# - Keel: the 2 g ballast hangs 6 cm below the wing plane (a carbon rod under
#   the disc), which puts the CM 5.5 mm below the wing and raises the hover
#   feather (its I_xz, 3 mm ahead of the CM).  It is the main stabiliser: with
#   the ballast 1 cm under the disc the hover grows at +1.74/s (on the level-0
#   table no wing mass of 6-18 g or incidence of 6.8-15 deg tried was stable
#   there: +0.10 to +1.4/s).  The window is narrow (6 g, 15 deg): the keel at
#   5 cm (+1.13/s) or the ballast 2 mm further aft (+0.35/s) is unstable; 1.5 mm
#   further forward is more stable (-0.27/s) but the feather reaches 6.3 deg,
#   the rate falls to 448 RPM (Re 27,200) and the motor runs at 90 %.
#   (Uncalibrated trims, `monocopter trim --no-calibration`; the calibrated
#   model, which flies by default, is in docs/dynamics.md.)
# - Disc tilted 30 deg relative to the reference x axis, as on the seed's vehicle
#   (Sec. II.A).  The disc sits on the far side of the spin axis, where the
#   rotation moves it trailing edge first; tilt_deg = -30 (leading edge down
#   about y) gives it a positive angle of attack there, as on the seed's
#   vehicle, whose disc becomes flat when the wing pitches up by about 25 deg
#   (seed Fig. 7; docs/frames.md on the seed's feather sign).
# - Propeller coefficients from C_T = 0.10, C_P = 0.05 for a 3 cm micro
#   propeller (UIUC propeller database class, Brandt & Selig 2011):
#   k_T = C_T rho D^4 / (4 pi^2), k_Q = C_P rho D^5 / (8 pi^3).  Its spinning
#   parts (a 0.1 g propeller, m r^2 / 3, plus the motor's rotor) are 1e-8 kg m^2.
#   In hover (uncalibrated) it runs at 48,500 RPM (5075 rad/s, 85 % of
#   max_speed): the section drag leaves the motor little margin, and that,
#   with the stability, bounds the design.
# - The inertia-only feather estimate (seed eq. 16) is +4.3 deg, near the
#   seed's magnitude (its sign convention is opposite to ours: docs/frames.md);
#   the trimmed feather is +4.2 deg (uncalibrated).
name: samarai
description: Samarai-class monocopter, 24 cm wing, NACA 4406 at 15 deg incidence, 30 deg disc tilt, keel ballast, tip propeller
hover_rpm_guess: 489
air:
  density: 1.225              # kg/m^3, ISA sea level
  kinematic_viscosity: 1.46e-5  # m^2/s, ISA sea level (15 degC)
wing:
  mass: 0.006                 # kg
  stations:                   # reference frame: origin at the root quarter chord, y root -> tip
    y:          [0.000, 0.080, 0.160, 0.240]   # m
    chord:      [0.080, 0.075, 0.070, 0.065]   # m
    twist_deg:  [15.0, 15.0, 15.0, 15.0]           # deg, positive leading edge up (incidence)
    section:    [naca4406, naca4406, naca4406, naca4406]
  flap:
    y_start: 0.120            # m
    y_end: 0.220              # m
    chord_fraction: 0.25
    max_deflection_deg: 30
    mass: 0.0004              # kg, part of the wing mass
disc:
  mass: 0.014                 # kg
  radius: 0.030               # m
  thickness: 0.010            # m
  center: [0.010, -0.025, 0.0]  # m
  tilt_deg: -30               # deg, about y relative to the wing root (seed Sec. II.A; see header)
  drag_coefficient: 1.17      # flat disc normal to the flow (Hoerner, Fluid-Dynamic Drag, 1965)
propeller:
  mass: 0.005                 # kg, motor + propeller
  position: [-0.030, 0.235, 0.0]  # m, hub ahead of the tip leading edge
  thrust_axis: [-1.0, 0.0, 0.0]   # pushes the wing leading edge first (x is aft)
  radius: 0.015               # m
  rotor_inertia: 1.0e-8       # kg m^2, 0.1 g propeller plus motor rotor
  spin: 1
  thrust_coefficient: 2.5e-9  # N s^2
  torque_coefficient: 6.0e-12 # N m s^2
  max_speed: 6000.0           # rad/s
point_masses:
  - name: ballast
    mass: 0.002
    position: [0.003, -0.025, -0.060]  # m, on a 6 cm keel below the disc (see header)
