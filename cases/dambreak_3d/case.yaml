# A 3D dam break in a closed-top-open tank: a water column 0.4 x 0.67 x 0.3 m released at one end of a
# 1.6 m tank. Used by the benchmark and for ParaView; no experimental reference is compared. See README.md.
name: dambreak_3d
dimension: 3
time:
  end: 0.6
  output_interval: 0.005
  fields_interval: 0.02
  restart_interval: 0.2
fluid:
  density: 1000
  sound_speed: 36.0      # 10 x sqrt(2 g H), H = 0.3 m
  gravity: [0, 0, -9.81]
  artificial_viscosity: 0.02
  density_diffusion: 0.1
numerics:
  kernel: cubic_spline
  particle_spacing: 0.02
  h_over_dp: 1.3
  cfl: 0.2
geometry:
  domain: {min: [-0.1, -0.1, -0.1], max: [1.7, 0.77, 0.8]}
  fluid:
    - box: {min: [0, 0, 0], max: [0.4, 0.67, 0.3]}
  walls:
    - tank: {min: [0, 0, 0], max: [1.6, 0.67, 0.5], layers: 3, open_top: true}
