/* The schema machinery (src/schema.c) on a small table of every key type, and the scene
 * tables (src/scene_schema.c) end to end: defaults, bounds, enums, did-you-mean, messages with
 * file:line:col, the resolved-scene writer read back field by field, string quoting. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "render.h"
#include "scene.h"
#include "scene_schema.h"
#include "schema.h"
#include "schema_read.h"
#include "stree.h"
#include "test.h"
#include "vec3.h"

/* ------------------------------------------------------------ a test table --- */

typedef struct {
    double a;
} Sub;

typedef struct {
    double x;        /* (0, 10] m */
    int n;           /* [1, 5] */
    int flag;
    double v[3];     /* [-1, 1] */
    int e;           /* alpha, beta, gamma */
    char s[16];
    int ref;         /* a "thing" */
    double deg;      /* [-180, 180) deg, stored in rad */
    double mv;       /* mV, stored in V */
    Sub sub;
    int sub_set;
    double req;      /* required, any finite value */
} T;

static const char *const greek[] = {"alpha", "beta", "gamma"};
static const SchemaKey sub_keys[] = {
    {.name = "a", .type = SCHEMA_NUMBER, .offset = offsetof(Sub, a), .unit = "", .lo = 0, .hi = 1, .flags = SCHEMA_REQUIRED, .help = "the a"},
};
static const SchemaSection sub_section = {"t.sub", sub_keys, 1, "a nested section"};
static const SchemaKey t_keys[] = {
    {.name = "x", .type = SCHEMA_NUMBER, .offset = offsetof(T, x), .unit = "m", .def = {2}, .lo = 0, .hi = 10, .flags = SCHEMA_LO_OPEN, .help = "x"},
    {.name = "n", .type = SCHEMA_INT, .offset = offsetof(T, n), .unit = "", .def = {3}, .lo = 1, .hi = 5, .help = "n"},
    {.name = "flag", .type = SCHEMA_BOOL, .offset = offsetof(T, flag), .def = {1}, .help = "flag"},
    {.name = "v", .type = SCHEMA_VEC, .offset = offsetof(T, v), .count = 3, .unit = "m", .def = {0.5, 0, -0.5}, .lo = -1, .hi = 1, .help = "v"},
    {.name = "e", .type = SCHEMA_ENUM, .offset = offsetof(T, e), .def = {1}, .values = greek, .nvalues = 3, .help = "e"},
    {.name = "s", .type = SCHEMA_STRING, .offset = offsetof(T, s), .count = 16, .def_text = "abc", .help = "s"},
    {.name = "ref", .type = SCHEMA_REF, .offset = offsetof(T, ref), .unit = "thing", .def = {-1}, .help = "ref"},
    {.name = "deg", .type = SCHEMA_NUMBER, .offset = offsetof(T, deg), .unit = "deg", .scale = ELBOW_PI / 180.0, .def = {90}, .lo = -180, .hi = 180, .flags = SCHEMA_HI_OPEN, .help = "deg"},
    {.name = "mv", .type = SCHEMA_NUMBER, .offset = offsetof(T, mv), .unit = "mV", .scale = 0.001, .def = {-40}, .lo = -1000, .hi = 1000, .help = "mv"},
    {.name = "sub", .type = SCHEMA_SECTION, .offset = offsetof(T, sub), .sub = &sub_section, .flags = SCHEMA_SET_FLAG, .set_offset = offsetof(T, sub_set), .help = "sub"},
    {.name = "req", .type = SCHEMA_NUMBER, .offset = offsetof(T, req), .unit = "", .flags = SCHEMA_REQUIRED | SCHEMA_NO_RANGE, .help = "the required one"},
};
static const SchemaSection t_section = {"t", t_keys, (int)(sizeof t_keys / sizeof t_keys[0]), "the test section"};

static const char *const things[] = {"one", "two"};
static int resolve_thing(SchemaWalk *w, const SchemaKey *k, const SNode *n, int *out) {
    for (int i = 0; i < 2; i++)
        if (!strcmp(n->text, things[i])) {
            *out = i;
            return 0;
        }
    return schema_fail_at(w, n, k->name, "unknown thing '%s'", n->text);
}

