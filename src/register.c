/* register: the template mapped onto the user's bones; see register.h. */
#include "register.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model.h"
#include "muscle_law.h"
#include "scene.h"
#include "schema.h"
#include "stree.h"
#include "vec3.h"

typedef struct {
    int fitted;          /* 1 = this body has its own fit */
    int from;            /* body whose fit maps this one (itself, or its weld root) */
    LandmarkFit fit;
    int n;               /* landmark pairs */
    double src[LANDMARK_FIT_MAX][3], dst[LANDMARK_FIT_MAX][3];
    const LandmarkDef *user[LANDMARK_FIT_MAX];
} BoneFit;

static void m3_transpose(double o[9], const double a[9]) {
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) o[c * 3 + r] = a[r * 3 + c];
}

/* body-fixed X-Y-Z angles [deg] of R = Rx Ry Rz (as scene.c writes humerus_rotation_deg) */
static void xyz_body_deg(const double R[9], double out[3]) {
    double ry = asin(fmax(-1.0, fmin(1.0, R[2])));
    out[0] = RAD2DEG(atan2(-R[5], R[8]));
    out[1] = RAD2DEG(ry);
    out[2] = RAD2DEG(atan2(-R[1], R[0]));
}

static double det3(const double a[9]) {
    return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) + a[2] * (a[3] * a[7] - a[4] * a[6]);
}

/* two unit vectors across unit axis a */
static void across(const double a[3], double u[3], double v[3]) {
    double t[3] = {1, 0, 0};
    if (fabs(a[0]) > 0.9) v3_set(t, 0, 1, 0);
    v3_cross(u, a, t);
    v3_normalize(u);
    v3_cross(v, a, u);
}

static void map_wrap(const LandmarkFit *f, WrapDef *wd) {
    double J[9], c[3], ax[3];
    landmark_fit_jacobian(f, wd->center, J);
    landmark_fit_apply(f, wd->center, c);
    double a0[3];
    v3_copy(a0, wd->axis);
    double an = v3_normalize(a0);
    if (!(an > 0)) v3_set(a0, 0, 0, 1);
    m3_mulv(ax, J, a0);
    v3_normalize(ax);
    double factor;
    if (wd->kind == WRAP_CYLINDER) {
        double u[3], v[3], ju[3], jv[3], cr[3];
        across(a0, u, v);
        m3_mulv(ju, J, u);
        m3_mulv(jv, J, v);
        /* the mapped cross-section seen along the mapped axis */
        v3_madd(ju, ju, ax, -v3_dot(ju, ax));
        v3_madd(jv, jv, ax, -v3_dot(jv, ax));
        v3_cross(cr, ju, jv);
        factor = sqrt(v3_norm(cr));
    } else {
        factor = cbrt(fabs(det3(J)));
    }
    v3_copy(wd->center, c);
    if (an > 0) v3_scale(wd->axis, ax, an); /* the length as given (it means nothing) */
    wd->radius *= factor;
}

/* signed angle [rad] from a to b about unit axis u, both taken across u */
static double angle_about(const double a[3], const double b[3], const double u[3]) {
    double pa[3], pb[3], c[3];
    v3_madd(pa, a, u, -v3_dot(a, u));
    v3_madd(pb, b, u, -v3_dot(b, u));
    v3_cross(c, pa, pb);
    return atan2(v3_dot(c, u), v3_dot(pa, pb));
}

/* the pronation axis U->C and its zero direction (flexion axis across it), as model.c */
static void pronation_frame(const double T[3], const double C[3], const double U[3], double u[3], double r0[3]) {
    double f[3];
    v3_sub(u, C, U);
    v3_normalize(u);
    v3_sub(f, C, T);
    v3_normalize(f);
    v3_madd(r0, f, u, -v3_dot(f, u));
    v3_normalize(r0);
}

