# Hanging cable between two anchors at the same height, relaxed under gravity to the elastic catenary
# (Irvine 1981). Span 10 m, unstretched length 12 m, w = rho A g = 77.0 N/m, EA = 1e6 N, 40 tension-only
# truss elements. The mesh starts stress free on a parabola of the same length (the cable primitive's
# initial shape) and relaxes to the catenary under dynamic relaxation.
case: fe_catenary
dimension: 2
time: {end: 0.0, output_interval: 0.1}
gravity: [0, -9.81]
relaxation: {damping: 3.0, tolerance: 1.0e-12, hold_steps: 200, max_time: 60.0}
materials:
  chain: {type: elastic, density: 7850.0, youngs_modulus: 1.0e9}
parts:
  - name: line
    type: cable
    material: chain
    line: {from: [0, 0], to: [10, 0], elements: 40, length: 12.0}
    area: 1.0e-3
    tension_only: true
boundary:
  - {at: [0, 0], fix: [x, y]}
  - {at: [10, 0], fix: [x, y]}
probes:
  - {name: anchor_tension, node: {at: [0, 0]}, quantity: reaction, component: magnitude}
  - {name: anchor_horizontal, node: {at: [0, 0]}, quantity: reaction, component: x}
  - {name: mid_height, node: {at: [5, -3], nearest: true}, quantity: position, component: y}
metrics:
  - {name: end_tension, probe: anchor_tension, kind: relaxed, reference: 586.347, relative_tolerance: 0.01, unit: N,
     note: "anchor reaction vs elastic catenary T = sqrt(H^2 + (wL/2)^2), H from the span equation (Irvine 1981)"}
  - {name: horizontal_tension, probe: anchor_horizontal, kind: relaxed, reference: -360.986, relative_tolerance: 0.01,
     unit: N, note: "horizontal tension H (reaction on the left anchor points left)"}
  - {name: sag, probe: mid_height, kind: relaxed, reference: -2.92782, tolerance: 0.05, unit: m,
     note: "mid-span sag (H/w)(sqrt(1 + (wL/2H)^2) - 1) + wL^2/(8EA); tolerance 0.5 % of the 10 m span"}
