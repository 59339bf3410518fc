# The coarse spacing of plate_hydrostatic_2d (case.yaml, dp = 0.02 m): dp = 0.04 m, 50 beam elements (dp/2).
# Fourey, Hermange, Le Touze & Oger (2017), hydrostatic test: a water column 1 m wide and 2 m high at rest on
# a clamped-clamped aluminium strip 1 m long and 0.05 m thick (rho_s 2700, E 67.5 GPa, nu 0.3), 2D, coupled
# SPH + FE beam. Static mid-span deflection 7.06e-5 m: the clamped-clamped beam under the uniform load of
# the water and the strip's own weight, q = rho g H + rho_s g t = 20944 Pa, w = q L^4 / (384 E' I) with the
# plate's plane-strain modulus E' = E / (1 - nu^2) (README.md). See README.md.
name: plate_hydrostatic_2d_dp0.04
dimension: 2
gravity: [0, -9.81]
time:
  end: 0.5
  output_interval: 0.0025
  fields_interval: 0.05
fluid:
  density: 1000
  sound_speed: 62.6        # 10 sqrt(2 g H), H = 2 m
numerics:
  particle_spacing: 0.04   # H / 50 (case.yaml: H / 100)
geometry:
  domain: {min: [-0.2, -0.2], max: [1.2, 2.3]}
  fluid:
    - box: {min: [0, 0], max: [1, 2]}
  walls:
    # the side walls of the column; the strip is its floor (no wall particles under it)
    - box: {min: [-0.12, -0.12], max: [0, 2.2]}
    - box: {min: [1, -0.12], max: [1.12, 2.2]}
contact:
  # K from the contact layer (docs/notes/issue-4.md): the particles next to the strip are held 0.75 dp from
  # its nodes at the hydrostatic pressure there, rho g H = 19620 Pa
  exponent: 12
  dp_avg: 0.04
  gap: 0.75
  design_pressure: 19620
structure:
  backend: fe
  case: plate_hydrostatic_2d_structure
  materials:
    aluminium: {type: elastic, density: 2700.0, youngs_modulus: 67.5e9, poisson_ratio: 0.3}
  parts:
    - name: strip
      type: beam
      material: aluminium
      # nodes dp/4 below the wetted face y = 0: the first particle row (y = dp/2) starts at the contact gap
      # 0.75 dp, the fluid's boundary (dp/2 below that row) on the face, as next to the walls' particles.
      # 50 elements: node spacing dp/2
      line: {from: [0.0, -0.01], to: [1.0, -0.01], elements: 50}
      thickness: 0.05
      plane_strain: true   # the strip is a plate across the tank's width, in cylindrical bending
      contact: true
  boundary:
    - {at: [0.0, -0.01], fix: [x, y, rz]}
    - {at: [1.0, -0.01], fix: [x, y, rz]}
  probes:
    - {name: midspan_uy, node: {at: [0.5, -0.01]}, quantity: displacement, component: y}
  metrics:
    - {name: midspan_deflection, probe: midspan_uy, kind: mean, window: [0.25, 0.5], reference: -7.06e-5,
       relative_tolerance: 0.05, unit: m,
       note: "mean mid-span deflection over 0.25-0.5 s against the clamped-clamped plate, 7.06e-5 m (Fourey et al. 2017)"}
  plots:
    - file: midspan_deflection.png
      title: "plate_hydrostatic_2d: mid-span deflection against the static plate solution (Fourey et al. 2017)"
      ylabel: "mid-span displacement uy [m]"
      probes: [midspan_uy]
      references:
        - {file: static_deflection.csv, label: "static plate solution q L^4 / (384 E' I)", style: dashed}
coupling:
  n_sub: auto
  window_timeout_s: 60
