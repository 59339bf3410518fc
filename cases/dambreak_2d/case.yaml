# Martin & Moyce (1952) collapse of a water column (width a, height 2a) along a dry floor, 2D.
# a = 2.25 in = 0.05715 m, as in the experiment. See README.md.
name: dambreak_2d
dimension: 2
time:
  end: 0.1404            # T = t sqrt(2g/a) = 2.6
  output_interval: 0.001
  fields_interval: 0.01
  restart_interval: 0.05
fluid:
  density: 1000
  sound_speed: 15.0      # 10 x sqrt(2 g 2a): Mach <= 0.1 for the free-fall speed of the column
  gravity: [0, -9.81]
  artificial_viscosity: 0.02
  density_diffusion: 0.1
numerics:
  kernel: cubic_spline
  particle_spacing: 0.00142875   # a / 40
  h_over_dp: 1.3
  cfl: 0.2
  wall_viscosity: 1.0            # artificial viscosity also between fluid and wall particles (a no-slip-like floor)
geometry:
  domain: {min: [-0.02, -0.02], max: [0.32, 0.2]}
  fluid:
    - box: {min: [0, 0], max: [0.05715, 0.1143]}
  walls:
    - tank: {min: [0, 0], max: [0.2858, 0.15], layers: 3, open_top: true}
analysis:
  surge_front:
    column_width: 0.05715
    back_wall: 0.0
    reference: martin_moyce1952_table_n2_2_front.csv
    t_max: 2.5
    error_low: -0.10
    error_high: 0.45
    rms_tolerance: 0.30
    z_at_t2_low: 2.45
    z_at_t2_high: 2.70
