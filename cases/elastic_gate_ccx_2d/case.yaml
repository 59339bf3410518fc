# Antoci, Gallati & Sibilla (2007): a water column 0.1 m wide and 0.14 m high behind a rubber gate
# (0.079 m long, 0.005 m thick) clamped at its top; released at t = 0 by the gate alone, the water bends
# the gate and escapes under its free lower end into the dry tank downstream (2D, coupled SPH + FE beam).
# Geometry as SPHinXsys' elastic_gate. The same case as ../elastic_gate_2d with the gate in CalculiX
# (a plane-strain slab of C3D8, gate.inp from make_deck.py) instead of wavestrike-fe's beams. See README.md.
name: elastic_gate_ccx_2d
dimension: 2
gravity: [0, -9.81]       # shared by the fluid and the structure
time:
  end: 0.4
  output_interval: 0.002
  fields_interval: 0.02
fluid:
  density: 1000
  sound_speed: 16.6        # 10 sqrt(2 g H), H = 0.14 m
numerics:
  particle_spacing: 0.0025 # gate thickness / 2 (SPHinXsys' resolution)
geometry:
  domain: {min: [-0.02, -0.02], max: [0.52, 0.4]}
  fluid:
    - box: {min: [0, 0], max: [0.1, 0.14]}
  walls:
    - tank: {min: [0, 0], max: [0.5, 0.2], layers: 3}
    # the rigid wall above the gate's clamp holds the water above the gate (0.079-0.14 m)
    - box: {min: [0.1, 0.079], max: [0.1075, 0.16]}
contact:
  # K from the contact layer, as for the floats (docs/notes/issue-4.md): a particle next to the gate is
  # held 0.75 dp from its nodes at the mean hydrostatic pressure on the gate, rho g (0.14 - 0.079 / 2) = 986 Pa.
  exponent: 12
  dp_avg: 0.0025
  gap: 0.75
  design_pressure: 986
structure:
  backend: calculix
  deck: gate.inp           # CalculiX ccx 2.20: rho 1100, E 12 MPa, nu 0.4, clamped top, gravity (make_deck.py)
  interface: WET           # upstream face, free end and downstream face (both faces of the slab)
coupling:
  # no relaxation: the experiment starts from rest under the full hydrostatic load on the straight gate,
  # the state the run starts from (hydrostatic density, the first particle column at the contact gap)
  n_sub: auto
  window_timeout_s: 60
