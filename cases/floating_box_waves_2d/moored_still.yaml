# floating_box_waves_2d, moored part: the 0.1 m box of half the water's density on two mooring lines, in still
# water. Coupled dynamic relaxation (fluid, body and lines together, rotation held), then 0.5 s free: the
# fairlead pretension against the elastic catenary (Irvine 1981, FORMULAS.md 8c) at the fairleads where the run
# put them, and the draft against Archimedes with the lines' vertical pull. Coarse (dp 1 cm, draft 5 dp) for
# the default suite; scripts/moored_body_analysis.py computes both references. See README.md.
name: floating_box_moored_still
dimension: 2
gravity: [0, -9.81]
time:
  end: 0.5
  output_interval: 0.01
  fields_interval: 0.1
fluid:
  density: 1000
  sound_speed: 17.2        # 10 sqrt(g h), h = 0.3 m
numerics:
  particle_spacing: 0.01   # B / 10
geometry:
  domain: {min: [-0.05, -0.05], max: [0.65, 0.5]}
  fluid:
    - difference:
        - box: {min: [0, 0], max: [0.6, 0.3]}
        - box: {min: [0.25, 0.25], max: [0.35, 0.35]}
  walls:
    - tank: {min: [0, 0], max: [0.6, 0.45], layers: 3}
probes:
  # the water level away from the body (draft_error)
  - {name: level, type: wave_gauge, position: [0.08], z_min: 0.0, z_max: 0.45, still_water_level: 0.3, interval: 0.01}
relaxation:
  damping: 5              # [1/s], fluid damping during the coupled relaxation (validated at 5; stated as 10 before the damping fix)
contact:
  # the floats' contact layer (cases/float_*: gap 0.75 dp, n = 12, calibrated once on a flat draft,
  # docs/notes/issue-4.md); mean hydrostatic pressure on the wetted faces at draft 52 mm: ~380 Pa
  exponent: 12
  dp_avg: 0.01
  gap: 0.75
  design_pressure: 380
structure:
  backend: fe
  case: floating_box_moored_still_structure
  time: {max_step: 1.0e-4}
  materials:
    # a light chain per metre of the 2D section: w = rho A g = 2.0 N/m (submerged), EA = 1e3 N
    line: {type: elastic, density: 203.874, youngs_modulus: 1.0e6}
  parts:
    - name: box
      type: rigid
      shape:
        polygon: {points: [[0.25, 0.25], [0.35, 0.25], [0.35, 0.35], [0.25, 0.35]], node_spacing: 0.0025}
      mass: 5.0              # 0.5 x 1000 x 0.01 m^2 (per metre of width): free draft 50 mm
      constraints:
        - {dofs: [rz], phase: relaxation}
    # lines from seabed anchors to the box's lower corners (fairleads), 1.2 m long, 120 trusses each; they run
    # through and beyond the tank (FE only: cable nodes are never sent to the water)
    - {name: line_left, type: cable, material: line, area: 1.0e-3,
       line: {from: [-0.846, 0.0], to: [0.25, 0.25], elements: 120, length: 1.2}}
    - {name: line_right, type: cable, material: line, area: 1.0e-3,
       line: {from: [1.446, 0.0], to: [0.35, 0.25], elements: 120, length: 1.2}}
  boundary:
    - {at: [-0.846, 0.0], fix: [x, y]}
    - {at: [1.446, 0.0], fix: [x, y]}
  seabed: {level: 0.0}      # the tank's floor; frictionless (the catenary's seabed)
  probes:
    - {name: line_left.fairlead_tension, cable: line_left, quantity: tension, end: to, component: magnitude}
    - {name: line_right.fairlead_tension, cable: line_right, quantity: tension, end: to, component: magnitude}
    - {name: line_left.anchor_tension, cable: line_left, quantity: tension, end: from, component: magnitude}
    - {name: line_right.anchor_tension, cable: line_right, quantity: tension, end: from, component: magnitude}
    - {name: line_left.touchdown_x, cable: line_left, quantity: touchdown, component: x}
    - {name: line_right.touchdown_x, cable: line_right, quantity: touchdown, component: x}
coupling:
  n_sub: auto
  relaxation: {duration: 3.0, constraints: no_rotation}
  window_timeout_s: 120
