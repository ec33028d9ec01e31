# The two 2-D levels of the wall-resolution slice (docs/cfd3d.md, translating-wing check):
# config/cfd2d.yaml's `default` level with these keys, added under its `fidelity:` block of a
# copy passed as `sweep2d --config COPY case --fidelity wall-fam1 ...`.  Wall spec of the 3-D
# family at 75 % span (chord 68.75 mm): fam1 wing cell 2.34 mm = 0.034 c (n_around 2/0.034 = 60),
# first layer 0.65 mm = 0.0095 c; fam3 1.04 mm = 0.015 c (132), 0.29 mm = 0.0042 c.
fidelity:
  wall-fam1:
    sections:
    - naca4406
    solver: &id001
      simple_iterations: 1500
    run: &id002
      pimple_t_min: 10.0
      pimple_chunk: 5.0
      pimple_t_max: 20.0
      min_periods: 2
      verify_steady_t: 6.0
      wall_limit_s: 7200.0
    re:
    - 30000
    flaps_deg:
    - 0
    alphas_deg:
    - 0
    - 5
    - 10
    mesh_level: 0
    mesh:
      n_around: 60
      first_cell: 0.0095
      n_radial: 32
  wall-fam3:
    sections:
    - naca4406
    solver: *id001
    run: *id002
    re:
    - 30000
    flaps_deg:
    - 0
    alphas_deg:
    - 0
    - 5
    - 10
    mesh_level: 0
    mesh:
      n_around: 132
      first_cell: 0.0042
      n_radial: 40
