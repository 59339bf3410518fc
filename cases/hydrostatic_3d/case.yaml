# Water at rest in a square tank (3D): pressure against depth vs. the compressible hydrostatic
# profile of the Tait EOS (FORMULAS.md 1). See README.md.
name: hydrostatic_3d
dimension: 3
time:
  end: 1.5
  output_interval: 0.02
  fields_interval: 0.5
  restart_interval: 0.5
fluid:
  density: 1000
  sound_speed: 17.16     # 10 sqrt(g H)
  gravity: [0, 0, -9.81]
  artificial_viscosity: 0.02
  density_diffusion: 0.1
numerics:
  kernel: cubic_spline
  particle_spacing: 0.02
  h_over_dp: 1.3
  cfl: 0.2
geometry:
  domain: {min: [-0.1, -0.1, -0.1], max: [0.4, 0.4, 0.5]}
  fluid:
    - box: {min: [0, 0, 0], max: [0.3, 0.3, 0.3]}
  walls:
    - tank: {min: [0, 0, 0], max: [0.3, 0.3, 0.4], layers: 3, open_top: true}
analysis:
  hydrostatic:
    l2_tolerance: 0.01
    max_tolerance: 0.02
    drift_tolerance_dp: 0.5
    average_from: 1.2
