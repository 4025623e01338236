"""Numba kernels of a leg in wind (docs/wind.md): a model's power and its derivatives,
the cheapest airspeed for one piece of track, the wind at a point of a field, and legs.

A model comes as (kind, prm, xs, coef, ...) (`power.kernel_model`, `fly_piece`), a
field as the arrays of a `field.Locator`. On a track with wind wpar along it and wperp
across it, the UAV crabs: its airspeed V splits into s = sqrt(V^2 - wperp^2) along the
track and -wperp across it, so its ground speed is g = s + wpar, and a metre costs
f = P(V) / g. The search runs over s, in which f is smooth down to V = |wperp|.

`inline="always"` (numba inlines at IR level, which is slow to compile) is kept only on
the callees of the legs' inner loops that run slower as calls (docs/cold-start.md); the
other helpers are left to LLVM.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .power import CONSTANT, ROTARY_WING, TABLE

NEWTON_STEPS = 60
POLISH_STEPS = 8
# m/s: a Newton step this small is the last: on the smooth rotary-wing curve the error
# after it is of the order of its square; a table's P'' jumps at its airspeeds
ACCEPT_S = 1e-3
ACCEPT_TABLE_S = 1e-7
# a piece of a leg in a field is at most this long, m
PIECE_M = 50.0
INSIDE_EPS = 1e-12  # a barycentric coordinate this far below 0 still counts as inside


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _rotary(prm, v):
    """(P, dP/dV, d2P/dV2) of the rotary-wing model at airspeed v."""
    p0, pi, k, a, u2 = prm[2], prm[3], prm[6], prm[7], prm[8]
    x = 0.5 * v * v * a
    r = math.sqrt(1.0 + x * x)
    ir = 1.0 / r
    sq = math.sqrt(1.0 / (r + x))  # (sqrt(1 + x^2) - x)^(1/2)
    i_x = -0.5 * pi * sq * ir
    i_xx = 0.5 * pi * sq * ir * ir * (0.5 + x * ir)
    p = p0 * (1.0 + 3.0 * v * v * u2) + pi * sq + k * v * v * v
    dp = 6.0 * p0 * v * u2 + i_x * v * a + 3.0 * k * v * v
    d2p = 6.0 * p0 * u2 + i_xx * (v * a) ** 2 + i_x * a + 6.0 * k * v
    return p, dp, d2p


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _table(xs, coef, v):
    """(P, dP/dV, d2P/dV2) of the table's cubic on the interval of v."""
    i = np.searchsorted(xs, v, side="right") - 1
    i = min(max(i, 0), xs.shape[0] - 2)
    d = v - xs[i]
    c0, c1, c2, c3 = coef[0, i], coef[1, i], coef[2, i], coef[3, i]
    return (
        ((c0 * d + c1) * d + c2) * d + c3,
        (3.0 * c0 * d + 2.0 * c1) * d + c2,
        6.0 * c0 * d + 2.0 * c1,
    )


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy", inline="always")
def power3(kind, prm, xs, coef, v):
    if kind == CONSTANT:
        return prm[2], 0.0, 0.0
    if kind == ROTARY_WING:
        return _rotary(prm, v)
    return _table(xs, coef, v)


