#!/usr/bin/env python3
"""Independent reference curves of the servo-valve model (docs/model.md §2-§7, E20).

A separate implementation in pure Python (standard library only), written from the
text of docs/model.md and not from the Rust code, for tests that compare the program
with an independent computation.

Usage:  python3 tools/reference-adapted/curves.py DESIGN.toml > DESIGN.csv
        python3 tools/reference-adapted/curves.py --figures DESIGN.toml > DESIGN.figures.csv

The design file is in the project's format (one body, no back-up stage). An optional
[slot.chamber2] table gives the slot of edges c and d (E20); [slot] is then the slot
of edges a and b, and of all four edges when [slot.chamber2] is absent.

Output: 41 openings, -100...100 % of x_max in steps of 5 %, with the columns
  opening_pct, opening_mm, flow_l_min      (ports shorted, load flow Q_L = Q_b - Q_a)
  p1_bar, p2_bar, leakage_l_min            (ports blocked, Q_s = Q_b + Q_c)
  speed_mm_s                               (steady motion, seals, design load)

With --figures, one row instead, with the columns
  rest_force_n               P1*S1 - P2*S2 at X = 0, ports blocked, no load (§17)
  zero_force_opening_um      X where P1*S1 - P2*S2 = 0, ports blocked (empty if the
                             force keeps one sign over +-x_max)
  seized_consumption_l_min   the closed formula of §10.1 for an adapted valve: the
                             paths P -> b -> 1 -> a -> R and P -> c -> 2 -> d -> R in
                             parallel, each two full-open edges of its own chamber in
                             series, S_valve = (S1max + S2max)/sqrt(2), in series with
                             the restriction (see seized_consumption)

Every solve is a nested bracketed root (Brent-Dekker on a sign change, falling back
to bisection), each level refined to about machine precision: every residual is
monotone in its unknown (§6.5).
"""

import math
import sys
import tomllib

EPS = 2.220446049250313e-16

# ---------------------------------------------------------------------------
# Root finding
# ---------------------------------------------------------------------------


def brent(f, a, b, fa=None, fb=None, xtol=0.0, maxiter=400):
    """Root of f on [a, b] where f(a), f(b) have opposite signs (or one is zero).

    Brent-Dekker (inverse quadratic interpolation, secant, bisection). Stops when
    the bracket is below 4*eps*|x| + xtol, i.e. essentially at machine precision.
    """
    if fa is None:
        fa = f(a)
    if fb is None:
        fb = f(b)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if (fa > 0) == (fb > 0):
        raise ValueError("brent: no sign change")
    c, fc = a, fa
    d = e = b - a
    for _ in range(maxiter):
        if (fb > 0) == (fc > 0):
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol = 2.0 * EPS * abs(b) + 0.5 * xtol + 1e-300
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0:
            return b
        if abs(e) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                p = 2.0 * m * s
                q = 1.0 - s
            else:
                q = fa / fc
                r = fb / fc
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0:
                q = -q
            else:
                p = -p
            if 2.0 * p < min(3.0 * m * q - abs(tol * q), abs(e * q)):
                e = d
                d = p / q
            else:
                d = m
                e = m
        else:
            d = m
            e = m
        a, fa = b, fb
        if abs(d) > tol:
            b = b + d
        else:
            b = b + (tol if m > 0 else -tol)
        fb = f(b)
    return b


def root_decreasing(f, lo, hi, xtol=0.0, widen=True):
    """Root of a non-increasing function f, bracketed from [lo, hi].

    If [lo, hi] shows no sign change the bracket is widened geometrically (the width
    doubles each time, up to 200 times) on the side where the root must lie.
    """
    flo = f(lo)
    fhi = f(hi)
    n = 0
    width = hi - lo
    if width <= 0.0:
        width = max(abs(lo), 1.0)
    while flo < 0.0 and fhi < 0.0:
        if not widen or n >= 200:
            raise ValueError("no sign change (below)")
        hi, fhi = lo, flo
        lo = lo - width
        width *= 2.0
        flo = f(lo)
        n += 1
    while flo > 0.0 and fhi > 0.0:
        if not widen or n >= 200:
            raise ValueError("no sign change (above)")
        lo, flo = hi, fhi
        hi = hi + width
        width *= 2.0
        fhi = f(hi)
        n += 1
    return brent(f, lo, hi, flo, fhi, xtol=xtol)


