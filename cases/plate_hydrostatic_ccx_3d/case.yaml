# A water column 1 m x 1 m x 1 m high at rest on a clamped square aluminium plate (a = 1 m, t = 0.02 m,
# rho_s 2700, E 67.5 GPa, nu 0.3): 3D, coupled SPH + CalculiX S8R shells. Centre deflection against the
# clamped plate under a uniform load (Timoshenko & Woinowsky-Krieger, table 35): w = 0.00126 q a^4 / D,
# D = E t^3 / (12 (1 - nu^2)) = 49 450 N m, q = rho g H + rho_s g t = 10 340 Pa (the water and the plate's own
# weight, as in plate_hydrostatic_2d): w = 2.635e-4 m. The water's vertical force on the plate must be its
# weight, rho g H a^2 = 9 810 N, within 1 %. The same case as ../plate_hydrostatic_3d with the plate in
# CalculiX (plate.inp from make_deck.py: 10 x 10 S8R, which ccx expands to C3D20R) instead of wavestrike-fe's
# Belytschko-Tsay shells. See README.md.
name: plate_hydrostatic_ccx_3d
dimension: 3
gravity: [0, 0, -9.81]
time:
  end: 0.4
  output_interval: 0.0025
  fields_interval: 0.05
fluid:
  density: 1000
  sound_speed: 44.3        # 10 sqrt(2 g H), H = 1 m
numerics:
  particle_spacing: 0.05   # H / 20
geometry:
  domain: {min: [-0.2, -0.2, -0.2], max: [1.2, 1.2, 1.3]}
  fluid:
    - box: {min: [0, 0, 0], max: [1, 1, 1]}
  walls:
    # the four side walls of the column (3 layers); the plate is its floor
    - box: {min: [-0.15, -0.15, -0.15], max: [0, 1.15, 1.1]}
    - box: {min: [1, -0.15, -0.15], max: [1.15, 1.15, 1.1]}
    - box: {min: [0, -0.15, -0.15], max: [1, 0, 1.1]}
    - box: {min: [0, 1, -0.15], max: [1, 1.15, 1.1]}
contact:
  # the particles next to the plate held 0.75 dp from its nodes at rho g H = 9810 Pa
  exponent: 12
  dp_avg: 0.05
  gap: 0.75
  design_pressure: 9810
structure:
  backend: calculix
  deck: plate.inp          # CalculiX ccx 2.20: 10 x 10 S8R on z = -0.0125 m, clamped edges, gravity (make_deck.py)
  interface: WET           # every shell node (the mid-surface; no *CLOAD on them: adapters/calculix/README.md)
coupling:
  n_sub: auto
  window_timeout_s: 120
