# Campbell & Vignjevic 4.2: a 10 cm square float of a quarter of the water's density (2D). Coupled dynamic
# relaxation with rotation prevented (the float rises to its draft), then released: it rolls and settles
# with a face at 26.57 deg from the horizontal, i.e. 63.4 deg = arctan 2 from the other face. See README.md.
name: float_square_quarter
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
        # the float, centred on the still-water line and tilted 5 deg (a perturbation: the flat
        # position is unstable, and a start from round-off would only take longer)
        - polygon: {points: [[0.2545481, 0.2458325], [0.3541675, 0.2545481], [0.3454519, 0.3541675], [0.2458325, 0.3454519]]}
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
  design_pressure: 220      # rho g (a sin 26.57 deg) / 2: mean depth of the wetted faces at the tilt
# The one difference from case.yaml: the structure is in the fluid's sums as boundary particles
# (sph/include/wavestrike/sph/boundary_particles.hpp; issue 11) instead of the contact potential.
interface: boundary_particles
structure:
  backend: fe
  case: float_square_quarter_structure
  time: {max_step: 1.0e-4}    # dimension, gravity, time.end and output_interval from the top
  parts:
    - name: float
      type: rigid
      shape:
        # nodes at dp/4: with n = 12 a wall of nodes at dp/2 is bumpy (tangential force 2.5 % of the
        # normal one, which pins a slowly rolling float short of its equilibrium); at dp/4, 4e-7
        polygon: {points: [[0.2545481, 0.2458325], [0.3541675, 0.2545481], [0.3454519, 0.3541675], [0.2458325, 0.3454519]], node_spacing: 0.00125}
      mass: 2.5              # 0.25 x 1000 kg/m^3 x 0.01 m^2 (per metre of width)
      constraints:
        - {dofs: [rz], phase: relaxation}
  probes:
    - {name: angle, body: float, quantity: angle}
    - {name: angular_velocity, body: float, quantity: angular_velocity}
    - {name: y_cg, body: float, quantity: position, component: y}
  metrics:
    - {name: final_angle_deg, probe: angle, kind: final_tilt, symmetry: 90, offset: 5.0, reference: 63.435, tolerance: 2.0, unit: deg,
       note: "stable tilt of a square of density ratio 1/4, from the farther face: arctan 2 (FORMULAS.md 5.1; Campbell & Vignjevic 4.2)"}
    - {name: final_angular_velocity, probe: angular_velocity, kind: final_magnitude, reference: 0.0, tolerance: 0.0573, unit: deg/s,
       note: "residual angular velocity below 1e-3 rad/s"}
coupling:
  n_sub: auto
  relaxation: {duration: 1.0, constraints: no_rotation}
  window_timeout_s: 120