# ---------------------------------------------------------------------------
# Design file
# ---------------------------------------------------------------------------


class DesignError(Exception):
    pass


def check_range(key, value, lo, hi):
    if not (isinstance(value, (int, float)) and not isinstance(value, bool)):
        raise DesignError(f"{key}: not a number")
    if not (lo <= value <= hi) or math.isnan(value):
        raise DesignError(f"{key} = {value} outside {lo}...{hi}")
    return float(value)


def walther_coefficients():
    """A, B of log10(log10(nu + 0.7)) = A - B*log10(T_K), exactly through
    (-40 C, 2000 cSt) and (100 C, 3.7 cSt) (§2)."""
    t1, n1 = -40.0 + 273.15, 2000.0
    t2, n2 = 100.0 + 273.15, 3.7
    y1 = math.log10(math.log10(n1 + 0.7))
    y2 = math.log10(math.log10(n2 + 0.7))
    b = (y1 - y2) / (math.log10(t2) - math.log10(t1))
    a = y1 + b * math.log10(t1)
    return a, b


def fluid_from(table):
    """(rho kg/m3, nu m2/s) from [fluid] (§2)."""
    if "temperature_c" in table:
        if "density_kg_m3" in table or "viscosity_cst" in table:
            raise DesignError("fluid: give one form")
        t = check_range("fluid.temperature_c", table["temperature_c"], -40.0, 110.0)
        a, b = walther_coefficients()
        nu_cst = 10.0 ** (10.0 ** (a - b * math.log10(t + 273.15))) - 0.7
        rho = 894.0 - 0.6 * (t + 40.0)
    else:
        rho = check_range("fluid.density_kg_m3", table["density_kg_m3"], 600.0, 1200.0)
        nu_cst = check_range("fluid.viscosity_cst", table["viscosity_cst"], 0.5, 5000.0)
    return rho, nu_cst * 1e-6


class Slot:
    """One slot (E1-E3, §3.2) as a piecewise-linear width profile in SI units.

    A trapezoid is the two-vertex profile (0, a), (h, b). n slots per edge.
    """

    def __init__(self, count, vertices):
        self.n = count
        self.s = [v[0] for v in vertices]
        self.w = [v[1] for v in vertices]
        self.h = self.s[-1]
        self.trapezoid = len(vertices) == 2

    def area1(self, s):
        """Open area of one slot at metering length s (E1 / §3.2), m2."""
        if s <= 0.0:
            return 0.0
        if self.trapezoid:
            a, b, h = self.w[0], self.w[1], self.h
            if s >= h:
                return (a + b) * h / 2.0
            return a * s + (b - a) * s * s / (2.0 * h)
        total = 0.0
        for j in range(len(self.s) - 1):
            sj = self.s[j]
            if s <= sj:
                break
            lj = self.s[j + 1] - sj
            t = min(s - sj, lj)
            wj, wk = self.w[j], self.w[j + 1]
            total += wj * t + (wk - wj) * t * t / (2.0 * lj)
        return total

    def area_and_dh(self, s):
        """(edge area n*A1(s), hydraulic diameter of one slot D_h(s)) (E3, E6)."""
        a1 = self.area1(s)
        if s <= 0.0 or a1 <= 0.0:
            return 0.0, 0.0
        wbar = a1 / s
        dh = 2.0 * wbar * s / (wbar + s)
        return self.n * a1, dh

    def full_area(self):
        return self.n * self.area1(self.h)


SLOT_KEYS = {"count", "small_base_mm", "large_base_mm", "full_open_area_mm2",
             "length_mm", "profile_mm"}


