#!/usr/bin/python3
"""Fit the tendon slack lengths of scenes/elbow_hill.yaml's elbow muscles (both biceps, brachialis,
brachioradialis, triceps, anconeus) to the maximum isometric elbow moments of Amis et al. as
reproduced in Holzbaur, Murray & Delp 2005 Fig. 5A (tests/data/published/
holzbaur2005_fig5a_max_isometric_moments.csv, the "Amis" rows: 11 flexion and 8 extension points).
Buchanan et al.'s rows of the same file are held out: printed, never used by the fit.

What is fixed (not fitted):
  * the muscle paths (scenes/elbow_hill.yaml; their moment arms are fitted to Pigeon et al. 1996
    by tests/tools/fit_moment_arms.py);
  * maximum isometric forces, optimal fibre lengths and pennation angles: MoBL-ARMS (Saul et al.
    2015, Comput Methods Biomech Biomed Engin 18:1445, the successor of Holzbaur et al. 2005), as
    its OpenSim file gives them: aikkala/O2MConverter@2de87a03dda6410f0c9af8e49d2f51279fe4dfc9:
    models/opensim/MoBL_ARMS_OpenSim_tutorial_33/ModelFiles/MoBL_ARMS_model_for_opensim.osim
    (tests/data/published/mobl_arms_elbow_muscles.csv; the triceps is the sum of its three heads);
  * the supinator and both pronators keep the scene's values (no flexion moment arm to speak of).

What is fitted: one number per muscle, its normalised fibre length (rigid tendon) at a reference
pose, lambda = l_fibre / lopt (flexors at full extension, extensors at full flexion, forearm
neutral), i.e. its tendon slack length
    l_ts = L_path(ref) - sqrt((lambda lopt)^2 - (lopt sin(pennation))^2).
The maximum moment at flexion q is, as tests/test_physio_arm.c asserts the simulation computes it,
    M(q) = sum_i r_i(q) F0_i (a_i fL(l_i) + fPE(l_i)) cos(alpha_i)
with OpenSim's Thelen 2003 curves, a_i = 1 for the muscles pulling the tested way (moment arm > 0
for flexion, <= 0 for extension), the minimum activation 0.01 for the others.

Objective (differential evolution, scipy): the sum over Amis' 19 points of the squared relative
error (ours - Amis)/|Amis|, plus 1000 x the squared excess of each relative error beyond 0.245
(pulls points into the 25 % band of the test with a small margin; Amis' flexion at 0 and 12 deg
is left out of that penalty: even with every flexor at the peak of its force-length curve the
flexor moment there is below 75 % of Amis', see `bound_at`), subject to (penalties):
  * passive (activation 0) and relaxed (activation 0.01) moments below 0.9 N m from 30 to 120 deg
    (the test: 1 N m);
  * the relaxed moment 0.2 N m below the forearm's weight moment m g d sin(q) (1.6725 kg,
    d = 0.178 m) from 25 to 145 deg, so that the relaxed arm under gravity hangs within 25 deg of
    full extension;
  * every fitted fibre between 0.40 and 1.63 lopt (a penalty, not a hard bound: the fit ends with
    the four shortest at 0.393-0.394) over flexion 0-145 deg (forearm neutral) and
    pronation -85..85 deg at 90 deg flexion: 0.40 is where MoBL-ARMS' own active force-length
    curve (the SimmSpline of the file above) reaches zero; 1.63 the longest operating length of
    OpenSim arm26 (MyoSuite's MyoElbow conversion of it, `range` of BICshort).

Path lengths come from the binary (`elbowsim lengths`, every 0.5 deg; moment arms are their
central differences). Run from the source directory with Debian's python3 (numpy, scipy):
    tests/tools/fit_strength.py [build/elbowsim]
It prints the fitted slack lengths (to paste into scenes/elbow_hill.yaml) and the predicted
tables; tests/test_physio_arm.c and tests/test_published_arm.c then measure the real ones. The
prediction is within about 0.06 N m of the simulation (finite-difference moment arms): for the
scene's values it puts Amis' extension at 90 deg at 39.04 N m, just inside the 25 % band, where
the simulation gives 38.98 N m, just outside (tests/test_published_arm.c lists it).
"""
import csv
import io
import math
import subprocess
import sys

import numpy as np
from scipy.optimize import differential_evolution

ELBOWSIM = "build/elbowsim"
SCENE = "scenes/elbow_hill.yaml"
DATA = "tests/data/published/holzbaur2005_fig5a_max_isometric_moments.csv"
STEP = 0.5  # deg

MOBL_CSV = "tests/data/published/mobl_arms_elbow_muscles.csv"
FIT = ["biceps_radius", "biceps_ulna", "brachialis", "brachioradialis", "triceps", "anconeus"]
SHAPE = {"triceps": "TRIlat"}  # the lumped triceps: TRIlat's (= TRImed's) lopt and pennation


