# A small 2D tank at rest with dynamic relaxation, for the decomposed run (sph_rank_decomposition_bitwise_relaxation).
name: small_relaxed_2d
dimension: 2
time: {end: 0.012, output_interval: 0.001, fields_interval: 0.004, restart_interval: 0.004}
fluid: {density: 1000, sound_speed: 15, gravity: [0, -9.81], artificial_viscosity: 0.02, density_diffusion: 0.1}
numerics: {kernel: cubic_spline, particle_spacing: 0.0025, h_over_dp: 1.3, cfl: 0.2}
relaxation: {max_time: 0.01, damping: 20}
geometry:
  domain: {min: [-0.02, -0.02], max: [0.22, 0.2]}
  fluid:
    - box: {min: [0, 0], max: [0.2, 0.05]}
  walls:
    - tank: {min: [0, 0], max: [0.2, 0.15], layers: 3, open_top: true}