def slot_from(table, prefix):
    for k in table:
        if k not in SLOT_KEYS and not (prefix == "slot" and k == "chamber2"):
            raise DesignError(f"{prefix}.{k}: unknown key")
    if "count" not in table:
        raise DesignError(f"{prefix}.count missing")
    count = table["count"]
    if not isinstance(count, int) or isinstance(count, bool) or not 1 <= count <= 4:
        raise DesignError(f"{prefix}.count = {count} outside 1...4")
    if "profile_mm" in table:
        for k in ("small_base_mm", "large_base_mm", "full_open_area_mm2", "length_mm"):
            if k in table:
                raise DesignError(f"{prefix}: give one form ({k} beside profile_mm)")
        prof = table["profile_mm"]
        if not isinstance(prof, list) or not 2 <= len(prof) <= 9:
            raise DesignError(f"{prefix}.profile_mm: 2...9 vertices")
        verts = []
        for j, v in enumerate(prof):
            if not isinstance(v, list) or len(v) != 2:
                raise DesignError(f"{prefix}.profile_mm[{j}]: not [s, w]")
            s = check_range(f"{prefix}.profile_mm[{j}].s", v[0], 0.0, 5.0)
            w = check_range(f"{prefix}.profile_mm[{j}].w", v[1], 0.0, 6.0)
            verts.append((s, w))
        if verts[0][0] != 0.0:
            raise DesignError(f"{prefix}.profile_mm: first s must be 0")
        for j in range(1, len(verts)):
            if not verts[j][0] > verts[j - 1][0]:
                raise DesignError(f"{prefix}.profile_mm: s not strictly increasing")
        check_range(f"{prefix}.profile_mm: last s", verts[-1][0], 0.1, 5.0)
        if not any(w > 0.0 for _, w in verts):
            raise DesignError(f"{prefix}.profile_mm: no width above 0")
        return Slot(count, [(s * 1e-3, w * 1e-3) for s, w in verts])
    a = check_range(f"{prefix}.small_base_mm", table["small_base_mm"], 0.1, 3.0)
    h = check_range(f"{prefix}.length_mm", table["length_mm"], 0.1, 5.0)
    if "large_base_mm" in table and "full_open_area_mm2" in table:
        raise DesignError(f"{prefix}: give one form (large_base_mm or full_open_area_mm2)")
    if "large_base_mm" in table:
        b = check_range(f"{prefix}.large_base_mm", table["large_base_mm"], 0.0, 6.0)
    elif "full_open_area_mm2" in table:
        smax = table["full_open_area_mm2"]
        b = 2.0 * smax / (count * h) - a                                  # E2
        if not 0.0 <= b <= 6.0:
            lo = count * h * a / 2.0
            hi = count * h * (a + 6.0) / 2.0
            raise DesignError(
                f"{prefix}.full_open_area_mm2 = {smax}: large base {b} mm outside "
                f"0...6 mm (admissible {lo}...{hi} mm2)")
    else:
        raise DesignError(f"{prefix}: large_base_mm or full_open_area_mm2 missing")
    return Slot(count, [(0.0, a * 1e-3), (h * 1e-3, b * 1e-3)])


class Design:
    def __init__(self, doc):
        if doc.get("format_version") != 1:
            raise DesignError("format_version must be 1")
        self.name = doc.get("name", "")
        self.rho, self.nu = fluid_from(doc["fluid"])
        sup = doc["supply"]
        self.P = float(sup["supply_bar"]) * 1e5
        self.R = float(sup.get("return_bar", 0.0)) * 1e5
        if not self.P > self.R:
            raise DesignError("supply must exceed return")
        st = doc["slot"]
        slot1 = slot_from(st, "slot")
        if "chamber2" in st:
            c2 = st["chamber2"]
            if not isinstance(c2, dict):
                raise DesignError("slot.chamber2: not a table")
            if "chamber2" in c2:
                raise DesignError("slot.chamber2.chamber2: refused")
            slot2 = slot_from(c2, "slot.chamber2")
        else:
            slot2 = slot1
        # Edges a, b meter through chamber 1's slot; c, d through chamber 2's (E20).
        self.slots = [slot1, slot1, slot2, slot2]
        ed = doc["edges"]
        ov = ed["overlap_um"]
        ra = ed["radius_um"]
        if len(ov) != 4 or len(ra) != 4:
            raise DesignError("edges: four values (a, b, c, d)")
        self.u = [check_range(f"edges.overlap_um[{i}]", v, -50.0, 100.0) * 1e-6
                  for i, v in enumerate(ov)]
        self.r = [check_range(f"edges.radius_um[{i}]", v, 0.0, 50.0) * 1e-6
                  for i, v in enumerate(ra)]
        self.c = check_range("edges.diametral_clearance_um",
                             ed["diametral_clearance_um"], 0.0, 20.0) * 1e-6 / 2.0
        fl = doc["flow"]
        self.cq = float(fl["cq"])
        self.lt = float(fl["lambda_t"])
        rs = doc.get("restriction", {"enabled": False})
        self.restricted = bool(rs.get("enabled", False))
        self.sigma = float(rs.get("diameter_mm", 1.15)) * 1e-3
        # Optional restriction cq; else the valve's C_q (§5).
        self.cq_sigma = float(rs.get("cq", self.cq))
        stroke = doc["stroke"]
        self.xmax = float(stroke["x_max_mm"]) * 1e-3
        jk = doc["jack"]
        self.S1 = float(jk["s1_mm2"]) * 1e-6
        self.S2 = float(jk["s2_mm2"]) * 1e-6
        self.Fext = float(jk["friction_ext_n"])
        self.Fret = float(jk["friction_ret_n"])
        self.FL = float(jk.get("load_n", 0.0))