/* reads YAML text `yaml` (a mapping under key t) into *t; 0 or the error code, message in err */
static int read_t(const char *yaml, T *t, ElbowError *err) {
    memset(err, 0, sizeof *err);
    memset(t, 0, sizeof *t);
    schema_defaults(&t_section, t);
    SNode *root = stree_load_string("t.yaml", yaml, strlen(yaml), err);
    if (!root) return err->code;
    SchemaWalk w;
    memset(&w, 0, sizeof w);
    w.err = err;
    w.resolve = resolve_thing;
    SNode *n = stree_get(root, "t");
    int rc = n ? 0 : elbow_fail(err, ELBOW_EXIT_SCENE, "no t");
    if (!rc) {
        char saved[512];
        schema_push(&w, "t", saved, sizeof saved);
        rc = schema_read(&w, &t_section, n, t);
    }
    stree_free(root);
    return rc;
}

/* fails (prints) unless reading yaml fails with a message containing `frag` */
static int rejects(const char *yaml, const char *frag) {
    T t;
    ElbowError err;
    int rc = read_t(yaml, &t, &err);
    if (rc != ELBOW_EXIT_SCENE || !strstr(err.msg, frag)) {
        fprintf(stderr, "  yaml '%s': rc %d, message '%s', wanted '%s'\n", yaml, rc, err.msg, frag);
        return 0;
    }
    return 1;
}

static int accepts(const char *yaml, T *t) {
    ElbowError err;
    int rc = read_t(yaml, t, &err);
    if (rc) fprintf(stderr, "  yaml '%s': rc %d, message '%s'\n", yaml, rc, err.msg);
    return rc == 0;
}

static int test_defaults_filled(void) {
    T t;
    memset(&t, 0x55, sizeof t);
    schema_defaults(&t_section, &t);
    ENSURE(t.x == 2 && t.n == 3 && t.flag == 1 && t.e == 1 && t.ref == -1 && t.sub_set == 0);
    ENSURE(t.v[0] == 0.5 && t.v[1] == 0 && t.v[2] == -0.5);
    ENSURE(!strcmp(t.s, "abc"));
    ENSURE(t.deg == DEG2RAD(90.0)); /* x scale, exactly as DEG2RAD */
    ENSURE(t.mv == -0.040);         /* mV -> V exactly rounded */
    /* absent keys keep their defaults */
    ENSURE(accepts("t: {req: 0}", &t));
    ENSURE(t.x == 2 && t.n == 3 && t.flag == 1 && t.e == 1 && !strcmp(t.s, "abc") && t.sub_set == 0);
    return 0;
}

static int test_every_type_reads(void) {
    T t;
    ENSURE(accepts("t: {x: 10, n: 5, flag: false, v: [1, -1, 0.25], e: gamma, s: \"hello\", ref: two,\n"
                   "    deg: -180, mv: -37.5, sub: {a: 0.5}, req: -1e300}",
                   &t));
    ENSURE(t.x == 10 && t.n == 5 && t.flag == 0 && t.e == 2 && t.ref == 1 && t.sub_set == 1);
    ENSURE(t.v[0] == 1 && t.v[1] == -1 && t.v[2] == 0.25);
    ENSURE(!strcmp(t.s, "hello"));
    ENSURE(t.deg == DEG2RAD(-180.0));
    ENSURE(t.mv == -37.5 / 1000);
    ENSURE(t.sub.a == 0.5 && t.req == -1e300);
    ENSURE(accepts("t: {flag: yes, req: 1}", &t) && t.flag == 1);
    return 0;
}