@njit(cache=True, nogil=True, error_model="numpy")
def power_curve(kind, prm, xs, coef, v):
    """(3, len(v)): P, dP/dV and d2P/dV2 at the airspeeds v."""
    out = np.empty((3, v.shape[0]))
    for k in range(v.shape[0]):
        out[0, k], out[1, k], out[2, k] = power3(kind, prm, xs, coef, v[k])
    return out


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _airspeed(s, c):
    return s if c == 0.0 else math.sqrt(s * s + c * c)


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _slope(kind, prm, xs, coef, s, c, wpar):
    """(F, dF/ds) with F = (s + wpar)^2 df/ds: its sign is that of f's slope."""
    v = _airspeed(s, c)
    p, dp, d2p = power3(kind, prm, xs, coef, v)
    iv = 1.0 / v
    ratio = s * iv if v > 0.0 else 1.0  # dV/ds (1 at V = 0, which only c = 0 reaches)
    curl = c * c * iv * iv * iv if c > 0.0 else 0.0  # d2V/ds2
    g = s + wpar
    return dp * ratio * g - p, g * (d2p * ratio * ratio + dp * curl)


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _root(kind, prm, xs, coef, a, b, c, wpar):
    """The s in (a, b) where f's slope changes from - to +: Newton steps, a bisection
    where a step leaves the bracket."""
    s = 0.5 * (a + b)
    for _ in range(NEWTON_STEPS):
        fs, ds = _slope(kind, prm, xs, coef, s, c, wpar)
        if fs < 0.0:
            a = s
        else:
            b = s
        nxt = s - fs / ds if ds > 0.0 else 0.5 * (a + b)
        if not (a < nxt < b):
            nxt = 0.5 * (a + b)
        if abs(nxt - s) <= 1e-13 * (1.0 + s) or b - a <= 1e-13 * (1.0 + b):
            return nxt
        s = nxt
    return s


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _cost(kind, prm, xs, coef, s, c, wpar):
    return power3(kind, prm, xs, coef, _airspeed(s, c))[0] / (s + wpar)


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _best_s(kind, prm, xs, coef, nodes, lo, hi, closed, c, wpar):
    """The s in [lo, hi] (lo itself only when `closed`) of least f: the top end, the bottom
    end or a local minimum between two of the airspeeds `nodes` (or the ends). With no
    nodes f has one minimum (`wind_legs.one_minimum`): the first found is it."""
    best, best_f = hi, _cost(kind, prm, xs, coef, hi, c, wpar)
    f_hi = _slope(kind, prm, xs, coef, hi, c, wpar)[0]
    if f_hi <= 0.0 and nodes.shape[0] == 0:
        return best
    fa = -1.0  # f falls at an open end (g -> 0), and it falls at V = |wperp|
    if closed:
        fa = _slope(kind, prm, xs, coef, lo, c, wpar)[0]
        if fa >= 0.0:
            f = _cost(kind, prm, xs, coef, lo, c, wpar)
            if f < best_f:
                best, best_f = lo, f
    a = lo
    for i in range(nodes.shape[0] + 1):
        b = hi
        if i < nodes.shape[0]:
            v = nodes[i]
            if v <= c or _airspeed_s(v, c) <= lo:
                continue
            b = min(_airspeed_s(v, c), hi)
        fb = f_hi if b == hi else _slope(kind, prm, xs, coef, b, c, wpar)[0]
        if fa < 0.0 and fb >= 0.0:
            s = _root(kind, prm, xs, coef, a, b, c, wpar)
            f = _cost(kind, prm, xs, coef, s, c, wpar)
            if f < best_f:
                best, best_f = s, f
        if b == hi:
            break
        a, fa = b, fb
    return best


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _airspeed_s(v, c):
    """s of airspeed v in a crosswind c."""
    return v if c == 0.0 else math.sqrt(v * v - c * c)


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _bounds(prm, wpar, c):
    """(lo, hi, closed) of s for a track: hi at the max airspeed, lo at the min airspeed
    (`closed`: lo can be flown) or where the ground speed reaches 0 (lo cannot); hi < 0
    when no airspeed flies the track."""
    vmin, vmax = prm[0], prm[1]
    if vmax <= c:
        return 0.0, -1.0, False
    hi = _airspeed_s(vmax, c)
    if hi + wpar <= 0.0:
        return 0.0, -1.0, False
    s_min = _airspeed_s(vmin, c) if vmin > c else 0.0
    closed = s_min > -wpar
    return (s_min if closed else -wpar), hi, closed


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def best_s(kind, prm, xs, coef, nodes, wpar, c):
    """The s of least cost per metre on a track (NaN when none can fly it), by the
    search of `_best_s`."""
    lo, hi, closed = _bounds(prm, wpar, c)
    if hi < 0.0:
        return np.nan
    if kind == CONSTANT or prm[0] == prm[1]:
        return hi
    return _best_s(kind, prm, xs, coef, nodes, lo, hi, closed, c, wpar)


