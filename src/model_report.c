/* model_report: body mass properties with their sources, and segment masses against de Leva
 * 1996 (see model_report.h). */
#include "model_report.h"

#include <ctype.h>
#include <math.h>
#include <string.h>

#include "vec3.h"

const char *const report_source_names[4] = {"explicit", "mesh", "hull", "none"};

/* de Leva P. (1996) Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters.
 * J Biomech 29(9):1223-1230, Table 4, segment mass [% of body mass]: male, female */
#define DELEVA_UPPER_ARM_M 0.0271
#define DELEVA_UPPER_ARM_F 0.0255
#define DELEVA_FOREARM_M 0.0162
#define DELEVA_FOREARM_F 0.0138
#define DELEVA_HAND_M 0.0061
#define DELEVA_HAND_F 0.0056

void model_report_body(const ElbowModel *m, int i, BodyReport *r) {
    const BodyDef *b = &m->bodies[i];
    const MassProps *p = &m->own_mass[i];
    memset(r, 0, sizeof *r);
    r->mass = p->mass;
    v3_copy(r->com, p->com);
    massprops_principal(p, r->principal);
    const Mesh *mesh = &m->meshes[i];
    r->has_mesh = mesh->ntriangles > 0;
    ReportSource derived = b->mass_from == MASS_MESH_HULL ? REPORT_HULL : REPORT_MESH;
    r->mass_source = b->mass_source == MASS_FROM_DENSITY ? derived : REPORT_EXPLICIT;
    r->com_source = r->inertia_source = b->mass_source == MASS_EXPLICIT ? REPORT_EXPLICIT : derived;
    r->volume_source = REPORT_NONE;
    if (m->hulls[i].ntriangles > 0) {
        r->volume = mesh_signed_volume(&m->hulls[i]);
        r->volume_source = REPORT_HULL;
    } else if (r->has_mesh && !mesh_defects_any(&m->mesh_defects[i])) {
        r->volume = mesh_signed_volume(mesh);
        r->volume_source = REPORT_MESH;
    }
    r->density = r->volume > 0 ? r->mass / r->volume : 0.0;
    r->unit_guess = "m";
    if (!r->has_mesh) return;
    double ext = 0;
    for (int k = 0; k < 3; k++) {
        r->bbox_min[k] = mesh->bbox_min[k];
        r->bbox_max[k] = mesh->bbox_max[k];
        ext = fmax(ext, mesh->bbox_max[k] - mesh->bbox_min[k]);
    }
    r->file_extent = b->placement.scale > 0 ? ext / b->placement.scale : ext;
    /* the unit in which the file's extent reads as a bone of about 0.25 m */
    static const char *const unit[3] = {"m", "cm", "mm"};
    static const double per[3] = {1.0, 0.01, 0.001};
    int best = 0;
    for (int u = 1; u < 3; u++)
        if (fabs(log10(r->file_extent * per[u] / 0.25)) < fabs(log10(r->file_extent * per[best] / 0.25))) best = u;
    r->unit_guess = unit[best];
    r->scale_matches = fabs(b->placement.scale / per[best] - 1.0) < 1e-9;
}

static int name_says_hand(const char *name) {
    char low[ELBOW_NAME_MAX];
    size_t n = strlen(name);
    if (n >= sizeof low) n = sizeof low - 1;
    for (size_t k = 0; k < n; k++) low[k] = (char)tolower((unsigned char)name[k]);
    low[n] = '\0';
    return strstr(low, "hand") != NULL;
}

static void seg_init(SegmentReport *s, const char *name, double fm, double ff, double body_mass) {
    memset(s, 0, sizeof *s);
    s->name = name;
    s->expected_male = fm * body_mass;
    s->expected_female = ff * body_mass;
}

int model_report_segments(const ElbowModel *m, SegmentReport seg[3]) {
    const ElbowDef *e = &m->elbow;
    double bm = m->checks.body_mass;
    int has_hand = 0;
    for (int i = 0; i < m->nbodies; i++) {
        int r = model_body_root(m, i);
        if (i != e->ulna && i != e->radius && (r == e->ulna || r == e->radius) && name_says_hand(m->bodies[i].name))
            has_hand = 1;
    }
    seg_init(&seg[0], "upper_arm", DELEVA_UPPER_ARM_M, DELEVA_UPPER_ARM_F, bm);
    if (has_hand) {
        seg_init(&seg[1], "forearm", DELEVA_FOREARM_M, DELEVA_FOREARM_F, bm);
        seg_init(&seg[2], "hand", DELEVA_HAND_M, DELEVA_HAND_F, bm);
    } else {
        seg_init(&seg[1], "forearm_and_hand", DELEVA_FOREARM_M + DELEVA_HAND_M, DELEVA_FOREARM_F + DELEVA_HAND_F, bm);
    }
    for (int i = 0; i < m->nbodies; i++) {
        int r = model_body_root(m, i);
        SegmentReport *s = NULL;
        if (r == e->humerus) s = &seg[0];
        else if (r == e->ulna || r == e->radius)
            s = has_hand && i != e->ulna && i != e->radius && name_says_hand(m->bodies[i].name) ? &seg[2] : &seg[1];
        if (!s) continue;
        s->mass += m->own_mass[i].mass;
        s->bodies[s->nbodies++] = i;
    }
    int n = has_hand ? 3 : 2;
    for (int k = 0; k < n; k++) seg[k].ratio = seg[k].mass / (0.5 * (seg[k].expected_male + seg[k].expected_female));
    return n;
}

