# A wall of interface nodes (fake FE, prescribed motion, smooth start) pushed into a free block of water
# with no gravity and no tank: the contact is the only external force on the fluid, so the fluid's
# momentum change must equal minus the impulse on the wall (test RealSph.FluidMomentumChangeEqualsImpulse).
name: wall_push_free_block
dimension: 2
time: {end: 0.08, output_interval: 0.002}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0]}
numerics: {particle_spacing: 0.005}
geometry:
  domain: {min: [-0.2, -0.2], max: [0.5, 0.35]}
  fluid:
    - box: {min: [0, 0], max: [0.3, 0.15]}
contact: {exponent: 12, dp_avg: 0.005, gap: 0.75, design_pressure: 736}
structure:
  backend: fake
  fake: {dim: 2, nodes: 100, origin: [0.3025, -0.05], spacing: [0.0, 0.0025], velocity: [-0.3, 0.0], ramp: 0.03, area: 0.0025, dt: 1.0e-4}
coupling: {n_sub: auto, window_timeout_s: 60}
