/* Scene tree -> ElbowModel: strict, schema-driven validation before anything reaches ODE.
 *
 * Every key, its type, unit, default and range is in one table (scene_schema.c); schema.c
 * reads a section through it: unknown keys get a did-you-mean; every value is type-,
 * finiteness- and range-checked; names must refer to declared bodies and neurons. This file
 * reads what is not a plain key (named objects, path and wrap lists, tables, the sweep), and
 * holds every rule that involves several keys in one place: scene_cross_checks(). Messages read
 *   scenes/x.yaml:12:7: model.bodies.ulna.density: expected a number in (0, 30000] kg/m^3, got -5 (out of range)
 */
#include "scene.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "landmarks.h"
#include "scene_schema.h"
#include "schema_read.h"
#include "vec3.h"

typedef SchemaWalk Walk;
#define fail_at schema_fail_at
#define take schema_take
#define kind_name schema_kind_name
#define push schema_push
#define pop schema_pop
#define get_map schema_get_map

static int valid_name(const char *s) {
    if (!s[0] || strlen(s) >= ELBOW_NAME_MAX) return 0;
    for (const char *p = s; *p; p++)
        if (!(isalnum((unsigned char)*p) || *p == '_' || *p == '-' || *p == '.')) return 0;
    return strcmp(s, ".") && strcmp(s, "..");
}

/* SCHEMA_REF: a body or neuron by name; unknown names get a suggestion */
static int resolve_ref(Walk *w, const SchemaKey *k, const SNode *s, int *out) {
    const ElbowModel *m = w->ctx;
    const char *names[1024] = {0};
    int n = 0;
    int body = !strcmp(k->unit, "body");
    if (body)
        for (int i = 0; i < m->nbodies; i++) names[n++] = m->bodies[i].name;
    else
        for (int i = 0; i < m->nneurons && n < 1024; i++) names[n++] = m->neurons[i].name;
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], s->text)) {
            *out = i;
            return 0;
        }
    const char *sug = stree_suggest(s->text, names, n);
    if (!body) {
        if (sug) return fail_at(w, s, k->name, "unknown %s '%.60s' (did you mean '%s'?)", k->unit, s->text, sug);
        return fail_at(w, s, k->name, "unknown %s '%.60s'%s", k->unit, s->text, n ? "" : " (none declared)");
    }
    char list[ELBOW_MAX_BODIES * (ELBOW_NAME_MAX + 2)] = "";
    for (int i = 0; i < n; i++) {
        strcat(list, names[i]);
        if (i + 1 < n) strcat(list, ", ");
    }
    if (sug) return fail_at(w, s, k->name, "unknown body '%.60s' (did you mean '%s'?); bodies are: %s", s->text, sug, list);
    return fail_at(w, s, k->name, "unknown body '%.60s'; bodies are: %s", s->text, list[0] ? list : "(none declared)");
}

static const SchemaKey *key_of(const SchemaSection *s, const char *name) {
    const SchemaKey *k = schema_find(s, name);
    if (!k) abort(); /* a name spelled here that the table lacks: a programming error */
    return k;
}

/* a mapping of named objects: the names are valid and at most `max` */
static int check_names(Walk *w, const SNode *map, const char *what, const char *plural, int max) {
    int n = 0;
    for (const SNode *c = map->child; c; c = c->next, n++) {
        if (n >= max) return fail_at(w, c, c->key, "too many %s (at most %d)", plural, max);
        if (!valid_name(c->key))
            return elbow_fail(w->err, ELBOW_EXIT_SCENE, "%s:%d:%d: %s.%s: %s names use letters, digits, '_', '-', '.'",
                              c->file, c->key_line, c->key_col, w->path, c->key, what);
    }
    return 0;
}

/* --------------------------------------------------------------- cross checks --- */

static int limits_outside(double v, double lo, double hi) { return v < lo - 1e-9 || v > hi + 1e-9; }

/* implausible but legal input: printed by the CLI as a warning */
static void scene_warn(ElbowModel *m, const char *msg) {
    if (m->nwarnings < ELBOW_MAX_WARNINGS) snprintf(m->warnings[m->nwarnings++], sizeof m->warnings[0], "%s", msg);
}

/* "file:line:col" of a node into out (truncated safely) */
static void where_text(const SNode *n, char *out, size_t size) {
    if (snprintf(out, size, "%s:%d:%d", n->file, n->line, n->col) >= (int)size) out[size - 1] = '\0';
}

/* an angle in rad as the degrees a scene file would give (shortest exact text) */
static const char *deg_text(double rad, char *out, size_t n) {
    static const SchemaKey deg = {.name = "deg", .scale = ELBOW_PI / 180.0};
    schema_format_double(schema_to_file(&deg, rad), out, n);
    return out;
}

/* the node at a key path from a mapping (NULL if any step is absent) */
static SNode *node_at(const SNode *map, const char *const *keys, int n) {
    SNode *c = (SNode *)map;
    for (int i = 0; i < n && c; i++) c = c->kind == SN_MAP ? stree_get(c, keys[i]) : NULL;
    return c;
}


/* each linear-hill muscle's forward-Euler tension step (muscle.h, linear_hill_stability):
 * refused when unstable (Euler factor >= 2), warned about when it oscillates (> 1) */
static int check_linear_hill_stability(Walk *w, ElbowModel *m, SNode *root) {
    const double dt = m->experiment.timestep;
    for (int i = 0; i < m->nmuscles; i++) {
        const MuscleDef *d = &m->muscles[i];
        if (d->law != MUSCLE_LINEAR_HILL) continue;
        const LinearHillParams *p = &d->linear_hill;
        LinearHillStability st = linear_hill_stability(p, dt);
        if (!(st.euler_factor > 1.0)) continue;
        char f[32], sdt[32], skse[32], skpe[32], sb[32], mdt[32], mkse[32], mdt1[32], mkse1[32];
        snprintf(f, sizeof f, "%.4g", st.euler_factor);
        schema_format_double(dt, sdt, sizeof sdt);
        schema_format_double(p->kse, skse, sizeof skse);
        schema_format_double(p->kpe, skpe, sizeof skpe);
        schema_format_double(p->damping_b, sb, sizeof sb);
        snprintf(mdt, sizeof mdt, "%.3g", st.max_stable_dt);
        snprintf(mkse, sizeof mkse, "%.4g", st.max_stable_kse);
        snprintf(mdt1, sizeof mdt1, "%.3g", 0.5 * st.max_stable_dt);
        snprintf(mkse1, sizeof mkse1, "%.4g", 0.5 * (st.max_stable_kse - p->kpe));
        if (st.euler_factor >= 2.0) {
            /* point at the kse that applies (the muscle's, else muscle_defaults'), else the time step */
            /* (kpe's when kpe alone is too stiff) */
            const char *stiff = st.max_stable_kse > 0 ? "kse" : "kpe";
            const char *mk[] = {"model", "muscles", d->name, "linear_hill", stiff};
            const char *dk[] = {"model", "muscle_defaults", "linear_hill", stiff};
            const char *tk[] = {"experiment", "timestep"};
            const char *mm[] = {"model", "muscles", d->name};
            SNode *at = node_at(root, mk, 5);
            char key[300];
            snprintf(key, sizeof key, "model.muscles.%s.linear_hill.%s", d->name, stiff);
            if (!at && (at = node_at(root, dk, 4))) snprintf(key, sizeof key, "model.muscle_defaults.linear_hill.%s", stiff);
            if (!at && (at = node_at(root, tk, 2))) snprintf(key, sizeof key, "experiment.timestep");
            if (!at) at = node_at(root, mm, 3);
            if (!at) at = root;
            char fix[300];
            if (st.max_stable_kse > 0)
                snprintf(fix, sizeof fix, "experiment.timestep < %s s (with this kse) or kse < %s N/m (with this "
                                          "time step)", mdt, mkse);
            else
                snprintf(fix, sizeof fix, "experiment.timestep < %s s; kpe alone is too stiff for this time step "
                                          "(kse + kpe < 2 damping / timestep)", mdt);
            return elbow_fail(w->err, ELBOW_EXIT_SCENE,
                              "%s:%d:%d: %s: muscle '%s': the linear-hill tension step is unstable: "
                              "experiment.timestep x (kse + kpe) / damping = %s x (%s + %s) / %s = %s >= 2, and "
                              "explicit Euler diverges above 2 (the tension would blow up to NaN); stable: %s",
                              at->file, at->line, at->col, key, d->name, sdt, skse, skpe, sb, f, fix);
        }
        char msg[256];
        if (snprintf(msg, sizeof msg,
                     "muscle '%s': linear-hill timestep x (kse + kpe) / damping = %.3g > 1: the Euler tension "
                     "step oscillates (diverges at 2); timestep <= %s s or kse <= %s N/m keeps it monotone",
                     d->name, st.euler_factor, mdt1, mkse1) >= (int)sizeof msg)
            msg[sizeof msg - 1] = '\0';
        scene_warn(m, msg);
    }
    return 0;
}

/* input that would silently do nothing: a load on the fixed humerus, an initial velocity or
 * position on a locked coordinate (a body that no joint or weld holds: model_finalize) */
