# floating_box_waves_2d: a free floating box (B = 0.09 m square, half the water's density) in long regular
# waves, lambda / B = 21.5: T = 1.2 s, H = 0.04 m in h = 0.4 m (kh = 1.298, L = 1.936 m; the wave of
# cases/wave_flume_2d, lower), second order (Madsen), a damping zone one wavelength long at the far end.
# The box floats 1.25 L from the paddle; gauges L/4 either side of it give the wave there. Heave RAO
# (first harmonic of the heave over that of the wave) against 1 (long-wave limit, FORMULAS.md 7.3):
# scripts/moored_body_analysis.py --wave-gauges. validation_long (tens of minutes). See README.md.
name: floating_box_waves_2d
dimension: 2
gravity: [0, -9.81]
time:
  end: 12.0
  output_interval: 0.02
  fields_interval: 0.5
fluid:
  density: 1000
  sound_speed: 20          # 10 sqrt(g (h + H)), as the flume
numerics:
  particle_spacing: 0.01   # B / 9, H / 4
  kernel: wendland_c2
motions:
  paddle: {type: piston_wave, wave: regular, depth: 0.4, height: 0.04, period: 1.2, order: 2, ramp: 2.4}
damping_zones:
  - {from: [3.872, 0], to: [5.808, 0], strength: 2.5}   # [1/s] (validated at 2.5; stated as 5 before the damping fix of issue 11)
geometry:
  domain: {min: [-0.3, -0.1], max: [6.0, 0.8]}
  fluid:
    - difference:
        - box: {min: [0.0, 0.0], max: [5.808, 0.4]}
        - box: {min: [2.37, 0.36], max: [2.46, 0.45]}
  walls:
    - tank: {min: [-0.2, 0.0], max: [5.808, 0.6], layers: 3, open_top: true}
    - box: {min: [-0.03, 0.0], max: [0.0, 0.6]}
      motion: paddle
probes:
  - {name: g_up, type: wave_gauge, position: [1.931], z_min: 0.0, z_max: 0.7, still_water_level: 0.4, interval: 0.02}
  - {name: g_down, type: wave_gauge, position: [2.899], z_min: 0.0, z_max: 0.7, still_water_level: 0.4, interval: 0.02}
relaxation:
  damping: 5               # [1/s] (validated at 5; stated as 10 before the damping fix of issue 11)
contact:
  # the floats' contact layer (gap 0.75 dp, n = 12; docs/notes/issue-4.md); wetted faces at draft 45 mm ~ 330 Pa
  exponent: 12
  dp_avg: 0.01
  gap: 0.75
  design_pressure: 330
structure:
  backend: fe
  case: floating_box_waves_2d_structure
  time: {max_step: 1.0e-4}
  parts:
    - name: box
      type: rigid
      shape:
        polygon: {points: [[2.37, 0.36], [2.46, 0.36], [2.46, 0.45], [2.37, 0.45]], node_spacing: 0.0025}
      mass: 4.05             # 0.5 x 1000 x 0.09^2 (per metre of width): draft 45 mm (it starts 5 mm high, its faces
                             # on the particle lattice's cell edges, 0.5 dp from the nearest particles)
      constraints:
        - {dofs: [rz], phase: relaxation}
  probes:
    - {name: heave, body: box, quantity: position, component: y}
    - {name: surge, body: box, quantity: position, component: x}
    - {name: pitch, body: box, quantity: angle}
coupling:
  n_sub: auto
  relaxation: {duration: 1.0, constraints: no_rotation}
  window_timeout_s: 120
