# calm_buoy_2d: a 2D section of the paper's CALM buoy (Campbell & Vignjevic, section 4.4): D = 12 m,
# height 8 m, the 3D buoy's draft (400 t: 3.450 m in sea water), two mooring lines in the plane of the
# section; depth 21 m; a 12 m regular wave of period 15 s from a piston paddle (first order: Madsen's
# correction is invalid at H L^2/h^3 = 59), the paper's 430.5 m flume with a damping zone about a
# wavelength long behind the buoy. Coupled dynamic relaxation (30 s, rotation held) settles the draft
# and the pretension; then 60 s of the wave. Coarse (dp 1.5 m, the paper's coarse spacing) for CI; dp 0.75 m
# in dp_0.75.yaml. Line properties and the figures: README.md; scripts/moored_body_analysis.py.
name: calm_buoy_2d
dimension: 2
gravity: [0, -9.81]
time:
  end: 60.0
  output_interval: 0.1
  fields_interval: 1.0
fluid:
  density: 1025            # sea water
  sound_speed: 180         # 10 sqrt(g (h + H)), h = 20 m, H = 12 m
numerics:
  particle_spacing: 1.5
  kernel: wendland_c2
motions:
  paddle: {type: piston_wave, wave: regular, depth: 21.0, height: 12.0, period: 15.0, order: 1, ramp: 30.0}
damping_zones:
  - {from: [235.5, 0], to: [430.5, 0], strength: 0.25}   # [1/s] (as run; stated as 0.5 before the damping fix of issue 11)
geometry:
  domain: {min: [-20.0, -6.0], max: [436.5, 41.0]}
  fluid:
    - difference:
        - box: {min: [0.0, 0.0], max: [430.5, 21.0]}
        # the buoy starts 0.45 m high (keel at 18 m, draft 3.0 m): its faces on the particle lattice's cell
        # edges (0.5 dp from the nearest particles) and the water depth a whole number of dp, so that no
        # particle starts inside the contact layer and the level is exact; it sinks to its draft in the relaxation
        - box: {min: [193.5, 18.0], max: [205.5, 26.0]}
  walls:
    - tank: {min: [-15.0, 0.0], max: [430.5, 35.0], layers: 3, open_top: true}
    - box: {min: [-4.5, 0.0], max: [0.0, 35.0]}
      motion: paddle
probes:
  - {name: level, type: wave_gauge, position: [150.0], z_min: 0.0, z_max: 35.0, still_water_level: 21.0, interval: 0.1}
  - {name: g_up, type: wave_gauge, position: [170.0], z_min: 0.0, z_max: 35.0, still_water_level: 21.0, interval: 0.1}
  - {name: g_down, type: wave_gauge, position: [229.0], z_min: 0.0, z_max: 35.0, still_water_level: 21.0, interval: 0.1}
# The one difference from case.yaml: the structure is in the fluid's sums as boundary particles
# (sph/include/wavestrike/sph/boundary_particles.hpp; issue 11) instead of the contact potential.
interface: boundary_particles
relaxation:
  damping: 1               # [1/s], fluid damping during the coupled relaxation (as run; stated as 2 before the damping fix)
contact:
  # the floats' contact layer (gap 0.75 dp, n = 12; docs/notes/issue-4.md); mean hydrostatic pressure on the
  # wetted faces at draft 3.5 m: (35 kPa x 12 m + 17.6 kPa x 7 m) / 19 m ~ 29 kPa
  exponent: 12
  dp_avg: 1.5
  gap: 0.75
  design_pressure: 29000
structure:
  backend: fe
  case: calm_buoy_2d_structure
  time: {max_step: 1.0e-3}
  relaxation: {damping: 1.0, max_time: 30.0}   # the FE's damping in the coupled relaxation [1/s]
  materials:
    # per metre of the 2D section: w = rho A g = 100 N/m (submerged weight), EA = 1e8 N
    chain: {type: elastic, density: 1019.368, youngs_modulus: 1.0e10}
  parts:
    - name: buoy
      type: rigid
      shape:
        polygon: {points: [[193.5, 18.0], [205.5, 18.0], [205.5, 26.0], [193.5, 26.0]], node_spacing: 0.375}
      mass: 42441.0          # 1025 x 12 x 3.4505 kg/m: the 3D buoy's draft, 400 t / (rho pi 6^2)
      constraints:
        - {dofs: [rz], phase: relaxation}
    # two lines of 200 trusses (the paper's count) from seabed anchors to the keel corners, 100 m long
    - {name: line_up, type: cable, material: chain, area: 1.0e-2,
       line: {from: [98.8, 0.0], to: [193.5, 18.0], elements: 200, length: 100.0}}
    - {name: line_down, type: cable, material: chain, area: 1.0e-2,
       line: {from: [300.2, 0.0], to: [205.5, 18.0], elements: 200, length: 100.0}}
  boundary:
    - {at: [98.8, 0.0], fix: [x, y]}
    - {at: [300.2, 0.0], fix: [x, y]}
  seabed: {level: 0.0}
  probes:
    - {name: line_up.fairlead_tension, cable: line_up, quantity: tension, end: to, component: magnitude}
    - {name: line_down.fairlead_tension, cable: line_down, quantity: tension, end: to, component: magnitude}
    - {name: line_up.anchor_tension, cable: line_up, quantity: tension, end: from, component: magnitude}
    - {name: line_down.anchor_tension, cable: line_down, quantity: tension, end: from, component: magnitude}
    - {name: line_up.touchdown_x, cable: line_up, quantity: touchdown, component: x}
    - {name: line_down.touchdown_x, cable: line_down, quantity: touchdown, component: x}
coupling:
  n_sub: auto
  relaxation: {duration: 30.0, constraints: no_rotation}
  window_timeout_s: 300