static int check_no_ops(Walk *w, ElbowModel *m, SNode *root) {
    const ElbowDef *d = &m->elbow;
    const ExperimentDef *x = &m->experiment;
    for (int i = 0; i < m->nloads; i++) {
        if (model_body_root(m, m->loads[i].body) != d->humerus) continue;
        const char *lk[] = {"experiment", "loads", m->loads[i].name, "body"};
        SNode *at = node_at(root, lk, 4);
        if (!at) at = root;
        return elbow_fail(w->err, ELBOW_EXIT_SCENE,
                          "%s:%d:%d: experiment.loads.%s.body: '%s' is %sthe humerus, which is fixed (it "
                          "takes no force), so this load would do nothing; put it on the forearm (ulna, "
                          "radius or a body welded to them)",
                          at->file, at->line, at->col, m->loads[i].name, m->bodies[m->loads[i].body].name,
                          m->loads[i].body == d->humerus ? "" : "welded to ");
    }
    const char *const *coord = coordinate_names;
    const int locked[2] = {x->lock_flexion, x->lock_pronation};
    const double vel[2] = {x->initial_flexion_velocity, x->initial_pronation_velocity};
    const double pos[2] = {x->initial_flexion, x->initial_pronation};
    const double lockv[2] = {x->lock_flexion_value, x->lock_pronation_value};
    for (int c = 0; c < 2; c++) {
        if (!locked[c]) continue;
        char vkey[64], pkey[64];
        snprintf(vkey, sizeof vkey, "%s_velocity_deg_s", coord[c]);
        snprintf(pkey, sizeof pkey, "%s_deg", coord[c]);
        const char *vk[] = {"experiment", "initial", vkey};
        const char *pk[] = {"experiment", "initial", pkey};
        SNode *vn = node_at(root, vk, 3), *pn = node_at(root, pk, 3);
        char a[32], b[32];
        if (vn && vel[c] != 0.0) {
            snprintf(a, sizeof a, "%.10g", RAD2DEG(vel[c]));
            return elbow_fail(w->err, ELBOW_EXIT_SCENE,
                              "%s:%d:%d: experiment.initial.%s: %s is locked (experiment.lock.%s), so an "
                              "initial velocity of %s deg/s would be ignored; remove one of the two",
                              vn->file, vn->line, vn->col, vkey, coord[c], pkey, a);
        }
        if (pn && fabs(pos[c] - lockv[c]) > 1e-12) {
            /* a warning: a base scene's initial pose with a lock added on top is common */
            snprintf(a, sizeof a, "%.10g", RAD2DEG(pos[c]));
            snprintf(b, sizeof b, "%.10g", RAD2DEG(lockv[c]));
            char msg[256];
            if (snprintf(msg, sizeof msg, "%s:%d:%d: experiment.initial.%s: %s is locked at %s deg, so the initial "
                                          "%s deg is not used", pn->file, pn->line, pn->col, pkey, coord[c], b, a) >=
                (int)sizeof msg)
                msg[sizeof msg - 1] = '\0';
            scene_warn(m, msg);
        }
    }
    return 0;
}

/* Every rule that involves more than one key (or a key and the rest of the model), one
 * section at a time, called right after section `s` was read from `n` into `obj` (so the keys'
 * positions are at hand); s == &scene_schema: the whole scene, once everything is read. */
static int scene_cross_checks(Walk *w, ElbowModel *m, const SchemaSection *s, const SNode *n, void *obj) {
    if (s == &scene_body_schema) {
        BodyDef *b = obj;
        int index = (int)(b - m->bodies);
        SNode *weld = stree_get(n, "weld_to");
        if (weld && b->weld_to == index) return fail_at(w, weld, "weld_to", "a body cannot be welded to itself");
        int has_density = stree_get(n, "density") != NULL, has_mass = stree_get(n, "mass") != NULL;
        int has_com = stree_get(n, "com") != NULL, has_inertia = stree_get(n, "inertia") != NULL;
        if (has_density && has_mass)
            return fail_at(w, stree_get(n, "mass"), "mass", "give either density (mass from the mesh volume) or mass, not both");
        if (has_inertia || has_com) {
            if (!has_mass || !has_com || !has_inertia)
                return fail_at(w, n, "", "explicit mass properties need all of mass, com and inertia [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]");
            b->mass_source = MASS_EXPLICIT;
        } else if (has_mass) {
            b->mass_source = MASS_FROM_MESH_SCALED;
        } else if (has_density) {
            b->mass_source = MASS_FROM_DENSITY;
        } else {
            return fail_at(w, n, "", "missing mass: give density [kg/m^3] (mass from the mesh), mass [kg] "
                                     "(mesh shape scaled to that mass), or mass + com + inertia");
        }
        if (b->mass_source != MASS_EXPLICIT && !b->mesh_path[0])
            return fail_at(w, n, "", "mass from %s needs a mesh: add mesh: <file>", has_mass ? "mass alone" : "density");
        SNode *mf = stree_get(n, "mass_from");
        if (mf && b->mass_source == MASS_EXPLICIT && b->mass_from != MASS_MESH_SURFACE)
            return fail_at(w, mf, "mass_from",
                           "mass, com and inertia are given, so no mass comes from the mesh; mass_from: %s applies "
                           "to density or mass alone", mass_mesh_names[b->mass_from]);
        return 0;
    }
    if (s == &scene_model_schema) { /* after the bodies: weld chains end in an unwelded body */
        SNode *bodies = stree_get(n, "bodies");
        int k = 0;
        for (SNode *c = bodies->child; c; c = c->next, k++) {
            int j = k, steps = 0;
            while (m->bodies[j].weld_to >= 0 && steps <= m->nbodies) {
                j = m->bodies[j].weld_to;
                steps++;
            }
            if (steps > m->nbodies) {
                char s2[512], s3[512];
                push(w, "bodies", s2, sizeof s2);
                push(w, c->key, s3, sizeof s3);
                return fail_at(w, stree_get(c, "weld_to"), "weld_to", "weld_to forms a cycle of bodies");
            }
        }
        return 0;
    }
    if (s == &scene_elbow_schema) {
        ElbowDef *d = obj;
        if (d->humerus == d->ulna || d->humerus == d->radius || d->ulna == d->radius)
            return fail_at(w, n, "", "humerus, ulna and radius must be three different bodies");
        const int roles[3] = {d->humerus, d->ulna, d->radius};
        for (int r = 0; r < 3; r++)
            if (m->bodies[roles[r]].weld_to >= 0)
                return fail_at(w, n, "", "the humerus, ulna and radius bodies cannot be welded to another body (%s is)",
                               m->bodies[roles[r]].name);
        SNode *ln = stree_get(n, "flexion_limits_deg");
        if (ln && !(d->flexion_min < d->flexion_max))
            return fail_at(w, ln, "flexion_limits_deg", "the lower limit must be below the upper limit");
        ln = stree_get(n, "pronation_limits_deg");
        if (ln && !(d->pronation_min < d->pronation_max))
            return fail_at(w, ln, "pronation_limits_deg", "the lower limit must be below the upper limit");
        double span = RAD2DEG(d->pronation_max - d->pronation_min);
        if (ln && span > 350 + 1e-9 && span < 360 - 1e-9) {
            char t[40];
            schema_format_double(span, t, sizeof t);
            return fail_at(w, ln, "pronation_limits_deg",
                           "the limits span %s deg; a span must be at most 350 deg, or a full turn [-180, 180] "
                           "(no stops): joint angles are measured within 180 deg of the middle of the limits, and a "
                           "stop closer than 5 deg to that wrap can be passed in one step", t);
        }
        const char *dkeys[2] = {"flexion_damping", "pronation_damping"};
        for (int k = 0; k < 2; k++) {
            SNode *dn = stree_get(n, dkeys[k]);
            if (dn) where_text(dn, d->damping_where[k], sizeof d->damping_where[k]);
        }
        return 0;
    }
    if (s == &scene_muscle_schema) { /* a muscle, or model.muscle_defaults */
        MuscleDef *d = obj;
        SNode *lh = stree_get(n, "linear_hill"), *st = lh && lh->kind == SN_MAP ? stree_get(lh, "stimulus_tension") : NULL;
        const LinearHillParams *p = &d->linear_hill;
        if (st && p->st_use_limits && !(p->st_lower_limit < p->st_upper_limit)) {
            char s2[512], s3[512];
            push(w, "linear_hill", s2, sizeof s2);
            push(w, "stimulus_tension", s3, sizeof s3);
            return fail_at(w, st, "lower_limit_mV", "the lower limit must be below the upper limit");
        }
        SNode *mapn = stree_get(n, "excitation_from_neuron_mV");
        if (mapn && !(d->neuron_zero_mV != d->neuron_full_mV))
            return fail_at(w, mapn, "excitation_from_neuron_mV", "the two voltages must differ");
        SNode *ex = stree_get(n, "excitation");
        if (ex && d->neuron >= 0) return fail_at(w, ex, "excitation", "give a neuron or a constant excitation, not both");
        if (ex && muscle_law_class(d->law)->drive != MUSCLE_DRIVE_EXCITATION)
            return fail_at(w, ex, "excitation",
                           "a constant excitation drives the excitation-driven laws; law %s takes a neuron's voltage",
                           muscle_law_names[d->law]);
        SNode *path = stree_get(n, "path");
        if (!path) return 0; /* muscle_defaults */
        int k = 0;
        for (SNode *pn = path->child; pn; pn = pn->next, k++) {
            const PathPointDef *pp = &d->points[k];
            char key[32], s2[512];
            snprintf(key, sizeof key, "path[%d]", k);
            push(w, key, s2, sizeof s2);
            SNode *cn = stree_get(pn, "conditional");
            if (cn && !(pp->range_min < pp->range_max)) {
                char s3[512];
                push(w, "conditional", s3, sizeof s3);
                return fail_at(w, stree_get(cn, "range_deg"), "range_deg", "the lower limit must be below the upper limit");
            }
            if (k > 0 && v3_dist(pp->point, d->points[k - 1].point) < 1e-4)
                return fail_at(w, pn, "point", "this path point coincides with the previous one (less than 0.1 mm apart); a muscle needs distinct points");
            pop(w, s2);
        }
        if (d->points[0].conditional || d->points[d->npoints - 1].conditional)
            return fail_at(w, path, "path", "the origin and the insertion cannot be conditional points");
        /* a path that stays on one rigid body (welds included) pulls that body on itself: nothing
         * moves; a warning, since such a path is still useful for its geometry (tests) */
        int same = 1;
        for (int k2 = 1; k2 < d->npoints; k2++)
            if (model_body_root(m, d->points[k2].body) != model_body_root(m, d->points[0].body)) same = 0;
        if (same && d->npoints > 0) {
            char msg[256];
            if (snprintf(msg, sizeof msg, "%s:%d:%d: %s.path: every point is on body '%s' (or welded to it): the "
                                          "muscle pulls that body on itself and moves nothing",
                         path->file, path->line, path->col, w->path,
                         m->bodies[model_body_root(m, d->points[0].body)].name) >= (int)sizeof msg)
                msg[sizeof msg - 1] = '\0';
            scene_warn(m, msg);
        }
        SNode *wl = stree_get(n, "wrap");
        k = 0;
        for (SNode *c = wl ? wl->child : NULL; c; c = c->next, k++) {
            const WrapDef *wd = &d->wraps[k];
            char key[32], s2[512];
            snprintf(key, sizeof key, "wrap[%d]", k);
            push(w, key, s2, sizeof s2);
            if (wd->kind == WRAP_CYLINDER && !stree_get(c, "axis"))
                return fail_at(w, c, "axis", "missing required key: the axis direction [x, y, z]");
            if (wd->kind == WRAP_SPHERE && stree_get(c, "side"))
                return fail_at(w, stree_get(c, "side"), "side",
                               "a sphere wrap always takes the shorter way round; side applies to cylinders");
            if (v3_norm(wd->axis) < 1e-9) return fail_at(w, stree_get(c, "axis"), "axis", "the axis must not be zero");
            if (wd->after_point > d->npoints - 2)
                return fail_at(w, stree_get(c, "after_point"), "after_point",
                               "expected the index of a path point before the last, in [0, %d], got %d", d->npoints - 2,
                               wd->after_point);
            if (wd->side == 0)
                return fail_at(w, stree_get(c, "side"), "side", "expected +1 or -1 (the direction the path turns about the axis)");
            pop(w, s2);
        }
        return 0;
    }
    if (s == &scene_experiment_schema) {
        ExperimentDef *x = obj;
        if (x->timestep > x->duration)
            return fail_at(w, stree_get(n, "timestep") ? stree_get(n, "timestep") : n, "timestep",
                           "the time step must not exceed the duration");
        return 0;
    }
    if (s == &scene_load_schema) {
        LoadDef *l = obj;
        SNode *force = stree_get(n, "force"), *weight = stree_get(n, "weight_kg"), *endn = stree_get(n, "end");
        SNode *tab = stree_get(n, "table");
        if (force && weight) return fail_at(w, weight, "weight_kg", "give force [N] or weight_kg, not both");
        if (endn && !(l->end > l->start)) return fail_at(w, endn, "end", "the load must end after it starts (end > start)");
        if (l->profile == LOAD_RAMP && l->ramp_time <= 0) return fail_at(w, n, "ramp_time", "profile ramp needs ramp_time > 0 [s]");
        if (l->profile != LOAD_TABLE && tab) return fail_at(w, tab, "table", "table is only used with profile: table");
        if (l->profile != LOAD_TABLE && !force && !weight)
            return fail_at(w, n, "force", "missing required key: force [fx, fy, fz] in N (world frame), or weight_kg");
        return 0;
    }
    if (s == &scene_stimulus_schema) {
        StimulusDef *d = obj;
        SNode *endn = stree_get(n, "end"), *tab = stree_get(n, "table");
        if (!stree_get(n, "amplitude_nA") && d->profile != LOAD_TABLE)
            return fail_at(w, n, "amplitude_nA", "missing required key: the injected current in nA");
        if (endn && !(d->end > d->start))
            return fail_at(w, endn, "end", "the stimulus ends before it starts (end must be greater than start)");
        if (d->profile == LOAD_RAMP && d->ramp_time <= 0) return fail_at(w, n, "ramp_time", "profile ramp needs ramp_time > 0 [s]");
        if (d->profile != LOAD_TABLE && tab) return fail_at(w, tab, "table", "table is only used with profile: table");
        return 0;
    }
    if (s == &scene_output_schema) {
        SNode *nn = stree_get(n, "name");
        if (nn && !valid_name(((OutputDef *)obj)->name))
            return fail_at(w, nn, "name", "expected a folder name of letters, digits, '_', '-', '.' (no '/'), got \"%s\"", nn->text);
        return 0;
    }
    if (s == &scene_render_schema) {
        const char *key;
        SNode *cn = stree_get(n, "camera");
        const char *why = cn ? model_camera_problem(obj, &key) : NULL;
        if (why) {
            char s2[512];
            push(w, "camera", s2, sizeof s2);
            return fail_at(w, cn, key, "%s", why);
        }
        return 0;
    }
    if (s == &scene_schema) { /* the whole scene */
        ExperimentDef *x = &m->experiment;
        ElbowDef *d = &m->elbow;
        SNode *exp = stree_get(n, "experiment");
        SNode *ini = exp ? stree_get(exp, "initial") : NULL;
        SNode *at = ini ? ini : (exp ? exp : (SNode *)n);
        const char *keypath = ini ? "experiment.initial" : "experiment";
        char v[40], lo[40], hi[40];
        if (limits_outside(x->initial_flexion, d->flexion_min, d->flexion_max))
            return elbow_fail(w->err, ELBOW_EXIT_SCENE,
                              "%s:%d:%d: %s.flexion_deg: %s deg is outside the flexion limits [%s, %s] deg (model.elbow.flexion_limits_deg)",
                              at->file, at->line, at->col, keypath, deg_text(x->initial_flexion, v, sizeof v),
                              deg_text(d->flexion_min, lo, sizeof lo), deg_text(d->flexion_max, hi, sizeof hi));
        if (limits_outside(x->initial_pronation, d->pronation_min, d->pronation_max))
            return elbow_fail(w->err, ELBOW_EXIT_SCENE,
                              "%s:%d:%d: %s.pronation_deg: %s deg is outside the pronation limits [%s, %s] deg (model.elbow.pronation_limits_deg)",
                              at->file, at->line, at->col, keypath, deg_text(x->initial_pronation, v, sizeof v),
                              deg_text(d->pronation_min, lo, sizeof lo), deg_text(d->pronation_max, hi, sizeof hi));
        if (x->lock_flexion && limits_outside(x->lock_flexion_value, d->flexion_min, d->flexion_max))
            return elbow_fail(w->err, ELBOW_EXIT_SCENE, "%s:%d:%d: experiment.lock.flexion_deg: outside the flexion limits",
                              at->file, at->line, at->col);
        if (x->lock_pronation && limits_outside(x->lock_pronation_value, d->pronation_min, d->pronation_max))
            return elbow_fail(w->err, ELBOW_EXIT_SCENE, "%s:%d:%d: experiment.lock.pronation_deg: outside the pronation limits",
                              at->file, at->line, at->col);
        return 0;
    }
    return 0;
}

