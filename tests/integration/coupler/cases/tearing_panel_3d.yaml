# Issue 12: a torn skin lets the water through. A soft, brittle square shell panel (0.2 m, 1 mm, J2 with
# a 1 MPa yield and erosion at 2 % plastic strain) is driven by its edges down into a water layer at
# 2 m/s. The water behind the panel's middle bows it back until its elements erode: the eroded facets
# leave the SPH's interface (their nodes' contact volume, the crossing test), water flows through the
# opening, and the run counts it (structure_crossing.particles_through_openings > 0) without failing.
name: tearing_panel_3d
dimension: 3
gravity: [0, 0, -9.81]
time:
  end: 0.06
  output_interval: 0.002
fluid:
  density: 1000
  sound_speed: 20
numerics:
  particle_spacing: 0.02
geometry:
  domain: {min: [-0.08, -0.08, -0.08], max: [0.48, 0.48, 0.4]}
  fluid:
    - box: {min: [0, 0, 0], max: [0.4, 0.4, 0.14]}
  walls:
    - tank: {min: [0, 0, 0], max: [0.4, 0.4, 0.3], layers: 3}
checks:
  density_band: 0.9        # the panel pushes the layer hard: the run is about the opening, not accuracy
  structure_crossing: count
contact:
  exponent: 12
  dp_avg: 0.02
  gap: 0.75
  design_pressure: 20000
structure:
  backend: fe
  case: tearing_panel_3d_structure
  materials:
    soft: {type: j2, density: 2700.0, youngs_modulus: 7.0e9, poisson_ratio: 0.3, yield_stress: 1.0e6,
           hardening_modulus: 1.0e6, failure_strain: 0.02}
  parts:
    - {name: panel, type: shell, material: soft, thickness: 0.001, contact: true,
       plate: {corner: [0.1, 0.1, 0.16], edge1: [0.2, 0, 0], edge2: [0, 0.2, 0], elements: [20, 20]}}
  boundary:
    - {box: {min: [0.1, 0.1, 0.16], max: [0.3, 0.1, 0.16]}, fix: [x, y, z, rx, ry, rz], velocity: [0, 0, -2]}
    - {box: {min: [0.1, 0.3, 0.16], max: [0.3, 0.3, 0.16]}, fix: [x, y, z, rx, ry, rz], velocity: [0, 0, -2]}
    - {box: {min: [0.1, 0.1, 0.16], max: [0.1, 0.3, 0.16]}, fix: [x, y, z, rx, ry, rz], velocity: [0, 0, -2]}
    - {box: {min: [0.3, 0.1, 0.16], max: [0.3, 0.3, 0.16]}, fix: [x, y, z, rx, ry, rz], velocity: [0, 0, -2]}
  initial_velocities:
    - {box: {min: [0, 0, 0], max: [0.4, 0.4, 0.3]}, velocity: [0, 0, -2]}
coupling:
  n_sub: auto
  window_timeout_s: 60
