# Turek & Hron (2006) CSM3: an elastic flag (0.35 x 0.02 m, rho = 1000 kg/m^3, E = 1.4 MPa, nu = 0.4) clamped
# to a rigid cylinder (r = 0.05 m, centre (0.2, 0.2)) swings freely under gravity 2 m/s^2 applied at t = 0.
# 2D, plane strain, large rotations. Modelled as a co-rotational beam from the cylinder surface
# (x = 0.2 + sqrt(0.05^2 - 0.01^2) = 0.24899 m) to point A = (0.6, 0.2); plane-strain modulus E/(1 - nu^2).
case: fe_turek_hron_csm3
dimension: 2
time: {end: 10.0, output_interval: 0.005}
output: {fields: true, field_interval: 0.1}
gravity: [0, -2.0]
materials:
  stvk: {type: elastic, density: 1000.0, youngs_modulus: 1.4e6, poisson_ratio: 0.4}
parts:
  - name: flag
    type: beam
    material: stvk
    line: {from: [0.24898979485566358, 0.2], to: [0.6, 0.2], elements: 20}
    thickness: 0.02
    width: 1.0
    plane_strain: true
    contact: true
boundary:
  - {at: [0.24898979485566358, 0.2], fix: [x, y, rz]}
probes:
  - {name: A_uy, node: {at: [0.6, 0.2]}, quantity: displacement, component: y}
  - {name: A_ux, node: {at: [0.6, 0.2]}, quantity: displacement, component: x}
metrics:
  - {name: uy_amplitude, probe: A_uy, kind: amplitude, reference: 0.0656401, relative_tolerance: 0.05, unit: m,
     window: [0.0, 10.0], note: "(max - min)/2 of Uy(A), turek_hron_csm3_pointA_reference.csv over 0-10 s"}
  - {name: uy_frequency, probe: A_uy, kind: frequency, reference: 1.094417, relative_tolerance: 0.02, unit: Hz,
     window: [0.0, 10.0], note: "zero crossings of Uy(A) - mean, same reference file and window"}
  - {name: uy_mean, probe: A_uy, kind: mean, reference: -0.0648517, unit: m, window: [0.0, 10.0],
     note: "for information (no tolerance)"}