/* schema_read + the section's cross checks */
static int read_section(Walk *w, ElbowModel *m, const SchemaSection *s, const SNode *n, void *obj) {
    if (schema_read(w, s, n, obj)) return w->err->code;
    return scene_cross_checks(w, m, s, n, obj);
}

/* ------------------------------------------------------------------- sections --- */

static int read_mesh(Walk *w, BodyDef *b, const SNode *bn) {
    SNode *mesh = take(bn, "mesh");
    if (!mesh) return 0;
    if (mesh->kind != SN_SCALAR || !mesh->text[0])
        return fail_at(w, mesh, "mesh", "expected a mesh file name, got %s", kind_name(mesh));
    char dir[ELBOW_PATH_MAX];
    stree_dir_of(mesh->file, dir, sizeof dir);
    if (mesh->text[0] == '/' || strncmp(mesh->file, "--set", 5) == 0)
        snprintf(b->mesh_path, sizeof b->mesh_path, "%s", mesh->text);
    else if ((size_t)snprintf(b->mesh_path, sizeof b->mesh_path, "%s/%s", dir, mesh->text) >= sizeof b->mesh_path)
        return fail_at(w, mesh, "mesh", "path too long");
    /* stat, not open: a FIFO named as a mesh must not block here (mesh.c refuses it) */
    struct stat st;
    if (stat(b->mesh_path, &st) != 0) {
        char kp[600];
        snprintf(kp, sizeof kp, "%s.mesh", w->path);
        return elbow_fail(w->err, ELBOW_EXIT_MESH,
                          "%s:%d:%d: %s: mesh file '%s' not found (looked for %s, relative to "
                          "the scene file that names it)",
                          mesh->file, mesh->line, mesh->col, kp, mesh->text, b->mesh_path);
    }
    if (!S_ISREG(st.st_mode)) {
        char kp[600];
        snprintf(kp, sizeof kp, "%s.mesh", w->path);
        return elbow_fail(w->err, ELBOW_EXIT_MESH, "%s:%d:%d: %s: '%s' is %s; mesh files must be regular files",
                          mesh->file, mesh->line, mesh->col, kp, b->mesh_path,
                          S_ISDIR(st.st_mode)    ? "a directory"
                          : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                          : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                                                                       : "not a regular file");
    }
    return 0;
}

/* landmarks: {name: [x, y, z], ...} in the mesh file's units and frame, or a Slicer markups
 * file; each placed in the reference frame like the mesh (v' = R (scale v) + t) */
