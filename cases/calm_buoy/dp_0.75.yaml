# calm_buoy_dp_0.75: the paper's moored CALM buoy in 3D (Campbell & Vignjevic, section 4.4): a 400 t cylinder of D = 12 m
# (height 6 m chosen; free draft 400 t / (rho pi 6^2) = 3.4505 m) on six lines of 200 trusses, in a 12 m regular
# wave of period 15 s from a piston paddle, the paper's 430.5 x 36 m flume, depth 21 m; a coupled dynamic
# relaxation (30 s, rotation held) settles the draft and the pretension, then 60 s of the wave.
# Written by cases/calm_buoy/make_cases.py (edit that, not this); choices and figures in README.md.
name: calm_buoy_dp_0.75
dimension: 3
gravity: [0, 0, -9.81]
time:
  end: 60.0
  output_interval: 0.1
  fields_interval: 1.0
fluid:
  density: 1025            # sea water
  sound_speed: 180         # 10 sqrt(g (h + H)), h = 20 m, H = 12 m (as calm_buoy_2d)
numerics:
  particle_spacing: 0.75
  kernel: wendland_c2
motions:
  paddle: {type: piston_wave, wave: regular, depth: 21.0, height: 12.0, period: 15.0, order: 1, ramp: 30.0}
damping_zones:
  - {from: [235.5, 0, 0], to: [430.5, 0, 0], strength: 0.25}   # [1/s] (as run; stated as 0.5 before the damping fix of issue 11)
geometry:
  # 60 m high: calm_buoy_2d's dp 0.75 m run stopped at t = 55 s with a spray particle from the steep wave above
  # its 41 m domain (docs/notes/issue-13.md, Session 4)
  domain: {min: [-20.0, -6.0, -6.0], max: [436.5, 42.0, 60.0]}
  fluid:
    - difference:
        - box: {min: [0.0, 0.0, 0.0], max: [430.5, 36.0, 21.0]}
        # the buoy's keel on a cell edge, the hole dp/2 wider than its radius: no particle starts inside
        # the contact layer; it sinks to its draft in the relaxation
        - cylinder: {center: [199.5, 18, 18], radius: 6.375, axis: z, length: 12.0}
  walls:
    - tank: {min: [-15.0, 0.0, 0.0], max: [430.5, 36.0, 35.0], layers: 3, open_top: true}
    - box: {min: [-4.5, 0.0, 0.0], max: [0.0, 36.0, 35.0]}
      motion: paddle
probes:
  - {name: level, type: wave_gauge, position: [150, 18], z_min: 0, z_max: 35.0, still_water_level: 21.0, interval: 0.1}
  - {name: g_up, type: wave_gauge, position: [170, 18], z_min: 0, z_max: 35.0, still_water_level: 21.0, interval: 0.1}
  - {name: g_down, type: wave_gauge, position: [229, 18], z_min: 0, z_max: 35.0, still_water_level: 21.0, interval: 0.1}
  - {name: at_buoy_up, type: wave_gauge, position: [190.5, 18], z_min: 0, z_max: 35.0, still_water_level: 21.0, interval: 0.1}
  - {name: at_buoy_side, type: wave_gauge, position: [199.5, 3], z_min: 0, z_max: 35.0, still_water_level: 21.0, interval: 0.1}
  - {name: at_buoy_down, type: wave_gauge, position: [208.5, 18], z_min: 0, z_max: 35.0, still_water_level: 21.0, interval: 0.1}
  - {name: over_buoy, type: wave_gauge, position: [199.5, 18], z_min: 23, z_max: 35.0, still_water_level: 21.0, interval: 0.1}
relaxation:
  damping: 1               # [1/s], fluid damping during the coupled relaxation (as run; stated as 2 before the damping fix) (as calm_buoy_2d)
contact:
  # the floats' contact layer (gap 0.75 dp, n = 12; docs/notes/issue-4.md); the mean hydrostatic pressure on the
  # wetted faces at draft 3.5 m: (35.2 kPa x 113 m2 keel + 17.6 kPa x 132 m2 side) / 245 m2 ~ 25.7 kPa
  exponent: 12
  dp_avg: 0.75
  gap: 0.75
  design_pressure: 25700
