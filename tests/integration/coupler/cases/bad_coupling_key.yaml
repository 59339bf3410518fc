name: bad_coupling_key
time: {end: 0.01}
structure: {backend: fake}
coupling:
  n_sub: auto
  max_nsub: 10
