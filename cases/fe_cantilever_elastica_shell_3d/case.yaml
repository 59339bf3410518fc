# Large-deflection shell strip (the elastica in 3D): the strip of fe_cantilever_shell_3d (E = 210 GPa, nu = 0,
# L = 1 m, b = 0.05 m, t = 0.01 m, EI = 875 N m^2, 10 x 1 Belytschko-Tsay shells) under a tip load of fixed
# direction P = 3 EI / L^2 = 2625 N (-z, half on each tip node), relaxed to its static state.
# Reference: cantilever_elastica_tip_load.csv (copied from reference-data/fe_structural), P L^2/EI = 3.
case: fe_cantilever_elastica_shell_3d
dimension: 3
time: {end: 0.0, output_interval: 0.01}
relaxation: {damping: 150.0, tolerance: 1.0e-8, hold_steps: 200, max_time: 2.0}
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
  - {box: {min: [1, 0, 0], max: [1, 0.05, 0]}, force: [0, 0, -1312.5]}
probes:
  - {name: tip_z, node: {at: [1, 0, 0]}, quantity: displacement, component: z}
  - {name: tip_x, node: {at: [1, 0, 0]}, quantity: displacement, component: x}
metrics:
  - {name: tip_deflection_over_L, probe: tip_z, kind: relaxed, reference: -0.60325, relative_tolerance: 0.02,
     unit: "-", note: "elastica w_tip/L at P L^2/EI = 3 (cantilever_elastica_tip_load.csv)"}
  - {name: tip_shortening_over_L, probe: tip_x, kind: relaxed, reference: -0.25442, relative_tolerance: 0.02,
     unit: "-", note: "elastica u_tip/L at P L^2/EI = 3"}