# ---------------------------------------------------------------------------
# Orifices (E4-E9) and restriction (§5)
# ---------------------------------------------------------------------------

SIGN = (-1.0, 1.0, -1.0, 1.0)   # epsilon of edges a, b, c, d


class Orifice:
    """Q(dp) = Ce * tanh(k*u) * u * sign(dp), u = sqrt(2|dp|/rho).

    With Ce = C_q*A/(1 + K_g*L) and k = 2*D_h/(nu*lambda_t) this is E7-E9:
    2*lambda/lambda_t = k*u.
    """

    __slots__ = ("ce", "k", "rho", "zero")

    def __init__(self, ce, k, rho):
        self.ce = ce
        self.k = k
        self.rho = rho
        self.zero = not (ce > 0.0 and k > 0.0)

    def q(self, dp):
        if self.zero or dp == 0.0:
            return 0.0
        u = math.sqrt(2.0 * abs(dp) / self.rho)
        qq = self.ce * math.tanh(self.k * u) * u
        return qq if dp > 0.0 else -qq


def edges_at(d, X):
    """The four edge orifices at spool opening X (E4-E8)."""
    out = []
    for i in range(4):
        x = SIGN[i] * X - d.u[i]                                           # E4
        if x > 0.0:
            two_r = 2.0 * d.r[i]
            s = math.sqrt(x * x + (two_r + d.c) ** 2) - two_r              # E5
        else:
            s = d.c
        area, dh = d.slots[i].area_and_dh(s)                               # E6, E3
        if area <= 0.0 or dh <= 0.0:
            out.append(Orifice(0.0, 0.0, d.rho))
            continue
        kg = 64.0 * d.cq / (dh * d.lt)
        lcov = max(-x, 0.0)
        ce = d.cq * area / (1.0 + kg * lcov)                               # E8
        k = 2.0 * dh / (d.nu * d.lt)
        out.append(Orifice(ce, k, d.rho))
    return out


def restriction(d):
    area = math.pi * d.sigma ** 2 / 4.0
    k = 2.0 * d.sigma / (d.nu * d.lt)
    return Orifice(d.cq_sigma * area, k, d.rho)


# ---------------------------------------------------------------------------
# Bench configurations (§6) and steady motion (§7)
# ---------------------------------------------------------------------------


def chamber_pressure(up, down, ps, R, demand, free):
    """Pressure p of a chamber fed by q_up(ps - p), drained by q_down(p - R), with a
    net inflow `demand`: root of q_up(ps - p) - q_down(p - R) - demand (decreasing).

    Returns (p, sealed)."""
    if up.zero and down.zero:
        return 0.5 * (ps + R), True

    def f(p):
        return up.q(ps - p) - down.q(p - R) - demand

    lo, hi = (R, ps) if ps >= R else (ps, R)
    if lo == hi:
        hi = lo + 1.0
    return root_decreasing(f, lo, hi, widen=free), False


def ports_blocked(d, X):
    """(Ps, P1, P2, Q_s, sealed?) with Q1 = Q2 = 0 (§6.2, §6.3)."""
    qa, qb, qc, qd = edges_at(d, X)
    R, P = d.R, d.P

    def through(up, down, ps, p):
        # Q_up = Q_down at the root; take the edge with the larger drop, whose flow
        # is the better resolved (a wide-open edge has a drop of a few ulps of P).
        return up.q(ps - p) if ps - p >= p - R else down.q(p - R)

    def inner(ps):
        p1, s1 = chamber_pressure(qb, qa, ps, R, 0.0, False)
        p2, s2 = chamber_pressure(qc, qd, ps, R, 0.0, False)
        return p1, p2, through(qb, qa, ps, p1) + through(qc, qd, ps, p2), s1 or s2

    if d.restricted:
        qs = restriction(d)
        ps = root_decreasing(lambda ps: qs.q(P - ps) - inner(ps)[2], R, P, widen=False)
    else:
        ps = P
    p1, p2, q, sealed = inner(ps)
    return ps, p1, p2, q, sealed


