# Issue 12: the Scolan (2004) hydroelastic benchmark: a symmetric aluminium wedge of 10 deg deadrise, half-span
# 0.6 m (0.609 m panels), 4 cm thick, entering calm water at a constant 30 m/s (2D, coupled SPH + FE beams).
# Both panels' outer ends are driven at 30 m/s (clamped: no rotation), the keel joins the two panels and is
# free, as in the SPH-shell set-up of the published comparisons (README.md). Checked against the analytical
# curves of ../shared/reference-data/wedge_elastic_10deg/ (copied here): the deflection of the middle of the
# right panel relative to the rigid motion, w_B(t), within 15 % to 2.2 ms (the whole panel wet), and the
# keel pressure's mean within 20 %; scripts/wedge_elastic_analysis.py draws both against the published SPH-FEM
# results.
name: wedge_elastic_10deg_2d
dimension: 2
gravity: [0, -9.81]
time:
  end: 0.0024
  output_interval: 0.00002
  fields_interval: 0.0002
fluid:
  density: 1000
  sound_speed: 300         # 10 x the entry speed, as the published SPH-shell runs (SPHinXsys); the references 1500
numerics:
  particle_spacing: 0.01
geometry:
  # 2 m x 0.7 m of water: the pressure wave (300 m/s) reaches the floor at 2.3 ms and is back at the wedge after
  # 4.7 ms, the side walls after 3.3 ms: the end of the check (2.2 ms) sees neither.
  domain: {min: [-1.05, -0.05], max: [1.05, 1.0]}
  fluid:
    - box: {min: [-1.0, 0], max: [1.0, 0.7]}
  walls:
    - tank: {min: [-1.0, 0], max: [1.0, 0.95], layers: 3}
checks:
  structure_crossing: fatal
  density_band: 0.9        # the entry compresses the water under the keel by up to rho V / c = 10 %
contact:
  # the particles next to the wedge held 0.75 dp from its nodes at the mean Wagner pressure on the wetted
  # part of the rigid wedge, (pi/2) rho V dc/dt = 12.6 MPa
  exponent: 12
  dp_avg: 0.01
  gap: 0.75
  design_pressure: 12.6e6
structure:
  backend: fe
  case: wedge_elastic_10deg_2d_structure
  materials:
    aluminium: {type: elastic, density: 2700.0, youngs_modulus: 67.5e9, poisson_ratio: 0.34}
  parts:
    # keel at 0.7 + dp/4 / cos(beta): the fluid's boundary lies dp/4 outside the nodes, so the wedge as the
    # water sees it touches the free surface (y = 0.7) at t = 0. 122 elements per panel: 5 mm = dp/2.
    - {name: left, type: beam, material: aluminium, thickness: 0.04, contact: true,
       line: {from: [-0.6, 0.80833475], to: [0.0, 0.70253857], elements: 122}}
    - {name: right, type: beam, material: aluminium, thickness: 0.04, contact: true,
       line: {from: [0.0, 0.70253857], to: [0.6, 0.80833475], elements: 122}}
  boundary:
    - {at: [-0.6, 0.80833475], fix: [x, y, rz], velocity: [0, -30]}
    - {at: [0.6, 0.80833475], fix: [x, y, rz], velocity: [0, -30]}
  initial_velocities:
    - {box: {min: [-1, 0], max: [1, 1]}, velocity: [0, -30]}
  probes:
    # B: the middle of the right panel (x = 0.3 m); A: the keel
    - {name: b_ux, node: {at: [0.3, 0.75543666], nearest: true}, quantity: displacement, component: x}
    - {name: b_uy, node: {at: [0.3, 0.75543666], nearest: true}, quantity: displacement, component: y}
    - {name: keel_uy, node: {at: [0.0, 0.70253857]}, quantity: displacement, component: y}
    - {name: keel_fy, node: {at: [0.0, 0.70253857]}, quantity: interface_force, component: y}
coupling:
  n_sub: auto
  window_timeout_s: 120