/* the straight path through a muscle's unconditional points as drawn (the reference pose) [m] */
static double drawn_length(const MuscleDef *md) {
    double len = 0;
    const double *prev = NULL;
    for (int k = 0; k < md->npoints; k++) {
        if (md->points[k].conditional) continue;
        if (prev) len += v3_dist(prev, md->points[k].point);
        prev = md->points[k].point;
    }
    return len;
}

/* every length [m] of every law block of a muscle (optimal fibre and tendon slack lengths,
 * linear-hill's rest length and width) times k, as OpenSim's Scale tool scales them by the
 * change of the musculotendon length; 0 (= automatic) and `auto` stay as they are */
#define LAW_SECTION_(E, n, f, P, S, c) &f##_params_schema,
static void scale_law_lengths(MuscleDef *md, double k) {
    static const SchemaSection *const sections[MUSCLE_LAW_COUNT] = {MUSCLE_LAW_LIST(LAW_SECTION_)};
    for (int law = 0; law < MUSCLE_LAW_COUNT; law++) {
        char *params = model_law_params_mut(md, law);
        if (!params) continue;
        for (int i = 0; i < sections[law]->nkeys; i++) {
            const SchemaKey *key = &sections[law]->keys[i];
            if (key->type != SCHEMA_NUMBER || strcmp(key->unit, "m")) continue;
            if ((key->flags & SCHEMA_AUTO) && *(const int *)(params + key->set_offset)) continue;
            double *v = (double *)(params + key->offset);
            if (*v != 0) *v *= k;
        }
    }
}

static const LandmarkDef *find_landmark(const BodyDef *b, const char *name) {
    for (int i = 0; i < b->nlandmarks; i++)
        if (!strcmp(b->landmarks[i].name, name)) return &b->landmarks[i];
    return NULL;
}

static void list_landmarks(const BodyDef *b, char *out, size_t n) {
    out[0] = '\0';
    for (int i = 0; i < b->nlandmarks; i++) {
        strncat(out, b->landmarks[i].name, n - strlen(out) - 1);
        if (i + 1 < b->nlandmarks) strncat(out, ", ", n - strlen(out) - 1);
    }
    if (!b->nlandmarks) snprintf(out, n, "(none)");
}

/* pairs the user's landmarks with the template's and fits */
static int fit_bone(const BodyDef *tb, const BodyDef *ub, FitKind kind, BoneFit *bf, ElbowError *err) {
    char list[1024];
    list_landmarks(tb, list, sizeof list);
    bf->n = 0;
    for (int i = 0; i < ub->nlandmarks; i++) {
        const LandmarkDef *ul = &ub->landmarks[i];
        const LandmarkDef *tl = find_landmark(tb, ul->name);
        if (!tl)
            return elbow_fail(err, ELBOW_EXIT_SCENE,
                              "%s: bodies.%s.landmarks: the template's %s has no landmark '%s' to pair it with; it has: %s",
                              ul->where, ub->name, tb->name, ul->name, list);
        v3_copy(bf->src[bf->n], tl->point);
        v3_copy(bf->dst[bf->n], ul->point);
        bf->user[bf->n++] = ul;
    }
    char msg[512];
    if (landmark_fit(kind, (const double (*)[3])bf->src, (const double (*)[3])bf->dst, bf->n, &bf->fit, msg, sizeof msg))
        return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: bodies.%s.landmarks: %s (the template's %s has: %s)", ub->where,
                          ub->name, msg, tb->name, list);
    bf->fitted = 1;
    return 0;
}

static void map_point(const BoneFit *fits, int body, double p[3]) {
    double q[3];
    landmark_fit_apply(&fits[fits[body].from].fit, p, q);
    v3_copy(p, q);
}

/* rotates an inertia tensor [Ixx Iyy Izz Ixy Ixz Iyz] by R and scales it by k */
static void rotate_inertia(double in[6], const double R[9], double k) {
    double I[9] = {in[0], in[3], in[4], in[3], in[1], in[5], in[4], in[5], in[2]}, RI[9], Rt[9], O[9];
    m3_mul(RI, R, I);
    m3_transpose(Rt, R);
    m3_mul(O, RI, Rt);
    in[0] = k * O[0], in[1] = k * O[4], in[2] = k * O[8], in[3] = k * O[1], in[4] = k * O[2], in[5] = k * O[5];
}

