"""The push sprint's greedy decision at each catch: the torso row, the catch and the release.

At the chair's speed v at the catch, the choice that maximises the rate of kinetic-energy gain
over the coming cycle, estimated at constant speed v (:mod:`rcmodel.model.push.sprint`'s
docstring gives the score and why),

.. math:: \\max_{\\beta, c, r} \\frac{n W(c, r; v) - F_{res}(v) (R_{wheel} \\theta_{cr} + v T_{rec})}
          {R_{wheel} \\theta_{cr} / v + T_{rec}},

searched on the :data:`COARSE_NODES` grid of each torso row's reach window, then at 1 node around
the best; between full searches (every :data:`FULL_EVERY` calls) only the rows within
+-:data:`BETA_WINDOW` and the grid pairs within +-:data:`PAIR_WINDOW` steps of the previous
choice are scored. The rule is ours (an ASSUMPTION, :mod:`rcmodel.model.push.sprint`).

A pair is admissible only if its catch can be matched (``catch_rule`` matched,
:func:`rcmodel.model.push.recovery.catch_limit_m_s`) at the release speed the push will reach,
estimated at constant speed, v_r^2 = v^2 + 2 (n W - F_res R_wheel theta_cr) / M: the hand comes
back to the catch while the chair coasts down from v_r, so a catch matchable at v_r is matchable
whenever the hand arrives. (Issue 23: scored at v alone, 49 of 3270 pushes over a 100 mm pelvis
grid caught a rim faster than the arm could match, by up to 2.65 against 1.22 m/s.)
"""

from __future__ import annotations

import numpy as np

from rcmodel.model.push import recovery, stroke

#: Catch and release grid step of the coarse decision [nodes = deg].
COARSE_NODES = 4
#: Torso rows scored around the previous best, and the period of a search over all of them.
BETA_WINDOW = 2
FULL_EVERY = 10
#: Coarse grid steps around the previous catch and release scored between full searches.
PAIR_WINDOW = 2


