#!/usr/bin/python3
"""Writes the 3D CALM buoy's case files (case.yaml at dp 1.5 m, dp_0.75.yaml) from its parameters.

Campbell & Vignjevic, section 4.4: a 400 t cylindrical buoy of 12 m diameter moored by six lines of 200
trusses each in a 12 m regular wave of period 15 s, in a 430.5 x 36 m flume; the FE sub-cycled; a coupled
dynamic relaxation of the moored body first; the lines outside the water (FE only). The choices the paper
does not give are stated in README.md (buoy height 6 m, depth 21 m, the lines' L, w, EA and anchor radius).
Run: /usr/bin/python3 cases/calm_buoy/make_cases.py  (rewrites both files beside it).
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))

RHO = 1025.0               # sea water
G = 9.81
DEPTH = 21.0               # as calm_buoy_2d (14 dp at 1.5 m, 28 at 0.75 m)
LX, LY = 430.5, 36.0       # the paper's flume
WALL_TOP = 35.0            # the 2D section's crest reached +10.6 m over 21 m: walls to 35 m (README)
MASS = 400.0e3
R, HEIGHT = 6.0, 6.0       # D = 12 m (the paper); height 6 m chosen (README)
XC, YC = 199.5, 18.0       # the buoy's axis (as calm_buoy_2d: its faces on the lattice's cell edges)
KEEL0 = 18.0               # the keel starts 0.45 m above its draft (as calm_buoy_2d), on a cell edge
N_LINES = 6
ANCHOR_SPAN = 94.7         # horizontal fairlead-to-anchor distance at the start (as calm_buoy_2d)
LINE_LENGTH = 100.0
LINE_ELEMENTS = 200        # the paper's count
LINE_AREA = 0.1            # w = rho_FE A g = 1000 N/m, EA = 1e9 N (README)
CHAIN_DENSITY = 1019.368
CHAIN_E = 1.0e10


def draft_free():
    return MASS / (RHO * math.pi * R * R)


def node_spacing(dp):
    # about dp/4 (the 2D floats' rule, docs/notes/issue-4.md), rounded so that the rim holds a multiple of
    # 6 nodes (the fairleads at 60 degrees are rim nodes): n_around = 102 at 1.5 m, 204 at 0.75 m
    n = 6 * math.ceil(2 * math.pi * R / (dp / 4) / 6 - 1e-9)
    return 2 * math.pi * R / n * 1.0008, n  # 0.08 % above the exact arc, so that ceil() gives n


def fmt(v):
    return f"{v:.10g}"


# The relaxation: 30 s, as calm_buoy_2d. Session 4's dp 1.5 m run used 10 s (the buoy's kinetic energy had
# fallen to 1e-4 of its peak by 7.6 s in a first run), but the fluid's was still 0.3 of its peak at 10 s (the
# SPH's warning): the start's kick sloshes the 430 m flume for longer (docs/notes/issue-13.md, Session 4).
def case(dp, end, name, relaxation=30.0, timing_note="", output_interval=0.1):
    ns, n_around = node_spacing(dp)
    zc = KEEL0 + HEIGHT / 2
    hole_r = R + dp / 2   # the hole dp/2 wider than the buoy: no particle inside the contact layer (as rising_cylinder)
    lines, bnds, probes = [], [], []
    for j in range(N_LINES):
        th = 2 * math.pi * j / N_LINES
        c, s = math.cos(th), math.sin(th)
        fair = (XC + R * c, YC + R * s, KEEL0)
        anc = (XC + (R + ANCHOR_SPAN) * c, YC + (R + ANCHOR_SPAN) * s, 0.0)
        nm = f"line_{j}"
        lines.append(f"    - {{name: {nm}, type: cable, material: chain, area: {LINE_AREA},\n"
                     f"       line: {{from: [{fmt(anc[0])}, {fmt(anc[1])}, 0.0], to: [{fmt(fair[0])}, {fmt(fair[1])}, {fmt(KEEL0)}], "
                     f"elements: {LINE_ELEMENTS}, length: {LINE_LENGTH}}}}}")
        bnds.append(f"    - {{at: [{fmt(anc[0])}, {fmt(anc[1])}, 0.0], fix: [x, y, z]}}")
        probes += [f"    - {{name: {nm}.fairlead_tension, cable: {nm}, quantity: tension, end: to, component: magnitude}}",
                   f"    - {{name: {nm}.anchor_tension, cable: {nm}, quantity: tension, end: from, component: magnitude}}",
                   f"    - {{name: {nm}.fairlead_x, node: {{at: [{fmt(fair[0])}, {fmt(fair[1])}, {fmt(KEEL0)}]}}, quantity: position, component: x}}",
                   f"    - {{name: {nm}.fairlead_y, node: {{at: [{fmt(fair[0])}, {fmt(fair[1])}, {fmt(KEEL0)}]}}, quantity: position, component: y}}",
                   f"    - {{name: {nm}.fairlead_z, node: {{at: [{fmt(fair[0])}, {fmt(fair[1])}, {fmt(KEEL0)}]}}, quantity: position, component: z}}"]
    # the body's centre of gravity (buoy.x, buoy.y, buoy.z), velocity and rotation vector are history columns of
    # every rigid body already
    for tag, z in (("keel", KEEL0), ("top", KEEL0 + HEIGHT)):
        for comp in "xyz":
            probes.append(f"    - {{name: {tag}_centre.{comp}, node: {{at: [{fmt(XC)}, {fmt(YC)}, {fmt(z)}]}}, quantity: position, component: {comp}}}")
    gauges = [("level", 150.0, YC), ("g_up", 170.0, YC), ("g_down", 229.0, YC),
              ("at_buoy_up", XC - R - 3.0, YC), ("at_buoy_side", XC, 3.0), ("at_buoy_down", XC + R + 3.0, YC),
              ("over_buoy", XC, YC)]
    gauge_lines = []
    for nm, x, y in gauges:
        zmin = KEEL0 + HEIGHT - 1.0 if nm == "over_buoy" else 0.0
        gauge_lines.append(f"  - {{name: {nm}, type: wave_gauge, position: [{fmt(x)}, {fmt(y)}], z_min: {fmt(zmin)}, "
                           f"z_max: {WALL_TOP}, still_water_level: {DEPTH}, interval: {min(0.1, output_interval)}}}")
    d_a = draft_free()
    text = f"""# {name}: the paper's moored CALM buoy in 3D (Campbell & Vignjevic, section 4.4): a 400 t cylinder of D = 12 m