static int write_scene(const RegisterOptions *o, const ElbowModel *t, const BoneFit *fits, const char *summary,
                       ElbowError *err) {
    char tmp[ELBOW_PATH_MAX + 16];
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.XXXXXX", o->out_path) >= sizeof tmp)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: path too long", o->out_path);
    int fd = mkstemp(tmp);
    if (fd < 0) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create the scene: %s", o->out_path, strerror(errno));
    FILE *f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        unlink(tmp);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot write: %s", o->out_path, strerror(errno));
    }
    (void)fits;
    fprintf(f, "# written by elbowsim register: the template %s mapped onto the bones of %s\n", o->template_path,
            o->bones_path);
    fputs(summary, f);
    int bad = scene_write_resolved(t, f) != 0;
    bad |= fflush(f) != 0 || ferror(f);
    bad |= fsync(fileno(f)) != 0;
    int e = errno;
    bad |= fclose(f) != 0;
    if (bad) {
        unlink(tmp);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: writing the scene failed: %s", o->out_path, strerror(e ? e : EIO));
    }
    /* what was written reads back, before it takes the scene's name */
    ElbowModel *chk = calloc(1, sizeof *chk);
    ElbowError e2 = {0, ""};
    if (!chk) {
        unlink(tmp);
        return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    model_init(chk);
    int r2 = scene_load(tmp, NULL, 0, chk, &e2);
    model_free(chk);
    free(chk);
    if (r2) {
        unlink(tmp);
        return elbow_fail(err, r2, "the registered scene does not read back (nothing written): %s", e2.msg);
    }
    if (rename(tmp, o->out_path) != 0) {
        e = errno;
        unlink(tmp);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: writing the scene failed: %s", o->out_path, strerror(e));
    }
    return 0;
}

int register_scene(const RegisterOptions *o, ElbowError *err) {
    struct stat st;
    if (!o->force && lstat(o->out_path, &st) == 0)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s exists; register will not replace it (add --force to replace it)",
                          o->out_path);
    ElbowModel *t = calloc(1, sizeof *t), *u = calloc(1, sizeof *u);
    BoneFit *fits = calloc(ELBOW_MAX_BODIES, sizeof *fits);
    char *summary = calloc(1, 16384);
    int rc = 0;
    if (!t || !u || !fits || !summary) {
        rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        goto done;
    }
    model_init(t);
    model_init(u);
    if ((rc = scene_load(o->template_path, NULL, 0, t, err))) goto done;
    if ((rc = scene_load_bodies(o->bones_path, u, err))) goto done;
    const ElbowDef *ed = &t->elbow;
    /* every bone of the bones file is a template body */
    for (int j = 0; j < u->nbodies; j++) {
        if (model_find_body(t, u->bodies[j].name) >= 0) continue;
        const char *names[ELBOW_MAX_BODIES];
        for (int i = 0; i < t->nbodies; i++) names[i] = t->bodies[i].name;
        const char *sug = stree_suggest(u->bodies[j].name, names, t->nbodies);
        rc = elbow_fail(err, ELBOW_EXIT_SCENE, "%s: bodies.%s: the template %s has no body '%s'%s%s%s", u->bodies[j].where,
                        u->bodies[j].name, o->template_path, u->bodies[j].name, sug ? " (did you mean '" : "",
                        sug ? sug : "", sug ? "'?)" : "");
        goto done;
    }
    /* the fits */
    for (int i = 0; i < t->nbodies; i++) {
        BodyDef *tb = &t->bodies[i];
        int j = model_find_body(u, tb->name);
        fits[i].from = i;
        if (j < 0) {
            if (tb->weld_to < 0) {
                rc = elbow_fail(err, ELBOW_EXIT_SCENE,
                                "%s: bodies: the template's body '%s' is missing (give its mesh and landmarks: %s)",
                                o->bones_path, tb->name, tb->nlandmarks ? "see the template" : "the template has none");
                goto done;
            }
            continue;
        }
        if (!tb->nlandmarks) {
            rc = elbow_fail(err, ELBOW_EXIT_SCENE,
                            "%s: model.bodies.%s: the template body has no landmarks, so it cannot be fitted to %s's %s",
                            tb->where, tb->name, o->bones_path, tb->name);
            goto done;
        }
        if (!u->bodies[j].nlandmarks) {
            char list[1024];
            list_landmarks(tb, list, sizeof list);
            rc = elbow_fail(err, ELBOW_EXIT_SCENE,
                            "%s: bodies.%s: no landmarks; give at least %d of the template's (%s) as landmarks: "
                            "{name: [x, y, z]} or a 3D Slicer markups file",
                            u->bodies[j].where, tb->name, landmark_fit_min_points(o->fit), list);
            goto done;
        }
        if ((rc = fit_bone(tb, &u->bodies[j], o->fit, &fits[i], err))) goto done;
    }
    for (int i = 0; i < t->nbodies; i++)
        if (!fits[i].fitted) {
            int r = model_body_root(t, i);
            if (!fits[r].fitted) {
                rc = elbow_fail(err, ELBOW_EXIT_SCENE, "%s: bodies: body '%s' is welded to '%s', which the bones file does not fit",
                                o->bones_path, t->bodies[i].name, t->bodies[r].name);
                goto done;
            }
            fits[i].from = r;
        }

    /* the report: residual per landmark and per bone */
    size_t sl = 0, scap = 16384;
