"""The sprint's torso search: the best torso angle beta for each push cycle, fast and exact.

The sprint model (:mod:`rcmodel.model.paper.sprint`) needs, at every cycle k of the race and for every
pelvis position still racing, the torso angle that gives the most energy at the cycle's speed v_k.
This module holds that search, apart from the race itself:

:class:`CycleRows`
    the speed-independent cycle terms (:class:`rcmodel.model.paper.cycle.CycleTerms`) of every
    (pelvis, beta) row of a block, packed once so that W(v) of many rows costs one small matrix
    product per cycle.
:class:`BestTorsoPerCycle`
    the ``cycle`` torso rule: one beta per cycle, the one with the largest W(v_k).
:class:`BestTorsoPerStep`
    the ``step`` torso rule: each 1 deg alpha step takes the beta with the largest step energy,
    W = sum_alpha max_beta Delta W(alpha, beta, v_k).

Both searches are branch and bound. For the separable torque models every step energy never rises
with the speed (every velocity factor falls), so a value computed at an earlier, lower speed is an
upper bound at the current one: only the betas whose bound reaches the current best are evaluated.
They return the same floats as evaluating every beta (checked against brute-force searches in
``tests/test_sprint.py``). ``evaluations`` counts the W (or Delta W) values computed.
"""

from __future__ import annotations

import numpy as np

from rcmodel.model.paper import cycle, speedroot

_TINY = np.nextafter(0.0, 1.0)        # the smallest positive float64



class CycleRows:
    """Cycle terms of the (pelvis, beta) rows of one block, packed for repeated W(v).

    ``parts`` are :class:`rcmodel.model.paper.cycle.CycleTerms` of consecutive pelvis sub-blocks, each of
    shape (pelvis, beta). Separable models: (R, K) arrays ``A`` (amp), ``BS`` (b s) and ``CS``
    (c s) over the entries (alpha step x joint) where some row of the sub-block does work, zero
    padded, so W(v) = sum A max(0, (1 + BS v) / (1 + CS v)) row by row.
    Table models and the ``step`` rule (which packs its own (alpha, beta) entries,
    :class:`BestTorsoPerStep`) use the unpacked terms ``t``, kept when the block is a single part.
    """

    def __init__(self, parts, n_beta: int, *, pack=True, model=None):
        parts = list(parts)
        lean = isinstance(parts[0], speedroot.Rows)
        self.t = parts[0] if len(parts) == 1 and not lean else None
        self.B = n_beta
        self.reach_any = np.concatenate(
            [(p.reach_any if lean else p.reach.any(axis=-1)).reshape(-1, n_beta) for p in parts],
            axis=0)
        self.P = self.reach_any.shape[0]
        if lean and model is None:
            raise ValueError("CycleRows of speedroot.Rows parts need their torque model")
        model = model if lean else parts[0].model
        self.separable = model.separable
        # W(v) is non-increasing in v when every velocity factor is (b <= c): bounds are valid
        self.monotone = bool(self.separable and np.all(model.vf_b <= model.vf_c))
        self.packed = bool(pack and self.separable)
        if not self.packed:
            if self.t is None:
                raise ValueError("unpacked rows need a single part")
            return
        packed = [self._pack(p) for p in parts]
        K = max(a.shape[1] for a, _, _ in packed)
        R = self.P * n_beta
        dtype = parts[0].amp.dtype
        self.A, self.BS, self.CS = (np.zeros((R, K), dtype) for _ in range(3))
        i = 0
        for a, bs, cs in packed:
            n, k = a.shape
            self.A[i:i + n, :k], self.BS[i:i + n, :k], self.CS[i:i + n, :k] = a, bs, cs
            i += n

    @staticmethod
    def _pack(t):
        """(A, BS, CS) of one part, cropped to the entries where some row does work.

        A part is :class:`rcmodel.model.paper.cycle.CycleTerms` or the same coefficients built lean,
        :class:`rcmodel.model.paper.speedroot.Rows` (A, B = b s, C = c s; the sprint's path).
        Cropping the columns no row of the sub-block uses (about a third, the no-contact range)
        costs one pass; packing every row to its own entries costs more than it saves.
        """
        if isinstance(t, speedroot.Rows):
            rows = t.amp.shape[0]
            amp, bs, cs = (a.reshape(rows, -1) for a in (t.amp, t.b, t.c))
        else:
            n = t.amp.shape[-2] * t.amp.shape[-1]
            amp = t.amp.reshape(-1, n)
            s = t.speed_per_v.reshape(-1, n)
            bs, cs = t.vf_b.reshape(-1, n) * s, t.vf_c.reshape(-1, n) * s
        cols = np.flatnonzero((amp > 0).any(axis=0))
        if cols.size == 0:
            cols = np.zeros(1, dtype=np.intp)
        return amp[:, cols], bs[:, cols], cs[:, cols]

    def work(self, rows, v):
        """W [J] of ``rows`` (indices into pelvis * B + beta, or None for all) at speeds ``v``."""
        v = np.asarray(v, float)
        if not self.packed:
            sub = self.t if rows is None else self.t.take(rows)
            return np.asarray(cycle.work(sub, v.reshape(sub.shape)), float).reshape(-1)
        if not np.any(v):                 # from rest every velocity factor is 1: W(0) = sum A
            return (self.A if rows is None else self.A[rows]).sum(axis=1, dtype=float)
        if rows is None:
            A, BS, CS = self.A, self.BS, self.CS
        else:
            A, BS, CS = self.A[rows], self.BS[rows], self.CS[rows]
        x = v.astype(A.dtype)[:, None]
        num = BS * x
        num += 1
        den = CS * x
        den += 1
        num /= den
        np.maximum(num, 0, out=num)
        return np.einsum("ij,ij->i", A, num).astype(float)

    def steps(self, rows, v):
        """Step energies [J] of ``rows`` (array, any shape) at speeds ``v`` (same shape)."""
        sub = self.t.take(np.asarray(rows))
        return cycle.step_energy(sub, np.asarray(v, float))