static int test_types_rejected(void) {
    ENSURE(rejects("t: {x: abc, req: 0}", "t.yaml:1:8: t.x: expected a number in (0, 10] m, got \"abc\""));
    ENSURE(rejects("t: {x: \"5\", req: 0}", "t.x: expected a number in (0, 10] m, got a string"));
    ENSURE(rejects("t: {x: [5], req: 0}", "t.x: expected a number in (0, 10] m, got a list"));
    ENSURE(rejects("t: {x: .inf, req: 0}", "got the non-finite value \".inf\""));
    ENSURE(rejects("t: {x: .nan, req: 0}", "got the non-finite value \".nan\""));
    ENSURE(rejects("t: {n: 2.5, req: 0}", "t.n: expected a whole number, got 2.5"));
    ENSURE(rejects("t: {flag: maybe, req: 0}", "t.flag: expected true or false, got maybe"));
    ENSURE(rejects("t: {v: [0, 0], req: 0}", "t.v: expected a list of 3 numbers in m, e.g. [0, 0, 0], got a list of another length"));
    ENSURE(rejects("t: {v: [0, 2, 0], req: 0}", "t.v[1]: expected a number in [-1, 1] m, got 2 (out of range)"));
    ENSURE(rejects("t: {s: [a], req: 0}", "t.s: expected a non-empty string, got a list"));
    ENSURE(rejects("t: {s: \"0123456789abcdefXYZ\", req: 0}", "t.s: string too long"));
    ENSURE(rejects("t: {ref: three, req: 0}", "t.ref: unknown thing 'three'"));
    ENSURE(rejects("t: {sub: 3, req: 0}", "t.sub: expected a mapping of keys, got a scalar"));
    ENSURE(rejects("t: {sub: {}, req: 0}", "t.sub.a: missing required key: the a"));
    ENSURE(rejects("t: {x: 1}", "t.yaml:1:4: t.req: missing required key: the required one"));
    return 0;
}

static int test_range_bounds(void) {
    T t;
    /* (0, 10]: 0 excluded, 10 included */
    ENSURE(rejects("t: {x: 0, req: 0}", "t.x: expected a number in (0, 10] m, got 0 (out of range)"));
    ENSURE(accepts("t: {x: 1e-300, req: 0}", &t) && t.x == 1e-300);
    ENSURE(accepts("t: {x: 10, req: 0}", &t) && t.x == 10);
    /* enough digits to see why: not "10" */
    ENSURE(rejects("t: {x: 10.000000001, req: 0}", "got 10.000000001 (out of range)"));
    ENSURE(rejects("t: {x: 1000001, req: 0}", "got 1000001 (out of range)"));
    /* [1, 5] closed both ends */
    ENSURE(accepts("t: {n: 1, req: 0}", &t) && t.n == 1);
    ENSURE(accepts("t: {n: 5, req: 0}", &t) && t.n == 5);
    ENSURE(rejects("t: {n: 0, req: 0}", "t.n: expected a number in [1, 5], got 0 (out of range)"));
    ENSURE(rejects("t: {n: 6, req: 0}", "got 6 (out of range)"));
    /* [-180, 180): the range is in file units (deg) */
    ENSURE(accepts("t: {deg: -180, req: 0}", &t));
    ENSURE(rejects("t: {deg: 180, req: 0}", "t.deg: expected a number in [-180, 180) deg, got 180 (out of range)"));
    /* SCHEMA_NO_RANGE: any finite value */
    ENSURE(accepts("t: {req: -1.5e308}", &t) && t.req == -1.5e308);
    return 0;
}

static int test_enum_and_unknown_key(void) {
    T t;
    ENSURE(accepts("t: {e: alpha, req: 0}", &t) && t.e == 0);
    ENSURE(rejects("t: {e: gama, req: 0}", "t.e: expected one of alpha, beta, gamma, got \"gama\" (did you mean 'gamma'?)"));
    ENSURE(rejects("t: {e: omega, req: 0}", "t.e: expected one of alpha, beta, gamma, got \"omega\""));
    ENSURE(rejects("t: {e: [alpha], req: 0}", "expected one of alpha, beta, gamma, got a list"));
    ENSURE(rejects("t:\n  req: 0\n  flg: true\n", "t.yaml:3:3: t.flg: unknown key 'flg' (did you mean 'flag'?); expected one of: x, n, flag"));
    ENSURE(rejects("t: {zzzzzzzz: 1, req: 0}", "t.zzzzzzzz: unknown key 'zzzzzzzz'; expected one of:"));
    return 0;
}

