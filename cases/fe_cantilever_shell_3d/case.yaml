# Cantilever shell strip (3D Belytschko-Tsay shells): steel E = 210 GPa, nu = 0 (so that the strip bends as an
# Euler-Bernoulli beam whatever its width), L = 1 m along x, b = 0.05 m, t = 0.01 m (EI = 875 N m^2),
# 10 x 1 elements, 5 integration points through the thickness, clamped at x = 0.
# 1. Dynamic relaxation under a tip load P = 1 N (-z, 1/2 on each tip node), acting only during relaxation:
#    tip deflection vs PL^3/(3EI) = 0.380952 mm.
# 2. Free vibration from that static shape: first frequency vs 8.3554 Hz (same t^2/12 as the 10 mm beam).
case: fe_cantilever_shell_3d
dimension: 3
time: {end: 0.7, output_interval: 5.0e-4}
output: {fields: true, field_interval: 0.05}
relaxation: {damping: 105.0, tolerance: 1.0e-8, hold_steps: 200, max_time: 2.0}
materials:
  steel: {type: elastic, density: 7850.0, youngs_modulus: 2.1e11, poisson_ratio: 0.0}
parts:
  - name: strip
    type: shell
    material: steel
    plate: {corner: [0, 0, 0], edge1: [1, 0, 0], edge2: [0, 0.05, 0], elements: [10, 1]}
    thickness: 0.01
boundary:
  - {box: {min: [0, 0, 0], max: [0, 0.05, 0]}, fix: [x, y, z, rx, ry, rz]}
loads:
  - {box: {min: [1, 0, 0], max: [1, 0.05, 0]}, force: [0, 0, -0.5], phase: relaxation}
probes:
  - {name: tip_z, node: {at: [1, 0, 0]}, quantity: displacement, component: z}
metrics:
  - {name: static_tip_deflection, probe: tip_z, kind: relaxed, reference: -3.809524e-4, relative_tolerance: 0.01,
     unit: m, note: "Euler-Bernoulli P L^3 / (3 E I), P = 1 N, EI = 875 N m^2"}
  - {name: first_frequency, probe: tip_z, kind: frequency, reference: 8.3554, relative_tolerance: 0.02, unit: Hz,
     window: [0.0, 0.7], note: "(beta1 L)^2 / (2 pi L^2) sqrt(EI / (rho A)), beta1 L = 1.875104 (lumped mass: 2 %)"}