class BestTorsoPerCycle:
    """Best beta per cycle, exact branch and bound over the beta rows (module docstring)."""

    def __init__(self, rows: CycleRows, betas_deg):
        self.rows, self.betas = rows, np.asarray(betas_deg, float)
        P, B = rows.P, rows.B
        self.U = np.full((P, B), np.inf)     # W at speed vU (an upper bound at any v >= vU)
        self.vU = np.zeros((P, B))
        self.best = np.zeros(P, dtype=np.intp)
        self.evaluations = 0

    def __call__(self, idx, v):
        rows, B = self.rows, self.rows.B
        n = idx.size
        ar = np.arange(n)
        if not rows.monotone or B == 1:
            w = rows.work((idx[:, None] * B + np.arange(B)).reshape(-1), np.repeat(v, B))
            self.evaluations += w.size
            U = w.reshape(n, B)
            j = np.argmax(U, axis=1)
            return U[ar, j], self.betas[j]
        best = self.best[idx]
        wb = rows.work(idx * B + best, v)
        U, vU = self.U[idx], self.vU[idx]
        U[ar, best] = wb
        vU[ar, best] = v
        need = (U >= wb[:, None]) | (vU > v[:, None])
        need[ar, best] = False
        pi, bj = np.nonzero(need)
        if pi.size:
            U[pi, bj] = rows.work(idx[pi] * B + bj, v[pi])
            vU[pi, bj] = v[pi]
        self.evaluations += n + pi.size
        j = np.argmax(U, axis=1)
        self.U[idx], self.vU[idx], self.best[idx] = U, vU, j
        return U[ar, j], self.betas[j]


