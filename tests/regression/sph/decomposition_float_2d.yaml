# A small coupled case for the SPH decomposed over MPI ranks (issue 15, sph_rank_decomposition_coupled_*):
# cases/float_square_half at dp = 1 cm (1,700 fluid particles), a 5 ms coupled relaxation and 30 ms of the
# released float, interface nodes at dp/4 on the float, whose faces the slab faces of 2 and 4 ranks cross.
# Used by scripts/check_coupled_rank_decomposition.py, which sets `interface:` for the boundary-particle run.
name: decomposition_float_2d
dimension: 2
gravity: [0, -9.81]
time:
  end: 0.03
  output_interval: 0.005
  fields_interval: 0.01
  restart_interval: 0.015
fluid:
  density: 1000
  sound_speed: 24.3
numerics:
  particle_spacing: 0.01
geometry:
  domain: {min: [-0.05, -0.05], max: [0.65, 0.6]}
  fluid:
    - difference:
        - box: {min: [0, 0], max: [0.6, 0.3]}
        - box: {min: [0.25, 0.25], max: [0.35, 0.35]}
  walls:
    - tank: {min: [0, 0], max: [0.6, 0.45], layers: 3}
relaxation:
  damping: 5
contact:
  exponent: 12
  dp_avg: 0.01
  gap: 0.75
  design_pressure: 350
structure:
  backend: fe
  case: decomposition_float_2d_structure
  time: {max_step: 1.0e-4}
  parts:
    - name: float
      type: rigid
      shape:
        polygon: {points: [[0.25, 0.25], [0.35, 0.25], [0.35, 0.35], [0.25, 0.35]], node_spacing: 0.0025}
      mass: 5.0
      constraints:
        - {dofs: [rz], phase: relaxation}
  probes:
    - {name: angle, body: float, quantity: angle}
    - {name: y_cg, body: float, quantity: position, component: y}
coupling:
  n_sub: auto
  relaxation: {duration: 0.005, constraints: no_rotation}
  window_timeout_s: 60
