# Large-deflection cantilever under a tip load of fixed direction (the elastica): steel, L = 1 m,
# 10 x 10 mm (EI = 175 N m^2), 20 co-rotational beam elements, P = 3 EI / L^2 = 525 N (P L^2 / EI = 3).
# Static state by dynamic relaxation; tip deflection and shortening vs the elastica table
# (reference-data/fe_structural/cantilever_elastica_tip_load.csv, row P L^2/EI = 3, copied here).
# L = 1 m, so the tip displacements in m are the ratios to L.
case: fe_cantilever_elastica_2d
dimension: 2
time: {end: 0.0, output_interval: 0.01}
relaxation: {damping: 150.0, tolerance: 1.0e-14, hold_steps: 200, max_time: 5.0}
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
  - {at: [1, 0], force: [0, -525.0]}
probes:
  - {name: tip_y, node: {at: [1, 0]}, quantity: displacement, component: y}
  - {name: tip_x, node: {at: [1, 0]}, quantity: displacement, component: x}
  - {name: tip_rotation, node: {at: [1, 0]}, quantity: rotation}
metrics:
  - {name: tip_deflection_over_L, probe: tip_y, kind: relaxed, reference: -0.60325, relative_tolerance: 0.02,
     unit: "-", note: "elastica w_tip/L at P L^2/EI = 3 (cantilever_elastica_tip_load.csv)"}
  - {name: tip_shortening_over_L, probe: tip_x, kind: relaxed, reference: -0.25442, relative_tolerance: 0.02,
     unit: "-", note: "elastica u_tip/L at P L^2/EI = 3"}
  - {name: tip_rotation_deg, probe: tip_rotation, kind: relaxed, reference: -56.495, relative_tolerance: 0.02,
     unit: deg, note: "elastica tip rotation 0.98602 rad"}