static const char *thing_name(void *ctx, const SchemaKey *k, int i) {
    (void)ctx;
    (void)k;
    return things[i];
}

static int test_writer_round_trip(void) {
    T t, u;
    memset(&t, 0, sizeof t);
    schema_defaults(&t_section, &t);
    t.x = 1.0 / 3.0;
    t.n = 4;
    t.flag = 0;
    v3_set(t.v, 0.1, -0.7, 1e-9);
    t.e = 2;
    snprintf(t.s, sizeof t.s, "a \"b\"\\c");
    t.ref = 1;
    SchemaWriter wr = {0};
    wr.ref_name = thing_name;
    t.deg = DEG2RAD(33.3);
    t.mv = -37.7 / 1000;
    t.sub_set = 1;
    t.sub.a = 0.3;
    t.req = -123456789.123;
    for (int pass = 0; pass < 2; pass++) {
        char *buf = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&buf, &len);
        ENSURE(f);
        fputs("t:\n", f);
        ENSURE(schema_write(f, &t_section, &t, 2, 0, &wr) == 0);
        fclose(f);
        ElbowError err;
        int rc = read_t(buf, &u, &err);
        if (rc) fprintf(stderr, "  %s\n  %s\n", err.msg, buf);
        free(buf);
        ENSURE(rc == 0);
        /* field by field, bit for bit */
        ENSURE(u.x == t.x && u.n == t.n && u.flag == t.flag && u.e == t.e && u.ref == t.ref);
        ENSURE(memcmp(u.v, t.v, sizeof t.v) == 0);
        ENSURE(!strcmp(u.s, t.s));
        ENSURE(u.deg == t.deg && u.mv == t.mv && u.req == t.req);
        ENSURE(u.sub_set == t.sub_set && u.sub.a == (t.sub_set ? t.sub.a : 0));
        t.ref = -1;    /* second pass: no reference (left out), */
        t.sub_set = 0; /* and the unset section is left out */
    }
    return 0;
}

/* strings with quotes, backslashes, line breaks, control characters and unicode survive a
 * write -> parse round trip */
static int test_string_quoting(void) {
    static const char *const awkward[] = {
        "plain", "with \"double\" quotes", "it's", "back\\slash\\", "new\nline", "tab\there", "cr\rhere",
        "bell\x07" "ctl\x01\x1f", "del\x7f", "# not a comment", "key: value", "- dash", "true", "null", "~",
        "  leading and trailing  ", "micro \xc2\xb5m, caf\xc3\xa9", "line\xe2\x80\xa8sep\xe2\x80\xa9para",
        "nel\xc2\x85", "\xef\xbb\xbf" "bom", "{[&*!|>'%@`]}", "",
    };
    for (size_t i = 0; i < sizeof awkward / sizeof awkward[0]; i++) {
        char *buf = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&buf, &len);
        ENSURE(f);
        fputs("s: ", f);
        schema_write_string(f, awkward[i]);
        fputs("\n", f);
        fclose(f);
        ElbowError err = {0};
        SNode *root = stree_load_string("q.yaml", buf, len, &err);
        if (!root) fprintf(stderr, "  string %zu: '%s' did not parse: %s\n", i, buf, err.msg);
        ENSURE(root);
        SNode *s = stree_get(root, "s");
        ENSURE(s && s->kind == SN_SCALAR && s->quoted);
        if (strcmp(s->text, awkward[i])) fprintf(stderr, "  string %zu: wrote %s read back '%s'\n", i, buf, s->text);
        ENSURE(!strcmp(s->text, awkward[i]));
        /* one line: no raw line break in the output */
        ENSURE(strchr(buf, '\n') == buf + len - 1);
        stree_free(root);
        free(buf);
    }
    return 0;
}

