/* Run folders, the CSV time series and the run metadata. */
#include "output.h"

#include <errno.h>
#include <ftw.h>
#include <libfyaml.h>
#include <ode/ode.h>
#include <png.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "scene.h"
#include "vec3.h"

#define CSV_BUFFER_BYTES (1 << 20)

int output_mkdir_p(const char *path) {
    char tmp[ELBOW_PATH_MAX];
    snprintf(tmp, sizeof tmp, "%s", path);
    for (char *p = tmp + 1; *p; p++) {
        if (*p != '/') continue;
        *p = '\0';
        if (mkdir(tmp, 0777) && errno != EEXIST) return -1;
        *p = '/';
    }
    if (mkdir(tmp, 0777) && errno != EEXIST) return -1;
    return 0;
}

/* a YAML double-quoted scalar, with " and \\ escaped */
void yaml_write_quoted(FILE *f, const char *text) {
    fputc('"', f);
    for (const char *p = text; *p; p++) {
        if (*p == '"' || *p == '\\') fputc('\\', f);
        fputc(*p, f);
    }
    fputc('"', f);
}

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw) {
    (void)sb; (void)flag; (void)ftw;
    return remove(path);
}

int output_remove_tree(const char *dir) {
    struct stat st;
    if (stat(dir, &st) != 0) return 0;
    return nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static void csv_header(FILE *f, const ElbowModel *m) {
    fputs("time_s,flexion_deg,pronation_deg,flexion_rate_deg_s,pronation_rate_deg_s,"
          "forearm_elevation_deg,eq3_humeroradial_gap_m,eq4_humeroulnar_gap_m,"
          "eq5_radioulnar_gap_m,eq6_ulna_axial_rotation_rad",
          f);
    for (int i = 0; i < m->nloads; i++)
        fprintf(f, ",load_%s_fx_N,load_%s_fy_N,load_%s_fz_N", m->loads[i].name, m->loads[i].name,
                m->loads[i].name);
    for (int i = 0; i < m->nmuscles; i++) {
        const char *n = m->muscles[i].name;
        fprintf(f, ",%s_tension_N,%s_length_m,%s_speed_m_s,%s_activation,%s_voltage_mV,"
                   "%s_moment_arm_flexion_m,%s_moment_arm_pronation_m",
                n, n, n, n, n, n, n);
    }
    fputs(",kinetic_energy_J,potential_energy_J,work_in_J,energy_balance_J\n", f);
}

void output_row(RunOutput *o, const SimState *s) {
    FILE *f = o->csv;
    const ElbowModel *m = s->model;
    fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g", s->time, RAD2DEG(s->flexion),
            RAD2DEG(s->pronation), RAD2DEG(s->flexion_rate), RAD2DEG(s->pronation_rate),
            RAD2DEG(s->forearm_elevation), s->residual_eq3, s->residual_eq4, s->residual_eq5,
            s->residual_eq6);
    for (int i = 0; i < m->nloads; i++)
        fprintf(f, ",%.9g,%.9g,%.9g", s->load_force[i][0], s->load_force[i][1], s->load_force[i][2]);
    for (int i = 0; i < m->nmuscles; i++) {
        const MuscleState *ms = &s->muscle[i];
        fprintf(f, ",%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g", ms->tension, ms->length, ms->speed, ms->activation,
                1000.0 * ms->voltage, ms->moment_arm[0], ms->moment_arm[1]);
    }
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g\n", s->kinetic_energy, s->potential_energy, s->work_in,
            s->kinetic_energy + s->potential_energy - s->work_in);
    o->rows++;
}

int output_open(RunOutput *o, const ElbowModel *m, int force, ElbowError *err) {
    memset(o, 0, sizeof *o);
    snprintf(o->root, sizeof o->root, "%s", m->output.root);
    if (output_mkdir_p(o->root))
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "output root '%s': cannot create it: %s", o->root,
                          strerror(errno));
    if ((size_t)snprintf(o->final_dir, sizeof o->final_dir, "%s/%s", o->root, m->output.name) >= sizeof o->final_dir)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "output path too long");
    struct stat st;
    if (!force && stat(o->final_dir, &st) == 0)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT,
                          "%s: a run folder of that name exists; pass --force to replace it, or "
                          "--set output.name=<other>",
                          o->final_dir);
    snprintf(o->tmp_dir, sizeof o->tmp_dir, "%s/.%s.tmp-%ld", o->root, m->output.name, (long)getpid());
    output_remove_tree(o->tmp_dir);
    if (mkdir(o->tmp_dir, 0777))
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create the run folder: %s", o->tmp_dir,
                          strerror(errno));
    char path[ELBOW_PATH_MAX + 256];
    snprintf(path, sizeof path, "%s/scene.resolved.yaml", o->tmp_dir);
    FILE *f = fopen(path, "w");
    int bad = !f || scene_write_resolved(m, f);
    if (f && fclose(f)) bad = 1;
    if (bad) {
        output_abort(o);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot write: %s", path, strerror(errno));
    }
    snprintf(path, sizeof path, "%s/timeseries.csv", o->tmp_dir);
    o->csv = fopen(path, "w");
    if (!o->csv) {
        output_abort(o);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot write: %s", path, strerror(errno));
    }
    o->csv_buffer = malloc(CSV_BUFFER_BYTES);
    if (o->csv_buffer) setvbuf(o->csv, o->csv_buffer, _IOFBF, CSV_BUFFER_BYTES);
    csv_header(o->csv, m);
    return 0;
}

