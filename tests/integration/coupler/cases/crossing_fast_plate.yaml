# Issue 12: a thin rigid plate (0.2 m x 0.01 m) driven down at 8 m/s into a 0.1 m water layer whose contact
# layer is sized for 100 Pa: the dynamic pressure rho V^2 / 2 = 32 kPa is 300 times what the layer holds,
# so the plate goes through the water and particles pass through it (particles_through_structure > 0).
# test_structure_crossing.cpp runs it as is (count) and with checks.structure_crossing: fatal.
name: crossing_fast_plate
dimension: 2
gravity: [0, -9.81]
time:
  end: 0.02
  output_interval: 0.002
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
  exponent: 4
  dp_avg: 0.01
  gap: 0.75
  design_pressure: 100
structure:
  backend: fe
  case: crossing_fast_plate_structure
  time: {max_step: 1.0e-4}
  parts:
    - name: plate
      type: rigid
      shape:
        polygon: {points: [[0.1, 0.11], [0.3, 0.11], [0.3, 0.12], [0.1, 0.12]], node_spacing: 0.005}
      mass: 1.0
      prescribed_velocity: {value: [0, -8]}
coupling:
  n_sub: auto
  window_timeout_s: 60
