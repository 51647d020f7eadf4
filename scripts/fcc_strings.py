#!/usr/bin/env python3
"""Strings at the first tension of phantom lattice networks (issue 32), read from the store.

For every stored rigidity task of a lattice network (FCC `fcc`/`fcc111` sets, and the 2D
`triangular` ones with --all), the first-tension backbone (backbone.parquet: the dual tension of
every segment at γ_c) is classified:
  string    every taut component is one closed cycle of bonds whose exact γ_c,
            γ_s = (√(ℓ² − D_y² − D_z²) ∓ D_x)/D_y (ℓ = rest length, D its periodic vector, shear
            x += γy), equals the stored gamma_c_tension;
  small     backbone on < 10% of the fibers but not a union of such cycles (a "theta" of paths);
  extensive otherwise.
Each string's taut path is reconstructed on the lattice: winding (box units), ℓ, its main
(collinear, stretched) bond direction, runs of main bonds and the detours between them —
T = one run closed by a two-bond triangle detour A–C–B around the line's only missing bond;
H = two runs on parallel lines joined by two single off-direction bonds (a "hop", runs a + b);
K (fcc111) = one run closed by a two-bond kink that is not a triangle —, the bonds missing on
the lines of its runs, its fibers and cross-links.

Independently of the backbone, every network × direction is searched (depth-first, exact, in the
periodic lift) for all simple cycles with the winding of the stretched lattice line and excess
e = ℓ − ℓ_lat ≤ --max-excess, ℓ_lat the shortest path of that winding in the full lattice
(a whole straight line in fcc and triangular, which the one cut per line forbids, so e ≥ 1
there), and for all cycles of small winding with γ_s ≤ gamma_c_tension (a check: such cycles
exist iff the backbone is a string or small). The hypothesis of issue 32 predicts a string-like
backbone iff a candidate (e = 1 in fcc/triangular, e = 0 in fcc111) exists and its γ_s is below
the extensive γ_c.

Also prints, per set, the measured dilution per stretched line (fraction of lines missing only
one bond, i.e. only their mandatory cut) against p_used^(m−1), m the line's bonds.

Usage: scripts/fcc_strings.py [RESULTS] [--all] [--max-excess E]   (E default 1)
       scripts/fcc_strings.py --networks DIR [DIR ...] [--max-excess E]
The second form counts candidate cycles (per direction ±1, by excess) in network directories
written by `fibernet generate` (no rigidity task needed), for predictions at sizes not computed.
pandas (and numpy) only; about 1 s per n = 4 network, 10 s per n = 12 network.
"""
import collections
import glob
import math
import re
import sys
import tomllib

import numpy as np
import pandas as pd
import pyarrow.parquet as pq

FCC_DIRS = [(1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1)]
H3 = math.sqrt(3) / 2


