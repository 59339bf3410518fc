# Dam break against a vertical wall, 2D: the Zhou et al. (1999) / Colagrossi & Landrini (2003) / Marrone et
# al. (2011) geometry, pressure at Buchner's (2002) sensor P1 on the wall hit by the flow. See README.md.
# H = 0.6 m; column 2H x H at the left wall; tank length 5.366 H (3.216 m, on the particle lattice).
# Scales of the reference: t* = t sqrt(g/H) = 4.043513 t,  p* = p / (rho0 g H) = 1.6989467e-4 p.
name: dambreak_pressure_2d
dimension: 2
time:
  end: 1.78                # t* = 7.2
  output_interval: 0.01
  fields_interval: 0.1
  restart_interval: 0.5
fluid:
  density: 1000
  sound_speed: 48.52       # 20 sqrt(g H), as Marrone et al. (2011)
  gravity: [0, -9.81]
  artificial_viscosity: 0.02
  density_diffusion: 0.1   # delta-SPH
numerics:
  kernel: cubic_spline
  particle_spacing: 0.012  # H / 50
  h_over_dp: 1.3
  cfl: 0.2
  # Free-slip walls: the floor's boundary layer at Re = sqrt(gH) H / nu ~ 1.5e6 is far thinner than dp, and
  # the artificial viscosity on the walls (wall_viscosity: 1) slows the thin surge front over the dry floor:
  # P1 then rises 0.29 in t* late (measured; README.md). Free slip is what an inviscid model of the flow has.
  wall_viscosity: 0.0
geometry:
  domain: {min: [-0.1, -0.1], max: [3.32, 3.0]}
  fluid:
    - box: {min: [0, 0], max: [1.2, 0.6]}
  walls:
    - tank: {min: [0, 0], max: [3.216, 2.4], layers: 3, open_top: true}
# Buchner's sensors sit on the right wall, 9 mm across, their tops at 0.160 m (P1) and 0.584 m (P2)
# (shared/reference-data/dambreak_2d/README.md): the probes average over that face of the wall.
probes:
  - {name: P1, type: pressure, position: [3.216, 0.1555], sensor: {diameter: 0.009, normal: [-1, 0]}, interval: 0.001}
  - {name: P2, type: pressure, position: [3.216, 0.5795], sensor: {diameter: 0.009, normal: [-1, 0]}, interval: 0.001}
  # P1 where PySPH's Buchner example reads it (y = 0.2 H, a point): the sources disagree on the height.
  - {name: P1_at_0.2H, type: pressure, position: [3.216, 0.12], interval: 0.001}
  - {name: depth_x2.5, type: wave_gauge, position: [2.5]}
metrics:
  - {name: p1_arrival_error, probe: P1, kind: arrival_time, threshold: 0.1, time_scale: 4.043513, value_scale: 1.6989467e-4,
     reference_data: {file: buchner2002_exp_pressure_P1_nondim.csv, time: time, value: P1}, error: absolute,
     tolerance: 0.15, unit: "t sqrt(g/H)",
     note: "first time P1 reaches 0.1 rho0 g H, minus Buchner's (2002)"}
  - {name: p1_first_peak_error, probe: P1, kind: first_peak, threshold: 0.3, peak_window: 0.2, smoothing: 0.05,
     time_scale: 4.043513, value_scale: 1.6989467e-4,
     reference_data: {file: buchner2002_exp_pressure_P1_nondim.csv, time: time, value: P1}, error: relative,
     tolerance: 0.20,
     note: "first local maximum above 0.3 rho0 g H (largest within +-0.2 in t*, after a running mean over 0.05), relative to Buchner's"}
  - {name: p1_plateau_error, probe: P1, kind: mean, window: [3.0, 5.0], time_scale: 4.043513, value_scale: 1.6989467e-4,
     reference_data: {file: buchner2002_exp_pressure_P1_nondim.csv, time: time, value: P1}, error: relative,
     tolerance: 0.15,
     note: "time-averaged P1 over t* in [3, 5], relative to Buchner's"}
  - {name: p2_first_peak_error, probe: P2, kind: first_peak, threshold: 0.1, peak_window: 0.2, smoothing: 0.05,
     time_scale: 4.043513, value_scale: 1.6989467e-4,
     reference_data: {file: buchner2002_exp_pressure_P2_nondim.csv, time: time, value: P2}, error: relative,
     note: "informative (no target): first peak of P2 against Buchner's"}
  - {name: p1_at_0.2H_plateau_error, probe: P1_at_0.2H, kind: mean, window: [3.0, 5.0], time_scale: 4.043513,
     value_scale: 1.6989467e-4, reference_data: {file: buchner2002_exp_pressure_P1_nondim.csv, time: time, value: P1},
     error: relative, note: "informative (no target): P1 read at y = 0.2 H instead"}
