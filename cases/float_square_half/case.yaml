# Campbell & Vignjevic 4.1: a 10 cm square float of half the water's density (2D). Coupled dynamic
# relaxation with rotation prevented, then released: it rotates and settles at 45 degrees. See README.md.
name: float_square_half
dimension: 2
gravity: [0, -9.81]       # shared by the fluid and the structure
time:
  end: 40.0
  output_interval: 0.02
  fields_interval: 0.1
fluid:
  density: 1000
  sound_speed: 24.3        # 10 sqrt(2 g H), H = 0.3 m
numerics:
  particle_spacing: 0.005  # a / 20
geometry:
  domain: {min: [-0.05, -0.05], max: [0.65, 0.6]}
  fluid:
    - difference:
        - box: {min: [0, 0], max: [0.6, 0.3]}
        - box: {min: [0.25, 0.25], max: [0.35, 0.35]}
  walls:
    - tank: {min: [0, 0], max: [0.6, 0.45], layers: 3}
relaxation:
  damping: 5              # [1/s], fluid damping during the coupled relaxation (validated at 5; stated as 10 before the damping fix)
contact:
  # K from the contact layer (contact.gap), as for the other floats: a particle next to a flat wall is
  # held 0.75 dp from it at the mean hydrostatic pressure on the wetted faces at 45 deg,
  # rho g (a / sqrt 2) / 2 = 347 Pa (the gap was set once on the quarter float's flat draft against
  # Archimedes; docs/notes/issue-4.md). n = 12 keeps the gap within about 0.6-0.9 dp over 20 Pa-1 kPa.
  exponent: 12
  dp_avg: 0.005
  gap: 0.75
  design_pressure: 350
structure:
  backend: fe
  case: float_square_half_structure
  time: {max_step: 1.0e-4}    # dimension, gravity, time.end and output_interval from the top
  parts:
    - name: float
      type: rigid
      shape:
        # nodes at dp/4: with n = 12 a wall of nodes at dp/2 is bumpy (docs/notes/issue-4.md)
        polygon: {points: [[0.25, 0.25], [0.35, 0.25], [0.35, 0.35], [0.25, 0.35]], node_spacing: 0.00125}
      mass: 5.0              # 0.5 x 1000 kg/m^3 x 0.01 m^2 (per metre of width)
      constraints:
        - {dofs: [rz], phase: relaxation}
  probes:
    - {name: angle, body: float, quantity: angle}
    - {name: angular_velocity, body: float, quantity: angular_velocity}
    - {name: y_cg, body: float, quantity: position, component: y}
  metrics:
    - {name: final_angle_deg, probe: angle, kind: final_magnitude, reference: 45.0, tolerance: 2.0, unit: deg,
       note: "stable tilt of a square of density ratio 0.5 (FORMULAS.md 5.1; Campbell & Vignjevic 4.1)"}
    - {name: final_angular_velocity, probe: angular_velocity, kind: final_magnitude, reference: 0.0, tolerance: 0.0573, unit: deg/s,
       note: "residual angular velocity below 1e-3 rad/s"}
coupling:
  n_sub: auto
  relaxation: {duration: 0.5, constraints: no_rotation}
  window_timeout_s: 120