class Lattice:
    """The generator's lattice (src/network/fcc.rs, triangular.rs) on integer coordinates:
    vertices, the bond vector of each direction, and every periodic line traced as the generator
    traces it (line_of[(vertex, dir)] = (line, position of the bond leaving vertex along dir))."""

    def __init__(self, arch, size):
        self.arch, self.size = arch, size
        if arch == "fcc":
            m = 2 * size
            self.per = np.array([m, m, m])
            self.scale = np.array([math.sqrt(2) / 2] * 3)
            self.delta = [np.array(d) for d in FCC_DIRS]
            verts = [(i, j, k) for k in range(m) for j in range(m) for i in range(m) if (i + j + k) % 2 == 0]
        elif arch == "fcc111":
            r = lambda x: max(int(round(x)), 1)
            cells = [r(size * math.sqrt(2 / 3)), r(size / math.sqrt(3)), r(size * math.sqrt(2))]
            self.per = np.array([6 * cells[0], 6 * cells[1], 2 * cells[2]])
            self.scale = np.array([1 / (2 * math.sqrt(3)), 1 / math.sqrt(6), 0.5])
            self.delta = [np.array([d[0] + d[1] - 2 * d[2], d[0] + d[1] + d[2], d[0] - d[1]]) for d in FCC_DIRS]
            verts = []
            for p in range(self.per[2]):
                for q in range(0, self.per[1], 2):
                    for s in range(self.per[0]):
                        k3 = q - s
                        if k3 % 3 == 0 and (p - (q - k3 // 3)) % 2 == 0:
                            verts.append((s, q, p))
        elif arch == "triangular":
            w = size  # coordinates (2x, j, 0): x = i + (j mod 2)/2, y = j√3/2
            self.per = np.array([2 * w, w, 1])
            self.scale = np.array([0.5, H3, 1.0])
            self.delta = [np.array(d) for d in [(2, 0, 0), (1, 1, 0), (-1, 1, 0)]]
            verts = [(2 * i + (j % 2), j, 0) for j in range(w) for i in range(w)]
        else:
            raise ValueError(arch)
        self.dim = 2 if arch == "triangular" else 3
        self.verts = verts
        self.index = {v: i for i, v in enumerate(verts)}
        self.box = self.per * self.scale
        self._short = {}
        self.line_of, self.lines = {}, []
        for v in range(len(verts)):
            for d in range(len(self.delta)):
                if (v, d) in self.line_of:
                    continue
                li, seq, cur = len(self.lines), [], v
                while True:
                    self.line_of[(cur, d)] = (li, len(seq))
                    seq.append(cur)
                    c = (np.array(verts[cur]) + self.delta[d]) % self.per
                    cur = self.index[tuple(int(x) for x in c)]
                    if cur == v:
                        break
                self.lines.append((d, seq))

    def vertex(self, xyz):
        c = np.rint(np.asarray(xyz) / self.scale).astype(int) % self.per
        if self.arch == "triangular":
            c[2] = 0
        return self.index[tuple(int(x) for x in c)]

    def stretched(self, direction):
        """Line directions whose bonds stretch at first order under shear `direction`·γ."""
        return [d for d, v in enumerate(self.delta)
                if direction * (v[0] * self.scale[0]) * (v[1] * self.scale[1]) > 1e-9]

    def winding_of_line(self, d):
        """Winding (box units, y-component > 0) of a whole line of direction d, and its bonds."""
        li = self.line_of[(0, d)][0]
        m = len(self.lines[li][1])
        w = (self.delta[d] * m) // self.per
        return (tuple(int(x) for x in (w if w[1] > 0 else -w)), m)

    def shortest(self, w, limit):
        """Shortest path of winding w (box units) in the full lattice, None if longer than limit
        (iterative deepening on the Euclidean bound; cached)."""
        key = (tuple(w), limit)
        if key in self._short:
            return self._short[key]
        target = np.array(w) * self.per
        steps = self.delta + [-x for x in self.delta]
        length = lambda c: float(np.linalg.norm(c * self.scale))
        goal, found = tuple(int(x) for x in target), None
        for ell in range(math.ceil(length(target) - 1e-9), limit + 1):
            layer = {(0, 0, 0)}
            for depth in range(1, ell + 1):
                layer = {u for c in layer for s in steps
                         for u in [tuple(int(a + b) for a, b in zip(c, s))]
                         if depth + length(target - np.array(u)) <= ell + 1e-9}
            if goal in layer:
                found = ell
                break
        self._short[key] = found
        return found


def gamma_string(D, ell, direction):
    """The |γ| at which a cable of rest length ell and periodic vector D becomes taut."""
    Dx, Dy, Dz = D
    if Dy < 0:
        Dx, Dy, Dz = -Dx, -Dy, -Dz
    r = ell ** 2 - Dy ** 2 - Dz ** 2
    if abs(Dy) < 1e-9 or r < 0:
        return math.inf
    return (math.sqrt(r) - direction * Dx) / Dy


def ell_at(D, gamma, direction):
    return float(np.linalg.norm([D[0] + direction * gamma * D[1], D[1], D[2]]))


class Net:
    """A network directory mapped onto its lattice: bonds (two segments through a midpoint)."""

    def __init__(self, path, arch, size):
        nodes = pd.read_parquet(f"{path}/nodes.parquet")
        segs = pd.read_parquet(f"{path}/segments.parquet")
        meta = pq.read_table(f"{path}/nodes.parquet").schema.metadata or {}
        self.p_used = float(meta.get(b"fibernet.p_used", b"nan"))
        self.lat = lat = lattice(arch, size)
        axes = [c for c in ("x", "y", "z") if c in nodes]
        pos = np.zeros((len(nodes), 3))
        pos[:, :len(axes)] = nodes[axes].to_numpy()
        sh = np.zeros((len(segs), 3), int)
        sh[:, :len(axes)] = segs[["sx", "sy", "sz"][:len(axes)]].to_numpy()
        a, b = segs.node_a.to_numpy(), segs.node_b.to_numpy()
        kind = nodes.kind.to_numpy()
        assert (kind[b[0::2]] == "midpoint").all() and (b[0::2] == a[1::2]).all(), "segment pairs"
        self.pos, self.kind, self.nseg = pos, kind, len(segs)
        self.A, self.B = a[0::2], b[1::2]
        self.S = sh[0::2] + sh[1::2]
        self.fib = segs.fiber.to_numpy()[0::2]
        self.n_fibers = len(set(segs.fiber))
        self.vec = pos[self.B] - pos[self.A] + self.S * lat.box
        ci = np.rint(self.vec / lat.scale).astype(int)
        nb = len(self.A)
        self.dir, self.line, self.k = np.zeros(nb, int), np.zeros(nb, int), np.zeros(nb, int)
        vA = [lat.vertex(p) for p in pos[self.A]]
        vB = [lat.vertex(p) for p in pos[self.B]]
        for e in range(nb):
            for d, dv in enumerate(lat.delta):
                if (ci[e] == dv).all():
                    u = vA[e]
                    break
                if (ci[e] == -dv).all():
                    u = vB[e]
                    break
            else:
                raise ValueError(f"bond {e}: {ci[e]} is no lattice bond")
            self.dir[e] = d
            self.line[e], self.k[e] = lat.line_of[(u, d)]
        self.present = collections.Counter(self.line.tolist())
        self.adj = collections.defaultdict(list)
        for e in range(nb):
            self.adj[self.A[e]].append((e, self.B[e], self.vec[e]))
            self.adj[self.B[e]].append((e, self.A[e], -self.vec[e]))

    def absent(self, li):
        return len(self.lat.lines[li][1]) - self.present.get(li, 0)

    def cycles(self, w, ell_max):
        """Every simple cycle of bonds with winding w and ℓ ≤ ell_max, each once, as walks
        [(bond, +1|-1)]. Every such cycle passes a vertex at y = 0 (a bond moves one row)."""
        D = np.array(w, float) * self.lat.box
        if np.linalg.norm(D) > ell_max + 1e-9:
            return []
        found = {}
        for s in [v for v in self.adj if abs(self.pos[v][1]) < 1e-9]:
            target = self.pos[s] + D
            path, visited = [], {s}

            def dfs(v, P, depth):
                for e, u, vec in self.adj[v]:
                    Q = P + vec
                    rem = float(np.linalg.norm(target - Q))
                    if depth + 1 + rem > ell_max + 1e-9:
                        continue
                    o = 1 if self.A[e] == v else -1
                    if u == s and rem < 1e-6:
                        key = frozenset([x for x, _ in path] + [e])
                        found.setdefault(key, path + [(e, o)])
                    elif u not in visited:
                        visited.add(u)
                        path.append((e, o))
                        dfs(u, Q, depth + 1)
                        path.pop()
                        visited.discard(u)

            dfs(s, self.pos[s].copy(), 0)
        return list(found.values())

    def describe(self, walk, direction):
        """Lattice reconstruction of one cycle (a walk of (bond, orientation))."""
        bonds = [e for e, _ in walk]
        D = sum(o * self.vec[e] for e, o in walk)
        w = tuple(int(x) for x in np.rint(D / self.lat.box))
        dirs = [int(self.dir[e]) for e in bonds]
        main = collections.Counter(dirs).most_common(1)[0][0]
        is_main = [d == main for d in dirs]
        n = len(walk)
        start = next(i for i in range(n) if is_main[i] and not is_main[i - 1]) if not all(is_main) else 0
        blocks = []  # (main?, [bond positions]) in walk order
        for i in range(n):
            j = (start + i) % n
            if blocks and blocks[-1][0] == is_main[j]:
                blocks[-1][1].append(j)
            else:
                blocks.append((is_main[j], [j]))
        runs = [b for m, b in blocks if m]
        det = [b for m, b in blocks if not m]
        run_lines = [int(self.line[bonds[b[0]]]) for b in runs]
        if len(runs) == 1 and len(det) == 1 and len(det[0]) == 2:
            dsum = sum(walk[j][1] * self.vec[walk[j][0]] for j in det[0])
            mvec = walk[runs[0][0]][1] * self.vec[walk[runs[0][0]][0]]
            kind = "T" if np.allclose(dsum, mvec) else "K"
        elif len(runs) == 2 and all(len(b) == 1 for b in det):
            kind = "H"
        else:
            kind = f"other({len(runs)} runs, {len(det)} detours)"
        fibs = [int(self.fib[e]) for e in bonds]
        return dict(
            w=w, ell=n, gamma=gamma_string(D, n, direction), main=main, kind=kind,
            runs=tuple(len(b) for b in runs),
            absent=tuple(self.absent(li) for li in run_lines),
            line_bonds=tuple(len(self.lat.lines[li][1]) for li in run_lines),
            detour_dirs=tuple(tuple(sorted(dirs[j] for j in b)) for b in det),
            fibers=len(set(fibs)), xlinks=sum(1 for i in range(n) if fibs[i] != fibs[i - 1]),
            bonds=frozenset(bonds))


_LAT = {}


def lattice(arch, size):
    if (arch, size) not in _LAT:
        _LAT[(arch, size)] = Lattice(arch, size)
    return _LAT[(arch, size)]


def small_windings(lat):
    r = range(-2, 3)
    zs = r if lat.dim == 3 else [0]
    return [(a, b, c) for a in r for b in (1, 2) for c in zs]


def candidates(net, direction, max_excess, gamma_cap=0.25):
    """Cycles of every small winding w that can carry a string below gamma_cap: ℓ_lat(w) the
    shortest path of winding w in the full lattice, e_min = 1 if that path is a whole straight
    line (cut on every line) else 0; the cycles with excess e = ℓ − ℓ_lat ≤ e_min + max_excess."""
    lat, out, kept = net.lat, [], []
    lines = {lat.winding_of_line(d) for d in range(len(lat.delta))}
    for w in small_windings(lat):
        D = np.array(w, float) * lat.box
        limit = math.floor(ell_at(D, gamma_cap, direction) + 1e-9)  # ℓ with γ_s ≤ gamma_cap
        if gamma_string(D, limit, direction) > gamma_cap:
            continue
        ell_lat = lat.shortest(w, limit)
        if ell_lat is None:
            continue
        e_min = 1 if (w, ell_lat) in lines else 0
        if ell_lat + e_min > limit:
            continue
        kept.append(w)
        for c in net.cycles(w, ell_lat + e_min + max_excess):
            x = net.describe(c, direction)
            x["excess"], x["e_min"], x["ell_lat"] = x["ell"] - ell_lat, e_min, ell_lat
            out.append(x)
    uniq = {x["bonds"]: x for x in out}
    return list(uniq.values()), kept


def below(net, direction, gamma_c):
    """Cycles of small winding with γ_s ≤ γ_c (there must be one iff the backbone is a string)."""
    out = []
    for w in small_windings(net.lat):
        D = np.array(w, float) * net.lat.box
        ell_max = math.floor(max(np.linalg.norm(D), ell_at(D, gamma_c, direction)) + 1e-7)
        for c in net.cycles(w, ell_max):
            x = net.describe(c, direction)
            if x["gamma"] <= gamma_c * (1 + 1e-7):
                out.append(x)
    return out


def backbone(net, tension_per_segment, gamma_c, direction, n_fibers_backbone):
    """Classify the taut bonds: ('string', [cycles]) | ('small', info) | ('extensive', info)."""
    T = np.maximum(tension_per_segment[0::2], tension_per_segment[1::2])
    taut = np.flatnonzero(T > 1e-6 * T.max())
    info = dict(bonds=len(taut), fibers=n_fibers_backbone)
    if n_fibers_backbone >= 0.1 * net.n_fibers:
        return "extensive", info, []
    adj = collections.defaultdict(list)
    for e in taut:
        adj[net.A[e]].append(e)
        adj[net.B[e]].append(e)
    seen, walks = set(), []
    for e0 in taut:
        if e0 in seen:
            continue
        comp, stack = [], [e0]
        seen.add(e0)
        while stack:
            e = stack.pop()
            comp.append(e)
            for v in (net.A[e], net.B[e]):
                for f in adj[v]:
                    if f not in seen:
                        seen.add(f)
                        stack.append(f)
        degs = collections.Counter([net.A[e] for e in comp] + [net.B[e] for e in comp])
        if any(k != 2 for k in degs.values()):
            info["branch_nodes"] = info.get("branch_nodes", 0) + sum(1 for k in degs.values() if k > 2)
            walks = None
            continue
        if walks is None:
            continue
        v = start = net.A[comp[0]]
        e, walk, cs = comp[0], [], set(comp)
        while True:
            o = 1 if net.A[e] == v else -1
            walk.append((e, o))
            v = net.B[e] if o > 0 else net.A[e]
            if v == start:
                break
            e = next(f for f in adj[v] if f in cs and f != e)
        walks.append(walk)
    if walks:
        cyc = [net.describe(wk, direction) for wk in walks]
        if all(abs(c["gamma"] - gamma_c) <= 1e-6 * gamma_c for c in cyc):
            return "string", info, cyc
    return "small", info, []


def store_tasks(res, include_2d):
    names = {}
    for f in glob.glob(f"{res}/store/names/*.toml"):
        rec = tomllib.load(open(f, "rb"))
        names[rec["name"]] = rec
    rows = []
    for name, rec in names.items():
        m = re.fullmatch(r"rigidity/(\w+)/r(\d+)/([+-]1)", name)
        if not m:
            continue
        gkey = rec["inputs"][0]  # the generate task this rigidity task read
        try:
            gp = tomllib.loads(tomllib.load(open(f"{res}/store/generate/{gkey}.toml", "rb"))["params"])
            row = pd.read_parquet(f"{res}/store/rigidity/{rec['key']}.parquet").iloc[0]
        except FileNotFoundError:
            continue
        if gp["arch"] not in ("fcc", "fcc111") + (("triangular",) if include_2d else ()):
            continue
        rows.append(dict(set=m[1], real=int(m[2]), dir=int(m[3]), arch=gp["arch"], n=int(gp["size"]),
                         seed=gp["seed"], gkey=gkey, rkey=rec["key"], gamma_c=row.gamma_c_tension,
                         bb_fibers=int(row.backbone_fibers)))
    d = pd.DataFrame(rows)
    d["legacy"] = ~d.set.str.startswith("gc_")  # a gc_* set first: the copy of a network it names
    return d.sort_values(["legacy", "set", "real", "dir"]).drop(columns="legacy").reset_index(drop=True)


def fmt_path(c):
    runs = "+".join(map(str, c["runs"]))
    return (f"w={c['w']} ℓ={c['ell']} {c['kind']} runs {runs} of {c['line_bonds'][0]}-bond lines,"
            f" absent {list(c['absent'])}, {c['fibers']} fibers {c['xlinks']} x-links")


def main_store(res, include_2d, max_excess):
    tasks = store_tasks(res, include_2d)
    seen_net = {}
    rows, line_stats = [], collections.defaultdict(lambda: collections.Counter())
    for _, t in tasks.iterrows():
        net = Net(f"{res}/store/generate/{t.gkey}.files", t.arch, t.n)
        bb = pd.read_parquet(f"{res}/store/rigidity/{t.rkey}.files/backbone.parquet")
        ten = np.zeros(net.nseg)
        ten[bb.segment.to_numpy()] = bb.tension.to_numpy()
        cls, info, cyc = backbone(net, ten, t.gamma_c, t.dir, t.bb_fibers)
        cand, _ = candidates(net, t.dir, max_excess)
        k1 = [c for c in cand if c["excess"] == c["e_min"]]
        k2 = [c for c in cand if c["excess"] == c["e_min"] + 1]
        sdirs = net.lat.stretched(t.dir)
        bel = below(net, t.dir, t.gamma_c)
        sig = pd.util.hash_pandas_object(pd.read_parquet(f"{res}/store/generate/{t.gkey}.files/segments.parquet"),
                                         index=False).sum()  # the same network stored twice
        dup = seen_net.setdefault(sig, f"{t.set}/r{t.real}")
        for d in sdirs:  # measured dilution of the stretched lines (each network once per direction)
            if dup == f"{t.set}/r{t.real}":
                for li, (dd, seq) in enumerate(net.lat.lines):
                    if dd == d:
                        line_stats[t.set][("lines", len(seq))] += 1
                        line_stats[t.set][("only_cut", len(seq))] += net.absent(li) == 1
        line_stats[t.set][("p", 0)] += net.p_used
        line_stats[t.set][("nets", 0)] += 1
        rows.append(dict(
            set=t.set, r=t.real, dir=t.dir, gamma_c=t.gamma_c, cls=cls,
            taut=f"{info['bonds']}b/{info['fibers']}f",
            path=(fmt_path(cyc[0]) + (f" ×{len(cyc)}" if len(cyc) > 1 else "")) if cyc else
            (f"{info.get('branch_nodes', 0)} branch nodes" if cls == "small" else ""),
            formula=(max(abs(c["gamma"] - t.gamma_c) for c in cyc) if cyc else np.nan),
            kinds="".join(sorted(c["kind"][0] for c in cyc)),
            cand=len(k1), cand_T=sum(c["kind"] == "T" for c in k1), cand_H=sum(c["kind"] == "H" for c in k1),
            cand_K=sum(c["kind"] == "K" for c in k1), cand_e2=len(k2),
            gamma_cand=min([c["gamma"] for c in k1], default=np.nan),
            gamma_e2=min([c["gamma"] for c in k2], default=np.nan),
            below=len(bel), dup=("" if dup == f"{t.set}/r{t.real}" else dup)))
    d = pd.DataFrame(rows)
    pd.set_option("display.width", 250, "display.max_colwidth", 120, "display.max_rows", 500)
    print("Per task (cand = candidate cycles of minimal excess e along the stretched line: e = 1 for")
    print("fcc/triangular, e = 0 for fcc111; T/H/K their kinds; e2 = one more excess; below = cycles")
    print("of any small winding with γ_s ≤ γ_c; formula = |γ_s − γ_c| of the taut cycles):")
    cols = ["set", "r", "dir", "gamma_c", "cls", "taut", "formula", "cand", "cand_T", "cand_H", "cand_K",
            "gamma_cand", "cand_e2", "gamma_e2", "below", "dup"]
    print(d[cols].to_string(index=False, float_format=lambda x: f"{x:.6g}"))
    print("\nString paths (first taut cycle of each string task):")
    for _, r in d[d.cls == "string"].iterrows():
        print(f"  {r.set} r{r.r} {r.dir:+d}: {r.path}")
    print("\nPer set: string-like (string or small) against ≥ 1 candidate (first row of each task):")
    for s, g in d[d.dup == ""].groupby("set"):
        like = g.cls != "extensive"
        has = g.cand > 0
        nets = line_stats[s][("nets", 0)]
        p = line_stats[s][("p", 0)] / nets
        ls = [(m, line_stats[s][("only_cut", m)], line_stats[s][("lines", m)])
              for (k, m) in line_stats[s] if k == "lines"]
        lines = ", ".join(f"{oc}/{tot} of the {m}-bond lines ({oc / tot:.3f}; p^{m - 1} = {p ** (m - 1):.3g})"
                          for m, oc, tot in sorted(ls))
        print(f"  {s}: tasks {len(g)}, string {int((g.cls == 'string').sum())}, small {int((g.cls == 'small').sum())},"
              f" extensive {int((~like).sum())}; with candidate: {int(has.sum())} (string-like {int((has & like).sum())}),"
              f" without: {int((~has).sum())} (string-like {int((~has & like).sum())});"
              f" candidates T {int(g.cand_T.sum())} H {int(g.cand_H.sum())} K {int(g.cand_K.sum())},"
              f" e+1 {int(g.cand_e2.sum())}; mean p_used {p:.4f}; stretched lines missing only their cut: {lines}")


def main_networks(dirs, max_excess):
    print("network\tarch\tsize\tseed\tp_used\tdirection\tcycles: winding ℓ (excess) γ_s count kinds")
    for path in dirs:
        meta = pq.read_table(f"{path}/nodes.parquet").schema.metadata
        arch = meta[b"fibernet.arch"].decode()
        params = dict(kv.split("=") for kv in meta[b"fibernet.params"].decode().split(","))
        size = int(params.get("n", params.get("W")))
        net = Net(path, arch, size)
        for direction in (1, -1):
            cand, _ = candidates(net, direction, max_excess)
            by = collections.defaultdict(list)
            for c in cand:
                by[(c["w"], c["ell"], c["excess"], round(c["gamma"], 6))].append(c["kind"][0])
            cells = [f"{''.join(map(str, w))} {ell} (e{e}) {g:.6f} {len(k)} {''.join(sorted(k))}"
                     for (w, ell, e, g), k in sorted(by.items(), key=lambda x: x[0][3])]
            print(f"{path}\t{arch}\t{size}\t{meta[b'fibernet.seed'].decode()}\t{net.p_used:.5f}\t{direction:+d}\t"
                  + "; ".join(cells), flush=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    max_excess = 1
    if "--max-excess" in args:
        i = args.index("--max-excess")
        max_excess = int(args[i + 1])
        del args[i:i + 2]
    if args and args[0] == "--networks":
        main_networks(args[1:], max_excess)
    else:
        include_2d = "--all" in args
        args = [a for a in args if a != "--all"]
        main_store(args[0] if args else "results", include_2d, max_excess)