static int read_landmarks(Walk *w, BodyDef *b, const SNode *bn) {
    SNode *ln = take(bn, "landmarks");
    if (!ln) return 0;
    static const SchemaKey point_key = {.name = "landmarks", .type = SCHEMA_VEC, .count = 3, .unit = "mesh file units",
                                        .scale = 1, .lo = -1e7, .hi = 1e7};
    b->nlandmarks = 0;
    if (ln->kind == SN_SCALAR) {
        char dir[ELBOW_PATH_MAX], path[ELBOW_PATH_MAX];
        stree_dir_of(ln->file, dir, sizeof dir);
        if (!ln->text[0]) return fail_at(w, ln, "landmarks", "expected a landmark file name or a mapping {name: [x, y, z]}");
        if (ln->text[0] == '/' || strncmp(ln->file, "--set", 5) == 0) snprintf(path, sizeof path, "%s", ln->text);
        else if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, ln->text) >= sizeof path)
            return fail_at(w, ln, "landmarks", "path too long");
        ElbowError e2 = {0, ""};
        if (landmarks_read_file(path, (MeshCoordinates)b->mesh_coordinates, b->landmarks, ELBOW_MAX_LANDMARKS,
                                &b->nlandmarks, &e2))
            return fail_at(w, ln, "landmarks", "%s", e2.msg);
    } else if (ln->kind == SN_MAP) {
        for (SNode *c = ln->child; c; c = c->next) {
            if (b->nlandmarks >= ELBOW_MAX_LANDMARKS)
                return fail_at(w, c, "landmarks", "more than %d landmarks on one body", ELBOW_MAX_LANDMARKS);
            LandmarkDef *l = &b->landmarks[b->nlandmarks++];
            memset(l, 0, sizeof *l);
            snprintf(l->name, sizeof l->name, "%s", c->key);
            if (snprintf(l->where, sizeof l->where, "%s:%d:%d", c->file, c->key_line, c->key_col) >= (int)sizeof l->where)
                l->where[sizeof l->where - 1] = '\0';
            char s2[512];
            push(w, "landmarks", s2, sizeof s2);
            SchemaKey k = point_key;
            k.name = c->key;
            int rc = schema_read_value(w, &k, c, l->file_point);
            pop(w, s2);
            if (rc) return w->err->code;
        }
    } else {
        return fail_at(w, ln, "landmarks", "expected a mapping {name: [x, y, z], ...} or a 3D Slicer markups file "
                                           "(.mrk.json, .fcsv), got %s", kind_name(ln));
    }
    double R[9];
    const MeshPlacement *pl = &b->placement;
    m3_from_xyz_body(R, DEG2RAD(pl->rotation_deg[0]), DEG2RAD(pl->rotation_deg[1]), DEG2RAD(pl->rotation_deg[2]));
    for (int i = 0; i < b->nlandmarks; i++) {
        LandmarkDef *l = &b->landmarks[i];
        if (model_landmark_index(l->name) < 0) {
            int nnames = 0;
            while (landmark_names[nnames]) nnames++;
            const char *sug = stree_suggest(l->name, landmark_names, nnames);
            char list[1024] = "";
            for (int k = 0; landmark_names[k]; k++) {
                strcat(list, landmark_names[k]);
                if (landmark_names[k + 1]) strcat(list, ", ");
            }
            return elbow_fail(w->err, ELBOW_EXIT_SCENE, "%s: %s.landmarks: unknown landmark '%.60s'%s%s%s; landmarks are: %s",
                              l->where, w->path, l->name, sug ? " (did you mean '" : "", sug ? sug : "", sug ? "'?)" : "", list);
        }
        for (int k = 0; k < i; k++)
            if (!strcmp(b->landmarks[k].name, l->name))
                return elbow_fail(w->err, ELBOW_EXIT_SCENE, "%s: %s.landmarks: landmark '%s' given twice (first at %s)",
                                  l->where, w->path, l->name, b->landmarks[k].where);
        double v[3];
        v3_scale(v, l->file_point, pl->scale);
        m3_mulv(l->point, R, v);
        v3_add(l->point, l->point, pl->translation);
    }
    return 0;
}

static int read_bodies_opt(Walk *w, ElbowModel *m, SNode *model, int mass_optional);
static int read_bodies(Walk *w, ElbowModel *m, SNode *model) { return read_bodies_opt(w, m, model, 0); }

/* mass_optional: a body without density, mass, com or inertia is accepted (mass 0: given
 * elsewhere, the bones file of `register`) */
static int read_bodies_opt(Walk *w, ElbowModel *m, SNode *model, int mass_optional) {
    SNode *bodies;
    if (get_map(w, model, "bodies", &bodies)) return w->err->code;
    if (!bodies || !bodies->child)
        return elbow_fail(w->err, ELBOW_EXIT_SCENE, "%s:%d:%d: model.bodies: missing required key (the bones: humerus, ulna, radius, ...)",
                          model->file, model->line, model->col);
    char saved[512];
    push(w, "bodies", saved, sizeof saved);
    if (check_names(w, bodies, "body", "bodies", ELBOW_MAX_BODIES)) return w->err->code;
    /* names first, so that weld_to may refer to any body */
    for (SNode *c = bodies->child; c; c = c->next) {
        BodyDef *b = &m->bodies[m->nbodies++];
        snprintf(b->name, ELBOW_NAME_MAX, "%s", c->key);
        if (snprintf(b->where, sizeof b->where, "%s:%d:%d", c->file, c->key_line, c->key_col) >= (int)sizeof b->where)
            b->where[sizeof b->where - 1] = '\0';
    }
    int i = 0;
    for (SNode *c = bodies->child; c; c = c->next, i++) {
        char s2[512];
        push(w, c->key, s2, sizeof s2);
        if (c->kind != SN_MAP) return fail_at(w, c, "", "expected a mapping of body keys, got %s", kind_name(c));
        if (schema_read(w, &scene_body_schema, c, &m->bodies[i])) return w->err->code;
        if (read_mesh(w, &m->bodies[i], c)) return w->err->code;
        if (read_landmarks(w, &m->bodies[i], c)) return w->err->code;
        int no_mass = !stree_get(c, "density") && !stree_get(c, "mass") && !stree_get(c, "com") && !stree_get(c, "inertia");
        if (mass_optional && no_mass) {
            m->bodies[i].mass_source = MASS_EXPLICIT;
            m->bodies[i].mass = 0;
        } else if (scene_cross_checks(w, m, &scene_body_schema, c, &m->bodies[i])) {
            return w->err->code;
        }
        pop(w, s2);
    }
    pop(w, saved);
    return scene_cross_checks(w, m, &scene_model_schema, model, NULL);
}

/* every landmark sits on the bone it belongs to; a joint centre far from the landmark that
 * marks it is a warning (the landmark or the centre is misplaced) */
static int check_landmark_roles(Walk *w, ElbowModel *m) {
    (void)w;
    const ElbowDef *d = &m->elbow;
    for (int i = 0; i < m->nbodies; i++) {
        const BodyDef *b = &m->bodies[i];
        const char *role = i == d->humerus ? "humerus" : i == d->ulna ? "ulna" : i == d->radius ? "radius" : NULL;
        for (int k = 0; k < b->nlandmarks; k++) {
            const LandmarkDef *l = &b->landmarks[k];
            const char *bone = landmark_bones[model_landmark_index(l->name)];
            if (!role || strcmp(role, bone))
                return elbow_fail(w->err, ELBOW_EXIT_SCENE,
                                  "%s: model.bodies.%s.landmarks: '%s' is a landmark of the %s, but body '%s' is %s%s "
                                  "(model.elbow names the humerus, ulna and radius)",
                                  l->where, b->name, l->name, bone, b->name, role ? "the " : "not one of the three bones",
                                  role ? role : "");
        }
    }
    static const char *const names[3] = {"trochlea_centre", "capitulum_centre", "ulnar_head_centre"};
    static const char *const keys[3] = {"trochlea", "capitulum", "druj"};
    const double *centres[3] = {d->trochlea, d->capitulum, d->druj};
    const int bodies[3] = {d->humerus, d->humerus, d->ulna};
    for (int c = 0; c < 3; c++) {
        const BodyDef *b = &m->bodies[bodies[c]];
        for (int k = 0; k < b->nlandmarks; k++) {
            if (strcmp(b->landmarks[k].name, names[c])) continue;
            double dist = v3_dist(b->landmarks[k].point, centres[c]);
            if (dist > 0.005) {
                char msg[512]; /* a model warning holds 512 */
                snprintf(msg, sizeof msg, "model.elbow.%s is %.1f mm from the %s's landmark %s (%s)", keys[c], 1000 * dist,
                         b->name, names[c], b->landmarks[k].where);
                scene_warn(m, msg);
            }
        }
    }
    return 0;
}

static int read_elbow(Walk *w, ElbowModel *m, SNode *model) {
    SNode *e;
    if (get_map(w, model, "elbow", &e)) return w->err->code;
    if (!e)
        return elbow_fail(w->err, ELBOW_EXIT_SCENE, "%s:%d:%d: model.elbow: missing required key (joint centres and roles)",
                          model->file, model->line, model->col);
    char saved[512];
    push(w, "elbow", saved, sizeof saved);
    ElbowDef *d = &m->elbow;
    if (schema_read(w, &scene_elbow_schema, e, d)) return w->err->code;
    SNode *rn = take(e, "humerus_rotation_deg");
    double rot[3] = {0, 0, 0};
    if (rn && schema_read_value(w, key_of(&scene_elbow_schema, "humerus_rotation_deg"), rn, rot)) return w->err->code;
    m3_from_xyz_body(d->humerus_rotation, DEG2RAD(rot[0]), DEG2RAD(rot[1]), DEG2RAD(rot[2]));
    if (scene_cross_checks(w, m, &scene_elbow_schema, e, d)) return w->err->code;
    pop(w, saved);
    return check_landmark_roles(w, m);
}

/* a time table [[t, v1, ..., v_{ncols-1}], ...] with strictly increasing t; owned copy;
 * cols: the columns' keys (ranges, units) */
static int read_table(Walk *w, SNode *tab, const SNode *parent, int ncols, const SchemaKey *cols,
                      const char *row_hint, int *nrows, double **out) {
    if (!tab || tab->kind != SN_SEQ || stree_count(tab) < 1)
        return fail_at(w, tab ? tab : parent, "table", "profile table needs table: %s", row_hint);
    int n = stree_count(tab);
    double *t = calloc((size_t)n * (size_t)ncols, sizeof(double));
    if (!t) return elbow_fail(w->err, ELBOW_EXIT_INTERNAL, "out of memory");
    *out = t; /* owned by the model from here, freed by model_free even on error */
    *nrows = n;
    int r = 0;
    char rk[64] = "table"; /* the row's key for messages, formatted only on an error */
    for (SNode *row = tab->child; row; row = row->next, r++) {
        if (row->kind != SN_SEQ || stree_count(row) != ncols) {
            snprintf(rk, sizeof rk, "table[%d]", r);
            return fail_at(w, row, rk, "expected a row %s", row_hint);
        }
        int k = 0;
        for (SNode *v = row->child; v; v = v->next, k++)
            if (schema_number(w, &cols[k], v, rk, &t[r * ncols + k])) {
                /* the message again with the row's key (formatted only now, on the error path) */
                snprintf(rk, sizeof rk, "table[%d]", r);
                w->err->code = 0;
                return schema_number(w, &cols[k], v, rk, &t[r * ncols + k]);
            }
        if (r > 0 && !(t[r * ncols] > t[(r - 1) * ncols])) {
            snprintf(rk, sizeof rk, "table[%d]", r);
            return fail_at(w, row, rk, "table times must increase strictly");
        }
    }
    return 0;
}