def ports_shorted(d, X):
    """Load flow Q_L = Q_b - Q_a with P1 = P2 = Pm (§6.1)."""
    qa, qb, qc, qd = edges_at(d, X)
    R, P = d.R, d.P

    def inner(ps):
        if qa.zero and qb.zero and qc.zero and qd.zero:
            pm = 0.5 * (ps + R)
        else:
            pm = root_decreasing(
                lambda p: qb.q(ps - p) + qc.q(ps - p) - qa.q(p - R) - qd.q(p - R),
                R, ps, widen=False) if ps > R else R
        return pm, qb.q(ps - pm) + qc.q(ps - pm)

    if d.restricted:
        qs = restriction(d)
        ps = root_decreasing(lambda ps: qs.q(P - ps) - inner(ps)[1], R, P, widen=False)
    else:
        ps = P
    pm, _ = inner(ps)
    return qb.q(ps - pm) - qa.q(pm - R)


def moving_state(d, edges, v):
    """For a trial speed v: Ps, P1, P2 from the supply node and the two chambers with
    the jack's demands v*S1 and -v*S2 (E12). Pressures are free."""
    qa, qb, qc, qd = edges
    R, P = d.R, d.P

    def inner(ps):
        p1, _ = chamber_pressure(qb, qa, ps, R, v * d.S1, True)
        p2, _ = chamber_pressure(qc, qd, ps, R, -v * d.S2, True)
        return p1, p2, qb.q(ps - p1) + qc.q(ps - p2)

    if d.restricted:
        qs = restriction(d)
        ps = root_decreasing(lambda ps: qs.q(P - ps) - inner(ps)[2], R, P, widen=True)
    else:
        ps = P
    p1, p2, _ = inner(ps)
    return ps, p1, p2


def steady_speed(d, X, blocked):
    """Steady speed v (m/s) at opening X with seals and the design load (§7.2)."""
    ps0, p10, p20, _, sealed = blocked
    if sealed:
        return 0.0                                  # locked
    stall = p10 * d.S1 - p20 * d.S2 - d.FL
    if stall > d.Fext:
        target = d.Fext
        direction = 1.0
    elif stall < -d.Fret:
        target = -d.Fret
        direction = -1.0
    else:
        return 0.0                                  # friction dead band
    edges = edges_at(d, X)

    def force(v):                                   # net force, decreasing in v
        _, p1, p2 = moving_state(d, edges, v)
        return p1 * d.S1 - p2 * d.S2 - d.FL - target

    # Guess from the largest edge flow at the full supply drop.
    qmax = max(e.q(d.P - d.R) for e in edges)
    vg = max(qmax / min(d.S1, d.S2), 1e-9)
    fz = stall - target                             # force(0) is the blocked stall force
    # Bracket [0, vg] (or [-vg, 0]), widened as needed; v keeps its branch's sign.
    n = 0
    if direction > 0:
        lo, flo = 0.0, fz
        hi = vg
        fhi = force(hi)
        while fhi > 0.0:
            if n >= 200:
                raise ValueError("speed: no bracket")
            lo, flo = hi, fhi
            hi *= 2.0
            fhi = force(hi)
            n += 1
    else:
        hi, fhi = 0.0, fz
        lo = -vg
        flo = force(lo)
        while flo < 0.0:
            if n >= 200:
                raise ValueError("speed: no bracket")
            hi, fhi = lo, flo
            lo *= 2.0
            flo = force(lo)
            n += 1
    return brent(force, lo, hi, flo, fhi, xtol=1e-300)


def curves(d):
    rows = []
    for i in range(41):
        pct = -100.0 + 5.0 * i
        X = d.xmax * pct / 100.0
        ql = ports_shorted(d, X)
        blocked = ports_blocked(d, X)
        _, p1, p2, qs, _ = blocked
        v = steady_speed(d, X, blocked)
        rows.append((pct, X * 1e3, ql * 6e4, p1 * 1e-5, p2 * 1e-5, qs * 6e4, v * 1e3))
    return rows


# ---------------------------------------------------------------------------
# Figures (§17 "The figures of the comparison", §10.1)
# ---------------------------------------------------------------------------


