# A rigid symmetric wedge of deadrise 20 deg driven into calm water at a constant 2 m/s (2D, coupled SPH +
# FE rigid body with a prescribed velocity). Checked against the closed forms of FORMULAS.md 4a
# (../shared/reference-data/wedge_rigid_theory/): the vertical force coefficient F / (rho V^3 t) between
# von Karman (23.7) and Wagner (58.5), closer to Wagner, and the wetted half-width c(t) (the spray root,
# where the pressure on the wedge peaks) within 10 % of Wagner's c = (pi/2) V t / tan(beta).
# scripts/wedge_entry_analysis.py computes both and draws them; see README.md.
name: wedge_constant_speed_2d
dimension: 2
gravity: [0, -9.81]
time:
  end: 0.04
  output_interval: 0.0005
  fields_interval: 0.0005  # every output time: the half-width is measured in every field frame (61 in 0.01-0.04 s; docs/notes/issue-12.md)
fluid:
  density: 1000
  sound_speed: 90          # about 10 x the spray root's speed, (pi/2) V / tan(beta) = 8.6 m/s
numerics:
  particle_spacing: 0.01
geometry:
  domain: {min: [-0.85, -0.05], max: [0.85, 0.9]}
  fluid:
    - box: {min: [-0.8, 0], max: [0.8, 0.5]}
  walls:
    - tank: {min: [-0.8, 0], max: [0.8, 0.8], layers: 3}
checks:
  structure_crossing: fatal  # a particle through the wedge would void the force: stop and say where
contact:
  # the particles next to the wedge are held 0.75 dp from its nodes at the mean Wagner pressure on the
  # wetted part, F / (2c) = 6.8 rho V^2 = 27 kPa
  exponent: 12
  dp_avg: 0.01
  gap: 0.75
  design_pressure: 27000
structure:
  backend: fe
  case: wedge_constant_speed_2d_structure
  time: {max_step: 1.0e-4}
  parts:
    - name: wedge
      type: rigid
      # keel at 0.5 + dp/4 / cos(beta): the fluid's boundary lies dp/4 outside the nodes (the gap 0.75 dp less
      # the particle's half-spacing), so the wedge as the water sees it touches the free surface (y = 0.5) at
      # t = 0. Half-beam 0.45 m: the wetted half-width reaches 0.35 m at the end.
      shape:
        polygon: {points: [[0.0, 0.50266044], [0.45, 0.66644705], [-0.45, 0.66644705]], node_spacing: 0.0025}
      mass: 10.0
      prescribed_velocity: {value: [0, -2]}
coupling:
  n_sub: auto
  window_timeout_s: 60