static int read_neurons(Walk *w, ElbowModel *m, SNode *model) {
    SNode *ns;
    if (get_map(w, model, "neurons", &ns)) return w->err->code;
    if (!ns) return 0;
    int n = stree_count(ns);
    m->neurons = calloc((size_t)n, sizeof *m->neurons);
    if (!m->neurons) return elbow_fail(w->err, ELBOW_EXIT_INTERNAL, "out of memory");
    char saved[512];
    push(w, "neurons", saved, sizeof saved);
    if (check_names(w, ns, "neuron", "neurons", INT_MAX)) return w->err->code;
    for (SNode *c = ns->child; c; c = c->next) {
        NeuronDef *d = &m->neurons[m->nneurons++];
        snprintf(d->name, sizeof d->name, "%s", c->key);
        d->params = neuron_default_params(); /* the threshold is not a scene key */
        schema_defaults(&scene_neuron_schema, d);
        char s2[512];
        push(w, c->key, s2, sizeof s2);
        if (c->kind != SN_MAP) return fail_at(w, c, "", "expected a mapping of neuron keys, got %s", kind_name(c));
        if (read_section(w, m, &scene_neuron_schema, c, d)) return w->err->code;
        pop(w, s2);
    }
    pop(w, saved);
    return 0;
}

static int read_path(Walk *w, const SNode *mn, MuscleDef *d) {
    SNode *path = take(mn, "path");
    if (!path) return fail_at(w, mn, "path", "missing required key: a list of at least two points {body, point: [x, y, z]}");
    if (path->kind != SN_SEQ || stree_count(path) < 2)
        return fail_at(w, path, "path", "expected a list of at least two path points (origin ... insertion), got %s",
                       path->kind == SN_SEQ ? "fewer" : kind_name(path));
    if (stree_count(path) > ELBOW_MAX_PATH_POINTS) return fail_at(w, path, "path", "at most %d path points", ELBOW_MAX_PATH_POINTS);
    int k = 0;
    for (SNode *pn = path->child; pn; pn = pn->next, k++) {
        char key[32], s2[512];
        snprintf(key, sizeof key, "path[%d]", k);
        if (pn->kind != SN_MAP) return fail_at(w, pn, key, "expected a mapping {body, point}, got %s", kind_name(pn));
        push(w, key, s2, sizeof s2);
        PathPointDef *pp = &d->points[d->npoints++];
        schema_defaults(&scene_path_point_schema, pp);
        if (schema_read(w, &scene_path_point_schema, pn, pp)) return w->err->code;
        pop(w, s2);
    }
    return 0;
}

static int read_wraps(Walk *w, const SNode *mn, MuscleDef *d) {
    SNode *wl = take(mn, "wrap");
    if (!wl) return 0;
    if (wl->kind != SN_SEQ) return fail_at(w, wl, "wrap", "expected a list of wrap surfaces, got %s", kind_name(wl));
    if (stree_count(wl) > 2) return fail_at(w, wl, "wrap", "at most %d wrap surfaces per muscle", 2);
    int k = 0;
    for (SNode *c = wl->child; c; c = c->next, k++) {
        char key[32], s2[512];
        snprintf(key, sizeof key, "wrap[%d]", k);
        if (c->kind != SN_MAP) return fail_at(w, c, key, "expected a mapping, got %s", kind_name(c));
        push(w, key, s2, sizeof s2);
        WrapDef *wd = &d->wraps[d->nwraps++];
        schema_defaults(&scene_wrap_schema, wd);
        if (schema_read(w, &scene_wrap_schema, c, wd)) return w->err->code;
        pop(w, s2);
    }
    return 0;
}

/* derived: the unit axis and (e1, e2, axis) right-handed (wrap.c) */
static void derive_wrap(WrapDef *wd) {
    v3_normalize(wd->axis);
    wrap_complete_frame(wd);
}

static int read_muscles(Walk *w, ElbowModel *m, SNode *model) {
    MuscleDef base = model_default_muscle();
    SNode *dn;
    if (get_map(w, model, "muscle_defaults", &dn)) return w->err->code;
    if (dn) {
        char s2[512];
        push(w, "muscle_defaults", s2, sizeof s2);
        w->only_flag = SCHEMA_IN_DEFAULTS;
        int rc = schema_read(w, &scene_muscle_schema, dn, &base);
        w->only_flag = 0;
        if (rc || scene_cross_checks(w, m, &scene_muscle_schema, dn, &base)) return w->err->code;
        pop(w, s2);
    }
    SNode *ms;
    if (get_map(w, model, "muscles", &ms)) return w->err->code;
    if (!ms) return 0;
    int n = stree_count(ms);
    m->muscles = calloc((size_t)n, sizeof *m->muscles);
    if (!m->muscles) return elbow_fail(w->err, ELBOW_EXIT_INTERNAL, "out of memory");
    char saved[512];
    push(w, "muscles", saved, sizeof saved);
    if (check_names(w, ms, "muscle", "muscles", INT_MAX)) return w->err->code;
    for (SNode *c = ms->child; c; c = c->next) {
        MuscleDef *d = &m->muscles[m->nmuscles++];
        *d = base;
        snprintf(d->name, sizeof d->name, "%s", c->key);
        char s2[512];
        push(w, c->key, s2, sizeof s2);
        if (c->kind != SN_MAP) return fail_at(w, c, "", "expected a mapping of muscle keys, got %s", kind_name(c));
        if (schema_read(w, &scene_muscle_schema, c, d)) return w->err->code;
        if (read_path(w, c, d) || read_wraps(w, c, d)) return w->err->code;
        if (scene_cross_checks(w, m, &scene_muscle_schema, c, d)) return w->err->code;
        for (int k = 0; k < d->nwraps; k++) derive_wrap(&d->wraps[k]);
        pop(w, s2);
    }
    pop(w, saved);
    return 0;
}

static int read_loads(Walk *w, ElbowModel *m, SNode *exp) {
    SNode *loads;
    if (get_map(w, exp, "loads", &loads)) return w->err->code;
    if (!loads) return 0;
    char saved[512];
    push(w, "loads", saved, sizeof saved);
    if (check_names(w, loads, "load", "loads", ELBOW_MAX_LOADS)) return w->err->code;
    for (SNode *c = loads->child; c; c = c->next) {
        LoadDef *l = &m->loads[m->nloads++];
        memset(l, 0, sizeof *l);
        snprintf(l->name, sizeof l->name, "%s", c->key);
        schema_defaults(&scene_load_schema, l);
        char s2[512];
        push(w, c->key, s2, sizeof s2);
        if (c->kind != SN_MAP) return fail_at(w, c, "", "expected a mapping of load keys, got %s", kind_name(c));
        if (read_section(w, m, &scene_load_schema, c, l)) return w->err->code;
        SNode *wn = take(c, "weight_kg");
        double wkg = 0;
        if (wn && schema_read_value(w, key_of(&scene_load_schema, "weight_kg"), wn, &wkg)) return w->err->code;
        if (wn) v3_scale(l->force, m->experiment.gravity, wkg); /* gravity is read before the loads */
        SNode *tab = take(c, "table");
        if (l->profile == LOAD_TABLE &&
            read_table(w, tab, c, 4, scene_load_table_columns, "[[t, fx, fy, fz], ...] (s, N, world frame)", &l->ntable, &l->table))
            return w->err->code;
        pop(w, s2);
    }
    pop(w, saved);
    return 0;
}

static int read_stimuli(Walk *w, ElbowModel *m, SNode *exp) {
    SNode *ss;
    if (get_map(w, exp, "stimuli", &ss)) return w->err->code;
    if (!ss) return 0;
    int n = stree_count(ss);
    m->stimuli = calloc((size_t)n, sizeof *m->stimuli);
    if (!m->stimuli) return elbow_fail(w->err, ELBOW_EXIT_INTERNAL, "out of memory");
    char saved[512];
    push(w, "stimuli", saved, sizeof saved);
    if (check_names(w, ss, "stimulus", "stimuli", INT_MAX)) return w->err->code;
    for (SNode *c = ss->child; c; c = c->next) {
        StimulusDef *d = &m->stimuli[m->nstimuli++];
        snprintf(d->name, sizeof d->name, "%s", c->key);
        schema_defaults(&scene_stimulus_schema, d);
        char s2[512];
        push(w, c->key, s2, sizeof s2);
        if (c->kind != SN_MAP) return fail_at(w, c, "", "expected a mapping of stimulus keys, got %s", kind_name(c));
        if (read_section(w, m, &scene_stimulus_schema, c, d)) return w->err->code;
        SNode *tab = take(c, "table");
        if (d->profile == LOAD_TABLE &&
            read_table(w, tab, c, 2, scene_stimulus_table_columns, "[[t, I], ...] (s, nA)", &d->ntable, &d->table))
            return w->err->code;
        pop(w, s2);
    }
    pop(w, saved);
    return 0;
}

static int read_experiment(Walk *w, ElbowModel *m, SNode *root) {
    SNode *e;
    if (get_map(w, root, "experiment", &e)) return w->err->code;
    if (!e) return 0;
    char saved[512];
    push(w, "experiment", saved, sizeof saved);
    if (read_section(w, m, &scene_experiment_schema, e, &m->experiment)) return w->err->code;
    if (read_loads(w, m, e) || read_stimuli(w, m, e)) return w->err->code;
    pop(w, saved);
    return 0;
}