static int test_format_double(void) {
    char t[40];
    const double v[] = {0, -0.0, 1, -40, 1000001, 0.1, 1.0 / 3, 1e-6, 1e-300, 6.02e23, -1e300, 0.013, 145.0 * (ELBOW_PI / 180)};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        schema_format_double(v[i], t, sizeof t);
        ENSURE(strtod(t, NULL) == v[i]);
        ENSURE(signbit(strtod(t, NULL)) == signbit(v[i]));
    }
    schema_format_double(1000001, t, sizeof t);
    ENSURE(!strcmp(t, "1000001"));
    schema_format_double(0.1, t, sizeof t);
    ENSURE(!strcmp(t, "0.1"));
    schema_format_double(-100, t, sizeof t);
    ENSURE(!strcmp(t, "-100"));
    return 0;
}

/* file <-> stored: deg -> rad is x DEG2RAD's constant, mV -> V a division by 1000; the file
 * value written for a stored one converts back to it exactly, and is the shortest such text */
static int test_unit_conversion(void) {
    const SchemaKey *deg = &t_keys[7], *mv = &t_keys[8];
    ENSURE(schema_to_stored(deg, 145) == DEG2RAD(145.0) && schema_to_file(deg, DEG2RAD(145.0)) == 145);
    ENSURE(schema_to_stored(mv, -37.7) == -37.7 / 1000 && schema_to_file(mv, -37.7 / 1000) == -37.7);
    /* a stored value that came from a file (an image of the conversion) gets a file value back
     * that converts to exactly it, and that is not longer than the one the file gave */
    unsigned seed = 12345;
    int n = 20000, exact = 0, not_longer = 0;
    for (int i = 0; i < n; i++) {
        seed = seed * 1103515245u + 12345u;
        double f = floor(((double)(seed >> 8) / (1 << 24) - 0.5) * 3.6e6) / 1e4; /* e.g. -123.4567 */
        if (i % 4 == 0) f = ((double)(seed >> 8) / (1 << 24) - 0.5) * 360.0;  /* and full-length values */
        const SchemaKey *k = (i & 1) ? deg : mv;
        double x = schema_to_stored(k, f), g = schema_to_file(k, x);
        char tf[40], tg[40];
        schema_format_double(f, tf, sizeof tf);
        schema_format_double(g, tg, sizeof tg);
        exact += schema_to_stored(k, g) == x;
        not_longer += strlen(tg) <= strlen(tf);
    }
    if (exact != n || not_longer != n) fprintf(stderr, "  of %d: %d exact, %d not longer\n", n, exact, not_longer);
    ENSURE(exact == n && not_longer == n);
    return 0;
}

static int test_check_struct(void) {
    T t;
    memset(&t, 0, sizeof t);
    schema_defaults(&t_section, &t);
    ElbowError err = {0};
    ENSURE(schema_check_struct(&t_section, &t, "t", &err) == 0);
    t.x = 0;
    ENSURE(schema_check_struct(&t_section, &t, "t", &err) == ELBOW_EXIT_SCENE);
    ENSURE(!strcmp(err.msg, "t.x: expected a number in (0, 10] m, got 0"));
    t.x = 1;
    t.v[2] = NAN;
    memset(&err, 0, sizeof err);
    ENSURE(schema_check_struct(&t_section, &t, "t", &err) == ELBOW_EXIT_SCENE);
    if (!strstr(err.msg, "t.v[2]:")) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(strstr(err.msg, "t.v[2]:"));
    t.v[2] = 0;
    t.e = 3;
    memset(&err, 0, sizeof err);
    ENSURE(schema_check_struct(&t_section, &t, "t", &err) == ELBOW_EXIT_SCENE && strstr(err.msg, "t.e: expected one of alpha"));
    return 0;
}

/* ------------------------------------------------------------ scene tables --- */

static int same_fields(const SchemaSection *s, const void *a, const void *b, const char *what);

/* every enum key of every section uses one of model.h's name arrays (no copies) */
static int enum_arrays_are_shared(const SchemaSection *s) {
    const char *const *shared[] = {humeroulnar_names, load_profile_names, muscle_law_names, coordinate_names,
                                   camera_view_names, wrap_kind_names, hill_flv_tendon_names,
                                   mesh_coordinates_names, mass_mesh_names, framing_names, sweep_design_names};
    for (int i = 0; i < s->nkeys; i++) {
        const SchemaKey *k = &s->keys[i];
        if (k->type == SCHEMA_ENUM) {
            int ok = 0;
            for (int j = 0; j < (int)(sizeof shared / sizeof shared[0]); j++) ok |= k->values == shared[j];
            if (!ok) fprintf(stderr, "  %s.%s: its own enum array\n", s->name, k->name);
            if (!ok) return 0;
        }
        if (k->sub && !enum_arrays_are_shared(k->sub)) return 0;
    }
    return 1;
}