void output_abort(RunOutput *o) {
    if (o->csv) fclose(o->csv);
    o->csv = NULL;
    free(o->csv_buffer);
    o->csv_buffer = NULL;
    if (o->tmp_dir[0]) output_remove_tree(o->tmp_dir);
}

int output_finish(RunOutput *o, const ElbowModel *m, const SimState *s, const RunSummary *sum,
                  int force, ElbowError *err) {
    int io_failed = 0;
    if (o->csv) {
        io_failed |= ferror(o->csv) != 0;
        io_failed |= fclose(o->csv) != 0;
        o->csv = NULL;
    }
    free(o->csv_buffer);
    o->csv_buffer = NULL;
    char path[ELBOW_PATH_MAX + 256];
    snprintf(path, sizeof path, "%s/metadata.yaml", o->tmp_dir);
    FILE *f = fopen(path, "w");
    if (f) {
        time_t now = time(NULL);
        char stamp[64];
        strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", gmtime(&now));
        fprintf(f, "# elbowsim run metadata\nstatus: %s\n", sum->status);
        if (sum->message && sum->message[0]) {
            fputs("message: ", f);
            yaml_write_quoted(f, sum->message);
            fputc('\n', f);
        }
        fputs("scene: ", f);
        yaml_write_quoted(f, m->scene_path);
        fprintf(f, "\nfinished_utc: \"%s\"\n", stamp);
        fprintf(f, "elbowsim_version: \"%s\"\n", ELBOW_VERSION);
        fprintf(f, "libraries:\n  ode: \"%s\"\n  ode_configuration: \"%s\"\n  assimp: \"%s\"\n  libfyaml: \"%s\"\n  libpng: \"%s\"\n",
                ELBOW_ODE_VERSION, dGetConfiguration(), ELBOW_ASSIMP_VERSION, fy_library_version(),
                PNG_LIBPNG_VER_STRING);
        fprintf(f, "timestep_s: %.17g\nduration_s: %.17g\nsteps: %ld\nsimulated_s: %.9g\nrows: %ld\nrecord_every: %d\n",
                m->experiment.timestep, m->experiment.duration, sum->steps, s ? s->time : 0.0, o->rows,
                m->output.record_every);
        fprintf(f, "setup_wall_s: %.6f\nrun_wall_s: %.6f\n", sum->setup_seconds, sum->wall_seconds);
        if (sum->wall_seconds > 0 && s)
            fprintf(f, "simulated_s_per_wall_s: %.6g\n", s->time / sum->wall_seconds);
        fprintf(f, "frames: %ld\n", sum->frames);
        fprintf(f, "files:\n  timeseries: timeseries.csv\n  scene: scene.resolved.yaml\n");
        if (sum->frames) fprintf(f, "  frames: frames/frame_%%06d.png\n");
        io_failed |= ferror(f) != 0;
        io_failed |= fclose(f) != 0;
    } else {
        io_failed = 1;
    }
    if (io_failed) {
        elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: writing the run output failed (disk full?): %s",
                   o->tmp_dir, strerror(errno));
        snprintf(o->done_dir, sizeof o->done_dir, "%s", o->tmp_dir);
        return ELBOW_EXIT_OUTPUT;
    }
    /* move into place: complete runs take the name, others a marked one */
    if (strcmp(sum->status, "complete") == 0) {
        snprintf(o->done_dir, sizeof o->done_dir, "%s", o->final_dir);
    } else {
        snprintf(o->done_dir, sizeof o->done_dir, "%s.%s", o->final_dir, sum->status);
        output_remove_tree(o->done_dir);
    }
    struct stat st;
    if (stat(o->done_dir, &st) == 0) {
        if (!force && strcmp(sum->status, "complete") == 0) {
            snprintf(o->done_dir, sizeof o->done_dir, "%s", o->tmp_dir);
            return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s appeared while running; output left in %s",
                              o->final_dir, o->tmp_dir);
        }
        output_remove_tree(o->done_dir);
    }
    if (rename(o->tmp_dir, o->done_dir)) {
        elbow_fail(err, ELBOW_EXIT_OUTPUT, "cannot move %s to %s: %s", o->tmp_dir, o->done_dir, strerror(errno));
        snprintf(o->done_dir, sizeof o->done_dir, "%s", o->tmp_dir);
        return ELBOW_EXIT_OUTPUT;
    }
    return 0;
}
