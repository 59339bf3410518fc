# Steel cantilever, L = 1 m, 10 x 10 mm, 20 co-rotational beam elements (2D), clamped at x = 0.
# 1. Dynamic relaxation under a small tip load P = 1 N (PL^2/EI = 0.0057): static tip deflection vs
#    Euler-Bernoulli PL^3/(3EI). The load acts only during relaxation.
# 2. Transient: the load is gone, the beam vibrates freely from the static shape: first natural frequency
#    vs (1.875104)^2 / (2 pi) sqrt(EI / (rho A L^4)) = 8.355 Hz.
case: fe_cantilever_beam_2d
dimension: 2
time: {end: 1.2, output_interval: 5.0e-4}
output: {fields: true, field_interval: 0.05}
relaxation: {damping: 105.0, tolerance: 1.0e-14, hold_steps: 200, max_time: 5.0}
materials:
  steel: {type: elastic, density: 7850.0, youngs_modulus: 2.1e11, poisson_ratio: 0.3}
parts:
  - name: beam
    type: beam
    material: steel
    line: {from: [0, 0], to: [1, 0], elements: 20}
    thickness: 0.01
    width: 0.01
boundary:
  - {at: [0, 0], fix: [x, y, rz]}
loads:
  - {at: [1, 0], force: [0, -1.0], phase: relaxation}
probes:
  - {name: tip_y, node: {at: [1, 0]}, quantity: displacement, component: y}
metrics:
  - {name: static_tip_deflection, probe: tip_y, kind: relaxed, reference: -1.904762e-3, relative_tolerance: 0.01,
     unit: m, note: "Euler-Bernoulli P L^3 / (3 E I), P = 1 N, EI = 175 N m^2"}
  - {name: first_frequency, probe: tip_y, kind: frequency, reference: 8.3554, relative_tolerance: 0.02, unit: Hz,
     window: [0.0, 1.2], note: "(beta1 L)^2 / (2 pi L^2) sqrt(EI / (rho A)), beta1 L = 1.875104 (lumped mass: 2 %)"}