int model_report_check_segments(ElbowModel *m) {
    SegmentReport seg[3];
    int n = model_report_segments(m, seg), added = 0;
    for (int k = 0; k < n; k++) {
        const SegmentReport *s = &seg[k];
        double lo = 0.3 * fmin(s->expected_male, s->expected_female);
        double hi = 3.0 * fmax(s->expected_male, s->expected_female);
        if (s->mass >= lo && s->mass <= hi) continue;
        char names[200] = "";
        for (int j = 0; j < s->nbodies; j++) {
            size_t len = strlen(names);
            snprintf(names + len, sizeof names - len, "%s'%s'", j ? " + " : "", m->bodies[s->bodies[j]].name);
        }
        model_add_warning(m,
                          "segment %s (%s): %.4g kg is %.2g x the %.3g-%.3g kg that de Leva 1996 gives for a "
                          "body mass of %.4g kg (model.body_mass_kg; warned outside 0.3-3 x); check density, "
                          "mass and mesh scale",
                          s->name, names, s->mass, s->ratio, fmin(s->expected_male, s->expected_female),
                          fmax(s->expected_male, s->expected_female), m->checks.body_mass);
        added++;
    }
    return added;
}

static void write_vec(FILE *f, const double *v, int n) {
    fputc('[', f);
    for (int k = 0; k < n; k++) fprintf(f, "%s%.6g", k ? ", " : "", v[k]);
    fputc(']', f);
}

int model_report_write(FILE *f, const ElbowModel *m, int ind) {
    fprintf(f, "%*sbody_mass_kg: %.6g\n", ind, "", m->checks.body_mass);
    fprintf(f, "%*sbodies:\n", ind, "");
    for (int i = 0; i < m->nbodies; i++) {
        BodyReport r;
        model_report_body(m, i, &r);
        const BodyDef *b = &m->bodies[i];
        int in = ind + 4;
        fprintf(f, "%*s%s:\n", ind + 2, "", b->name);
        if (b->weld_to >= 0) fprintf(f, "%*swelded_to: %s\n", in, "", m->bodies[b->weld_to].name);
        fprintf(f, "%*smass_kg: %.6g\n%*smass_source: %s\n", in, "", r.mass, in, "", report_source_names[r.mass_source]);
        fprintf(f, "%*scom_m: ", in, "");
        write_vec(f, r.com, 3);
        fprintf(f, "\n%*scom_source: %s\n%*sprincipal_inertia_kg_m2: ", in, "", report_source_names[r.com_source], in, "");
        write_vec(f, r.principal, 3);
        fprintf(f, "\n%*sinertia_source: %s\n", in, "", report_source_names[r.inertia_source]);
        if (r.volume_source != REPORT_NONE)
            fprintf(f, "%*svolume_m3: %.6g\n%*svolume_source: %s\n%*sdensity_kg_m3: %.5g\n", in, "", r.volume, in, "",
                    report_source_names[r.volume_source], in, "", r.density);
        else
            fprintf(f, "%*svolume_m3: null\n%*svolume_source: none\n", in, "", in, "");
        if (r.has_mesh) {
            const MeshDefects *d = &m->mesh_defects[i];
            char defects[512];
            mesh_defects_text(d, defects, sizeof defects);
            fprintf(f, "%*smesh_triangles: %d\n%*smesh_shells: %zu\n%*smesh_defects: ", in, "",
                    m->meshes[i].ntriangles, in, "", d->shells, in, "");
            if (defects[0]) {
                fputc('"', f);
                for (const char *c = defects; *c; c++) {
                    if (*c == '"' || *c == '\\') fputc('\\', f);
                    fputc(*c, f);
                }
                fputs("\"\n", f);
            } else fputs("none\n", f);
            fprintf(f, "%*sbbox_min_m: ", in, "");
            write_vec(f, r.bbox_min, 3);
            fprintf(f, "\n%*sbbox_max_m: ", in, "");
            write_vec(f, r.bbox_max, 3);
            fprintf(f, "\n%*sfile_extent: %.6g    # longest side, in the file's units\n", in, "", r.file_extent);
            fprintf(f, "%*sunits_guess: %s\n%*sscale: %.6g%s\n", in, "", r.unit_guess, in, "", b->placement.scale,
                    r.scale_matches ? "" : "    # not the guessed unit's scale: check scale");
        }
    }
    SegmentReport seg[3];
    int n = model_report_segments(m, seg);
    fprintf(f, "%*ssegments:    # de Leva 1996, Table 4 (male, female) x body_mass_kg\n", ind, "");
    for (int k = 0; k < n; k++) {
        fprintf(f, "%*s%s: {mass_kg: %.6g, expected_male_kg: %.6g, expected_female_kg: %.6g, ratio: %.3g, bodies: [",
                ind + 2, "", seg[k].name, seg[k].mass, seg[k].expected_male, seg[k].expected_female, seg[k].ratio);
        for (int j = 0; j < seg[k].nbodies; j++) fprintf(f, "%s%s", j ? ", " : "", m->bodies[seg[k].bodies[j]].name);
        fputs("]}\n", f);
    }
    return ferror(f) ? 1 : 0;
}
