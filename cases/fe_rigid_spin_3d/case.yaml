# Torque-free spinning rigid box with three distinct principal moments (no gravity). The spin is mostly
# about the major axis (z, stable) with a perturbation, so the body precesses and nutates. The angular
# momentum is conserved exactly by the flow; the kinetic energy is conserved by the flow and to O(dt^2)
# by the splitting integrator. 1e4 steps.
case: fe_rigid_spin_3d
dimension: 3
time: {end: 5.0, output_interval: 0.005, max_step: 5.0e-4}
output: {fields: false}
parts:
  - name: block
    type: rigid
    shape:
      box: {centre: [0, 0, 0], size: [1.0, 0.6, 0.3], node_spacing: 0.15}
    mass: 10.0
    angular_velocity: [30.0, 20.0, 170.0]   # deg/s
probes:
  - {name: L_x, body: block, quantity: angular_momentum, component: x}
  - {name: L_y, body: block, quantity: angular_momentum, component: y}
  - {name: L_z, body: block, quantity: angular_momentum, component: z}
  - {name: L_mag, body: block, quantity: angular_momentum, component: magnitude}
  - {name: w_z, body: block, quantity: angular_velocity, component: z}
  - {name: w_x, body: block, quantity: angular_velocity, component: x}
  - {name: ke, energy: kinetic}
metrics:
  - {name: angular_momentum_drift, probe: L_mag, kind: max_relative_drift, tolerance: 1.0e-10, unit: "-",
     note: "max |L(t)| - |L(0)| relative, torque-free: conserved exactly"}
  - {name: angular_momentum_x_drift, probe: L_x, kind: max_relative_drift, tolerance: 1.0e-10, unit: "-"}
  - {name: angular_momentum_z_drift, probe: L_z, kind: max_relative_drift, tolerance: 1.0e-10, unit: "-"}
  - {name: kinetic_energy_drift, probe: ke, kind: max_relative_drift, tolerance: 1.0e-6, unit: "-",
     note: "torque-free: kinetic energy conserved"}
