#!/usr/bin/env python3
"""Writes docs/figures/geometry.svg: every geometric key of a scenario file drawn
on one robot, with its reference point (README "Your first robot").

    /usr/bin/python3 scripts/geometry_figure.py   # rewrites docs/figures/geometry.svg

Proportions are examples/climbing.toml's (inches), the gap shortened to fit.
"""
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "docs", "figures", "geometry.svg")

S = 34.0                     # px per inch
L, R = 6.75, 1.5             # robot.wheelbase, robot.wheel_radius
AX, AY = 3.25, 3.0           # robot.cog
H_BODY = 5.0                 # robot.height
REST, BY = 9.0, 8.2          # slider.rest, slider.height
RAIL = (-4.5, 12.0)          # slider.rail
GAP, STEP_H = 3.2, 1.625     # step.gap, step.height
X0, Z_TOP = -10.5, 11.4      # the drawing's left edge and top, inches
W_IN = 28.5


def X(x):
    return (x - X0) * S


def Y(z):
    return (Z_TOP - z) * S


def line(x1, z1, x2, z2, cls="", extra=""):
    return f'<line x1="{X(x1):.1f}" y1="{Y(z1):.1f}" x2="{X(x2):.1f}" y2="{Y(z2):.1f}" class="{cls}" {extra}/>'


def text(x, z, s, cls="", anchor="middle", dx=0, dy=0):
    return (f'<text x="{X(x) + dx:.1f}" y="{Y(z) + dy:.1f}" text-anchor="{anchor}" class="{cls}">{s}</text>')


def hdim(x1, x2, z, label, below=False, cls="dim"):
    """A horizontal dimension from x1 to x2 at height z, label above (or below)."""
    out = [line(x1, z, x2, z, cls, 'marker-start="url(#a)" marker-end="url(#a)"')]
    out.append(text((x1 + x2) / 2, z, label, "lab", dy=16 if below else -6))
    return out


def vdim(x, z1, z2, label, left=False, cls="dim"):
    out = [line(x, z1, x, z2, cls, 'marker-start="url(#a)" marker-end="url(#a)"')]
    out.append(text(x, (z1 + z2) / 2, label, "lab", anchor="end" if left else "start", dx=-6 if left else 6, dy=4))
    return out