@njit(cache=True, nogil=True, error_model="numpy")
def guess_table(kind, prm, xs, coef, nodes, w0, h, nw, nc):
    """best_s at wpar = w0 + i h, c = j h: (nw, nc), NaN where no airspeed flies."""
    out = np.empty((nw, nc))
    for i in range(nw):
        for j in range(nc):
            out[i, j] = best_s(kind, prm, xs, coef, nodes, w0 + i * h, j * h)
    return out


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _guess(guess, ggrid, wpar, c):
    """best_s read off the guess table (ggrid [w0, step, 1 / step]), bilinear (NaN
    outside it or next to a NaN)."""
    if guess.shape[0] < 2:
        return np.nan
    fi = (wpar - ggrid[0]) * ggrid[2]
    fj = c * ggrid[2]
    if not (0.0 <= fi < guess.shape[0] - 1 and 0.0 <= fj < guess.shape[1] - 1):
        return np.nan
    i, j = int(fi), int(fj)
    ti, tj = fi - i, fj - j
    a = guess[i, j] + tj * (guess[i, j + 1] - guess[i, j])
    b = guess[i + 1, j] + tj * (guess[i + 1, j + 1] - guess[i + 1, j])
    return a + ti * (b - a)


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy", inline="always")
def _polish(kind, prm, xs, coef, s, lo, hi, closed, c, wpar):
    """Newton steps from s to the least cost on [lo, hi] (f having one minimum there):
    (s, V, P), or s NaN when it does not settle. The step under ACCEPT_S (a table's:
    ACCEPT_TABLE_S) is the last: taken, with V and P carried to it by their Taylor series
    (a table's P evaluated there)."""
    for _ in range(POLISH_STEPS):
        v = _airspeed(s, c)
        p, dp, d2p = power3(kind, prm, xs, coef, v)
        iv = 1.0 / v
        ratio = s * iv if v > 0.0 else 1.0
        g = s + wpar
        fs = dp * ratio * g - p
        ds = g * (d2p * ratio * ratio + dp * (c * c * iv * iv * iv if c > 0.0 else 0.0))
        if (s == hi and fs <= 0.0) or (s == lo and closed and fs >= 0.0):
            return s, v, p
        if not ds > 0.0:
            break
        step = -fs / ds
        nxt = s + step
        if nxt >= hi:
            nxt = hi
        elif nxt <= lo:
            nxt = lo if closed else 0.5 * (s + lo)
        elif abs(step) < (ACCEPT_TABLE_S if kind == TABLE else ACCEPT_S):
            if kind == TABLE:  # P'' jumps at the table's airspeeds: no Taylor across them
                vn = _airspeed(nxt, c)
                return nxt, vn, power3(kind, prm, xs, coef, vn)[0]
            # V and P carried to the step by their Taylor series (V: error of the step cubed)
            dv = step * (ratio + 0.5 * step * (c * c * iv * iv * iv if c > 0.0 else 0.0))
            return nxt, v + dv, p + dv * (dp + 0.5 * d2p * dv)
        s = nxt
    return np.nan, np.nan, np.nan


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy", inline="always")
def fly_piece(model, wpar, wperp):
    """(airspeed, ground speed, power) of the cheapest flight along a track in wind wpar
    (along it) and wperp (across it); airspeed NaN and power inf when none can fly it.
    model: (kind, prm, xs, coef, nodes, guess, ggrid): `power.kernel_model`'s arrays,
    the airspeeds between which `_best_s` looks for minima, and the start points of the
    Newton steps (`guess_table` over ggrid [w0, h, 1 / h]; empty where f has several minima)."""
    kind, prm, xs, coef, nodes, guess, ggrid = model
    c = abs(wperp)
    lo, hi, closed = _bounds(prm, wpar, c)
    if hi < 0.0:
        return np.nan, 0.0, np.inf
    vmax = prm[1]
    if kind == CONSTANT or prm[0] == vmax:
        return vmax, hi + wpar, power3(kind, prm, xs, coef, vmax)[0]
    s0 = _guess(guess, ggrid, wpar, c)
    if s0 == s0:
        s, v, p = _polish(kind, prm, xs, coef, min(max(s0, lo), hi), lo, hi, closed, c, wpar)
    else:
        s = np.nan
    if s != s:
        s = _best_s(kind, prm, xs, coef, nodes, lo, hi, closed, c, wpar)
        v = _airspeed(s, c)
        p = power3(kind, prm, xs, coef, v)[0]
    if s == hi:
        v, p = vmax, power3(kind, prm, xs, coef, vmax)[0]
    elif s == lo and closed and prm[0] > c:
        v, p = prm[0], power3(kind, prm, xs, coef, prm[0])[0]
    return v, s + wpar, p


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _nearest(px, py, xy, uv, idx, lo, hi, every):
    """The wind of the nearest of the points idx[lo:hi] (of xy[lo:hi] with `every`)."""
    best, bd = 0, np.inf
    for k in range(lo, hi):
        i = k if every else idx[k]
        d = (xy[i, 0] - px) ** 2 + (xy[i, 1] - py) ** 2
        if d < bd:
            best, bd = i, d
    return uv[best, 0], uv[best, 1]


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy", inline="always")
def _in_triangle(px, py, t, loc):
    """(u, v, True, -) when triangle t holds (px, py), linear in it as scipy's
    LinearNDInterpolator (the same barycentric coordinates); else (0, 0, False, k) with k
    the corner whose coordinate is lowest: the point is beyond the side facing it."""
    uv, simplices, tr = loc[1], loc[2], loc[3]
    dx = px - tr[t, 2, 0]
    dy = py - tr[t, 2, 1]
    b0 = tr[t, 0, 0] * dx + tr[t, 0, 1] * dy
    b1 = tr[t, 1, 0] * dx + tr[t, 1, 1] * dy
    b2 = 1.0 - b0 - b1
    if b0 >= -INSIDE_EPS and b1 >= -INSIDE_EPS and b2 >= -INSIDE_EPS:
        i0, i1, i2 = simplices[t, 0], simplices[t, 1], simplices[t, 2]
        u = b0 * uv[i0, 0] + b1 * uv[i1, 0] + b2 * uv[i2, 0]
        return u, b0 * uv[i0, 1] + b1 * uv[i1, 1] + b2 * uv[i2, 1], True, -1
    k = 0 if b0 <= b1 and b0 <= b2 else (1 if b1 <= b2 else 2)
    return 0.0, 0.0, False, k


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy", inline="always")
def wind_at(px, py, loc, hint):
    """(u, v, triangle) of a field (a `Locator` as a tuple) at (px, py): linear in the
    triangle that holds it (tried first: `hint`, the last one found, or -1, then its
    neighbour on the side the point is beyond), else the nearest point's wind
    (triangle -1)."""
    if hint >= 0:
        u, v, inside, k = _in_triangle(px, py, hint, loc)
        if inside:
            return u, v, hint
        step = loc[10][hint, k]
        if step >= 0:
            u, v, inside, _ = _in_triangle(px, py, step, loc)
            if inside:
                return u, v, step
    xy, uv, grid, shape = loc[0], loc[1], loc[4], loc[5]
    tri_start, tri_idx, near_start, near_idx = loc[6], loc[7], loc[8], loc[9]
    nx, ny = shape[0], shape[1]
    fx = (px - grid[0]) / grid[2]
    fy = (py - grid[1]) / grid[3]
    if not (0.0 <= fx <= nx and 0.0 <= fy <= ny):
        u, v = _nearest(px, py, xy, uv, near_idx, 0, xy.shape[0], True)
        return u, v, -1
    cell = min(int(fy), ny - 1) * nx + min(int(fx), nx - 1)
    for k in range(tri_start[cell], tri_start[cell + 1]):
        t = tri_idx[k]
        if t != hint:
            u, v, inside, _ = _in_triangle(px, py, t, loc)
            if inside:
                return u, v, t
    u, v = _nearest(px, py, xy, uv, near_idx, near_start[cell], near_start[cell + 1], False)
    return u, v, -1


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _heading_deg(east, north):
    """Degrees clockwise from north of the direction (east, north), in [0, 360)."""
    h = math.degrees(math.atan2(east, north))
    return h + 360.0 if h < 0.0 else h