static int test_scene_tables(void) {
    ENSURE(enum_arrays_are_shared(&scene_schema));
    /* the laws' keyed defaults are the laws' own defaults */
    MuscleDef d = model_default_muscle();
    LinearHillParams lh = linear_hill_default_params();
    HillFlvParams hf = hill_flv_default_params();
    ENSURE(same_fields(&linear_hill_params_schema, &d.linear_hill, &lh, "linear_hill"));
    ENSURE(same_fields(&hill_flv_params_schema, &d.hill_flv, &hf, "hill_flv"));
    NeuronDef nd;
    memset(&nd, 0, sizeof nd);
    NeuronParams np = neuron_default_params();
    nd.params = np;
    schema_defaults(&scene_neuron_schema, &nd);
    ENSURE(nd.params.rest_potential_mV == np.rest_potential_mV && nd.params.time_constant_ms == np.time_constant_ms &&
           nd.params.relative_size == np.relative_size && nd.params.threshold_mV == np.threshold_mV);
    /* the defaults pass their own checks */
    ElbowModel *m = calloc(1, sizeof *m);
    ENSURE(m);
    model_init(m);
    ElbowError err = {0};
    ENSURE(render_check_def(&m->render, &err) == 0);
    ENSURE(m->render.fov_deg == 35 && m->render.view == VIEW_SIDE && m->experiment.erp == 0.8);
    ENSURE(m->elbow.flexion_max == DEG2RAD(145.0) && m->bodies[3].placement.scale == 1 && m->bodies[0].weld_to == -1);
#ifndef ELBOW_TEST_NO_RENDER /* a build without rendering accepts any RenderDef: frames exit 8 there */
    m->render.fov_deg = 170; /* what render_create used to refuse while `check` said valid */
    ENSURE(render_check_def(&m->render, &err) == ELBOW_EXIT_SCENE && strstr(err.msg, "render.fov_deg"));
#endif
    free(m);
    return 0;
}

/* `--set render.fov_deg=170`: refused by the reader, with the position, as render refuses it */
static int test_render_keys_checked_on_read(void) {
    static const char *const sets[] = {"render.fov_deg=170", "render.fov_deg=1", "render.distance=-1",
                                       "render.camera={eye: [0, 0, 1], target: [0, 0, 0], up: [0, 0, 1e-3]}"};
    static const char *const frags[] = {"--set render.fov_deg=170:1:", "render.fov_deg: expected a number in (1, 170) deg, got 1",
                                        "render.distance: expected", "render.camera.up: the camera up vector must not be parallel"};
    for (int i = 0; i < 4; i++) {
        ElbowModel *m = calloc(1, sizeof *m);
        ENSURE(m);
        model_init(m);
        ElbowError err = {0};
        const char *o = sets[i];
        int rc = scene_load("tests/scenes/bare_model.yaml", &o, 1, m, &err);
        if (rc != ELBOW_EXIT_SCENE || !strstr(err.msg, frags[i])) fprintf(stderr, "  %s: rc %d '%s'\n", sets[i], rc, err.msg);
        ENSURE(rc == ELBOW_EXIT_SCENE && strstr(err.msg, frags[i]));
        model_free(m);
        free(m);
    }
    return 0;
}

