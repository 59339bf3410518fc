# A vertical wall of interface nodes pushed at constant speed into a block of still water (2D), coupled:
# wavestrike-sph + the fake FE back end (prescribed node motion) + the coupler. See README.md.
name: wall_push_2d
dimension: 2
time:
  end: 0.3
  output_interval: 0.005
  fields_interval: 0.025
fluid:
  density: 1000
  sound_speed: 20
  gravity: [0, -9.81]
numerics:
  particle_spacing: 0.005
geometry:
  domain: {min: [-0.05, -0.05], max: [0.45, 0.4]}
  fluid:
    - box: {min: [0, 0], max: [0.3, 0.15]}
  walls:
    - tank: {min: [0, 0], max: [0.4, 0.3], layers: 3}
contact:
  # K from the contact layer: the last particle column (x = 0.2975) is held 0.75 dp from the wall at the
  # mean hydrostatic pressure on it, rho g H / 2 = 736 Pa (as for the floats; docs/notes/issue-4.md)
  exponent: 12
  dp_avg: 0.005
  gap: 0.75
  design_pressure: 736
structure:
  backend: fake
  fake:
    dim: 2
    nodes: 100
    origin: [0.30125, 0.00125]   # 0.75 dp from the last particle column: the contact layer at rest
    spacing: [0.0, 0.0025]
    velocity: [-0.3, 0.0]
    ramp: 0.1                # smooth start over 0.1 s (an impulsive one is a water hammer, rho c0 v)
    area: 0.0025             # node spacing (m^2 per metre of width); the SPH makes the volume area x dp_avg
    dt: 1.0e-4
coupling:
  n_sub: auto
  window_timeout_s: 60
