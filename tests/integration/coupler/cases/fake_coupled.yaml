# A coupled case with the fake participants: four nodes sinking at 10 m/s into a penalty "water".
#   build/bin/wavestrike run tests/integration/coupler/cases/fake_coupled.yaml --out /tmp/fake --sph-program wavestrike-fake-sph
name: fake_coupled
time: {end: 0.01, output_interval: 0.001}
structure:
  backend: fake
  fake: {dim: 2, nodes: 4, origin: [0.0, 1.0], spacing: [0.1, 0.0], velocity: [0.0, -10.0], area: 1.0e-4, dt: 1.5e-5}
fake_sph: {dt: 1.0e-4, stiffness: 1.0e6, surface: 0.95}
coupling:
  n_sub: auto
  max_n_sub: 1000
  relaxation: {duration: 0.002, constraints: no_rotation}
  window_timeout_s: 10
