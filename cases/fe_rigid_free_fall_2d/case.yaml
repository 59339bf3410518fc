# Free fall of a rigid 2D box, thrown sideways and spinning: x(t) = x0 + u0 t, y(t) = y0 + v0 t - g t^2/2,
# angle(t) = omega0 t. Central difference is exact for constant acceleration (see README).
case: fe_rigid_free_fall_2d
dimension: 2
time: {end: 1.0, output_interval: 0.01, max_step: 1.0e-3}
gravity: [0, -9.81]
parts:
  - name: box
    type: rigid
    shape:
      polygon: {points: [[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]], node_spacing: 0.1}
    mass: 100.0
    velocity: [2.0, 7.95]
    angular_velocity: 90.0   # deg/s
probes:
  - {name: y_cg, body: box, quantity: position, component: y}
  - {name: x_cg, body: box, quantity: position, component: x}
  - {name: vy_cg, body: box, quantity: velocity, component: y}
  - {name: angle, body: box, quantity: angle}
metrics:
  - {name: y_cg_final, probe: y_cg, kind: final, reference: 3.045, tolerance: 1.0e-9, unit: m,
     note: "y0 + v0 t - g t^2/2 at t = 1 s (0 + 7.95 - 4.905)"}
  - {name: x_cg_final, probe: x_cg, kind: final, reference: 2.0, tolerance: 1.0e-9, unit: m, note: "x0 + u0 t"}
  - {name: angle_final, probe: angle, kind: final, reference: 90.0, tolerance: 1.0e-9, unit: deg, note: "omega0 t"}