def blocked_force(d, X):
    """P1*S1 - P2*S2 (N) with the ports blocked at opening X, no load."""
    _, p1, p2, _, _ = ports_blocked(d, X)
    return p1 * d.S1 - p2 * d.S2


def zero_force_opening(d):
    """Opening X (m) where the blocked force is 0, or None if it keeps one sign over
    [-x_max, x_max]. The force rises with X (P1 rises, P2 falls, §6.5), so a sign
    change at the ends brackets the one root; Brent to 1e-12 m (1e-6 um)."""
    lo, hi = -d.xmax, d.xmax
    flo, fhi = blocked_force(d, lo), blocked_force(d, hi)
    if flo == 0.0:
        return lo
    if fhi == 0.0:
        return hi
    if (flo > 0.0) == (fhi > 0.0):
        return None
    return brent(lambda x: blocked_force(d, x), lo, hi, flo, fhi, xtol=1e-12)


def series(*sections):
    """Sections in series: 1/S_eq^2 = sum 1/S_k^2; a zero section closes the path."""
    if any(s <= 0.0 for s in sections):
        return 0.0
    return 1.0 / math.sqrt(sum(1.0 / (s * s) for s in sections))


def seized_consumption(d):
    """Seized-spool consumption (m3/s), closed formula of §10.1 for an adapted valve.

    Chamber 1's two edges (a, b) are full open at S1max = n1*A1(h1), chamber 2's (c, d)
    at S2max. The two chambers' paths P -> b -> 1 -> a -> R and P -> c -> 2 -> d -> R
    are each two sections in series, in parallel with each other:
        S_valve = S1max/sqrt(2) + S2max/sqrt(2)        (sqrt(2)*S_max when equal)
    and the valve is in series with the restriction. Written with effective sections
    C*S, so that the restriction may have its own cq (§5):
        1/(C S)_tot^2 = 1/(cq_sigma*pi*sigma^2/4)^2 + 1/(cq*S_valve)^2
        Q = (C S)_tot * sqrt(2(P - R)/rho)
    which is §10.1's C_q*S_tot*sqrt(2(P - R)/rho) when cq_sigma = cq. Without a
    restriction (C S)_tot = cq*S_valve. Purely turbulent (no tanh), as in §10.1.
    """
    s1max = d.slots[0].full_area()
    s2max = d.slots[2].full_area()
    s_valve = series(s1max, s1max) + series(s2max, s2max)
    cs_valve = d.cq * s_valve
    if d.restricted:
        cs_sigma = d.cq_sigma * math.pi * d.sigma ** 2 / 4.0
        cs_tot = series(cs_sigma, cs_valve)
    else:
        cs_tot = cs_valve
    return cs_tot * math.sqrt(2.0 * (d.P - d.R) / d.rho)


def g10(x):
    if x == 0.0:
        return "0"
    return "%.10g" % x


def write_figures(d, out):
    f0 = blocked_force(d, 0.0)
    x0 = zero_force_opening(d)
    qs = seized_consumption(d)
    out.write("rest_force_n,zero_force_opening_um,seized_consumption_l_min\n")
    out.write("%s,%s,%s\n" % (g10(f0), "" if x0 is None else g10(x0 * 1e6),
                               g10(qs * 6e4)))


def g9(x):
    if x == 0.0:
        return "0"
    return "%.9g" % x


def write_csv(rows, out):
    out.write("opening_pct,opening_mm,flow_l_min,p1_bar,p2_bar,leakage_l_min,speed_mm_s\n")
    for pct, xmm, ql, p1, p2, qs, v in rows:
        out.write("%.1f,%.6f,%s,%s,%s,%s,%s\n" % (
            pct, xmm, g9(ql), g9(p1), g9(p2), g9(qs), g9(v)))


def load(path):
    with open(path, "rb") as fh:
        return Design(tomllib.load(fh))


def main(argv):
    args = argv[1:]
    figures = False
    if args and args[0] == "--figures":
        figures = True
        args = args[1:]
    if len(args) != 1:
        sys.stderr.write("usage: curves.py [--figures] DESIGN.toml > DESIGN.csv\n")
        return 2
    try:
        d = load(args[0])
    except (DesignError, KeyError) as exc:
        sys.stderr.write(f"{args[0]}: invalid design: {exc}\n")
        return 1
    if figures:
        write_figures(d, sys.stdout)
    else:
        write_csv(curves(d), sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
