# Antoci, Gallati & Sibilla (2007): a water column 0.1 m wide and 0.14 m high behind a rubber gate
# (0.079 m long, 0.005 m thick) clamped at its top; released at t = 0 by the gate alone, the water bends
# the gate and escapes under its free lower end into the dry tank downstream (2D, coupled SPH + FE beam).
# Geometry as SPHinXsys' elastic_gate (the water column against the gate's upstream face). See README.md.
name: elastic_gate_2d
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
  backend: fe
  case: elastic_gate_2d_structure    # dimension, gravity, time.end and output_interval from the top
  materials:
    # Antoci et al. (2007): rho 1100 kg/m^3, E = 12 MPa, nu = 0.4. Other papers use 10 MPa, which meets
    # both targets here (40.3 mm, RMS 9.6 mm; README.md): the case keeps the experimenters' value.
    rubber: {type: elastic, density: 1100.0, youngs_modulus: 12.0e6, poisson_ratio: 0.4}
  parts:
    - name: gate
      type: beam
      material: rubber
      # The nodes sit dp/4 downstream of the wetted face x = 0.1: the first particle column (x = 0.1 - dp/2)
      # then starts at the contact gap, 0.75 dp, and the fluid's boundary (dp/2 beyond that column) lies on
      # the face, as next to the tank's wall particles. 64 elements: node spacing 1.23 mm, about dp/2. The
      # floats put nodes at dp/4 because a node wall at dp/2 is bumpy with n = 12 (docs/notes/issue-4.md);
      # here 128 elements (dp/4) moved the peak tip displacement by 0.06 mm (0.2 %) and cost twice the wall
      # time (the beam's step falls as the element length squared), so the gate keeps dp/2.
      line: {from: [0.100625, 0.079], to: [0.100625, 0.0], elements: 64}
      thickness: 0.005
      # the gate spans the tank's width: cylindrical bending of a wide plate, E / (1 - nu^2)
      plane_strain: true
      contact: true
  boundary:
    - {at: [0.100625, 0.079], fix: [x, y, rz]}   # clamped at its top
  probes:
    - {name: tip_ux, node: {at: [0.100625, 0.0]}, quantity: displacement, component: x}
    - {name: tip_uy, node: {at: [0.100625, 0.0]}, quantity: displacement, component: y}
  metrics:
    - {name: tip_ux_peak, probe: tip_ux, kind: max, reference: 0.044, tolerance: 0.006, unit: m,
       note: "peak horizontal tip displacement in 38-50 mm (Antoci 2007 experiment 46.4 mm; SPH-FEM 39-43 mm)"}
    - {name: tip_ux_rms_error, probe: tip_ux, kind: rms_error, reference_file: antoci2007_experiment_tip_x_displacement.csv,
       tolerance: 0.012, unit: m, note: "RMS of tip_ux - experiment at its 9 samples, 0.04-0.36 s (Antoci 2007)"}
  plots:
    - file: tip_displacement.png
      title: "gate tip displacement against Antoci et al. (2007) and Yang et al. (2012)"
      ylabel: "tip displacement [m]"
      probes: [tip_ux, tip_uy]
      references:
        - {file: antoci2007_experiment_tip_x_displacement.csv, label: "experiment ux (Antoci 2007)", style: points}
        - {file: antoci2007_experiment_tip_y_displacement.csv, label: "experiment uy (Antoci 2007)", style: points}
        - {file: numerical_ref_x_displacement_yang_2012_sph_fem.csv, label: "SPH-FEM ux (Yang 2012)", style: dashed}
        - {file: numerical_ref_y_displacement_yang_2012_sph_fem.csv, label: "SPH-FEM uy (Yang 2012)", style: dashed}
coupling:
  # no relaxation: the experiment starts from rest under the full hydrostatic load on the straight gate,
  # the state the run starts from (hydrostatic density, the first particle column at the contact gap)
  n_sub: auto
  window_timeout_s: 60