def main():
    riser = L + R + GAP
    ground = -R
    w, h = W_IN * S, (Z_TOP + R + 2.2) * S
    e = []
    e.append(f'<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0f}" height="{h:.0f}" viewBox="0 0 {w:.0f} {h:.0f}" '
             'font-family="DejaVu Sans, Arial, sans-serif" font-size="13">')
    e.append('<title>stepsynth: the geometric keys of a scenario file</title>')
    e.append('<defs><marker id="a" viewBox="0 0 10 10" refX="5" refY="5" markerWidth="7" markerHeight="7" '
             'orient="auto-start-reverse"><path d="M0,2 L5,5 L0,8" fill="none" stroke="#b03030"/></marker></defs>')
    e.append('<style>.g{stroke:#555;stroke-width:2;fill:none}.body{stroke:#333;stroke-width:1.5;fill:#dfe8f3}'
             '.wheel{stroke:#222;stroke-width:2;fill:#f4f4f4}.axis{stroke:#2a6;stroke-width:1.2;stroke-dasharray:6 4}'
             '.rail{stroke:#555;stroke-width:4}.dim{stroke:#b03030;stroke-width:1.2}'
             '.lab{fill:#b03030}.key{fill:#b03030;font-family:DejaVu Sans Mono,monospace}.note{fill:#333;font-size:12px}'
             '.ref{fill:#2a6}.step{fill:#d9d2c3;stroke:#555;stroke-width:1.5}</style>')
    e.append(f'<rect width="{w:.0f}" height="{h:.0f}" fill="white"/>')
    # Ground and step.
    e.append(line(X0 + 0.3, ground, riser, ground, "g"))
    e.append(f'<path d="M{X(riser):.1f},{Y(ground):.1f} L{X(riser):.1f},{Y(ground + STEP_H):.1f} '
             f'L{X(X0 + W_IN - 0.3):.1f},{Y(ground + STEP_H):.1f} L{X(X0 + W_IN - 0.3):.1f},{Y(ground):.1f} Z" class="step"/>')
    # Body box, mast, rail, slider.
    e.append(f'<rect x="{X(0):.1f}" y="{Y(H_BODY * 0.7):.1f}" width="{L * S:.1f}" height="{H_BODY * 0.7 * S:.1f}" '
             'class="body" opacity="0.8"/>')
    e.append(line(RAIL[0], BY, RAIL[1], BY, "rail"))
    for xr in RAIL:
        e.append(line(xr, BY - 0.35, xr, BY + 0.35, "g"))
    e.append(line(L * 0.5, H_BODY * 0.7, L * 0.5, BY, "g"))
    e.append(f'<rect x="{X(REST) - 0.6 * S:.1f}" y="{Y(BY) - 0.55 * S:.1f}" width="{1.2 * S:.1f}" height="{0.8 * S:.1f}" '
             'fill="#f0c040" stroke="#222"/>')
    e.append(text(REST, BY, "slider m", "note", dy=-22))
    # Wheels.
    for xa in (0.0, L):
        e.append(f'<circle cx="{X(xa):.1f}" cy="{Y(0):.1f}" r="{R * S:.1f}" class="wheel"/>')
        e.append(f'<circle cx="{X(xa):.1f}" cy="{Y(0):.1f}" r="3" fill="#222"/>')
    # Body frame at the rear axle: x_b along the axle line, z_b up.
    e.append(line(-1.0, 0, L + R + 0.6, 0, "axis"))
    e.append(line(0, -0.8, 0, BY + 1.6, "axis"))
    e.append(text(L + R + 0.6, 0, "x_b (axle line)", "ref", anchor="end", dy=-8))
    e.append(text(0, BY + 1.7, "z_b", "ref", dy=-4))
    e.append(text(-R - 0.2, 0, "origin: the rear axle", "ref", anchor="end", dy=4))
    # COG.
    e.append(f'<circle cx="{X(AX):.1f}" cy="{Y(AY):.1f}" r="6" fill="white" stroke="#222"/>'
             f'<path d="M{X(AX):.1f},{Y(AY) - 6:.1f} A6,6 0 0,1 {X(AX) + 6:.1f},{Y(AY):.1f} L{X(AX):.1f},{Y(AY):.1f} Z" fill="#222"/>'
             f'<path d="M{X(AX):.1f},{Y(AY) + 6:.1f} A6,6 0 0,1 {X(AX) - 6:.1f},{Y(AY):.1f} L{X(AX):.1f},{Y(AY):.1f} Z" fill="#222"/>')
    e.append(text(AX, AY, "base COG (M)", "note", anchor="start", dx=10, dy=-8))
    e += hdim(0, AX, AY, "a_x")
    e.append(line(0, AY, 0, 0, "dim", 'stroke-dasharray="2 3"'))
    e += vdim(AX, 0, AY, "a_y")
    e.append(text(L / 2, H_BODY * 0.7, "robot.cog = [a_x, a_y], from the rear axle's centre", "key", dy=-8))
    # Wheelbase, radius.
    e += hdim(0, L, -R - 0.55, "", below=True)
    e.append(text(L / 2, -R - 0.55, "robot.wheelbase = L", "key", dy=16))
    e.append(line(0, 0, -R * 0.707, -R * 0.707, "dim", 'marker-end="url(#a)"'))
    e.append(text(-R * 0.75, -R * 0.75, "robot.wheel_radius = r", "key", anchor="end", dx=-4, dy=2))
    e += vdim(-2.0, 0, H_BODY * 0.7, "", left=True)
    e.append(text(-2.0, H_BODY * 0.35, "robot.height = h", "key", anchor="end", dx=-6, dy=4))
    e.append(text(-2.0, H_BODY * 0.35, "(body box: drawing, default inertia)", "note", anchor="end", dx=-6, dy=20))
    # Slider keys.
    e += hdim(0, REST, BY + 1.05, "")
    e.append(text(REST / 2, BY + 1.05, "slider.rest = b_x0 (spring unstretched)", "key", dy=-6))
    e += vdim(REST + 1.0, 0, BY, "slider.height = b_y")
    e.append(text(REST + 1.0, BY / 2, "(rail above the axle line)", "note", anchor="start", dx=6, dy=20))
    e += hdim(RAIL[0], RAIL[1], BY + 2.1, "")
    e.append(text((RAIL[0] + RAIL[1]) / 2, BY + 2.1,
                  "slider.rail = [b_x min, b_x max]: end stops, from the rear axle along x_b", "key", dy=-6))
    e.append(line(RAIL[0], BY + 2.1, RAIL[0], BY, "dim", 'stroke-dasharray="2 3"'))
    e.append(line(RAIL[1], BY + 2.1, RAIL[1], BY, "dim", 'stroke-dasharray="2 3"'))
    e.append(line(REST, BY + 1.05, REST, BY, "dim", 'stroke-dasharray="2 3"'))
    e.append(text(RAIL[0], BY, "delta > 0: slider moved back (b_x = rest - delta)", "note", anchor="start", dy=22))
    # Step keys.
    e += hdim(L + R, riser, ground + 0.45, "")
    e.append(line(L + R, 0, L + R, ground + 0.45, "dim", 'stroke-dasharray="2 3"'))
    e.append(text((L + R + riser) / 2, ground + 0.45, "step.gap", "key", dy=-6))
    e.append(text(riser + 1.5, ground, "step.gap: from the front wheel's foremost point to the riser, at t = 0", "note",
                  anchor="end", dy=58))
    e += vdim(riser + 2.6, ground, ground + STEP_H, "step.height = H")
    e.append(text(riser + 0.15, ground + STEP_H, "corner", "note", anchor="start", dy=-6))
    e.append('</svg>')
    with open(OUT, "w") as f:
        f.write("\n".join(e) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
