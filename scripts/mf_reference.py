#!/usr/bin/env python3
"""Independent reference values for tests/magicformula/mf_reference_test.cpp.

Implements the steady-state Magic Formula directly from the published equations
(Pacejka 2012, section 4.3.2, eqs 4.E1-4.E78; TNO forms of Besselink, Schmeitz &
Pacejka 2010, appendix, for Bt, Dt, alpha_eq, s, Mx, My; MF 5.2 forms for 5.2 files),
with its own minimal .tir reader. It does not call or share code with the C++ library.
Run once; the printed numbers are written as constants into the C++ test:

    python3 scripts/mf_reference.py examples/tir
"""
import math
import re
import sys


def read_tir(path):
    """Returns {KEY: float} for every numeric KEY = value line (last one wins)."""
    vals = {}
    for line in open(path, encoding="latin-1"):
        line = line.split("$")[0].strip()
        if not line or line.startswith("!") or line.startswith("["):
            continue
        m = re.match(r"([A-Za-z0-9_]+)\s*=\s*(.+)", line)
        if not m:
            continue
        try:
            vals[m.group(1).upper()] = float(m.group(2).strip())
        except ValueError:
            pass
    return vals


class P:
    """Coefficient access with the published defaults for absent keys."""

    DEFAULTS = {"PKY4": 2.0, "Q_RE0": 1.0, "LMUV": 0.0}

    def __init__(self, vals):
        self.v = vals

    def __getattr__(self, k):
        if k in self.v:
            return self.v[k]
        if k in self.DEFAULTS:
            return self.DEFAULTS[k]
        if k.startswith("L"):  # scaling factors
            return 1.0
        return 0.0


def sign(x):
    return 1.0 if x >= 0 else -1.0


def mf(B, C, D, E, x):
    return D * math.sin(C * math.atan(B * x - E * (B * x - math.atan(B * x))))