class Decisions:
    """The greedy choice of (torso row, catch node, push steps) for many positions at once.

    ``t`` holds the terms of rows ``position * B + beta``. The catch and release are scored on the
    :data:`COARSE_NODES` grid of the reach window, then at 1 node around the best
    (:func:`rcmodel.model.push.stroke.choose_contact`'s pair grids). The recovery times of every
    grid pair are computed once (``dynamics``: a line in the speed,
    :func:`rcmodel.model.push.recovery.speed_line`).
    Each call scores the torso rows within +-:data:`BETA_WINDOW` of a position's previous best
    (all rows at the first call, every :data:`FULL_EVERY` calls, and again with all rows for a
    position whose best lands on the edge of its window), so that the search costs a few rows per
    position.
    """

    def __init__(self, t: stroke.PushTerms, n_pos: int, n_beta: int):
        self.t, self.P, self.B = t, n_pos, n_beta
        self.W = min(2 * BETA_WINDOW + 1, n_beta)
        self.c_i, self.r_i, self.ok = stroke.pairs(t.n_nodes, COARSE_NODES)
        dyn = t.c.recovery_rule == "dynamics"
        self.trec = None if dyn else recovery.pair_recovery(t, self.c_i, self.r_i)
        self.G = int(round(np.sqrt(self.c_i.shape[1])))              # grid nodes per side
        # the real pairs, in row then grid order (a full search scores only these: ~1/8 of the
        # square grid of the batch's longest window), and each grid pair's index among them
        self.e_row, self.e_q = np.nonzero(self.ok)
        self.e_c, self.e_r = self.c_i[self.e_row, self.e_q], self.r_i[self.e_row, self.e_q]
        self.e_pos, self.e_beta = np.divmod(self.e_row, n_beta)
        self.e_start = np.searchsorted(self.e_pos, np.arange(n_pos + 1))
        self.e_id = np.full(self.ok.shape, -1, dtype=np.intp)
        self.e_id[self.e_row, self.e_q] = np.arange(self.e_row.size)
        if dyn:   # the recovery lines, computed when a search first needs them (:meth:`_lines`)
            n = self.e_row.size
            self.e_lim = recovery.pair_limits_m_s(t, self.e_row, self.e_c)
            self.e_t0, self.e_t1, self.e_done = np.empty(n), np.empty(n), np.zeros(n, bool)
        else:
            self.e_fixed = self.trec[self.e_row, self.e_q]
        self.best = np.zeros(n_pos, dtype=np.intp)
        self.pair = np.zeros(n_pos, dtype=np.intp)
        self.calls = 0
        self.dyn = dyn
        #: the last refinement's pairs; the chosen pairs' speed-free recovery terms and their
        #: recovery lines (T_0, T_1, v_lim) in the speed
        self.fine_key, self.fine, self.chosen, self.chosen_line = None, None, None, None
        self.rows_key, self.rows_sub = None, None

    def _score(self, rows, v, cum, c_i, r_i, ok, trec, v_lim=None):
        rr = np.arange(len(rows))[:, None]
        return self._rate(cum[rr, r_i] - cum[rr, c_i], r_i - c_i, v[:, None], ok, trec, v_lim)

    def _rate(self, dcum, n, vv, ok, trec, v_lim=None):
        """The decision's score (module docstring) of pairs n nodes apart with one arm's work
        ``dcum`` at speeds ``vv`` (broadcast); -inf where the pair is not admissible, among them
        a catch the arm cannot match (``v_lim``, the fastest matchable chair speed) at the
        release speed the push will reach, v_r^2 = v^2 + 2 (n W - F_res d) / M."""
        c = self.t.c
        work = c.arms * dcum
        dist = c.wheel_radius_m * n * stroke.H_RAD
        f = c.f0_N + c.f2_N_s2_m2 * vv * vv
        with np.errstate(divide="ignore", invalid="ignore"):
            gain = work - f * (dist + vv * trec)
            rate = np.where(vv > 0, gain / (dist / np.maximum(vv, 1e-300) + trec), gain)
        if v_lim is not None:     # the catch matched at the speed the push will reach
            v_rel2 = vv * vv + 2.0 * (work - f * dist) / c.mass_kg
            ok = ok & (v_rel2 <= v_lim * v_lim) & (v_lim >= 0)
        # from rest a push must gain energy; under way the best push is taken even where the
        # constant-speed estimate says it no longer gains (the plateau of top speed: the race's
        # own dynamics, not the estimate, decide whether the chair slows)
        return np.where(ok & np.isfinite(gain) & ((gain > 0) | (vv > 0)), rate, -np.inf)

    def _search(self, pos, v, full):
        """Best (beta, coarse pair index, score) of positions ``pos`` at speeds ``v``.

        ``full``: every torso row and every coarse pair; otherwise the rows around each
        position's previous best and the pairs within +-:data:`PAIR_WINDOW` grid steps of its
        previous catch and release.
        """
        if full:
            return self._search_all(pos, v)
        B, W = self.B, self.W
        lo = np.clip(self.best[pos] - (W // 2), 0, B - W)
        beta = lo[:, None] + np.arange(W)[None, :]                     # (m, W)
        rows = (pos[:, None] * B + beta).reshape(-1)
        vr = np.repeat(v, W)
        cum = stroke.cumulative_work(self._rows(rows), vr)
        G = self.G
        a, b = np.divmod(np.repeat(self.pair[pos], W), G)
        d = np.arange(-PAIR_WINDOW, PAIR_WINDOW + 1)
        aa = np.clip(a[:, None, None] + d[None, :, None], 0, G - 1)
        bb = np.clip(b[:, None, None] + d[None, None, :], 0, G - 1)
        q = (aa * G + bb).reshape(rows.size, -1)
        flat_q = rows[:, None] * self.ok.shape[1] + q        # the pairs' places in the grids
        ok = self.ok.reshape(-1)[flat_q]
        trec, v_lim = self._pair_recovery(rows, q, flat_q, vr, ok)
        s = self._score(rows, vr, cum, self.c_i.reshape(-1)[flat_q],
                        self.r_i.reshape(-1)[flat_q], ok, trec, v_lim)
        s = s.reshape(len(pos), W, -1)
        flat = s.reshape(len(pos), -1)
        k = np.argmax(flat, 1)
        w, j = np.divmod(k, s.shape[2])
        m = np.arange(len(pos))
        qq = q.reshape(len(pos), W, -1)[m, w, j]
        edge = ((w == 0) & (lo > 0)) | ((w == W - 1) & (lo + W < B))
        a0, b0 = np.divmod(self.pair[pos], G)         # the best pair on the window's inner edge
        ab, bb = np.divmod(qq, G)
        edge |= ((ab == a0 - PAIR_WINDOW) & (ab > 0)) | ((ab == a0 + PAIR_WINDOW) & (ab < G - 1))
        edge |= ((bb == b0 - PAIR_WINDOW) & (bb > 0)) | ((bb == b0 + PAIR_WINDOW) & (bb < G - 1))
        return beta[m, w], qq, flat[m, k], edge, cum.reshape(len(pos), W, -1)[m, w]

    def recovery_estimate(self, v_m_s, keep):
        """The last chosen pairs' (those ``keep`` selects) recovery line at chair speeds
        ``v_m_s``, T_0 + T_1 v, with the user's floor (the race's first estimate of a recovery)."""
        t0, t1, _ = (a[keep] for a in self.chosen_line)
        return np.maximum(self.t.c.recovery_min_s, t0 + t1 * np.asarray(v_m_s, float))

    def _lines(self, ids):
        """(T_0, T_1, v_lim) of the real pairs ``ids`` (:func:`rcmodel.model.push.recovery.
        pair_lines`), each computed once, when first asked."""
        new = np.unique(ids[~self.e_done[ids]])
        if new.size:
            t0, t1, _ = recovery.pair_lines(self.t, self.e_row[new], self.e_c[new], self.e_r[new])
            self.e_t0[new], self.e_t1[new], self.e_done[new] = t0, t1, True
        return self.e_t0[ids], self.e_t1[ids], self.e_lim[ids]

    def _rows(self, rows):
        """``t.rows(rows)``, kept while the local search asks for the same rows."""
        key = rows.tobytes()
        if key != self.rows_key:
            self.rows_key, self.rows_sub = key, self.t.rows(rows)
        return self.rows_sub

    def _search_all(self, pos, v, seed=None):
        """:meth:`_search` over every torso row and every real pair of positions ``pos``
        (ascending), scored pair by pair (the flat list of :meth:`__init__`), the first best in
        row then grid order (as an argmax over the rows' square grids would pick it).

        ``seed`` (per position, or None): a score the best is known to reach (the local search's
        best). A pair is scored only where it can beat it: with W > 0 the score falls as the
        recovery lengthens, so the score without a recovery, (n W - F_res d) v / d, bounds it;
        with W <= 0 it stays below -F_res v. The pairs it cannot beat are not scored (their
        recovery lines not computed): the same best as scoring every pair.
        """
        B, m = self.B, len(pos)
        every = m == self.P
        # each position's pairs are one run of the flat list
        first, count = self.e_start[pos], self.e_start[pos + 1] - self.e_start[pos]
        offset = np.cumsum(count) - count
        li = np.repeat(np.arange(m), count)                        # index in pos of each pair
        sel = slice(None) if every else np.arange(li.size) + np.repeat(first - offset, count)
        lrow = li * B + self.e_beta[sel]
        rows = (pos[:, None] * B + np.arange(B)[None, :]).reshape(-1)
        vr = np.repeat(v, B)
        cum = stroke.cumulative_work(self.t if every else self.t.rows(rows), vr)
        K = cum.shape[1]
        flat_cum = cum.reshape(-1)
        c_e, r_e = self.e_c[sel], self.e_r[sel]
        ve = v[li]
        dcum = flat_cum[lrow * K + r_e] - flat_cum[lrow * K + c_e]
        n_nodes = r_e - c_e
        if not self.dyn:
            s = self._rate(dcum, n_nodes, ve, True, self.e_fixed[sel])
        elif v.max(initial=0.0) <= 0:      # from rest: no recovery in the score, no line needed
            s = self._rate(dcum, n_nodes, ve, True, 0.0, self.e_lim[sel])
        else:
            ids = np.arange(self.e_row.size)[sel]
            c = self.t.c
            work = c.arms * dcum
            dist = c.wheel_radius_m * n_nodes * stroke.H_RAD
            f = c.f0_N + c.f2_N_s2_m2 * ve * ve
            lim = self.e_lim[ids]
            v_rel2 = ve * ve + 2.0 * (work - f * dist) / c.mass_kg
            need = (ve <= lim) & (v_rel2 <= lim * lim) & (lim >= 0)
            if seed is not None:
                with np.errstate(divide="ignore", invalid="ignore"):
                    bound = np.where(work > 0, (work - f * dist) * ve / dist, -f * ve)
                floor = seed[li]
                need &= ~(bound < floor - (1e-9 * np.abs(floor) + 1e-12))
            k = np.flatnonzero(need)
            s = np.full(ids.size, -np.inf)
            if k.size:
                t0, t1, lm = self._lines(ids[k])
                trec = self._line_recovery((t0, t1, lm), ve[k], True, v)
                # (need holds the matchability test _rate would repeat with lm)
                s[k] = self._rate(dcum[k], n_nodes[k], ve[k], True, trec)
        # the first best of each position (pairs sorted by position): segment max, first index
        n_e = s.size
        starts = offset
        has = count > 0
        mx = np.full(m, -np.inf)
        if n_e:
            mx[has] = np.maximum.reduceat(s, starts[has])
            first = np.minimum.reduceat(np.where(s == mx[li], np.arange(n_e), n_e), starts[has])
        hit = np.zeros(m, bool)
        k = np.zeros(m, dtype=np.intp)
        if n_e:
            hit[has] = np.isfinite(mx[has])
            k[has] = first
        # no scored pair: the first row and grid pair (an argmax over all -inf)
        beta = np.where(hit, self.e_beta[sel][k], 0)
        qq = np.where(hit, self.e_q[sel][k], 0)
        score = np.where(hit, mx, -np.inf)
        cum_best = cum.reshape(m, B, -1)[np.arange(m), beta]
        return beta, qq, score, np.zeros(m, bool), cum_best

    def _pair_recovery(self, rows, q, flat_q, v, ok):
        """Recovery times and fastest matchable speeds (None: no such limit) of the grid pairs
        ``q`` (``flat_q`` their places in the flattened grids) of rows ``rows`` at speeds ``v``
        (inf, -inf where not a pair, ``ok`` False: those are never scored)."""
        if self.trec is not None:
            return self.trec.reshape(-1)[flat_q], None
        ids = self.e_id.reshape(-1)[flat_q]
        t0, t1, lim = np.full(q.shape, np.inf), np.zeros(q.shape), np.full(q.shape, -np.inf)
        if ok.any():
            t0[ok], t1[ok], lim[ok] = self._lines(ids[ok])
        return self._line_recovery((t0, t1, lim), v[:, None], ok, v), lim

    def _line_recovery(self, rec, vv, ok, v):
        """Recovery times from the pairs' speed lines ``rec`` (T_0, T_1, v_lim) at speeds ``vv``
        (broadcast; ``v`` the positions' speeds), or the fixed times ``rec = (T,)``."""
        if len(rec) == 1:
            return rec[0]
        if v.max(initial=0.0) <= 0:       # from rest the score does not depend on the recovery
            return np.zeros(np.broadcast_shapes(np.shape(ok), np.shape(vv), rec[0].shape))
        t0, t1, v_lim = rec
        rec = np.where(ok & (vv <= v_lim), np.maximum(self.t.c.recovery_min_s, t0 + t1 * vv),
                       np.inf)
        # a row at rest scores without its recovery whoever shares its batch (row by row: the
        # same answer alone or in a batch)
        return np.where(vv > 0, rec, 0.0)

    def __call__(self, pos, v):
        """(beta, catch node, steps, ok) per position of ``pos`` at catch speeds ``v``."""
        self.calls += 1
        if self.calls == 1:
            beta, q, score, edge, cum = self._search_all(pos, v)
        else:
            beta, q, score, edge, cum = self._search(pos, v, False)
            if self.calls % FULL_EVERY == 0:   # every row and pair; the local best a known score
                beta, q, score, edge, cum = self._search_all(pos, v, score)
        if edge.any():
            e = np.flatnonzero(edge)
            b2, q2, s2, _, c2 = self._search_all(pos[e], v[e], score[e])
            beta[e], q[e], score[e], cum[e] = b2, q2, s2, c2
        self.best[pos], self.pair[pos] = beta, q
        rows = pos * self.B + beta
        c0, r0 = self.c_i[rows, q], self.r_i[rows, q]
        # +-1 coarse step around the best pair, at 1 node; the pairs' recovery as a line in the
        # speed (as the coarse pairs', :func:`rcmodel.model.push.recovery.speed_line`), kept
        # with their speed-free terms while the rows and the coarse pair stay the same
        key = (rows.tobytes(), c0.tobytes(), r0.tobytes())
        if key != self.fine_key:
            sub = self.t.rows(rows)
            c_i, r_i, ok = stroke.pairs(sub.n_nodes, 1, around=(c0, r0), half=COARSE_NODES - 1)
            prep = line = None
            if self.dyn:
                prep = recovery.pair_prepared(sub, c_i, r_i)
                t0, t1, lim = recovery.prepared_lines(self.t.c, prep)   # as speed_line, masked
                line = (np.where(ok, t0, np.inf), np.where(ok, t1, 0.0), np.where(ok, lim, -np.inf))
            self.fine_key, self.fine = key, (sub, c_i, r_i, ok, prep, line)
        sub, c_i, r_i, ok, prep, line = self.fine
        if self.dyn:
            trec, v_lim = self._line_recovery(line, v[:, None], ok, v), line[2]
        else:
            trec, v_lim = recovery.pair_recovery(sub, c_i, r_i, v), None
        s = self._score(rows, v, cum, c_i, r_i, ok, trec, v_lim)
        j = np.argmax(s, 1)
        m = np.arange(len(pos))
        good = np.isfinite(s[m, j])
        self.chosen = prep.take((m, j)) if self.dyn else None
        self.chosen_line = tuple(a[m, j] for a in line) if self.dyn else None
        return beta, c_i[m, j], r_i[m, j] - c_i[m, j], good