# (height 6 m chosen; free draft 400 t / (rho pi 6^2) = {d_a:.4f} m) on six lines of 200 trusses, in a 12 m regular
# wave of period 15 s from a piston paddle, the paper's 430.5 x 36 m flume, depth 21 m; a coupled dynamic
# relaxation ({relaxation:g} s, rotation held) settles the draft and the pretension, then {end:g} s of the wave.
# Written by cases/calm_buoy/make_cases.py (edit that, not this); choices and figures in README.md.{timing_note}
name: {name}
dimension: 3
gravity: [0, 0, -9.81]
time:
  end: {end}
  output_interval: {output_interval}
  fields_interval: 1.0
fluid:
  density: {RHO:g}            # sea water
  sound_speed: 180         # 10 sqrt(g (h + H)), h = 20 m, H = 12 m (as calm_buoy_2d)
numerics:
  particle_spacing: {dp}
  kernel: wendland_c2
motions:
  paddle: {{type: piston_wave, wave: regular, depth: {DEPTH}, height: 12.0, period: 15.0, order: 1, ramp: 30.0}}
damping_zones:
  - {{from: [235.5, 0, 0], to: [430.5, 0, 0], strength: 0.25}}   # [1/s] (as run; stated as 0.5 before the damping fix of issue 11)
geometry:
  # 60 m high: calm_buoy_2d's dp 0.75 m run stopped at t = 55 s with a spray particle from the steep wave above
  # its 41 m domain (docs/notes/issue-13.md, Session 4)
  domain: {{min: [-20.0, -6.0, -6.0], max: [436.5, 42.0, 60.0]}}
  fluid:
    - difference:
        - box: {{min: [0.0, 0.0, 0.0], max: [{LX}, {LY}, {DEPTH}]}}
        # the buoy's keel on a cell edge, the hole dp/2 wider than its radius: no particle starts inside
        # the contact layer; it sinks to its draft in the relaxation
        - cylinder: {{center: [{fmt(XC)}, {fmt(YC)}, {fmt(KEEL0)}], radius: {fmt(hole_r)}, axis: z, length: 12.0}}
  walls:
    - tank: {{min: [-15.0, 0.0, 0.0], max: [{LX}, {LY}, {WALL_TOP}], layers: 3, open_top: true}}
    - box: {{min: [-4.5, 0.0, 0.0], max: [0.0, {LY}, {WALL_TOP}]}}
      motion: paddle
