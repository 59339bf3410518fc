# Water at rest in a tank (2D): pressure against depth vs. the compressible hydrostatic profile of the
# Tait EOS (FORMULAS.md 1), and the free-surface level over 5 s. See README.md.
name: hydrostatic_2d
dimension: 2
time:
  end: 5.0
  output_interval: 0.02
  fields_interval: 0.5
  restart_interval: 1.0
fluid:
  density: 1000
  sound_speed: 22.15     # 10 sqrt(g H)
  gravity: [0, -9.81]
  artificial_viscosity: 0.02
  density_diffusion: 0.1
numerics:
  kernel: cubic_spline
  particle_spacing: 0.02
  h_over_dp: 1.3
  cfl: 0.2
geometry:
  domain: {min: [-0.1, -0.1], max: [1.1, 0.8]}
  fluid:
    - box: {min: [0, 0], max: [1.0, 0.5]}
  walls:
    - tank: {min: [0, 0], max: [1.0, 0.7], layers: 3, open_top: true}
      name: tank
analysis:
  hydrostatic:
    l2_tolerance: 0.01
    max_tolerance: 0.02
    drift_tolerance_dp: 0.5
    average_from: 4.0
    probe_l2_tolerance: 0.01   # probe_pressure_l2_error: the three pressure probes against the same profile
# Pressure at three depths below the initial surface (y = 0.5 m) in the middle of the tank, and the
# vertical force of the water on the tank, which must carry its weight (FORMULAS.md 1).
probes:
  - {name: p_d0.1, type: pressure, position: [0.5, 0.4]}
  - {name: p_d0.25, type: pressure, position: [0.5, 0.25]}
  - {name: p_d0.4, type: pressure, position: [0.5, 0.1]}
  - {name: tank_force_y, type: force, wall: tank, component: y}
