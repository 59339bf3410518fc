# Water at rest in a tank (2D), the hydrostatic_2d scene for 2 s with the right wall as its own named
# shape: the force of the water on it against the closed form (FORMULAS.md 1), per metre of wall,
#   F = integral_0^H p(d) dd = 1230.29 N/m  (Tait profile, c0 = 22.15 m/s; 1/2 rho0 g H^2 = 1226.25 N/m).
# See README.md.
name: hydrostatic_2d_wall_force
dimension: 2
time:
  end: 2.0
  output_interval: 0.02
  fields_interval: 1.0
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
    # Listed first, so that it owns its lattice points (the tank's right wall covers the same ones).
    - box: {min: [1.0, -0.06], max: [1.06, 0.7]}
      name: right_wall
    - tank: {min: [0, 0], max: [1.0, 0.7], layers: 3, open_top: true}
probes:
  - {name: right_wall_fx, type: force, wall: right_wall, component: x}
  - {name: right_wall_fy, type: force, wall: right_wall, component: y}
metrics:
  - {name: right_wall_force, probe: right_wall_fx, kind: mean, window: [1.0, 2.0], reference: 1230.29,
     relative_tolerance: 0.02, unit: N/m,
     note: "mean horizontal force of the water on the right wall over 1-2 s; closed form integral of the Tait hydrostatic pressure"}
