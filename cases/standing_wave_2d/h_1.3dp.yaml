# A linear standing wave (the first sloshing mode) in a closed 2D tank, released from rest: the fluid's own
# dispersion, with no paddle, no absorber and no gauge criterion in the way (issue 13). Tank length
# l = 0.9681 m = L/2 of the wave flume's wave (T = 1.2 s in h = 0.4 m, kh = 1.298), so the mode's period is
# the flume's: omega^2 = g k tanh(k h), k = pi / l (FORMULAS.md 7.1's dispersion relation). The surface
# starts at eta = a cos(pi x / l), a = 0.03 m (the flume's H/2). See README.md.
# The one difference from case.yaml: h = 1.3 dp, the project's default (the known shortfall: README.md).
name: standing_wave_2d_h1.3
dimension: 2
time: {end: 6.0, output_interval: 0.005, fields_interval: 0.5}
fluid:
  density: 1000
  sound_speed: 20
  gravity: [0, -9.81]
  artificial_viscosity: 0.01
numerics:
  particle_spacing: 0.02
  kernel: wendland_c2
  h_over_dp: 1.3
geometry:
  domain: {min: [-0.12, -0.12], max: [1.09, 0.8]}
  fluid:
    - polygon:
        points: [
        [0.0, 0.0],
        [0.9681, 0.0],
        [0.9681, 0.37],
        [0.9479, 0.37006],
        [0.9278, 0.37026],
        [0.9076, 0.37058],
        [0.8874, 0.37102],
        [0.8673, 0.37159],
        [0.8471, 0.37228],
        [0.8269, 0.37309],
        [0.8067, 0.37402],
        [0.7866, 0.37506],
        [0.7664, 0.3762],
        [0.7462, 0.37744],
        [0.7261, 0.37879],
        [0.7059, 0.38022],
        [0.6857, 0.38174],
        [0.6656, 0.38333],
        [0.6454, 0.385],
        [0.6252, 0.38673],
        [0.6051, 0.38852],
        [0.5849, 0.39036],
        [0.5647, 0.39224],
        [0.5446, 0.39415],
        [0.5244, 0.39608],
        [0.5042, 0.39804],
        [0.484, 0.4],
        [0.4639, 0.40196],
        [0.4437, 0.40392],
        [0.4235, 0.40585],
        [0.4034, 0.40776],
        [0.3832, 0.40964],
        [0.363, 0.41148],
        [0.3429, 0.41327],
        [0.3227, 0.415],
        [0.3025, 0.41667],
        [0.2824, 0.41826],
        [0.2622, 0.41978],
        [0.242, 0.42121],
        [0.2219, 0.42256],
        [0.2017, 0.4238],
        [0.1815, 0.42494],
        [0.1613, 0.42598],
        [0.1412, 0.42691],
        [0.121, 0.42772],
        [0.1008, 0.42841],
        [0.0807, 0.42898],
        [0.0605, 0.42942],
        [0.0403, 0.42974],
        [0.0202, 0.42994],
        [0.0, 0.43]]
  walls:
    - tank: {min: [0.0, 0.0], max: [0.9681, 0.7], open_top: true}
probes:
  - {name: eta_wall, type: wave_gauge, position: [0.06], z_min: 0.0, z_max: 0.7, still_water_level: 0.4, interval: 0.005}
