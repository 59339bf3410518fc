# Regular waves in a 2D flume from a piston paddle (issue 13): T = 1.2 s, H = 0.06 m in h = 0.4 m
# (kh = 1.298, L = 1.936 m, H/S = 1.240: FORMULAS.md 7.1's worked example), second order (Madsen), a
# damping zone one wavelength long at the far end. Gauges 1, 2, 2.25, 3 and 4 wavelengths from the paddle;
# scripts/wave_flume_analysis.py turns history.csv into the wave height, period, wavelength, decay and
# reflection figures against linear/Stokes theory. See README.md.
name: wave_flume_2d
dimension: 2
time: {end: 19.0, output_interval: 0.02, fields_interval: 0.5}
fluid:
  density: 1000
  sound_speed: 20          # 10 sqrt(g (h + H)): Mach 0.1 at the shallow-water speed
  gravity: [0, -9.81]
  artificial_viscosity: 0.005  # a quarter of the default: Lamb's viscous decay over 1 -> 4 L at the 5 % target (README.md)
numerics:
  particle_spacing: 0.01   # H/dp = 6
  kernel: wendland_c2
  h_over_dp: 2.0           # not the default 1.3: at 1.3 the waves run 5-11 % fast (README.md, standing_wave_2d)
motions:
  paddle: {type: piston_wave, wave: regular, depth: 0.4, height: 0.06, period: 1.2, order: 2, ramp: 2.4}
damping_zones:
  - {from: [8.7, 0], to: [10.6, 0], strength: 2.5}   # [1/s] (validated at 2.5; stated as 5 before the damping fix of issue 11)
geometry:
  domain: {min: [-0.3, -0.1], max: [10.8, 0.8]}
  fluid:
    - box: {min: [0.0, 0.0], max: [10.6, 0.4]}
  walls:
    - tank: {min: [-0.2, 0.0], max: [10.6, 0.6], open_top: true}   # layers: as deep as 2h
    - box: {min: [-0.08, 0.0], max: [0.0, 0.6]}          # the paddle, 2h = 4 dp thick at dp 0.02
      motion: paddle
probes:
  - {name: g_1L, type: wave_gauge, position: [1.936], z_min: 0.0, z_max: 0.7, still_water_level: 0.4, interval: 0.02}
  - {name: g_2L, type: wave_gauge, position: [3.872], z_min: 0.0, z_max: 0.7, still_water_level: 0.4, interval: 0.02}
  - {name: g_2.25L, type: wave_gauge, position: [4.356], z_min: 0.0, z_max: 0.7, still_water_level: 0.4, interval: 0.02}
  - {name: g_3L, type: wave_gauge, position: [5.808], z_min: 0.0, z_max: 0.7, still_water_level: 0.4, interval: 0.02}
  - {name: g_4L, type: wave_gauge, position: [7.744], z_min: 0.0, z_max: 0.7, still_water_level: 0.4, interval: 0.02}