/* output.format: a list of csv | hdf5 | sto (or one of them alone), each at most once */
static int read_output_format(Walk *w, ElbowModel *m, SNode *o) {
    SNode *f = take(o, "format");
    if (!f) return 0;
    const char *expected = "a list of csv, hdf5, sto, e.g. [csv, hdf5]";
    if (f->kind != SN_SEQ && f->kind != SN_SCALAR)
        return fail_at(w, f, "format", "expected %s, got %s", expected, kind_name(f));
    if (f->kind == SN_SEQ && stree_count(f) < 1)
        return fail_at(w, f, "format", "expected %s, got an empty list (a run writes at least one time series)", expected);
    unsigned formats = 0;
    const SNode *first = f->kind == SN_SEQ ? f->child : f;
    int k = 0;
    for (const SNode *c = first; c; c = f->kind == SN_SEQ ? c->next : NULL, k++) {
        char key[32];
        snprintf(key, sizeof key, f->kind == SN_SEQ ? "format[%d]" : "format", k);
        int kind = -1;
        if (c->kind == SN_SCALAR)
            for (int j = 0; j < OUTPUT_FORMAT_COUNT; j++)
                if (!strcmp(c->text, output_format_names[j])) kind = j;
        if (kind < 0)
            return fail_at(w, c, key, "expected one of csv, hdf5, sto, got %s", c->kind == SN_SCALAR ? c->text : kind_name(c));
        if (formats & (1u << kind)) return fail_at(w, c, key, "%s is listed twice", c->text);
#ifndef ELBOW_HAVE_HDF5
        if (kind == OUTPUT_FORMAT_HDF5)
            return fail_at(w, c, key, "hdf5 is not available: this elbowsim was built with ELBOW_WITH_HDF5=OFF");
#endif
        formats |= 1u << kind;
    }
    m->output.formats = formats;
    return 0;
}

static int read_output(Walk *w, ElbowModel *m, SNode *root) {
    SNode *o;
    if (get_map(w, root, "output", &o)) return w->err->code;
    if (!o) return 0;
    char saved[512];
    push(w, "output", saved, sizeof saved);
    if (read_section(w, m, &scene_output_schema, o, &m->output)) return w->err->code;
    if (read_output_format(w, m, o)) return w->err->code;
    pop(w, saved);
    return 0;
}

static int read_render(Walk *w, ElbowModel *m, SNode *root) {
    SNode *n;
    if (get_map(w, root, "render", &n)) return w->err->code;
    if (!n) return 0;
    char saved[512];
    push(w, "render", saved, sizeof saved);
    if (schema_read(w, &scene_render_schema, n, &m->render)) return w->err->code;
    if (stree_get(n, "camera") && !stree_get(n, "view")) m->render.view = VIEW_CUSTOM;
    if (scene_cross_checks(w, m, &scene_render_schema, n, &m->render)) return w->err->code;
    pop(w, saved);
    return 0;
}

/* the YAML text of a sweep value, as `--set key=<text>` parses it back: a scalar as written
 * (quoted ones re-quoted), or a flow list of scalars */
static int sweep_value_text(Walk *w, const SNode *c, const char *key, char *out, size_t cap) {
    size_t n = 0;
    int ok = 1;
    if (c->kind == SN_MAP) return fail_at(w, c, key, "expected a scalar or a list of scalars, got a mapping");
    const SNode *first = c->kind == SN_SEQ ? c->child : c;
    if (c->kind == SN_SEQ && !first) return fail_at(w, c, key, "expected a scalar or a non-empty list of scalars, got []");
    if (c->kind == SN_SEQ) out[n++] = '[';
    for (const SNode *e = first; e && ok; e = c->kind == SN_SEQ ? e->next : NULL) {
        if (e->kind != SN_SCALAR) return fail_at(w, e, key, "expected a scalar or a list of scalars, got a nested %s", kind_name(e));
        if (e != first) {
            if (n + 2 >= cap) { ok = 0; break; }
            out[n++] = ',';
            out[n++] = ' ';
        }
        if (e->quoted) {
            if (n + 1 >= cap) { ok = 0; break; }
            out[n++] = '"';
            for (const char *t = e->text; *t && ok; t++) {
                unsigned char ch = (unsigned char)*t;
                if (ch < 0x20) {
                    if (n + 4 >= cap) ok = 0;
                    else n += (size_t)snprintf(out + n, cap - n, "\\x%02x", ch);
                    continue;
                }
                if (n + 3 >= cap) { ok = 0; break; }
                if (ch == '"' || ch == '\\') out[n++] = '\\';
                out[n++] = (char)ch;
            }
            if (n + 1 >= cap) { ok = 0; break; }
            out[n++] = '"';
        } else {
            size_t len = strlen(e->text);
            if (!len) return fail_at(w, e, key, "expected a value, got an empty scalar");
            if (n + len >= cap) { ok = 0; break; }
            memcpy(out + n, e->text, len);
            n += len;
        }
    }
    if (ok && c->kind == SN_SEQ) {
        if (n + 1 >= cap) ok = 0;
        else out[n++] = ']';
    }
    if (!ok || n >= cap) return fail_at(w, c, key, "value too long (at most %d characters of YAML)", (int)cap - 1);
    out[n] = '\0';
    return 0;
}

/* one swept key: a values list (grid, zip) or a range (random, lhs) */
static int read_sweep_key(Walk *w, SweepKeyDef *k, const char *key, SNode *keynode, SNode *spec, SweepDesignKind design,
                          const char *label) {
    snprintf(k->key, sizeof k->key, "%s", key);
    snprintf(k->values_file, sizeof k->values_file, "%s", spec ? spec->file : keynode->file);
    k->line = keynode->key ? keynode->key_line : keynode->line;
    k->col = keynode->key ? keynode->key_col : keynode->col;
    if (strlen(key) >= sizeof k->key) return fail_at(w, keynode, label, "key too long");
    if (!key[0] || key[0] == '.' || key[strlen(key) - 1] == '.' || strstr(key, ".."))
        return fail_at(w, keynode, label, "expected a dotted scene key such as experiment.loads.weight.weight_kg, got '%.200s'", key);
    if (!strncmp(key, "sweep", 5) && (key[5] == '\0' || key[5] == '.'))
        return fail_at(w, keynode, label, "the sweep cannot vary sweep.* or output.* keys");
    if (!strncmp(key, "output", 6) && (key[6] == '\0' || key[6] == '.'))
        return fail_at(w, keynode, label, "the sweep cannot vary sweep.* or output.* keys");
    SNode *values = spec, *range = NULL, *integer = NULL;
    if (spec && spec->kind == SN_MAP) {
        static const char *const allowed[] = {"values", "range", "integer"};
        for (SNode *c = spec->child; c; c = c->next) {
            int known = 0;
            for (int i = 0; i < 3; i++) known |= !strcmp(c->key, allowed[i]);
            if (!known) {
                const char *sug = stree_suggest(c->key, allowed, 3);
                char sub[600];
                snprintf(sub, sizeof sub, "%s.%s", label, c->key);
                if (sug) return fail_at(w, c, sub, "unknown key (did you mean '%s'?)", sug);
                return fail_at(w, c, sub, "unknown key (expected values, range or integer)");
            }
        }
        values = take(spec, "values");
        range = take(spec, "range");
        integer = take(spec, "integer");
    }
    int sampled = design == SWEEP_RANDOM || design == SWEEP_LHS;
    if (sampled) {
        if (!range)
            return fail_at(w, spec ? spec : keynode, label, "a %s design needs range: [lo, hi] for every key",
                           sweep_design_names[design]);
        if (values) return fail_at(w, values, label, "a %s design samples its range: values are not used", sweep_design_names[design]);
        if (range->kind != SN_SEQ || stree_count(range) != 2)
            return fail_at(w, range, label, "range: expected [lo, hi], got %s", kind_name(range));
        double v[2];
        int i = 0;
        for (SNode *c = range->child; c; c = c->next, i++) {
            char *end = NULL;
            errno = 0;
            v[i] = c->kind == SN_SCALAR && !c->quoted ? strtod(c->text, &end) : NAN;
            if (c->kind != SN_SCALAR || c->quoted || end == c->text || *end || errno == ERANGE || !isfinite(v[i]))
                return fail_at(w, c, label, "range: expected a finite number, got %s", c->kind == SN_SCALAR ? c->text : kind_name(c));
        }
        if (!(v[0] < v[1])) return fail_at(w, range, label, "range: expected lo < hi, got [%.17g, %.17g]", v[0], v[1]);
        k->has_range = 1;
        k->lo = v[0];
        k->hi = v[1];
        if (integer) {
            if (integer->kind != SN_SCALAR || (strcmp(integer->text, "true") && strcmp(integer->text, "false")))
                return fail_at(w, integer, label, "integer: expected true or false");
            k->integer = !strcmp(integer->text, "true");
            if (k->integer && floor(k->hi) < ceil(k->lo))
                return fail_at(w, range, label, "range: holds no whole number, but integer: true");
        }
        return 0;
    }
    if (range) return fail_at(w, range, label, "a %s design lists values: range is for random and lhs designs", sweep_design_names[design]);
    if (integer) return fail_at(w, integer, label, "integer: is for random and lhs designs");
    if (!values || values->kind != SN_SEQ || stree_count(values) < 1 || stree_count(values) > ELBOW_MAX_SWEEP_VALUES)
        return fail_at(w, values ? values : keynode, label, "expected a list of 1 to %d values", ELBOW_MAX_SWEEP_VALUES);
    int nv = stree_count(values);
    k->values = calloc((size_t)nv, sizeof *k->values);
    k->value_line = calloc((size_t)nv, sizeof *k->value_line);
    k->value_col = calloc((size_t)nv, sizeof *k->value_col);
    if (!k->values || !k->value_line || !k->value_col) return elbow_fail(w->err, ELBOW_EXIT_INTERNAL, "out of memory");
    int i = 0;
    for (SNode *c = values->child; c; c = c->next, i++) {
        char vk[600];
        snprintf(vk, sizeof vk, "%s[%d]", label, i);
        if (sweep_value_text(w, c, vk, k->values[i], sizeof k->values[i])) return w->err->code;
        k->value_line[i] = c->line;
        k->value_col[i] = c->col;
        k->nvalues = i + 1;
    }
    return 0;
}