#define SUM(...) (sl += (size_t)snprintf(summary + sl, sl < scap ? scap - sl : 0, __VA_ARGS__), sl = sl < scap ? sl : scap - 1)
    FILE *rep = o->report ? o->report : stdout;
    fprintf(rep, "register: %s fit per bone (template %s -> bones %s)\n", fit_kind_names[o->fit], o->template_path, o->bones_path);
    fprintf(rep, "%-10s %-24s %12s %14s\n", "bone", "landmark", "residual_mm", "similarity_mm");
    SUM("# fit: %s per bone; landmark residuals (fitted template landmark - bone landmark):\n", fit_kind_names[o->fit]);
    int nwarn = 0;
    for (int i = 0; i < t->nbodies; i++) {
        const BoneFit *bf = &fits[i];
        if (!bf->fitted) continue;
        double ss = 0, smax = 0, ss_sim = 0;
        for (int k = 0; k < bf->n; k++) {
            double y[3], ys[3], rs[3];
            landmark_fit_apply(&bf->fit, bf->src[k], y);
            m3_mulv(rs, bf->fit.sim_rotation, bf->src[k]);
            v3_scale(ys, rs, bf->fit.sim_scale);
            v3_add(ys, ys, bf->fit.sim_offset);
            double r = v3_dist(y, bf->dst[k]), rsim = v3_dist(ys, bf->dst[k]);
            ss += r * r, ss_sim += rsim * rsim;
            if (r > smax) smax = r;
            fprintf(rep, "%-10s %-24s %12.3f %14.3f\n", t->bodies[i].name, bf->user[k]->name, 1000 * r, 1000 * rsim);
            if (r > o->warn_residual) {
                fprintf(stderr, "elbowsim: warning: %s: %s.%s is %.1f mm from the fitted template landmark (above %.1f mm): "
                        "check the landmark, or try --fit affine\n", bf->user[k]->where, t->bodies[i].name,
                        bf->user[k]->name, 1000 * r, 1000 * o->warn_residual);
                nwarn++;
            }
        }
        double rms = sqrt(ss / bf->n), rms_sim = sqrt(ss_sim / bf->n);
        fprintf(rep, "%-10s %-24s %12.3f %14.3f   (rms of %d; max %.3f mm; scale %.4f)\n", t->bodies[i].name, "RMS", 1000 * rms,
                1000 * rms_sim, bf->n, 1000 * smax, bf->fit.sim_scale);
        SUM("#   %s: %d landmarks, rms %.3f mm, max %.3f mm, similarity scale %.4f\n", t->bodies[i].name, bf->n, 1000 * rms,
            1000 * smax, bf->fit.sim_scale);
    }

    /* joint centres: the user's landmarks, else the template's mapped */
    ElbowDef *e = &t->elbow;
    const char *centre_landmark[3] = {"trochlea_centre", "capitulum_centre", "ulnar_head_centre"};
    const char *centre_key[3] = {"trochlea", "capitulum", "druj"};
    double *centre[3] = {e->trochlea, e->capitulum, e->druj};
    const int centre_body[3] = {ed->humerus, ed->humerus, ed->ulna};
    double T0[3], C0[3], U0[3];
    v3_copy(T0, e->trochlea), v3_copy(C0, e->capitulum), v3_copy(U0, e->druj);
    const char *centre_from[3];
    for (int c = 0; c < 3; c++) {
        const BodyDef *ub = &u->bodies[model_find_body(u, t->bodies[centre_body[c]].name)];
        const LandmarkDef *l = find_landmark(ub, centre_landmark[c]);
        if (l) {
            v3_copy(centre[c], l->point);
            centre_from[c] = "landmark";
        } else {
            map_point(fits, centre_body[c], centre[c]);
            centre_from[c] = "template, mapped";
        }
    }
    /* the radius' rotation about the pronation axis that its fit implies */
    double u0[3], r00[3], u1[3], r01[3], d[3];
    pronation_frame(T0, C0, U0, u0, r00);
    pronation_frame(e->trochlea, e->capitulum, e->druj, u1, r01);
    m3_mulv(d, fits[fits[ed->radius].from].fit.sim_rotation, r00);
    double dpron = angle_about(r01, d, u1);
    double old_pron = e->mesh_pronation;
    e->mesh_pronation = remainder(e->mesh_pronation + dpron, 2 * ELBOW_PI);
    double flex[3];
    v3_sub(flex, e->capitulum, e->trochlea);
    v3_normalize(flex);
    fprintf(rep, "joint centres (the bones' reference frame, m):\n");
    SUM("# joint centres:");
    for (int c = 0; c < 3; c++) {
        fprintf(rep, "  %-10s [%.6f, %.6f, %.6f]  (%s)\n", centre_key[c], centre[c][0], centre[c][1], centre[c][2], centre_from[c]);
        SUM(" %s from the %s;", centre_key[c], centre_from[c]);
    }
    SUM("\n");
    fprintf(rep, "  flexion axis T->C   [%.4f, %.4f, %.4f]\n", flex[0], flex[1], flex[2]);
    fprintf(rep, "  pronation axis U->C [%.4f, %.4f, %.4f]\n", u1[0], u1[1], u1[2]);
    fprintf(rep, "  mesh_pronation_deg  %.2f (template %.2f; the radius' fit turns it %+.2f deg about the pronation axis)\n",
            RAD2DEG(e->mesh_pronation), RAD2DEG(old_pron), RAD2DEG(dpron));

    /* the reference frame in the world: the humerus hangs as the template's */
    {
        const LandmarkFit *hf = &fits[ed->humerus].fit;
        double Rt[9], Rw[9], tw[3];
        m3_transpose(Rt, hf->sim_rotation);
        m3_mul(Rw, e->humerus_rotation, Rt);
        m3_mulv(tw, Rw, hf->sim_offset);
        v3_sub(e->humerus_translation, e->humerus_translation, tw);
        memcpy(e->humerus_rotation, Rw, sizeof Rw);
    }
    /* bodies: the user's meshes and landmarks; mass properties given or mapped */
    for (int i = 0; i < t->nbodies; i++) {
        BodyDef *tb = &t->bodies[i];
        const LandmarkFit *f = &fits[fits[i].from].fit;
        int j = model_find_body(u, tb->name);
        if (j >= 0) {
            const BodyDef *ub = &u->bodies[j];
            snprintf(tb->mesh_path, sizeof tb->mesh_path, "%s", ub->mesh_path);
            tb->placement = ub->placement;
            tb->mesh_coordinates = ub->mesh_coordinates;
            tb->nlandmarks = ub->nlandmarks;
            memcpy(tb->landmarks, ub->landmarks, sizeof tb->landmarks);
            if (!(ub->mass_source == MASS_EXPLICIT && ub->mass == 0)) { /* given in the bones file */
                tb->mass_source = ub->mass_source;
                tb->density = ub->density;
                tb->mass = ub->mass;
                memcpy(tb->com, ub->com, sizeof tb->com);
                memcpy(tb->inertia, ub->inertia, sizeof tb->inertia);
                continue;
            }
        } else { /* welded, not given: the template mesh placed by the root's similarity */
            double R0[9], R[9], v[3], deg[3];
            MeshPlacement *pl = &tb->placement;
            m3_from_xyz_body(R0, DEG2RAD(pl->rotation_deg[0]), DEG2RAD(pl->rotation_deg[1]), DEG2RAD(pl->rotation_deg[2]));
            m3_mul(R, f->sim_rotation, R0);
            xyz_body_deg(R, deg);
            m3_mulv(v, f->sim_rotation, pl->translation);
            v3_scale(v, v, f->sim_scale);
            v3_add(pl->translation, v, f->sim_offset);
            memcpy(pl->rotation_deg, deg, sizeof deg);
            pl->scale *= f->sim_scale;
            tb->nlandmarks = 0; /* none on the user's bones: this body is not fitted */
        }
        if (tb->mass_source == MASS_EXPLICIT) {
            map_point(fits, i, tb->com);
            rotate_inertia(tb->inertia, f->sim_rotation, f->sim_scale * f->sim_scale);
        }
    }
    /* muscles, wraps, loads */
    for (int mi = 0; mi < t->nmuscles; mi++) {
        MuscleDef *md = &t->muscles[mi];
        double before = drawn_length(md);
        for (int k = 0; k < md->npoints; k++) map_point(fits, md->points[k].body, md->points[k].point);
        for (int k = 0; k < md->nwraps; k++) map_wrap(&fits[fits[md->wraps[k].body].from].fit, &md->wraps[k]);
        double after = drawn_length(md);
        if (before > 0 && after > 0) scale_law_lengths(md, after / before);
    }
    for (int li = 0; li < t->nloads; li++) map_point(fits, t->loads[li].body, t->loads[li].point);

    if (nwarn) SUM("# %d landmark residual%s above %.1f mm (see register's warnings)\n", nwarn, nwarn == 1 ? "" : "s",
                   1000 * o->warn_residual);
#undef SUM
    snprintf(t->scene_path, sizeof t->scene_path, "%s", o->template_path);
    { /* runs of the new scene go to a folder named after it */
        const char *base = strrchr(o->out_path, '/');
        base = base ? base + 1 : o->out_path;
        size_t nl = strcspn(base, ".");
        int ok = nl > 0 && nl < sizeof t->output.name;
        for (size_t k = 0; ok && k < nl; k++)
            ok = (base[k] >= 'a' && base[k] <= 'z') || (base[k] >= 'A' && base[k] <= 'Z') || (base[k] >= '0' && base[k] <= '9') ||
                 base[k] == '_' || base[k] == '-';
        if (ok) snprintf(t->output.name, sizeof t->output.name, "%.*s", (int)nl, base);
    }
    if ((rc = write_scene(o, t, fits, summary, err))) goto done;
    fprintf(rep, "wrote %s\n", o->out_path);
done:
    if (t) model_free(t);
    if (u) model_free(u);
    free(t);
    free(u);
    free(fits);
    free(summary);
    return rc;
}
