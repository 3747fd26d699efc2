"""Which hub.csv channels a time history shows, and over what range (plot_results.py).

A channel is drawn when it varies: its peak-to-peak range exceeds both a share of its
magnitude (REL_CONSTANT of max |value|) and an absolute floor of its unit (a ripple of
a few digits of a settled load is not a signal). A channel that does not vary is named
with its mean instead of getting a panel. A drawn channel's axis spans at least
REL_SPAN of its magnitude (and an absolute minimum), so a small variation is drawn
small, not stretched over the panel.
"""
import math

REL_CONSTANT = 0.005  # range below 0.5 % of the magnitude: constant
REL_SPAN = 0.05  # an axis spans at least 5 % of the magnitude


class Channel:
    def __init__(self, column, symbol, unit, scale, floor, min_span, relative=True):
        self.column = column  # hub.csv column
        self.symbol = symbol  # mathtext for the label
        self.unit = unit  # unit shown (after scale)
        self.scale = scale  # hub.csv unit -> shown unit
        self.floor = floor  # (shown unit) ranges below this are constant
        self.min_span = min_span  # (shown unit) smallest axis span
        self.relative = relative  # False for positions (their magnitude is arbitrary)

    def label(self):
        return f"{self.symbol} ({self.unit})"


# Loads (TYDEX W) in one group, the hub's motion in the other; in hub.csv's order.
LOADS = [
    Channel("Fx_N", "$F_x$", "N", 1.0, 0.5, 5.0),
    Channel("Fy_N", "$F_y$", "N", 1.0, 0.5, 5.0),
    Channel("Fz_N", "$F_z$", "N", 1.0, 0.5, 5.0),
    Channel("Mx_Nm", "$M_x$", "N m", 1.0, 0.05, 0.5),
    Channel("My_Nm", "$M_y$", "N m", 1.0, 0.05, 0.5),
    Channel("Mz_Nm", "$M_z$", "N m", 1.0, 0.05, 0.5),
]
MOTION = [
    Channel("slip", r"slip $\kappa$", "-", 1.0, 1e-4, 0.01),
    Channel("slip_angle_rad", r"slip angle $\alpha$", "deg", 180.0 / math.pi, 0.01, 0.5),
    Channel("vx_mps", "$v_x$", "m/s", 1.0, 1e-4, 0.01),
    Channel("vy_mps", "$v_y$", "m/s", 1.0, 1e-4, 0.01),
    Channel("omega_radps", r"spin rate $\omega$", "rad/s", 1.0, 1e-3, 0.05),
    Channel("z_m", "hub height $z$", "mm", 1e3, 0.01, 1.0, relative=False),
]


def finite(values):
    return [v for v in values if math.isfinite(v)]


def varies(ch, values):
    """True when the channel's range (in shown units) is more than a ripple."""
    v = [ch.scale * x for x in finite(values)]
    if not v:
        return False
    rng = max(v) - min(v)
    mag = max(abs(x) for x in v) if ch.relative else 0.0
    return rng > max(REL_CONSTANT * mag, ch.floor)


def limits(ch, values):
    """(lo, hi) of the axis in shown units: the data with 5 % margins, widened about the
    data's middle to the smallest span the channel's magnitude allows."""
    v = [ch.scale * x for x in finite(values)] or [0.0]  # no finite value: around 0
    lo, hi = min(v), max(v)
    mag = max(abs(x) for x in v) if ch.relative else 0.0
    span = max(1.1 * (hi - lo), REL_SPAN * mag, ch.min_span)
    mid = 0.5 * (lo + hi)
    return mid - span / 2, mid + span / 2


def constant_text(ch, values):
    """'F_z = 1500 N': the mean to 4 digits, 0 below the channel's floor."""
    v = [ch.scale * x for x in finite(values)]
    if not v:
        return None
    m = sum(v) / len(v)
    if abs(m) < ch.floor:
        m = 0.0
    return f"{ch.symbol} = {m:.4g}" + ("" if ch.unit == "-" else f" {ch.unit}")


def select(cols):
    """-> (loads drawn, motion drawn, constant channels) for a dict of column arrays.
    With nothing varying, F_z and z are drawn (a plot without a channel says nothing)."""
    drawn = [[c for c in group if c.column in cols and varies(c, cols[c.column])]
             for group in (LOADS, MOTION)]
    const = [c for c in LOADS + MOTION
             if c.column in cols and c not in drawn[0] and c not in drawn[1]]
    if not drawn[0] and not drawn[1]:
        drawn = [[c for c in LOADS if c.column == "Fz_N" and c.column in cols],
                 [c for c in MOTION if c.column == "z_m" and c.column in cols]]
        const = [c for c in const if c not in drawn[0] and c not in drawn[1]]
    return drawn[0], drawn[1], const
