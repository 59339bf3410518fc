# Campbell & Vignjevic 4.3: a buoyant cylinder (radius 1 m, density 600 kg/m^3) released 5 m below the
# surface of a 6 m wide channel of water 6.9 m deep rises, speeds up to about 2.4 m/s and breaks through
# the free surface. Particle spacing 0.1 m (one of three: dp_0.100, dp_0.050, dp_0.025). See README.md.
name: rising_cylinder_dp_0.100
dimension: 2
gravity: [0, -9.81]       # shared by the fluid and the structure
time:
  end: 3.0
  output_interval: 0.01
  fields_interval: 0.1
fluid:
  density: 1000
  sound_speed: 60.0        # > 10 x the peak flow speed; hydrostatic density change g H / c^2 = 1.9 %
numerics:
  particle_spacing: 0.1
geometry:
  domain: {min: [-0.5, -0.5], max: [6.5, 10.5]}
  fluid:
    - difference:
        - box: {min: [0, 0], max: [6, 6.9]}
        # the hole is dp/2 wider than the cylinder, so that no particle starts closer than the contact
        # layer holds it (a lattice point just outside the circle could start at any distance down to 0,
        # inside the force peak, where the 49 kPa behind it would push it through)
        - circle: {center: [3.0, 1.9], radius: 1.05}
  walls:
    - tank: {min: [0, 0], max: [6, 10], layers: 3}
relaxation:
  damping: 5              # [1/s], fluid damping during the coupled relaxation (validated at 5; stated as 10 before the damping fix) (cylinder held)
contact:
  # K from the contact layer (contact.gap), as for the floats: a particle next to a flat wall is held
  # 0.75 dp from it at the hydrostatic pressure at the cylinder's centre depth, rho g 5 m = 49 kPa
  # (the gap was set once on the quarter float's relaxed draft against Archimedes; docs/notes/issue-4.md).
  exponent: 12
  dp_avg: 0.1
  gap: 0.75
  design_pressure: 49000
structure:
  backend: fe
  case: rising_cylinder_dp_0.100_structure
  time: {max_step: 1.0e-4}    # dimension, gravity, time.end and output_interval from the top
  parts:
    - name: cylinder
      type: rigid
      shape:
        # nodes at dp/4: with n = 12 nodes at dp/2 make a bumpy wall (docs/notes/issue-4.md)
        circle: {centre: [3.0, 1.9], radius: 1.0, node_spacing: 0.025}
      mass: 1884.9556        # 0.6 x 1000 kg/m^3 x pi (1 m)^2, per metre of width
      constraints:
        - {dofs: [x, y, rz], phase: relaxation}
  probes:
    - {name: y_centre, body: cylinder, quantity: position, component: y}
    - {name: vy_centre, body: cylinder, quantity: velocity, component: y}
  metrics:
    - {name: peak_rise_velocity, probe: vy_centre, kind: max, reference: 2.45, tolerance: 0.25, unit: m/s,
       note: "peak rise velocity within 2.2-2.7 m/s (Campbell & Vignjevic 4.3: 2.5 m/s at dp 0.1 m down to 2.35 m/s at 0.025 m)"}
    - {name: peak_centre_height, probe: y_centre, kind: max, reference: 6.9, tolerance: 1.0, unit: m,
       note: "breaks through the free surface: the top of the cylinder (centre + 1 m) rises above the still-water level 6.9 m"}
coupling:
  n_sub: auto
  relaxation: {duration: 2.0, constraints: none}   # 0.5 s left the held cylinder at 90 % of its buoyancy (docs/notes/issue-4.md)
  window_timeout_s: 300
