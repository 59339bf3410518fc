# float_square_half (Campbell & Vignjevic 4.1) with the float in CalculiX: a *RIGID BODY of a C3D8R ring
# along the outline and a centre point mass (make_deck.py). Coupled dynamic relaxation with the rotation
# held, then released: it rotates and settles at 45 degrees. See README.md.
name: float_square_half_ccx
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
  backend: calculix
  deck: float.inp          # CalculiX ccx 2.20: M = 5 kg/m, I = M a^2 / 6, gravity (make_deck.py)
  interface: WET           # the outline's nodes every 1.25 mm = dp / 4 (both faces of the slab)
  relaxation:
    damping: 10            # [1/s] v' = -c v on the body during the relaxation (wavestrike-fe's default rate)
    hold: ROT              # the *RIGID BODY's ROT NODE: no rotation while coupling.relaxation.constraints act
coupling:
  n_sub: auto
  relaxation: {duration: 0.5, constraints: no_rotation}
  window_timeout_s: 120
  restart_interval: 2.0     # periodic restarts (--resume) every 2 s of the transient