def mobl():
    """MoBL-ARMS' F0 [N], lopt [m], pennation [deg] per fitted scene muscle (MOBL_CSV): the forces of
    the rows naming it summed (the triceps' three heads), lopt and pennation of its SHAPE row"""
    rows = [r for r in csv.DictReader(l for l in open(MOBL_CSV) if not l.startswith("#")) if r["elbowsim"] in FIT]
    out = {}
    for m in FIT:
        mine = [r for r in rows if r["elbowsim"] == m]
        shape = next(r for r in mine if r["muscle"] == SHAPE.get(m, r["muscle"]))
        out[m] = (sum(float(r["max_isometric_force_N"]) for r in mine), float(shape["optimal_fiber_length_m"]),
                  float(shape["pennation_deg"]))
    return out


# kept as scenes/elbow_hill.yaml has them: F0, lopt, pennation, tendon slack length
FIXED = {
    "supinator": (339.1, 0.030, 0.0, 0.0160),
    "pronator_teres": (557.2, 0.0492, 10.0, 0.0813),
    "pronator_quadratus": (284.7, 0.0282, 10.0, 0.0149),
}
REF = {"biceps_radius": 0.0, "biceps_ulna": 0.0, "brachialis": 0.0, "brachioradialis": 0.0,
       "triceps": 145.0, "anconeus": 145.0}
FOREARM_WEIGHT_MOMENT = 1.6725 * 9.81 * 0.178  # N m at 90 deg
LMIN, LMAX = 0.40, 1.63
BAND, PULL = 0.25, 0.24


def lengths(pose):
    out = subprocess.run([ELBOWSIM, "lengths", SCENE, "--pose", pose], capture_output=True, text=True,
                         check=True).stdout
    d = {}
    for row in csv.reader(io.StringIO("\n".join(l for l in out.splitlines() if not l.startswith("#")))):
        if row[0] == "flexion_deg":
            continue
        d.setdefault(row[2], []).append(float(row[4]))
    return {m: np.array(v) for m, v in d.items()}


def published():
    rows = {}
    for row in csv.reader(l for l in open(DATA) if not l.startswith("#")):
        if row[0] == "source":
            continue
        rows.setdefault((row[0], row[1]), []).append((float(row[2]), float(row[3])))
    return rows


def fl(l):
    return np.exp(-(l - 1.0) ** 2 / 0.45)


def fpe(l):
    return np.where(l > 1.0, (np.exp(5.0 * (l - 1.0) / 0.6) - 1.0) / (math.exp(5.0) - 1.0), 0.0)


class Arm:
    def __init__(self):
        self.q = np.arange(0.0, 145.0 + 1e-9, STEP)
        self.L = lengths(f"flexion=0:145:{STEP},pronation=0")
        self.Lpro = lengths("flexion=90,pronation=-85:85:1")
        self.r = {m: -np.gradient(self.L[m], math.radians(STEP), edge_order=2) for m in self.L}
        self.par = mobl()
        self.par.update({m: v[:3] for m, v in FIXED.items()})
        self.data = published()

    def i(self, q):
        return int(round(q / STEP))

    def lts_of(self, m, lam):
        f0, lo, pen = self.par[m]
        h = lo * math.sin(math.radians(pen))
        return float(self.L[m][self.i(REF[m])] - math.sqrt((lam * lo) ** 2 - h * h))

    def norm_length(self, m, lts, L):
        f0, lo, pen = self.par[m]
        h = lo * math.sin(math.radians(pen))
        along = L - lts
        return np.sqrt(np.maximum(along, 0.0) ** 2 + h * h) / lo, along

    def moment(self, lts, mode):
        """net moment over self.q [N m]: mode flex / ext (maximum), relax (0.01), passive (0)"""
        tot = np.zeros_like(self.q)
        for m, (f0, lo, pen) in self.par.items():
            r = self.r[m]
            a = {"flex": np.where(r > 0, 1.0, 0.01), "ext": np.where(r > 0, 0.01, 1.0), "relax": 0.01,
                 "passive": 0.0}[mode]
            ln, along = self.norm_length(m, lts[m], self.L[m])
            cos = np.where(along > 0, along / np.maximum(ln * lo, 1e-12), 0.0)
            tot += r * f0 * (a * fl(ln) + fpe(ln)) * cos
        return tot

    def all_lts(self, x):
        lts = {m: v[3] for m, v in FIXED.items()}
        lts.update({m: self.lts_of(m, lam) for m, lam in zip(FIT, x)})
        return lts

    def ranges(self, lts):
        out = {}
        for m in FIT:
            ln, _ = self.norm_length(m, lts[m], np.concatenate([self.L[m], self.Lpro[m]]))
            out[m] = (float(ln.min()), float(ln.max()))
        return out

    def errors(self, lts, source):
        M = {"flexion": self.moment(lts, "flex"), "extension": self.moment(lts, "ext")}
        out = []
        for d in ("flexion", "extension"):
            for q, v in self.data[(source, d)]:
                ours = float(M[d][self.i(q)])
                out.append((d, q, v, ours, (ours - v) / abs(v)))
        return out

    def constraints(self, lts):
        relax, pas = self.moment(lts, "relax"), self.moment(lts, "passive")
        w = (self.q >= 30 - 1e-9) & (self.q <= 120 + 1e-9)
        h = self.q >= 25 - 1e-9
        weight = FOREARM_WEIGHT_MOMENT * np.sin(np.radians(self.q))
        rg = self.ranges(lts)
        return [0.9 - np.abs(relax[w]).max(), 0.9 - np.abs(pas[w]).max(), -0.2 - (relax[h] - weight[h]).max(),
                min(min(a - LMIN, LMAX - b) for a, b in rg.values())]

    def cost(self, x):
        lts = self.all_lts(x)
        e = self.errors(lts, "Amis")
        rel = np.array([x[4] for x in e])
        pulled = np.array([x[4] for x in e if not (x[0] == "flexion" and x[1] < 15)])
        c = np.array(self.constraints(lts))
        return ((rel ** 2).sum() + 1e3 * (np.maximum(np.abs(pulled) - PULL, 0.0) ** 2).sum()
                + 1e3 * (np.minimum(c, 0.0) ** 2).sum())

    def bound_at(self, q):
        """the largest flexion moment possible at q: every flexor at the peak of fL (=1), rigid"""
        k = self.i(q)
        return sum(self.r[m][k] * f0 * math.cos(math.radians(pen))
                   for m, (f0, lo, pen) in self.par.items() if self.r[m][k] > 0)


