#!/usr/bin/env python3
"""The tendon slack lengths of scenes/elbow_hill.yaml's supinator and pronators by the scene's rule
(its header comment): the fibre (rigid tendon) at 1.0 lopt where the path is longest over flexion
0-145 deg at neutral and pronation -85..85 deg at 90 deg flexion:
    l_ts = L_max - sqrt((lambda lopt)^2 - (lopt sin pen)^2), lambda = 1.
(The six elbow muscles' slack lengths followed this rule with lambda 1.2 for the flexors and 1.1
for triceps and anconeus until they were fitted to Amis et al.'s strength curve:
tests/tools/fit_strength.py.)
usage (from the source dir): tests/tools/tendon_slack_lengths.py scenes/elbow_hill.yaml"""
import subprocess, math, sys
scene = sys.argv[1]
lam = {"supinator":1.0,"pronator_teres":1.0,"pronator_quadratus":1.0}
par = {"supinator":(0.030,0),"pronator_teres":(0.0492,10.0),"pronator_quadratus":(0.0282,10.0)}
L = {}
for pose in ["flexion=0:145:0.5,pronation=0", "flexion=90,pronation=-85:85:0.5"]:
    out = subprocess.run(["build/elbowsim","lengths",scene,"--pose",pose],capture_output=True,text=True,check=True).stdout
    for l in out.splitlines():
        if l.startswith("#") or l.startswith("flexion"): continue
        f = l.split(","); L[f[2]] = max(L.get(f[2],0), float(f[4]))
for m,(lo,pen) in par.items():
    print(m, "%.4f" % (L[m] - math.sqrt((lam[m]*lo)**2 - (lo*math.sin(math.radians(pen)))**2)))