probes:
{chr(10).join(gauge_lines)}
relaxation:
  damping: 1               # [1/s], fluid damping during the coupled relaxation (as run; stated as 2 before the damping fix) (as calm_buoy_2d)
contact:
  # the floats' contact layer (gap 0.75 dp, n = 12; docs/notes/issue-4.md); the mean hydrostatic pressure on the
  # wetted faces at draft 3.5 m: (35.2 kPa x 113 m2 keel + 17.6 kPa x 132 m2 side) / 245 m2 ~ 25.7 kPa
  exponent: 12
  dp_avg: {dp}
  gap: 0.75
  design_pressure: 25700
structure:
  backend: fe
  case: {name}_structure
  time: {{max_step: 1.0e-3}}
  relaxation: {{damping: 1.0, max_time: {relaxation}}}   # the FE's damping in the coupled relaxation [1/s]
  materials:
    # w = rho A g = 1000 N/m (a chain's submerged weight), EA = 1e9 N
    chain: {{type: elastic, density: {CHAIN_DENSITY}, youngs_modulus: {CHAIN_E:g}}}
  parts:
    - name: buoy
      type: rigid
      shape:
        # nodes about dp/4 apart ({n_around} around the rim; the fairleads are rim nodes of the keel)
        cylinder: {{centre: [{fmt(XC)}, {fmt(YC)}, {fmt(zc)}], radius: {R}, length: {HEIGHT}, node_spacing: {ns:.6f}}}
      mass: {MASS}
      constraints:
        - {{dofs: [rx, ry, rz], phase: relaxation}}
    # six lines of 200 trusses (the paper's count) from seabed anchors to the keel's rim at 0, 60, ... 300 deg
{chr(10).join(lines)}
  boundary:
{chr(10).join(bnds)}
  seabed: {{level: 0.0}}
  probes:
{chr(10).join(probes)}
coupling:
  n_sub: auto
  relaxation: {{duration: {relaxation}, constraints: no_rotation}}
  # a resumable state (wavestrike run --resume) every 2 s of the transient: the dp 1.5 m run takes hours
  restart_interval: 2.0
  window_timeout_s: 600
"""
    return text


def main():
    with open(os.path.join(HERE, "case.yaml"), "w") as f:
        f.write(case(1.5, 60.0, "calm_buoy"))
    # case.yaml with a 10 s relaxation (session 4's first run): the whole job (10 + 60 s) fits the few hours a
    # session has on the loaded machine, where case.yaml's 30 + 60 s does not (docs/notes/issue-13.md, Session 5)
    with open(os.path.join(HERE, "relaxation_10s.yaml"), "w") as f:
        f.write(case(1.5, 60.0, "calm_buoy_relaxation_10s", relaxation=10.0,
                     timing_note="\n# case.yaml with a 10 s relaxation instead of 30 s (docs/notes/issue-13.md, Session 5)."))
    with open(os.path.join(HERE, "dp_0.75.yaml"), "w") as f:
        f.write(case(0.75, 60.0, "calm_buoy_dp_0.75"))
    # the timing run of dp 0.75 m: 0.5 s of relaxation and 0.5 s of the transient, output every 0.25 s (a coupled
    # job writes the particles at every output time: 140 MB a frame at 0.75 m)
    with open(os.path.join(HERE, "dp_0.75_timing.yaml"), "w") as f:
        f.write(case(0.75, 0.5, "calm_buoy_dp_0.75_timing", relaxation=0.5, output_interval=0.25,
                     timing_note="\n# The timing run of dp_0.75.yaml: 0.5 s of relaxation + 0.5 s of the transient (docs/notes/issue-13.md)."))
    print("draft (free) =", draft_free(), "node spacing", node_spacing(1.5), node_spacing(0.75))


if __name__ == "__main__":
    main()