def main(argv):
    global ELBOWSIM
    if argv:
        ELBOWSIM = argv[0]
    arm = Arm()
    bounds = [(0.8, 1.7)] * 4 + [(0.7, 1.6)] * 2
    res = differential_evolution(arm.cost, bounds, seed=1, tol=1e-10, maxiter=400, polish=True)
    # the scene carries 0.1 mm: round, then report what the rounded values give
    lts = arm.all_lts(res.x)
    lts.update({m: round(lts[m], 4) for m in FIT})
    print("fitted (cost %.5f):" % res.fun)
    rg = arm.ranges(lts)
    for m in FIT:
        f0, lo, pen = arm.par[m]
        print(f"  {m:16s} F0 {f0:8.2f} N  lopt {lo:.4f} m  pennation {pen:4.1f} deg  tendon_slack_length {lts[m]:.4f} m"
              f"  fibre {rg[m][0]:.2f}-{rg[m][1]:.2f} lopt")
    for src in ("Amis", "Buchanan"):
        e = arm.errors(lts, src)
        n = sum(abs(x[4]) <= BAND for x in e)
        print(f"{src}{' (fitted)' if src == 'Amis' else ' (held out)'}: {n} of {len(e)} within 25 %")
        for d, q, v, ours, rel in e:
            print(f"  {d:9s} {q:5.0f} deg  published {v:6.1f}  ours {ours:7.2f}  {100 * rel:+6.2f} %"
                  f"  {'agrees' if abs(rel) <= BAND else 'DEVIATES'}")
    for q in (0, 12):
        print(f"flexion at {q} deg: at most {arm.bound_at(q):.1f} N m with every flexor at fL = 1 (Amis' lower limit "
              f"{0.75 * dict(arm.data[('Amis', 'flexion')])[q]:.1f})")
    relax, pas = arm.moment(lts, "relax"), arm.moment(lts, "passive")
    fx, ex = arm.moment(lts, "flex"), arm.moment(lts, "ext")
    print("flexion_deg passive_Nm relaxed_Nm max_flexion_Nm max_extension_Nm")
    for q in range(0, 146, 15):
        k = arm.i(q)
        print(f"  {q:5d} {pas[k]:8.3f} {relax[k]:8.3f} {fx[k]:8.1f} {-ex[k]:8.1f}")
    k0, k1 = arm.i(68), arm.i(78)
    print("passive stiffness at 73 deg (over +-5 deg): %.3f N m/rad" % (-(pas[k1] - pas[k0]) / math.radians(10)))
    weight = FOREARM_WEIGHT_MOMENT * np.sin(np.radians(arm.q))
    net = relax - weight
    hang = next((float(arm.q[k]) for k in range(len(arm.q) - 1, -1, -1) if net[k] > 0), 0.0)
    print("relaxed arm under gravity: the relaxed moment exceeds the weight's up to %.1f deg (static estimate)" % hang)
    print("constraint margins (relaxed, passive, hang, fibre range):", [round(c, 3) for c in arm.constraints(lts)])


if __name__ == "__main__":
    main(sys.argv[1:])