static int read_sweep(Walk *w, ElbowModel *m, SNode *root) {
    SNode *n;
    if (get_map(w, root, "sweep", &n)) return w->err->code;
    if (!n) return 0;
    char saved[512];
    push(w, "sweep", saved, sizeof saved);
    SweepDef *sw = &m->sweep;
    if (read_section(w, m, &scene_sweep_schema, n, sw)) return w->err->code;
    snprintf(sw->file, sizeof sw->file, "%s", n->file);
    sw->line = n->key ? n->key_line : n->line;
    sw->col = n->key ? n->key_col : n->col;
    SNode *key = take(n, "key"), *values = take(n, "values"), *keys = take(n, "keys");
    int sampled = sw->design == SWEEP_RANDOM || sw->design == SWEEP_LHS;
    if (keys && (key || values))
        return fail_at(w, key ? key : values, key ? "key" : "values", "give either key: with values: (one key) or keys:, not both (when an included file gives the other form, set its keys to null here)");
    if (!keys && !key) return fail_at(w, n, "keys", "missing: the swept keys (keys: {scene.key: [values]}, or key: with values:)");
    if (key) {
        if (key->kind != SN_SCALAR) return fail_at(w, key, "key", "expected a dotted scene key, got %s", kind_name(key));
        if (sampled) return fail_at(w, key, "key", "a %s design takes keys: with a range for each", sweep_design_names[sw->design]);
        if (!values) return fail_at(w, key, "values", "missing: the list of values of %.200s", key->text);
        sw->nkeys = 1;
        sw->short_form = 1;
        if (read_sweep_key(w, &sw->keys[0], key->text, key, values, sw->design, "values")) return w->err->code;
    } else {
        if (keys->kind != SN_MAP || !keys->child)
            return fail_at(w, keys, "keys", "expected a mapping of dotted scene keys to their values or range, got %s", kind_name(keys));
        if (stree_count(keys) > ELBOW_MAX_SWEEP_KEYS) return fail_at(w, keys, "keys", "too many keys (at most %d)", ELBOW_MAX_SWEEP_KEYS);
        for (SNode *c = keys->child; c; c = c->next) {
            for (int j = 0; j < sw->nkeys; j++)
                if (!strcmp(sw->keys[j].key, c->key)) return fail_at(w, c, "keys", "key %.200s given twice", c->key);
            char label[600];
            snprintf(label, sizeof label, "keys.%.500s", c->key);
            SweepKeyDef *k = &sw->keys[sw->nkeys++];
            if (read_sweep_key(w, k, c->key, c, c, sw->design, label)) return w->err->code;
        }
    }
    /* a key swept twice through its parent (experiment.gravity and experiment.gravity.x)
     * would make the later one win silently */
    for (int i = 0; i < sw->nkeys; i++)
        for (int j = 0; j < sw->nkeys; j++) {
            size_t li = strlen(sw->keys[i].key);
            if (i != j && !strncmp(sw->keys[i].key, sw->keys[j].key, li) && sw->keys[j].key[li] == '.')
                return fail_at(w, keys, "keys", "%.200s is inside %.200s, which is also swept", sw->keys[j].key, sw->keys[i].key);
        }
    SNode *count = stree_get(n, "count");
    if (sampled && !count) return fail_at(w, n, "count", "missing: a %s design needs count: (the number of runs)", sweep_design_names[sw->design]);
    if (!sampled && count) return fail_at(w, count, "count", "count is for random and lhs designs (a %s design has one run per %s)",
                                          sweep_design_names[sw->design], sw->design == SWEEP_GRID ? "combination" : "value");
    if (!sampled && stree_get(n, "seed")) return fail_at(w, stree_get(n, "seed"), "seed", "seed is for random and lhs designs");
    if (sw->design == SWEEP_ZIP)
        for (int i = 1; i < sw->nkeys; i++)
            if (sw->keys[i].nvalues != sw->keys[0].nvalues)
                return fail_at(w, keys, "keys", "a zip design needs equally long lists: %.200s has %d values, %.200s %d",
                               sw->keys[0].key, sw->keys[0].nvalues, sw->keys[i].key, sw->keys[i].nvalues);
    if (sw->design == SWEEP_GRID) {
        double runs = 1;
        for (int i = 0; i < sw->nkeys; i++) runs *= sw->keys[i].nvalues;
        if (runs > ELBOW_MAX_SWEEP_RUNS)
            return fail_at(w, keys ? keys : values, keys ? "keys" : "values", "the grid has %.0f runs (at most %d)", runs, ELBOW_MAX_SWEEP_RUNS);
    }
    pop(w, saved);
    return 0;
}

int scene_from_tree(SNode *root, const char *scene_path, ElbowModel *m, ElbowError *err) {
    Walk w;
    memset(&w, 0, sizeof w);
    w.err = err;
    w.resolve = resolve_ref;
    w.ctx = m;
    snprintf(m->scene_path, sizeof m->scene_path, "%s", scene_path);
    if (!root || root->kind != SN_MAP)
        return elbow_fail(err, ELBOW_EXIT_SCENE, "%s:1:1: a scene file must be a mapping with model:, experiment:, output:", scene_path);
    if (schema_read(&w, &scene_schema, root, m)) return err->code; /* the top-level keys */
    SNode *model;
    if (get_map(&w, root, "model", &model)) return err->code;
    if (!model)
        return elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: model: missing required key (bodies and elbow; or include: a model file)",
                          root->file, root->line, root->col);
    char saved[512];
    push(&w, "model", saved, sizeof saved);
    if (schema_read(&w, &scene_model_schema, model, m)) return err->code; /* its keys */
    if (read_bodies(&w, m, model) || read_elbow(&w, m, model) || read_neurons(&w, m, model) ||
        read_muscles(&w, m, model))
        return err->code;
    pop(&w, saved);
    /* gravity before loads (weight_kg uses it): read_experiment reads gravity first */
    if (read_experiment(&w, m, root) || read_output(&w, m, root) || read_render(&w, m, root) ||
        read_sweep(&w, m, root))
        return err->code;
    if (scene_cross_checks(&w, m, &scene_schema, root, m)) return err->code;
    if (check_linear_hill_stability(&w, m, root) || check_no_ops(&w, m, root)) return err->code;
    if (!m->output.name[0]) {
        const char *base = strrchr(scene_path, '/');
        base = base ? base + 1 : scene_path;
        snprintf(m->output.name, sizeof m->output.name, "%.*s", (int)strcspn(base, "."), base);
        if (!valid_name(m->output.name)) snprintf(m->output.name, sizeof m->output.name, "run");
    }
    return 0;
}

static const SchemaKey bones_keys[] = {
    {.name = "bodies", .type = SCHEMA_CUSTOM, .unit = "", .flags = SCHEMA_REQUIRED | SCHEMA_NAMED, .sub = &scene_body_schema,
     .help = "the user's bones", .value_type = SCHEMA_CUSTOM},
};
static const SchemaSection bones_schema = {"", bones_keys, 1, "a bones file"};

int scene_load_bodies(const char *path, ElbowModel *m, ElbowError *err) {
    SNode *root = stree_load(path, err);
    if (!root) return err->code ? err->code : ELBOW_EXIT_SCENE;
    Walk w;
    memset(&w, 0, sizeof w);
    w.err = err;
    w.resolve = resolve_ref;
    w.ctx = m;
    snprintf(m->scene_path, sizeof m->scene_path, "%s", path);
    int rc = schema_read(&w, &bones_schema, root, m);
    if (!rc) rc = read_bodies_opt(&w, m, root, 1);
    stree_free(root);
    return rc ? err->code : 0;
}

void scene_print_reference(FILE *f, int markdown) {
    if (markdown) schema_markdown(f, &scene_schema);
    else schema_text(f, &scene_schema);
}

int scene_load(const char *path, const char *const *overrides, int noverrides, ElbowModel *m,
               ElbowError *err) {
    SNode *root = stree_load(path, err);
    if (!root) return err->code ? err->code : ELBOW_EXIT_SCENE;
    for (int i = 0; i < noverrides; i++) {
        if (stree_set(root, overrides[i], err)) {
            stree_free(root);
            return err->code;
        }
    }
    int rc = scene_from_tree(root, path, m, err);
    stree_free(root);
    return rc;
}

/* ------------------------------------------------------------- resolved scene --- */
/* The schema writes every key; what follows decides only what is left out (keys whose
 * presence means something: density vs mass, a profile's table) and writes the lists. */

/* the writer's context: the model, and where its meshes are named (NULL: their real paths) */
typedef struct {
    const ElbowModel *m;
    const char *mesh_dir;
} ResolvedCtx;

static const char *write_ref_name(void *ctx, const SchemaKey *k, int i) {
    const ElbowModel *m = ((const ResolvedCtx *)ctx)->m;
    if (!strcmp(k->unit, "body")) return i < m->nbodies ? m->bodies[i].name : NULL;
    return i < m->nneurons ? m->neurons[i].name : NULL;
}

