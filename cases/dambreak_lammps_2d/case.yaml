# Speed benchmark (issue 15): the 2D dam break of LAMMPS's SPH example set-up, a water column
# 0.146 x 0.292 m at one end of a 0.584 m tank, dx = 2 mm, c0 = 30 m/s, kernel support 2.6 dx
# (h = 1.3 dx), 0.3 s, with delta-SPH. No reference is compared; see README.md.
name: dambreak_lammps_2d
dimension: 2
time:
  end: 0.3
  output_interval: 0.01
  fields_interval: 0.3
  restart_interval: 0.3
fluid:
  density: 1000
  sound_speed: 30.0
  gravity: [0, -9.81]
  artificial_viscosity: 0.02
  density_diffusion: 0.1
numerics:
  kernel: cubic_spline
  particle_spacing: 0.002
  h_over_dp: 1.3
  cfl: 0.2
  wall_viscosity: 1.0
geometry:
  domain: {min: [-0.02, -0.02], max: [0.61, 0.6]}
  fluid:
    - box: {min: [0, 0], max: [0.146, 0.292]}
  walls:
    - tank: {min: [0, 0], max: [0.584, 0.45], layers: 3, open_top: true}