class BestTorsoPerStep:
    """Best beta per 1 deg step: W = sum_alpha max_beta Delta W (module docstring).

    Separable models with falling velocity factors (``rows.monotone``): exact branch and bound per
    (pelvis, alpha) group. The (alpha, beta) entries where some joint does work are packed once,
    sorted by pelvis, alpha and beta (an entry without work gives Delta W = 0 at every speed). Each
    cycle evaluates every group's previous best entry, then only the entries whose bound ``U``
    (Delta W at an earlier, lower speed) reaches that value; a position whose speed fell has all
    its entries evaluated. Delta W uses the float64 operations of
    :func:`rcmodel.model.paper.cycle.joint_work` (float32 terms widen exactly), ties go to the lowest beta as
    with ``np.argmax``, and the maxima are summed over a dense (pelvis, alpha) array, so W and beta
    are the same floats as :meth:`_brute`, the plain search used for the other models.
    ``evaluations`` counts the Delta W entries computed.
    """

    def __init__(self, rows: CycleRows, betas_deg):
        self.rows, self.betas = rows, np.asarray(betas_deg, float)
        self.evaluations = 0
        self.fast = rows.monotone
        if self.fast:
            self._pack(rows.t)

    def _pack(self, t):
        P, B = self.rows.P, self.rows.B
        n = t.amp.shape[-2]
        self.n = n

        amp = t.amp.reshape(P, B, n, 2)
        work = (amp[..., 0] > 0) | (amp[..., 1] > 0)
        k = np.flatnonzero(np.ascontiguousarray(work.transpose(0, 2, 1)))   # (pelvis, alpha, beta)
        q, b = np.divmod(k, B)
        p, a = np.divmod(q, n)
        f = (p * B + b) * n + a                                   # entry -> (pelvis, beta, alpha)
        # (8, entries) in the terms' precision: s, b, c and amp of both joints
        self.C = C = np.empty((8, f.size), t.amp.dtype)
        for i, x in enumerate((t.speed_per_v, t.vf_b, t.vf_c, t.amp)):
            x = x.reshape(-1, 2)
            C[2 * i], C[2 * i + 1] = x[:, 0].take(f), x[:, 1].take(f)
        self.beta_of = self.betas[b]
        g = p * n + a
        first = np.ones(g.size, dtype=bool)
        first[1:] = g[1:] != g[:-1]
        self.gs = np.flatnonzero(first)              # first entry of each (pelvis, alpha) group
        self.ge = np.cumsum(first) - 1               # group of each entry
        self.pe = p                                  # position (local index) of each entry
        self.gp, self.ga = p[self.gs], a[self.gs]    # position and alpha step of each group
        self.best = self.gs.copy()                   # entry of each group's best beta so far
        self.Cb = C.take(self.best, axis=1).astype(float)   # its coefficients
        self.gflat = self.gp * n + self.ga           # group -> (position, alpha) flat index
        self.U = np.full(g.size, np.inf)             # Delta W at a speed <= vprev: a bound
        self.vprev = np.zeros(P)                     # speed of the previous call, per position
        self.pos = np.arange(P)                      # the positions the arrays hold

    def _restrict(self, idx):
        """Drop the positions not in ``idx`` (a subset of ``self.pos``) from the packed arrays."""
        keep = np.isin(self.pos, idx)
        ek, gk = keep[self.pe], keep[self.gp]
        new_p = np.cumsum(keep) - 1
        new_e = np.cumsum(ek) - 1
        new_g = np.cumsum(gk) - 1
        self.C = self.C.compress(ek, axis=1)
        self.beta_of, self.U = self.beta_of[ek], self.U[ek]
        self.ge = new_g[self.ge[ek]]
        self.pe = new_p[self.pe[ek]]
        self.best, self.Cb = new_e[self.best[gk]], self.Cb.compress(gk, axis=1)
        self.gs, self.gp, self.ga = new_e[self.gs[gk]], new_p[self.gp[gk]], self.ga[gk]
        self.gflat = self.gp * self.n + self.ga
        self.vprev, self.pos = self.vprev[keep], self.pos[keep]

    def _set_best(self, best):
        """New best entry per group; ``Cb`` keeps their coefficients (copied where it changed)."""
        changed = np.flatnonzero(best != self.best)
        if changed.size:
            self.Cb[:, changed] = self.C.take(best[changed], axis=1)
        self.best = best

    def _delta_w(self, e, v, c=None):
        """Delta W of entries ``e`` (coefficients ``c``) at speeds ``v``, float64 as in
        :func:`rcmodel.model.paper.cycle.joint_work` (float32 terms widen exactly)."""
        if c is None:
            c = self.C.take(e, axis=1).astype(float, copy=False)
        x = c[0:2] * v
        den = c[4:6] * x
        den += 1
        num = c[2:4] * x
        num += 1
        num /= den
        np.maximum(num, 0, out=num)
        num *= c[6:8]
        return num[0] + num[1]

    def __call__(self, idx, v):
        """(W, beta) of the positions ``idx`` at speeds ``v``; ``idx`` are the positions still
        racing, so each call's are a subset of the previous call's
        (:func:`rcmodel.model.paper.sprint._race`)."""
        if not self.fast:
            return self._brute(idx, v)
        v = np.asarray(v, float)
        if idx.size != self.pos.size:
            self._restrict(idx)
        U, ge, best = self.U, self.ge, self.best
        m = idx.size
        if not U.size:
            return np.zeros(m), np.full(m, np.nan)
        if not v.any():                   # from rest every velocity factor is 1: Delta W = sum A
            U[:] = self.C[6].astype(float) + self.C[7]
            self.evaluations += U.size
            gmax = np.maximum.reduceat(U, self.gs)
            at = np.flatnonzero(U == gmax[ge])             # first entry at the maximum
            head = np.ones(at.size, dtype=bool)
            head[1:] = ge[at[1:]] != ge[at[:-1]]
            best = at[head]
            self._set_best(best)
        else:
            wb = self._delta_w(None, v[self.gp], self.Cb)
            U[best] = wb
            # entries that may beat or tie the best (a tie at a lower beta takes the argmax;
            # ties at 0 give nothing, so a group at 0 only needs the entries still above 0)
            need = U >= np.maximum(wb, _TINY)[ge]
            fell = v < self.vprev         # bounds from a higher speed are not bounds: redo all
            if fell.any():
                need |= fell[self.pe]
            need[best] = False
            e = np.flatnonzero(need)
            self.evaluations += best.size + e.size
            gmax = wb
            if e.size:
                we = self._delta_w(e, v[self.pe[e]])
                U[e] = we
                # group maxima and their first (lowest-beta) entries, as np.argmax over beta
                ge_e = ge[e]
                gmax = wb.copy()
                np.maximum.at(gmax, ge_e, we)
                top = we == gmax[ge_e]
                best = np.where(wb == gmax, best, U.size)
                np.minimum.at(best, ge_e[top], e[top])
                self._set_best(best)
        self.vprev = v.copy()             # every bound in U is now from a speed <= v
        # the maxima on a dense (position, alpha) grid, summed as the plain search sums them
        dense = np.zeros((2, m * self.n))
        dense[0, self.gflat] = gmax
        dense[1, self.gflat] = gmax * self.beta_of[best]
        w, wbeta = dense.reshape(2, m, self.n).sum(axis=-1)
        return w, np.divide(wbeta, w, out=np.full(m, np.nan), where=w > 0)

    def _brute(self, idx, v):
        """Every beta at every step (table models, or velocity factors that may rise)."""
        B = self.rows.B
        rr = idx[:, None] * B + np.arange(B)
        step = self.rows.steps(rr, np.broadcast_to(v[:, None], rr.shape))   # (n, B, 360)
        self.evaluations += step.size
        j = np.argmax(step, axis=1)
        smax = np.take_along_axis(step, j[:, None, :], axis=1)[:, 0, :]
        w = smax.sum(axis=-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            beta = (smax * self.betas[j]).sum(axis=-1) / w
        return w, np.where(w > 0, beta, np.nan)

    def steps(self, idx, v):
        B = self.rows.B
        rr = idx[:, None] * B + np.arange(B)
        return self.rows.steps(rr, np.broadcast_to(v[:, None], rr.shape)).max(axis=1)