structure:
  backend: fe
  case: calm_buoy_dp_0.75_structure
  time: {max_step: 1.0e-3}
  relaxation: {damping: 1.0, max_time: 30.0}   # the FE's damping in the coupled relaxation [1/s]
  materials:
    # w = rho A g = 1000 N/m (a chain's submerged weight), EA = 1e9 N
    chain: {type: elastic, density: 1019.368, youngs_modulus: 1e+10}
  parts:
    - name: buoy
      type: rigid
      shape:
        # nodes about dp/4 apart (204 around the rim; the fairleads are rim nodes of the keel)
        cylinder: {centre: [199.5, 18, 21], radius: 6.0, length: 6.0, node_spacing: 0.184947}
      mass: 400000.0
      constraints:
        - {dofs: [rx, ry, rz], phase: relaxation}
    # six lines of 200 trusses (the paper's count) from seabed anchors to the keel's rim at 0, 60, ... 300 deg
    - {name: line_0, type: cable, material: chain, area: 0.1,
       line: {from: [300.2, 18, 0.0], to: [205.5, 18, 18], elements: 200, length: 100.0}}
    - {name: line_1, type: cable, material: chain, area: 0.1,
       line: {from: [249.85, 105.2087582, 0.0], to: [202.5, 23.19615242, 18], elements: 200, length: 100.0}}
    - {name: line_2, type: cable, material: chain, area: 0.1,
       line: {from: [149.15, 105.2087582, 0.0], to: [196.5, 23.19615242, 18], elements: 200, length: 100.0}}
    - {name: line_3, type: cable, material: chain, area: 0.1,
       line: {from: [98.8, 18, 0.0], to: [193.5, 18, 18], elements: 200, length: 100.0}}
    - {name: line_4, type: cable, material: chain, area: 0.1,
       line: {from: [149.15, -69.20875816, 0.0], to: [196.5, 12.80384758, 18], elements: 200, length: 100.0}}
    - {name: line_5, type: cable, material: chain, area: 0.1,
       line: {from: [249.85, -69.20875816, 0.0], to: [202.5, 12.80384758, 18], elements: 200, length: 100.0}}
  boundary:
    - {at: [300.2, 18, 0.0], fix: [x, y, z]}
    - {at: [249.85, 105.2087582, 0.0], fix: [x, y, z]}
    - {at: [149.15, 105.2087582, 0.0], fix: [x, y, z]}
    - {at: [98.8, 18, 0.0], fix: [x, y, z]}
    - {at: [149.15, -69.20875816, 0.0], fix: [x, y, z]}
    - {at: [249.85, -69.20875816, 0.0], fix: [x, y, z]}
  seabed: {level: 0.0}
  probes:
    - {name: line_0.fairlead_tension, cable: line_0, quantity: tension, end: to, component: magnitude}
    - {name: line_0.anchor_tension, cable: line_0, quantity: tension, end: from, component: magnitude}
    - {name: line_0.fairlead_x, node: {at: [205.5, 18, 18]}, quantity: position, component: x}
    - {name: line_0.fairlead_y, node: {at: [205.5, 18, 18]}, quantity: position, component: y}
    - {name: line_0.fairlead_z, node: {at: [205.5, 18, 18]}, quantity: position, component: z}
    - {name: line_1.fairlead_tension, cable: line_1, quantity: tension, end: to, component: magnitude}
    - {name: line_1.anchor_tension, cable: line_1, quantity: tension, end: from, component: magnitude}
    - {name: line_1.fairlead_x, node: {at: [202.5, 23.19615242, 18]}, quantity: position, component: x}
    - {name: line_1.fairlead_y, node: {at: [202.5, 23.19615242, 18]}, quantity: position, component: y}
    - {name: line_1.fairlead_z, node: {at: [202.5, 23.19615242, 18]}, quantity: position, component: z}
    - {name: line_2.fairlead_tension, cable: line_2, quantity: tension, end: to, component: magnitude}
    - {name: line_2.anchor_tension, cable: line_2, quantity: tension, end: from, component: magnitude}
    - {name: line_2.fairlead_x, node: {at: [196.5, 23.19615242, 18]}, quantity: position, component: x}
    - {name: line_2.fairlead_y, node: {at: [196.5, 23.19615242, 18]}, quantity: position, component: y}
    - {name: line_2.fairlead_z, node: {at: [196.5, 23.19615242, 18]}, quantity: position, component: z}
    - {name: line_3.fairlead_tension, cable: line_3, quantity: tension, end: to, component: magnitude}
    - {name: line_3.anchor_tension, cable: line_3, quantity: tension, end: from, component: magnitude}
    - {name: line_3.fairlead_x, node: {at: [193.5, 18, 18]}, quantity: position, component: x}
    - {name: line_3.fairlead_y, node: {at: [193.5, 18, 18]}, quantity: position, component: y}
    - {name: line_3.fairlead_z, node: {at: [193.5, 18, 18]}, quantity: position, component: z}
    - {name: line_4.fairlead_tension, cable: line_4, quantity: tension, end: to, component: magnitude}
    - {name: line_4.anchor_tension, cable: line_4, quantity: tension, end: from, component: magnitude}
    - {name: line_4.fairlead_x, node: {at: [196.5, 12.80384758, 18]}, quantity: position, component: x}
    - {name: line_4.fairlead_y, node: {at: [196.5, 12.80384758, 18]}, quantity: position, component: y}
    - {name: line_4.fairlead_z, node: {at: [196.5, 12.80384758, 18]}, quantity: position, component: z}
    - {name: line_5.fairlead_tension, cable: line_5, quantity: tension, end: to, component: magnitude}
    - {name: line_5.anchor_tension, cable: line_5, quantity: tension, end: from, component: magnitude}
    - {name: line_5.fairlead_x, node: {at: [202.5, 12.80384758, 18]}, quantity: position, component: x}
    - {name: line_5.fairlead_y, node: {at: [202.5, 12.80384758, 18]}, quantity: position, component: y}
    - {name: line_5.fairlead_z, node: {at: [202.5, 12.80384758, 18]}, quantity: position, component: z}
    - {name: keel_centre.x, node: {at: [199.5, 18, 18]}, quantity: position, component: x}
    - {name: keel_centre.y, node: {at: [199.5, 18, 18]}, quantity: position, component: y}
    - {name: keel_centre.z, node: {at: [199.5, 18, 18]}, quantity: position, component: z}
    - {name: top_centre.x, node: {at: [199.5, 18, 24]}, quantity: position, component: x}
    - {name: top_centre.y, node: {at: [199.5, 18, 24]}, quantity: position, component: y}
    - {name: top_centre.z, node: {at: [199.5, 18, 24]}, quantity: position, component: z}
coupling:
  n_sub: auto
  relaxation: {duration: 30.0, constraints: no_rotation}
  # a resumable state (wavestrike run --resume) every 2 s of the transient: the dp 1.5 m run takes hours
  restart_interval: 2.0
  window_timeout_s: 600