static int write_omit(void *ctx, const SchemaSection *s, const SchemaKey *k, const void *obj) {
    const ElbowModel *m = ((const ResolvedCtx *)ctx)->m;
    const char *n = k->name;
    if (s == &scene_schema) return !strcmp(n, "sweep"); /* the resolved scene is one run */
    if (s == &scene_model_schema) {
        if (!strcmp(n, "muscle_defaults")) return 1; /* folded into every muscle */
        if (!strcmp(n, "neurons")) return m->nneurons == 0;
        if (!strcmp(n, "muscles")) return m->nmuscles == 0;
        return 0;
    }
    if (s == &scene_body_schema) {
        const BodyDef *b = obj;
        if (!strcmp(n, "mesh")) return !b->mesh_path[0];
        if (!strcmp(n, "landmarks")) return b->nlandmarks == 0;
        if (!strcmp(n, "density")) return b->mass_source != MASS_FROM_DENSITY;
        if (!strcmp(n, "mass")) return b->mass_source == MASS_FROM_DENSITY;
        if (!strcmp(n, "com") || !strcmp(n, "inertia")) return b->mass_source != MASS_EXPLICIT;
        if (!strcmp(n, "mass_from")) return b->mass_source == MASS_EXPLICIT;
        return 0;
    }
    if (s == &scene_muscle_schema) {
        const MuscleDef *d = obj;
        if (!strcmp(n, "excitation"))
            return !(d->neuron < 0 && muscle_law_class(d->law)->drive == MUSCLE_DRIVE_EXCITATION);
        if (!strcmp(n, "wrap")) return d->nwraps == 0;
        return 0;
    }
    if (s == &scene_wrap_schema) return !strcmp(n, "side") && ((const WrapDef *)obj)->kind != WRAP_CYLINDER;
    if (s == &scene_experiment_schema) {
        const ExperimentDef *x = obj;
        if (!strcmp(n, "lock")) return !x->lock_flexion && !x->lock_pronation;
        if (!strcmp(n, "loads")) return m->nloads == 0;
        if (!strcmp(n, "stimuli")) return m->nstimuli == 0;
        return 0;
    }
    if (s == &scene_load_schema || s == &scene_stimulus_schema) {
        int load = s == &scene_load_schema;
        LoadProfile p = load ? ((const LoadDef *)obj)->profile : ((const StimulusDef *)obj)->profile;
        double end = load ? ((const LoadDef *)obj)->end : ((const StimulusDef *)obj)->end;
        if (!strcmp(n, "weight_kg")) return 1; /* written as the force it gave */
        if (!strcmp(n, "end")) return !isfinite(end);
        if (!strcmp(n, "ramp_time")) return p != LOAD_RAMP;
        if (!strcmp(n, "table")) return p != LOAD_TABLE;
        if (!strcmp(n, "force") || !strcmp(n, "amplitude_nA")) return p == LOAD_TABLE;
        return 0;
    }
    return 0;
}

static void write_row(FILE *f, const double *v, int n, int indent) {
    char t[40];
    fprintf(f, "%*s- [", indent, "");
    for (int i = 0; i < n; i++) {
        schema_format_double(v[i], t, sizeof t);
        fprintf(f, "%s%s", i ? ", " : "", t);
    }
    fputs("]\n", f);
}

static int write_custom(void *ctx, FILE *f, const SchemaSection *s, const SchemaKey *k, const void *obj, int indent);

static const SchemaWriter *resolved_writer(const ResolvedCtx *rc, SchemaWriter *wr) {
    wr->ctx = (void *)rc;
    wr->ref_name = write_ref_name;
    wr->omit = write_omit;
    wr->custom = write_custom;
    return wr;
}

/* a mapping of named objects: "name": then its keys (each struct starts with its name) */
_Static_assert(offsetof(BodyDef, name) == 0 && offsetof(NeuronDef, name) == 0 && offsetof(MuscleDef, name) == 0 &&
                   offsetof(LoadDef, name) == 0 && offsetof(StimulusDef, name) == 0,
               "named scene objects start with their name");
static int write_named(FILE *f, const SchemaSection *s, const void *first, size_t size, int n, int indent,
                       const SchemaWriter *wr) {
    fputc('\n', f);
    for (int i = 0; i < n; i++) {
        const void *obj = (const char *)first + (size_t)i * size;
        fprintf(f, "%*s", indent, "");
        schema_write_string(f, (const char *)obj);
        fputs(":\n", f);
        if (schema_write(f, s, obj, indent + 2, 0, wr)) return -1;
    }
    return 0;
}

static int write_custom(void *ctx, FILE *f, const SchemaSection *s, const SchemaKey *k, const void *obj, int indent) {
    const ResolvedCtx *rc = ctx;
    const ElbowModel *m = rc->m;
    SchemaWriter wr;
    resolved_writer(rc, &wr);
    const char *n = k->name;
    if (s == &scene_schema) {
        fputc('\n', f);
        if (!strcmp(n, "model")) return schema_write(f, &scene_model_schema, m, indent + 2, 0, &wr);
        if (!strcmp(n, "experiment")) return schema_write(f, &scene_experiment_schema, &m->experiment, indent + 2, 0, &wr);
        if (!strcmp(n, "output")) return schema_write(f, &scene_output_schema, &m->output, indent + 2, 0, &wr);
        if (!strcmp(n, "render")) return schema_write(f, &scene_render_schema, &m->render, indent + 2, 0, &wr);
        return 0;
    }
    if (s == &scene_output_schema) { /* format: the list of names */
        fputs(" [", f);
        for (int k = 0, first = 1; k < OUTPUT_FORMAT_COUNT; k++)
            if (m->output.formats & OUTPUT_FORMAT_BIT(k)) {
                fprintf(f, "%s%s", first ? "" : ", ", output_format_names[k]);
                first = 0;
            }
        fputs("]\n", f);
        return 0;
    }
    if (s == &scene_model_schema) {
        if (!strcmp(n, "bodies"))
            return write_named(f, &scene_body_schema, m->bodies, sizeof m->bodies[0], m->nbodies, indent + 2, &wr);
        if (!strcmp(n, "neurons"))
            return write_named(f, &scene_neuron_schema, m->neurons, sizeof m->neurons[0], m->nneurons, indent + 2, &wr);
        if (!strcmp(n, "muscles"))
            return write_named(f, &scene_muscle_schema, m->muscles, sizeof m->muscles[0], m->nmuscles, indent + 2, &wr);
        fputc('\n', f);
        return schema_write(f, &scene_elbow_schema, &m->elbow, indent + 2, 0, &wr);
    }
    if (s == &scene_experiment_schema) {
        if (!strcmp(n, "loads")) return write_named(f, &scene_load_schema, m->loads, sizeof m->loads[0], m->nloads, indent + 2, &wr);
        return write_named(f, &scene_stimulus_schema, m->stimuli, sizeof m->stimuli[0], m->nstimuli, indent + 2, &wr);
    }
    if (s == &scene_body_schema && !strcmp(n, "landmarks")) { /* inline, as the mesh file's numbers */
        const BodyDef *b = obj;
        fputc('\n', f);
        for (int i = 0; i < b->nlandmarks; i++) {
            fprintf(f, "%*s%s: [", indent + 2, "", b->landmarks[i].name);
            for (int c = 0; c < 3; c++) {
                char t[40];
                schema_format_double(b->landmarks[i].file_point[c], t, sizeof t);
                fprintf(f, "%s%s", c ? ", " : "", t);
            }
            fputs("]\n", f);
        }
        return 0;
    }
    if (s == &scene_body_schema) { /* mesh */
        char real[PATH_MAX];
        const BodyDef *b = obj;
        fputc(' ', f);
        if (rc->mesh_dir) {
            char name[ELBOW_NAME_MAX + 32];
            scene_resolved_mesh_name(b, name, sizeof name);
            snprintf(real, sizeof real, "%s/%s", rc->mesh_dir, name);
            schema_write_string(f, real);
        } else schema_write_string(f, realpath(b->mesh_path, real) ? real : b->mesh_path);
        fputc('\n', f);
        return 0;
    }
    if (s == &scene_elbow_schema) { /* humerus_rotation_deg: back to body-fixed XYZ angles, R = Rx Ry Rz */
        const double *R = m->elbow.humerus_rotation;
        double ry = asin(fmax(-1.0, fmin(1.0, R[2])));
        double rx = atan2(-R[5], R[8]), rz = atan2(-R[1], R[0]);
        double rot[3] = {RAD2DEG(rx), RAD2DEG(ry), RAD2DEG(rz)};
        char t[40];
        fputs(" [", f);
        for (int i = 0; i < 3; i++) {
            schema_format_double(rot[i], t, sizeof t);
            fprintf(f, "%s%s", i ? ", " : "", t);
        }
        fputs("]\n", f);
        return 0;
    }
    if (s == &scene_muscle_schema) {
        const MuscleDef *d = obj;
        fputc('\n', f);
        if (!strcmp(n, "path")) {
            for (int i = 0; i < d->npoints; i++)
                if (schema_write(f, &scene_path_point_schema, &d->points[i], indent + 4, 1, &wr)) return -1;
        } else {
            for (int i = 0; i < d->nwraps; i++)
                if (schema_write(f, &scene_wrap_schema, &d->wraps[i], indent + 4, 1, &wr)) return -1;
        }
        return 0;
    }
    if (s == &scene_load_schema) {
        const LoadDef *l = obj;
        fputc('\n', f);
        for (int r = 0; r < l->ntable; r++) write_row(f, &l->table[r * 4], 4, indent + 2);
        return 0;
    }
    if (s == &scene_stimulus_schema) {
        const StimulusDef *st = obj;
        fputc('\n', f);
        for (int r = 0; r < st->ntable; r++) write_row(f, &st->table[r * 2], 2, indent + 2);
        return 0;
    }
    fputc('\n', f);
    return 0;
}

void scene_resolved_mesh_name(const BodyDef *b, char *out, size_t cap) {
    const char *slash = strrchr(b->mesh_path, '/');
    const char *dot = strrchr(slash ? slash + 1 : b->mesh_path, '.');
    /* the extension as it was (assimp picks the format by it); body names are plain names */
    snprintf(out, cap, "%s%.16s", b->name, dot ? dot : "");
}

int scene_write_resolved_in(const ElbowModel *m, const char *mesh_dir, FILE *f) {
    fputs("# fully resolved scene written by elbowsim " ELBOW_VERSION " from ", f);
    for (const char *p = m->scene_path; *p; p++) fputc(*p == '\n' || *p == '\r' ? ' ' : *p, f);
    if (mesh_dir)
        fprintf(f, "\n# every key with its value in effect; the meshes are copies in %s/ next to this file\n", mesh_dir);
    else fputs("\n# every key with its value in effect; mesh paths as resolved\n", f);
    ResolvedCtx rc = {m, mesh_dir};
    SchemaWriter wr;
    if (schema_write(f, &scene_schema, m, 0, 0, resolved_writer(&rc, &wr))) return -1;
    return ferror(f) ? -1 : 0;
}

int scene_write_resolved(const ElbowModel *m, FILE *f) { return scene_write_resolved_in(m, NULL, f); }