def evaluate(p, v52, Fz, kappa, alpha, gamma, Vx, press, omega, book=False):
    """book: alpha* = tan(alpha) sgn(Vx), gamma* = sin(gamma) (Pacejka 2012, 4.E3-4.E4) in
    the equations the book writes with them; the TNO forms (Bt, Dt, s, Mx, My) and
    mu_x (4.E13) keep gamma itself."""
    eps = 1e-6
    a_s = math.tan(alpha) * sign(Vx) if book else alpha
    g_s = math.sin(gamma) if book else gamma
    Fz0 = p.FNOMIN
    Fz0p = p.LFZO * Fz0
    dfz = (Fz - Fz0p) / Fz0p
    dpi = 0.0 if v52 else (press - p.NOMPRES) / p.NOMPRES
    R0 = p.UNLOADED_RADIUS
    V0 = p.LONGVL
    Vsy = math.tan(alpha) * abs(Vx)
    Vc = math.hypot(Vx, Vsy)
    cos_ap = Vx / (Vc + eps)
    lmux = p.LMUX
    lmuy = p.LMUY
    g = gamma
    gx = g * (p.LGAX if v52 else 1.0)
    gy = g_s * (p.LGAY if v52 else 1.0)
    gz = g * (p.LGAZ if v52 else 1.0)  # TNO forms
    gzs = g_s * (p.LGAZ if v52 else 1.0)  # book forms

    # Fx0
    Cx = p.PCX1 * p.LCX
    mux = (p.PDX1 + p.PDX2 * dfz) * (1 + p.PPX3 * dpi + p.PPX4 * dpi**2) * (1 - p.PDX3 * gx**2) * lmux
    Dx = mux * Fz
    Kxk = Fz * (p.PKX1 + p.PKX2 * dfz) * math.exp(p.PKX3 * dfz) * (1 + p.PPX1 * dpi + p.PPX2 * dpi**2) * p.LKX
    Bx = Kxk / (Cx * Dx + eps)
    SHx = (p.PHX1 + p.PHX2 * dfz) * p.LHX
    SVx = Fz * (p.PVX1 + p.PVX2 * dfz) * p.LVX * lmux
    kx = kappa + SHx
    Ex = min((p.PEX1 + p.PEX2 * dfz + p.PEX3 * dfz**2) * (1 - p.PEX4 * sign(kx)) * p.LEX, 1.0)
    Fx0 = mf(Bx, Cx, Dx, Ex, kx) + SVx

    # Fy0
    def kya(gam):
        return (p.PKY1 * Fz0p * (1 + p.PPY1 * dpi) * (1 - p.PKY3 * abs(gam))
                * math.sin(p.PKY4 * math.atan(Fz / Fz0p / ((p.PKY2 + p.PKY5 * gam**2) * (1 + p.PPY2 * dpi))))
                * p.LKY)

    def fy0(gam):
        Kya = kya(gam)
        if v52:
            SHy = (p.PHY1 + p.PHY2 * dfz) * p.LHY + p.PHY3 * gam
            SVy = Fz * ((p.PVY1 + p.PVY2 * dfz) * p.LVY + (p.PVY3 + p.PVY4 * dfz) * gam) * lmuy
        else:
            Kyg0 = Fz * (p.PKY6 + p.PKY7 * dfz) * (1 + p.PPY5 * dpi) * p.LKYC
            SVyg = Fz * (p.PVY3 + p.PVY4 * dfz) * gam * p.LKYC * lmuy
            SHy = (p.PHY1 + p.PHY2 * dfz) * p.LHY + (Kyg0 * gam - SVyg) / (Kya + eps * sign(Kya))
            SVy = Fz * (p.PVY1 + p.PVY2 * dfz) * p.LVY * lmuy + SVyg
        ay = a_s + SHy
        Cy = p.PCY1 * p.LCY
        muy = (p.PDY1 + p.PDY2 * dfz) * (1 + p.PPY3 * dpi + p.PPY4 * dpi**2) * (1 - p.PDY3 * gam**2) * lmuy
        Dy = muy * Fz
        Ey = min((p.PEY1 + p.PEY2 * dfz) * (1 + p.PEY5 * gam**2 - (p.PEY3 + p.PEY4 * gam) * sign(ay)) * p.LEY, 1.0)
        By = Kya / (Cy * Dy + eps * sign(Cy * Dy))
        return mf(By, Cy, Dy, Ey, ay) + SVy, dict(Kya=Kya, SHy=SHy, SVy=SVy, By=By, Cy=Cy, muy=muy)

    Fy0, y = fy0(gy)

    # combined
    Bxa = (p.RBX1 + p.RBX3 * g_s**2) * math.cos(math.atan(p.RBX2 * kappa)) * p.LXAL
    Cxa = p.RCX1
    Exa = min(p.REX1 + p.REX2 * dfz, 1.0)
    SHxa = p.RHX1

    def gfun(B, C, E, x):
        return math.cos(C * math.atan(B * x - E * (B * x - math.atan(B * x))))

    Gxa = gfun(Bxa, Cxa, Exa, a_s + SHxa) / gfun(Bxa, Cxa, Exa, SHxa)
    Fx = Gxa * Fx0

    def gyk(gam):
        Byk = (p.RBY1 + p.RBY4 * gam**2) * math.cos(math.atan(p.RBY2 * (a_s - p.RBY3))) * p.LYKA
        Cyk = p.RCY1
        Eyk = min(p.REY1 + p.REY2 * dfz, 1.0)
        SHyk = p.RHY1 + p.RHY2 * dfz
        return gfun(Byk, Cyk, Eyk, kappa + SHyk) / gfun(Byk, Cyk, Eyk, SHyk)

    DVyk = y["muy"] * Fz * (p.RVY1 + p.RVY2 * dfz + p.RVY3 * g_s) * math.cos(math.atan(p.RVY4 * a_s))
    SVyk = DVyk * math.sin(p.RVY5 * math.atan(p.RVY6 * kappa)) * p.LVYKA
    Gyk = gyk(g_s)
    Fy = Gyk * Fy0 + SVyk

    # Mz
    Kya = y["Kya"]
    Kyap = Kya + eps * sign(Kya)
    SHf = y["SHy"] + y["SVy"] / Kyap
    ar = a_s + SHf
    SHt = p.QHZ1 + p.QHZ2 * dfz + (p.QHZ3 + p.QHZ4 * dfz) * gzs
    at = a_s + SHt
    Bt = (p.QBZ1 + p.QBZ2 * dfz + p.QBZ3 * dfz**2) * (1 + p.QBZ4 * gz + p.QBZ5 * abs(gz)) * p.LKY / lmuy
    Ct = p.QCZ1
    Dt = (p.QDZ1 + p.QDZ2 * dfz) * (1 - p.PPZ1 * dpi) * (1 + p.QDZ3 * gz + p.QDZ4 * gz**2) * Fz * (R0 / Fz0p) * p.LTR
    Et = min((p.QEZ1 + p.QEZ2 * dfz + p.QEZ3 * dfz**2) * (1 + (p.QEZ4 + p.QEZ5 * gzs) * (2 / math.pi) * math.atan(Bt * Ct * at)), 1.0)
    Br = p.QBZ9 * p.LKY / lmuy + p.QBZ10 * y["By"] * y["Cy"]
    Dr = (Fz * R0 * ((p.QDZ6 + p.QDZ7 * dfz) * p.LRES
                     + ((p.QDZ8 + p.QDZ9 * dfz) * (1 + p.PPZ2 * dpi) + (p.QDZ10 + p.QDZ11 * dfz) * abs(gzs)) * gzs * p.LKZC)
          * lmuy * sign(Vx) * math.cos(a_s))
    r = (Kxk / Kyap) * kappa
    ar_eq = math.atan(math.sqrt(math.tan(ar) ** 2 + r**2)) * sign(ar)
    at_eq = math.atan(math.sqrt(math.tan(at) ** 2 + r**2)) * sign(at)
    s = R0 * (p.SSZ1 + p.SSZ2 * (Fy / Fz0) + (p.SSZ3 + p.SSZ4 * dfz) * gz) * p.LS
    Mzr = Dr * math.cos(math.atan(Br * ar_eq))
    t = Dt * math.cos(Ct * math.atan(Bt * at_eq - Et * (Bt * at_eq - math.atan(Bt * at_eq)))) * cos_ap
    if v52:
        Mz = -t * (Fy - SVyk) + Mzr + s * Fx
    else:
        Fy0g0, _ = fy0(0.0)
        Mz = -t * Gyk * Fy0g0 + Mzr + s * Fx  # Fy' = Gyk Fy0(gamma = 0)  (4.E74)

    # Mx (TNO form)
    Mx = (R0 * Fz * p.LMX * (p.QSX1 * p.LVMX - p.QSX2 * g * (1 + p.PPMX1 * dpi) + p.QSX3 * Fy / Fz0
                             + p.QSX4 * math.cos(p.QSX5 * math.atan((p.QSX6 * Fz / Fz0) ** 2))
                             * math.sin(p.QSX7 * g + p.QSX8 * math.atan(p.QSX9 * Fy / Fz0))
                             + p.QSX10 * math.atan(p.QSX11 * Fz / Fz0) * g)
          + R0 * p.LMX * (Fy * (p.QSX13 + p.QSX14 * abs(g)) - Fz * p.QSX12 * g * abs(g)))

    # My (TNO A48; 5.2 form)
    vr = Vx / V0
    if v52:
        My = -R0 * Fz * p.LMY * (p.QSY1 + p.QSY2 * Fx / Fz0 + p.QSY3 * abs(vr) + p.QSY4 * vr**4)
    else:
        My = (-R0 * Fz0 * p.LMY * (p.QSY1 + p.QSY2 * Fx / Fz0 + p.QSY3 * abs(vr) + p.QSY4 * vr**4
                                   + (p.QSY5 + p.QSY6 * Fz / Fz0) * g**2)
              * (Fz / Fz0) ** p.QSY7 * (press / p.NOMPRES) ** p.QSY8)

    # Re (omega given)
    Romega = R0 * (p.Q_RE0 + p.Q_V1 * (omega * R0 / V0) ** 2)
    Cz = p.VERTICAL_STIFFNESS * (1 + p.PFZ1 * dpi)
    Re = Romega - Fz0 / Cz * (p.DREFF * math.atan(p.BREFF * Fz / Fz0) + p.FREFF * Fz / Fz0)

    # Lateral relaxation length: MF 5.2 PTY law (plain gamma); 6.x Kya / Cy (Besselink 2010)
    if v52:
        sigy = (p.PTY1 * math.sin(2 * math.atan(Fz / (p.PTY2 * Fz0p))) * (1 - p.PKY3 * abs(g * p.LGAY))
                * R0 * p.LFZO * p.LSGAL)
    else:
        Cy_s = p.LATERAL_STIFFNESS * (1 + p.PCFY1 * dfz + p.PCFY2 * dfz**2) * (1 + p.PCFY3 * dpi)
        sigy = abs(Kya / Cy_s)

    return dict(Fx=Fx, Fy=Fy, Mz=Mz, Mx=Mx, My=My, Kxk=Kxk, Kya=Kya, mux=mux, muy=y["muy"],
                t=t, Mzr=Mzr, Re=Re, Fx0=Fx0, Fy0=Fy0, sigy=sigy)


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else "examples/tir"
    cases = [
        ("MagicFormula61_Parameters.tir", False, (5000.0, 0.05, 0.08, 0.03, 20.0, 240000.0, 55.0)),
        ("MagicFormula62_Parameters.tir", False, (7500.0, -0.08, -0.04, -0.02, 12.0, 280000.0, 33.0)),
        ("MagicFormula52_Parameters.tir", True, (4000.0, 0.03, -0.06, 0.05, 25.0, 0.0, 65.0)),
    ]
    if len(sys.argv) > 2 and sys.argv[2] == "--camber":
        camber_sweep(d, cases)
        return
    for name, v52, args in cases:
        p = P(read_tir(f"{d}/{name}"))
        r = evaluate(p, v52, *args)
        print(f"// {name}: Fz, kappa, alpha, gamma, Vx, p, omega = {args}")
        for k, val in r.items():
            print(f"  {{\"{k}\", {val!r}}},")


CAMBER_CHANNELS = ("Fx", "Fy", "Mz", "Mx", "My", "mux", "muy", "t", "Mzr", "sigy")
CAMBER_SWEEP = (-0.08, -0.04, 0.02, 0.06, 0.1)


def camber_sweep(d, cases):
    """Camber sweeps at each case's slip point, TNO (alpha, gamma) and book (alpha*, gamma*)
    slip, printed as C++ rows {file, book, gamma, {channels...}} for mf_reference_test.cpp."""
    print("// channels: " + ", ".join(CAMBER_CHANNELS))
    for name, v52, args in cases:
        p = P(read_tir(f"{d}/{name}"))
        for book in (False, True):
            for gam in CAMBER_SWEEP:
                a = list(args)
                a[3] = gam
                r = evaluate(p, v52, *a, book=book)
                vals = ", ".join(repr(r[k]) for k in CAMBER_CHANNELS)
                print(f'    {{"{name}", {str(book).lower()}, {gam!r}, {{{vals}}}}},')


if __name__ == "__main__":
    main()