/* every keyed field of two objects of section s equal (doubles: bit for bit, -0 == 0) */
static int same_fields(const SchemaSection *s, const void *a, const void *b, const char *what) {
    for (int i = 0; i < s->nkeys; i++) {
        const SchemaKey *k = &s->keys[i];
        const char *pa = (const char *)a + k->offset, *pb = (const char *)b + k->offset;
        int ok = 1;
        switch (k->type) {
        case SCHEMA_NUMBER: ok = *(const double *)pa == *(const double *)pb || (isnan(*(const double *)pa) && isnan(*(const double *)pb)); break;
        case SCHEMA_VEC:
            for (int c = 0; c < k->count; c++) ok &= ((const double *)pa)[c] == ((const double *)pb)[c];
            break;
        case SCHEMA_INT:
        case SCHEMA_BOOL:
        case SCHEMA_ENUM:
        case SCHEMA_REF: ok = *(const int *)pa == *(const int *)pb; break;
        case SCHEMA_STRING: ok = !strcmp(pa, pb); break;
        case SCHEMA_SECTION: ok = same_fields(k->sub, pa, pb, what); break;
        case SCHEMA_CUSTOM: break;
        }
        if (k->flags & SCHEMA_SET_FLAG)
            ok &= *(const int *)((const char *)a + k->set_offset) == *(const int *)((const char *)b + k->set_offset);
        if (!ok) {
            fprintf(stderr, "  %s: %s.%s differs after the round trip\n", what, s->name, k->name);
            return 0;
        }
    }
    return 1;
}

static int same_model(const ElbowModel *a, const ElbowModel *b) {
    ENSURE(a->nbodies == b->nbodies && a->nmuscles == b->nmuscles && a->nneurons == b->nneurons &&
           a->nloads == b->nloads && a->nstimuli == b->nstimuli);
    for (int i = 0; i < a->nbodies; i++) {
        ENSURE(same_fields(&scene_body_schema, &a->bodies[i], &b->bodies[i], a->bodies[i].name));
        ENSURE(a->bodies[i].mass_source == b->bodies[i].mass_source && !strcmp(a->bodies[i].name, b->bodies[i].name));
        ENSURE(!a->bodies[i].mesh_path[0] == !b->bodies[i].mesh_path[0]);
    }
    ENSURE(same_fields(&scene_elbow_schema, &a->elbow, &b->elbow, "elbow"));
    for (int k = 0; k < 9; k++) ENSURE(a->elbow.humerus_rotation[k] == b->elbow.humerus_rotation[k]);
    for (int i = 0; i < a->nneurons; i++) {
        ENSURE(same_fields(&scene_neuron_schema, &a->neurons[i], &b->neurons[i], a->neurons[i].name));
        ENSURE(a->neurons[i].params.threshold_mV == b->neurons[i].params.threshold_mV);
    }
    for (int i = 0; i < a->nmuscles; i++) {
        const MuscleDef *x = &a->muscles[i], *y = &b->muscles[i];
        ENSURE(same_fields(&scene_muscle_schema, x, y, x->name));
        ENSURE(x->hill_flv.fl_gamma == y->hill_flv.fl_gamma && x->hill_flv.fv_af == y->hill_flv.fv_af);
        ENSURE(x->npoints == y->npoints && x->nwraps == y->nwraps);
        for (int k = 0; k < x->npoints; k++) ENSURE(same_fields(&scene_path_point_schema, &x->points[k], &y->points[k], x->name));
        for (int k = 0; k < x->nwraps; k++) {
            ENSURE(same_fields(&scene_wrap_schema, &x->wraps[k], &y->wraps[k], x->name));
            ENSURE(memcmp(x->wraps[k].e1, y->wraps[k].e1, sizeof x->wraps[k].e1) == 0);
        }
    }
    ENSURE(same_fields(&scene_experiment_schema, &a->experiment, &b->experiment, "experiment"));
    for (int i = 0; i < a->nloads; i++) {
        ENSURE(same_fields(&scene_load_schema, &a->loads[i], &b->loads[i], a->loads[i].name));
        ENSURE(a->loads[i].ntable == b->loads[i].ntable);
        for (int r = 0; r < 4 * a->loads[i].ntable; r++) ENSURE(a->loads[i].table[r] == b->loads[i].table[r]);
    }
    for (int i = 0; i < a->nstimuli; i++) {
        ENSURE(same_fields(&scene_stimulus_schema, &a->stimuli[i], &b->stimuli[i], a->stimuli[i].name));
        ENSURE(a->stimuli[i].ntable == b->stimuli[i].ntable);
        for (int r = 0; r < 2 * a->stimuli[i].ntable; r++) ENSURE(a->stimuli[i].table[r] == b->stimuli[i].table[r]);
    }
    ENSURE(same_fields(&scene_output_schema, &a->output, &b->output, "output"));
    ENSURE(same_fields(&scene_render_schema, &a->render, &b->render, "render"));
    return 1;
}

