# Campbell & Vignjevic 4.2: a 10 cm x 5 cm rectangular float of half the water's density (2D), long axis
# vertical at the start. Coupled dynamic relaxation with rotation prevented, then released: it falls over
# and settles with its long axis horizontal (90 deg from the start; FORMULAS.md 5.1). See README.md.
name: float_rectangle
dimension: 2
gravity: [0, -9.81]       # shared by the fluid and the structure
time:
  end: 20.0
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
        # the float, centred on the still-water line (its draft upright), tilted 5 deg (a perturbation:
        # upright is unstable, and a start from round-off would only take longer)
        - polygon: {points: [[0.2794529, 0.2480114], [0.3292627, 0.2523692], [0.3205471, 0.3519886], [0.2707373, 0.3476308]]}
  walls:
    - tank: {min: [0, 0], max: [0.6, 0.45], layers: 3}
relaxation:
  damping: 5              # [1/s], fluid damping during the coupled relaxation (validated at 5; stated as 10 before the damping fix)
contact:
  # K from the contact layer (contact.gap): a particle next to a flat wall is held 0.75 dp from it at
  # the mean hydrostatic pressure on the wetted faces. The gap was set once, on the flat relaxed draft of
  # this float against Archimedes (0.5 dp: 16 % too deep; 0.75 dp: -1.8 %; docs/notes/issue-4.md), and
  # is used unchanged for every float and for the rising cylinder. n = 12 keeps the gap within
  # 0.61-0.92 dp from 20 Pa to 1 kPa; particles would pass the wall only above 36x design_pressure.
  exponent: 12
  dp_avg: 0.005
  gap: 0.75
  design_pressure: 200      # long axis horizontal, draft 25 mm: 204 Pa mean on the wetted faces
# The one difference from case.yaml: the structure is in the fluid's sums as boundary particles
# (sph/include/wavestrike/sph/boundary_particles.hpp; issue 11) instead of the contact potential.
interface: boundary_particles
structure:
  backend: fe
  case: float_rectangle_structure
  time: {max_step: 1.0e-4}    # dimension, gravity, time.end and output_interval from the top
  parts:
    - name: float
      type: rigid
      shape:
        # nodes at dp/4: with n = 12 a wall of nodes at dp/2 is bumpy (tangential force 2.5 % of the
        # normal one, which pins a slowly rolling float short of its equilibrium); at dp/4, 4e-7
        polygon: {points: [[0.2794529, 0.2480114], [0.3292627, 0.2523692], [0.3205471, 0.3519886], [0.2707373, 0.3476308]], node_spacing: 0.00125}
      mass: 2.5              # 0.5 x 1000 kg/m^3 x 0.005 m^2 (per metre of width)
      constraints:
        - {dofs: [rz], phase: relaxation}
  probes:
    - {name: angle, body: float, quantity: angle}
    - {name: angular_velocity, body: float, quantity: angular_velocity}
    - {name: y_cg, body: float, quantity: position, component: y}
  metrics:
    - {name: final_angle_deg, probe: angle, kind: final_tilt, symmetry: 180, offset: 5.0, reference: 90.0, tolerance: 2.0, unit: deg,
       note: "a 2:1 rectangle floats only with its long axis horizontal, 90 deg from upright (FORMULAS.md 5.1)"}
    - {name: final_angular_velocity, probe: angular_velocity, kind: final_magnitude, reference: 0.0, tolerance: 0.0573, unit: deg/s,
       note: "residual angular velocity below 1e-3 rad/s"}
coupling:
  n_sub: auto
  relaxation: {duration: 0.5, constraints: no_rotation}
  window_timeout_s: 120
