# plate_hydrostatic_3d (case.yaml) after a 0.3 s coupled dynamic relaxation (fluid and plate damped), then a
# 0.1 s transient from the relaxed state: the static state the reference describes, without the undamped
# oscillation the window of case.yaml has to average.
# A water column 1 m x 1 m x 1 m high at rest on a clamped square aluminium plate (a = 1 m, t = 0.02 m,
# rho_s 2700, E 67.5 GPa, nu 0.3): 3D, coupled SPH + FE Belytschko-Tsay shells. Centre deflection against the
# clamped plate under a uniform load (Timoshenko & Woinowsky-Krieger, table 35): w = 0.00126 q a^4 / D,
# D = E t^3 / (12 (1 - nu^2)) = 49 450 N m, q = rho g H + rho_s g t = 10 340 Pa (the water and the plate's own
# weight, as in plate_hydrostatic_2d): w = 2.635e-4 m. The water's vertical force on the plate must be its
# weight, rho g H a^2 = 9 810 N, within 1 %. See README.md.
name: plate_hydrostatic_3d_relaxed
dimension: 3
gravity: [0, 0, -9.81]
time:
  end: 0.1
  output_interval: 0.0025
  fields_interval: 0.05
fluid:
  density: 1000
  sound_speed: 44.3        # 10 sqrt(2 g H), H = 1 m
numerics:
  particle_spacing: 0.05   # H / 20
geometry:
  domain: {min: [-0.2, -0.2, -0.2], max: [1.2, 1.2, 1.3]}
  fluid:
    - box: {min: [0, 0, 0], max: [1, 1, 1]}
  walls:
    # the four side walls of the column (3 layers); the plate is its floor
    - box: {min: [-0.15, -0.15, -0.15], max: [0, 1.15, 1.1]}
    - box: {min: [1, -0.15, -0.15], max: [1.15, 1.15, 1.1]}
    - box: {min: [0, -0.15, -0.15], max: [1, 0, 1.1]}
    - box: {min: [0, 1, -0.15], max: [1, 1.15, 1.1]}
relaxation:
  damping: 15              # [1/s], fluid damping during the coupled relaxation (validated at 15; stated as 30 before the damping fix) (acoustic mode: omega = 70 1/s)
contact:
  # the particles next to the plate held 0.75 dp from its nodes at rho g H = 9810 Pa
  exponent: 12
  dp_avg: 0.05
  gap: 0.75
  design_pressure: 9810
structure:
  backend: fe
  case: plate_hydrostatic_3d_structure
  # mass-proportional damping near critical for the plate's first mode with the water (about 25 Hz) while relaxing
  relaxation: {damping: 300.0, max_time: 1.0}
  materials:
    aluminium: {type: elastic, density: 2700.0, youngs_modulus: 67.5e9, poisson_ratio: 0.3}
  parts:
    - name: plate
      type: shell
      material: aluminium
      # nodes dp/4 below the wetted face z = 0 (as in 2D); 40 x 40 elements: node spacing dp/2
      plate: {corner: [0, 0, -0.0125], edge1: [1, 0, 0], edge2: [0, 1, 0], elements: [40, 40]}
      thickness: 0.02
      contact: true
  boundary:
    - {box: {min: [0, 0, -0.0125], max: [0, 1, -0.0125]}, fix: [x, y, z, rx, ry, rz]}
    - {box: {min: [1, 0, -0.0125], max: [1, 1, -0.0125]}, fix: [x, y, z, rx, ry, rz]}
    - {box: {min: [0, 0, -0.0125], max: [1, 0, -0.0125]}, fix: [x, y, z, rx, ry, rz]}
    - {box: {min: [0, 1, -0.0125], max: [1, 1, -0.0125]}, fix: [x, y, z, rx, ry, rz]}
  probes:
    - {name: centre_uz, node: {at: [0.5, 0.5, -0.0125]}, quantity: displacement, component: z}
  metrics:
    - {name: centre_deflection, probe: centre_uz, kind: mean, window: [0.0, 0.1], reference: -2.635e-4,
       relative_tolerance: 0.05, unit: m,
       note: "mean centre deflection over the 0.1 s transient after the relaxation against the clamped square plate, 0.00126 q a^4 / D (Timoshenko)"}
coupling:
  n_sub: auto
  relaxation: {duration: 0.3, constraints: none}
  window_timeout_s: 120