/* shipped scenes (and awkward overrides) -> resolved scene -> the same model, field by field */
static int test_resolved_round_trip(void) {
    static const struct {
        const char *scene;
        const char *set[4];
    } cases[] = {
        {"scenes/elbow_hill.yaml", {"output.root=\"/tmp/we'ird \\\"root\\\" \\\\ #: \\t\\u00b5\"", NULL}},
        {"scenes/loads.yaml", {"experiment.loads.weight.profile=ramp", "experiment.loads.weight.ramp_time=0.3",
                               "experiment.loads.weight.end=1.7", NULL}},
        {"scenes/pronation.yaml", {"model.elbow.humerus_rotation_deg=[10, -20, 33.3]", "experiment.initial.pronation_velocity_deg_s=-12.3", "experiment.lock=null", NULL}},
        {"scenes/biceps_impulse.yaml", {"render.camera={eye: [0.1, 0.2, 0.7], target: [0, 0, 0], up: [0, 1, 0]}",
                                        "model.muscle_defaults.linear_hill.stimulus_tension.x_offset_mV=-37.7", NULL}},
        {"tests/scenes/wrap_test.yaml", {NULL}},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        int nset = 0;
        while (cases[c].set[nset]) nset++;
        ElbowModel *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
        ENSURE(a && b);
        model_init(a);
        model_init(b);
        ElbowError err = {0};
        int rc = scene_load(cases[c].scene, cases[c].set, nset, a, &err);
        if (rc) fprintf(stderr, "  %s: %s\n", cases[c].scene, err.msg);
        ENSURE(rc == 0);
        char *buf = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&buf, &len);
        ENSURE(f && scene_write_resolved(a, f) == 0);
        fclose(f);
        SNode *root = stree_load_string("scenes/resolved.yaml", buf, len, &err);
        if (!root) fprintf(stderr, "  %s: resolved scene does not parse: %s\n", cases[c].scene, err.msg);
        ENSURE(root);
        rc = scene_from_tree(root, "scenes/resolved.yaml", b, &err);
        if (rc) fprintf(stderr, "  %s: resolved scene refused: %s\n", cases[c].scene, err.msg);
        stree_free(root);
        free(buf);
        ENSURE(rc == 0);
        if (!same_model(a, b)) {
            fprintf(stderr, "  in %s\n", cases[c].scene);
            return 1;
        }
        model_free(a);
        model_free(b);
        free(a);
        free(b);
    }
    return 0;
}

static int test_markdown_reference(void) {
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ENSURE(f);
    scene_print_reference(f, 1);
    fclose(f);
    ENSURE(strstr(buf, "| key | unit | default | range / values | meaning |\n|---|---|---|---|---|\n") == buf);
    ENSURE(strstr(buf, "| **render** | | | | offscreen frames (OSMesa) |"));
    ENSURE(strstr(buf, "| `.fov_deg` | deg | 35 | (1, 170) | vertical field of view |"));
    ENSURE(strstr(buf, "| `.humeroulnar` |  | ball_amotor | ball_amotor, hinge |"));
    ENSURE(strstr(buf, "| `.x_offset_mV` | mV | -40 | [-1000, 1000] |"));
    ENSURE(strstr(buf, "| **model.muscles.*name*.hill_flv** |"));
    free(buf);
    return 0;
}

TEST_MAIN(test_defaults_filled, test_every_type_reads, test_types_rejected, test_range_bounds,
          test_enum_and_unknown_key, test_writer_round_trip, test_string_quoting, test_format_double, test_unit_conversion,
          test_check_struct, test_scene_tables, test_render_keys_checked_on_read, test_resolved_round_trip,
          test_markdown_reference)
