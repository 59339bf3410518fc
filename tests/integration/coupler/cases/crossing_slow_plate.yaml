# Issue 12: the plate of crossing_fast_plate.yaml driven down at 0.25 m/s (its dynamic pressure 31 Pa)
# into the layer, with a contact layer sized for 1000 Pa (n = 12, gap 0.75 dp): it enters the water 5 cm
# by 0.2 s, pushing the water aside, and no particle may pass through it (particles_through_structure = 0).
name: crossing_slow_plate
dimension: 2
gravity: [0, -9.81]
time:
  end: 0.2
  output_interval: 0.01
fluid:
  density: 1000
  sound_speed: 20
numerics:
  particle_spacing: 0.01
geometry:
  domain: {min: [-0.05, -0.05], max: [0.45, 0.3]}
  fluid:
    - box: {min: [0, 0], max: [0.4, 0.1]}
  walls:
    - tank: {min: [0, 0], max: [0.4, 0.25], layers: 3}
checks:
  density_band: 0.9        # the plate pushes the layer hard: the run is about crossings, not accuracy
contact:
  exponent: 12
  dp_avg: 0.01
  gap: 0.75
  design_pressure: 1000
structure:
  backend: fe
  case: crossing_slow_plate_structure
  time: {max_step: 1.0e-4}
  parts:
    - name: plate
      type: rigid
      shape:
        polygon: {points: [[0.1, 0.11], [0.3, 0.11], [0.3, 0.12], [0.1, 0.12]], node_spacing: 0.005}
      mass: 1.0
      prescribed_velocity: {value: [0, -0.25]}
coupling:
  n_sub: auto
  window_timeout_s: 60