NOT_FLOWN = (np.inf, np.inf, np.nan, np.nan)


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy", inline="always")
def _one_piece(length, ux, uy, wu, wv, model):
    """(joules, seconds, airspeed, heading) of a leg flown in one piece in wind (wu, wv)."""
    va, vg, p = fly_piece(model, wu * ux + wv * uy, wv * ux - wu * uy)
    if math.isnan(va):
        return NOT_FLOWN
    return length * (p / vg), length / vg, va, _heading_deg(vg * ux - wu, vg * uy - wv)


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _add(acc, first, va, vg, p, wu, wv, ux, uy):
    """A piece added to a leg's sums: cost per metre and time per metre as their offsets
    from the first piece's (so that equal pieces give the first's exactly), airspeed by
    time, the nose's direction by time."""
    c0, g0, dc, dg, va_t, t_sum, air_e, air_n = acc
    if first:
        c0, g0 = p / vg, vg
    per_m = 1.0 / vg
    return (
        c0,
        g0,
        dc + (p / vg - c0),
        dg + (g0 / vg - 1.0),
        va_t + va * per_m,
        t_sum + per_m,
        air_e + (ux - wu * per_m),
        air_n + (uy - wv * per_m),
    )


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def _total(acc, length, m):
    """(joules, seconds, airspeed, heading) of a leg of m pieces from its sums."""
    c0, g0, dc, dg, va_t, t_sum, air_e, air_n = acc
    seconds = length / (g0 / (1.0 + dg / m))
    return length * (c0 + dc / m), seconds, va_t / t_sum, _heading_deg(air_e, air_n)


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def fly_pair(ax, ay, bx, by, model, in_field, wu, wv, loc):
    """(joules, seconds, airspeed, heading) of the leg a -> b and of the leg b -> a, in the
    constant wind (wu, wv) or, with in_field, in pieces of at most PIECE_M, each at the
    field's wind at its middle (the same pieces both ways). Airspeed and heading (the
    nose's, degrees clockwise from north) are the pieces' means over time; a leg no
    airspeed can fly: inf, inf, NaN, NaN; a leg of length 0: 0, 0, NaN, NaN."""
    dx, dy = bx - ax, by - ay
    length = math.sqrt(dx * dx + dy * dy)
    if length == 0.0:
        return (0.0, 0.0, np.nan, np.nan), (0.0, 0.0, np.nan, np.nan)
    ux, uy = dx / length, dy / length
    m = max(1, math.ceil(length / PIECE_M)) if in_field else 1
    if m == 1:
        if in_field:
            wu, wv, _ = wind_at(ax + 0.5 * dx, ay + 0.5 * dy, loc, -1)
        return _one_piece(length, ux, uy, wu, wv, model), _one_piece(
            length, -ux, -uy, wu, wv, model
        )
    there = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    back = there
    ok_there, ok_back, tri = True, True, -1
    for k in range(m):
        t = (k + 0.5) / m
        wu, wv, tri = wind_at(ax + t * dx, ay + t * dy, loc, tri)
        wpar, wperp = wu * ux + wv * uy, wv * ux - wu * uy
        if ok_there:
            va, vg, p = fly_piece(model, wpar, wperp)
            ok_there = not math.isnan(va)
            if ok_there:
                there = _add(there, k == 0, va, vg, p, wu, wv, ux, uy)
        if ok_back:
            va, vg, p = fly_piece(model, -wpar, -wperp)
            ok_back = not math.isnan(va)
            if ok_back:
                back = _add(back, k == 0, va, vg, p, wu, wv, -ux, -uy)
    return (
        _total(there, length, m) if ok_there else NOT_FLOWN,
        _total(back, length, m) if ok_back else NOT_FLOWN,
    )


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def fly_legs(a, b, model, in_field, wu, wv, loc, out):
    """Each leg a[k] -> b[k] into out[:, k] (joules, seconds, airspeed, heading)."""
    for k in range(a.shape[0]):
        r = fly_pair(a[k, 0], a[k, 1], b[k, 0], b[k, 1], model, in_field, wu, wv, loc)[0]
        out[0, k], out[1, k], out[2, k], out[3, k] = r


@njit(cache=True, nogil=True, _nrt=False, error_model="numpy")
def leg_rows(points, rows, model, in_field, wu, wv, loc, out):
    """Each leg i -> j and j -> i, i in rows and j > i, into out[:, i, j] and
    out[:, j, i] (joules, seconds, airspeed, heading, length); the diagonal 0 s, 0 J."""
    n = points.shape[0]
    for i in rows:
        out[0, i, i], out[1, i, i], out[2, i, i], out[3, i, i] = 0.0, 0.0, np.nan, np.nan
        out[4, i, i] = 0.0
        ax, ay = points[i, 0], points[i, 1]
        for j in range(i + 1, n):
            bx, by = points[j, 0], points[j, 1]
            r, q = fly_pair(ax, ay, bx, by, model, in_field, wu, wv, loc)
            out[0, i, j], out[1, i, j], out[2, i, j], out[3, i, j] = r
            out[0, j, i], out[1, j, i], out[2, j, i], out[3, j, i] = q
            dx, dy = ax - bx, ay - by  # as the routing problem's matrix
            out[4, i, j] = math.sqrt(dx * dx + dy * dy)
            dx, dy = bx - ax, by - ay
            out[4, j, i] = math.sqrt(dx * dx + dy * dy)
