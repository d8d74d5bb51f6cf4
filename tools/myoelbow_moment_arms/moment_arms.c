/* -dL/dq of every spatial tendon of an MJCF model over its first hinge, 0-130 deg every 5 deg
 * (central differences of mjData.ten_length, +-0.01 deg); see README.md in this folder. */
#include <mujoco/mujoco.h>
#include <stdio.h>
#include <math.h>
int main(int argc, char **argv) {
    char err[1000];
    mjModel *m = mj_loadXML(argv[1], NULL, err, sizeof err);
    if (!m) { fprintf(stderr, "%s\n", err); return 1; }
    mjData *d = mj_makeData(m);
    printf("flexion_deg");
    for (int t = 0; t < m->ntendon; t++) printf(",%s", mj_id2name(m, mjOBJ_TENDON, t));
    printf("\n");
    for (int q = 0; q <= 130; q += 5) {
        double L[2][16];
        for (int s = 0; s < 2; s++) {
            d->qpos[0] = (q + (s ? 0.01 : -0.01)) * M_PI / 180.0;
            mj_forward(m, d);
            for (int t = 0; t < m->ntendon; t++) L[s][t] = d->ten_length[t];
        }
        d->qpos[0] = q * M_PI / 180.0; mj_forward(m, d);
        printf("%d", q);
        for (int t = 0; t < m->ntendon; t++) {
            double ma = -(L[1][t] - L[0][t]) / (0.02 * M_PI / 180.0);
            printf(",%.4f", ma);
        }
        printf("\n");
    }
    return 0;
}
