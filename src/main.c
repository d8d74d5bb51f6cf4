/* elbowsim command line: a thin driver over run.c (no physics here). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "errors.h"
#include "interrupt.h"
#include "model_report.h"
#include "output.h"
#include "paper.h"
#include "plot.h"
#include "register.h"
#include "run.h"
#include "scene.h"
#include "study.h"

#define MAX_OVERRIDES 256

static void usage(FILE *f) {
    fprintf(f,
            "usage: elbowsim run <scene.yaml> [--set key.path=value]... [--force] [--quiet] [--frames] [--video] [--format csv,hdf5] [--allow-large]\n"
            "       elbowsim check <scene.yaml> [--set key.path=value]...\n"
            "       elbowsim moment-arms <scene.yaml> [--coordinate flexion|pronation] [--step DEG]\n"
            "       elbowsim lengths <scene.yaml> [--pose flexion=DEG|FROM:TO:STEP,pronation=...] [--set ...]\n"
            "       elbowsim inverse-dynamics <scene.yaml> --motion FILE.{csv,mot,sto} [--cutoff HZ] [--passive] [--set ...] [--force]\n"
            "       elbowsim static-opt <scene.yaml> [--motion FILE | --pose flexion=DEG,pronation=DEG] [--exponent P] [--cutoff HZ] [--set ...] [--force]\n"
            "       elbowsim register <template.yaml> --bones BONES.yaml -o OUT.yaml [--fit similarity|affine|tps] [--max-residual MM] [--force]\n"
            "       elbowsim plot <run-folder>     remake the figures from a run's timeseries.csv\n"
            "       elbowsim schema [--markdown]   every scene key: unit, default, range, meaning\n"
            "       elbowsim paper-report [--markdown] [--scenes DIR]   the paper's section VI criteria: paper, ours,\n"
            "                                      agrees/deviates, for the anatomical and the paper geometry\n"
            "       elbowsim --version | --help\n"
            "\n"
            "  run     simulate the scene; outputs go to <output.root>/<output.name>/\n"
            "  check   validate the scene and its meshes without simulating; prints the model report\n"
            "          (each body's mass, COM, principal inertia, volume, bounding box, unit guess, sources)\n"
            "  lengths each muscle's path, fibre and tendon lengths at the poses (default: the initial pose)\n"
            "  --set   override one scene value, e.g. --set experiment.duration=2\n"
            "          --set 'experiment.gravity=[0, 0, -9.81]'\n"
            "  --force replace an existing run folder of the same name\n"
            "  --frames render PNG frames to <run folder>/frames/ (render.* keys set size, fps, camera)\n"
            "  --video also assemble frames.mp4 with ffmpeg, if installed\n"
            "  --no-plots skip the PNG figures (made by default next to timeseries.csv)\n"
            "  --allow-large run even if the estimated output is larger than the free disk space\n"
            "  --format csv,hdf5 the time-series files (output.format): timeseries.csv, timeseries.h5\n"
            "  inverse-dynamics  net flexion/pronation moments of a motion (and the joint reactions)\n"
            "  static-opt        muscle activations minimising sum a^P (default 2) for those moments;\n"
            "                    without --motion or --pose: the scene's initial pose (a sweep: one case per value)\n"
            "  --cutoff  low-pass cut-off of the motion [Hz], default 6 (zero-lag 4th-order Butterworth); 0 = none\n"
            "  --passive inverse dynamics: include the passive muscle forces and the joint damping\n"
            "  register  map the template's muscles, wraps and joint centres onto your bones by a landmark\n"
            "            fit per bone (default similarity); writes OUT.yaml (--force replaces it) and prints\n"
            "            each landmark's residual, warning above --max-residual (default 5 mm)\n"
            "\n"
            "exit codes: 0 ok, 2 usage, 3 scene error, 4 mesh error, 5 impossible joint geometry,\n"
            "            6 simulation fault, 7 output folder error, 8 render error, 130 interrupted\n");
}

/* stdout must have reached its destination: a failed write (a full disk, /dev/full, a closed
 * pipe) is an output error, not a success */
static int stdout_checked(int rc) {
    if (rc) return rc; /* already reported */
    errno = 0;
    if (fflush(stdout) != 0 || ferror(stdout)) {
        int e = errno ? errno : EIO;
        fprintf(stderr, "elbowsim: error: writing to standard output failed: %s\n", strerror(e));
        return rc ? rc : ELBOW_EXIT_OUTPUT;
    }
    return rc;
}

static int real_main(int argc, char **argv);

static int register_main(int argc, char **argv) {
    RegisterOptions o = {0};
    o.fit = FIT_SIMILARITY;
    o.warn_residual = 0.005;
    o.report = stdout;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--bones") && v) {
            o.bones_path = v, i++;
        } else if ((!strcmp(a, "-o") || !strcmp(a, "--output")) && v) {
            o.out_path = v, i++;
        } else if (!strcmp(a, "--fit") && v) {
            int k = model_enum_index(fit_kind_names, FIT_KIND_COUNT, v);
            if (k < 0) {
                fprintf(stderr, "elbowsim: --fit takes similarity, affine or tps, not '%s'\n", v);
                return ELBOW_EXIT_USAGE;
            }
            o.fit = (FitKind)k, i++;
        } else if (!strcmp(a, "--max-residual") && v) {
            char *end;
            double mm = strtod(v, &end);
            if (*end || !(mm > 0 && mm <= 1000)) {
                fprintf(stderr, "elbowsim: --max-residual takes millimetres in (0, 1000], not '%s'\n", v);
                return ELBOW_EXIT_USAGE;
            }
            o.warn_residual = mm / 1000, i++;
        } else if (!strcmp(a, "--force")) {
            o.force = 1;
        } else if (a[0] == '-' || o.template_path) {
            fprintf(stderr, "elbowsim: register: unexpected argument '%s'\n", a);
            usage(stderr);
            return ELBOW_EXIT_USAGE;
        } else {
            o.template_path = a;
        }
    }
    if (!o.template_path || !o.bones_path || !o.out_path) {
        fprintf(stderr, "elbowsim: register needs a template scene, --bones FILE and -o OUT.yaml\n");
        return ELBOW_EXIT_USAGE;
    }
    ElbowError err = {0, ""};
    int rc = register_scene(&o, &err);
    if (rc) fprintf(stderr, "elbowsim: error: %s\n", err.msg);
    return rc;
}

/* --format csv,hdf5 -> "output.format=[csv, hdf5]" (the scene key it overrides); 0, or a
 * usage message and -1 */
static int format_set_from_list(const char *list, char *out, size_t cap) {
    static const char *const names[] = {"csv", "hdf5", "sto"};
    if (!list || !list[0]) {
        fprintf(stderr, "elbowsim: --format takes a comma list of csv, hdf5, sto (e.g. --format csv,hdf5)\n");
        return -1;
    }
    size_t n = (size_t)snprintf(out, cap, "output.format=[");
    for (const char *p = list; *p;) {
        size_t len = strcspn(p, ",");
        int known = 0;
        for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
            if (len == strlen(names[k]) && !strncmp(p, names[k], len)) known = 1;
        if (!known || n + len + 4 >= cap) {
            fprintf(stderr, "elbowsim: --format: '%.*s' is not a format (csv, hdf5, sto; comma-separated, e.g. --format csv,hdf5)\n",
                    (int)len, p);
            return -1;
        }
        n += (size_t)snprintf(out + n, cap - n, "%s%.*s", n > 15 ? ", " : "", (int)len, p);
        p += len;
        if (*p == ',') p++;
    }
    snprintf(out + n, cap - n, "]");
    return 0;
}

/* inverse-dynamics and static-opt: options into StudyOptions, then study.c */
static int study_main(const char *cmd, int argc, char **argv) {
    const char *overrides[MAX_OVERRIDES];
    StudyOptions o = {0};
    o.cutoff_hz = 6.0;
    o.exponent = 2.0;
    o.plots = 1;
    o.overrides = overrides;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end;
        if (!strcmp(a, "--set") && v) {
            if (o.noverrides >= MAX_OVERRIDES) {
                fprintf(stderr, "elbowsim: at most %d --set overrides\n", MAX_OVERRIDES);
                return ELBOW_EXIT_USAGE;
            }
            overrides[o.noverrides++] = v, i++;
        } else if (!strcmp(a, "--motion") && v) {
            o.motion = v, i++;
        } else if (!strcmp(a, "--pose") && v) {
            double f, p;
            if (sscanf(v, "flexion=%lf,pronation=%lf", &f, &p) != 2) {
                fprintf(stderr, "elbowsim: --pose takes flexion=DEG,pronation=DEG (got '%s')\n", v);
                return ELBOW_EXIT_USAGE;
            }
            o.has_pose = 1, o.pose[0] = f * (3.14159265358979323846 / 180.0), o.pose[1] = p * (3.14159265358979323846 / 180.0);
            i++;
        } else if (!strcmp(a, "--cutoff") && v) {
            o.cutoff_hz = strtod(v, &end);
            if (*end || !(o.cutoff_hz >= 0)) {
                fprintf(stderr, "elbowsim: --cutoff takes a frequency in Hz >= 0 (0: no filter), not '%s'\n", v);
                return ELBOW_EXIT_USAGE;
            }
            i++;
        } else if (!strcmp(a, "--exponent") && v) {
            o.exponent = strtod(v, &end);
            if (*end || !(o.exponent >= 1 && o.exponent <= 10)) {
                fprintf(stderr, "elbowsim: --exponent takes a number in [1, 10], not '%s'\n", v);
                return ELBOW_EXIT_USAGE;
            }
            i++;
        } else if (!strcmp(a, "--passive")) {
            o.passive = 1;
        } else if (!strcmp(a, "--force")) {
            o.force = 1;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            o.quiet = 1;
        } else if (!strcmp(a, "--no-plots")) {
            o.plots = 0;
        } else if (a[0] == '-' || o.scene) {
            fprintf(stderr, "elbowsim: %s: unexpected argument '%s'\n", cmd, a);
            usage(stderr);
            return ELBOW_EXIT_USAGE;
        } else {
            o.scene = a;
        }
    }
    int is_id = !strcmp(cmd, "inverse-dynamics");
    if (!o.scene || (is_id && !o.motion) || (o.motion && o.has_pose)) {
        fprintf(stderr, "elbowsim: %s needs a scene file%s\n", cmd,
                is_id ? " and --motion FILE" : " and at most one of --motion, --pose");
        return ELBOW_EXIT_USAGE;
    }
    ElbowError err = {0, ""};
    int rc = is_id ? study_inverse_dynamics(&o, &err) : study_static_opt(&o, &err);
    if (rc) fprintf(stderr, "elbowsim: error: %s\n", err.msg);
    return rc;
}

int main(int argc, char **argv) { return stdout_checked(real_main(argc, argv)); }

static int real_main(int argc, char **argv) {
    if (argc < 2) {
        usage(stderr);
        return ELBOW_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(cmd, "--version")) {
        printf("elbowsim %s\n", ELBOW_VERSION);
        return 0;
    }
    if (!strcmp(cmd, "schema")) {
        if (argc > 3 || (argc == 3 && strcmp(argv[2], "--markdown"))) {
            fprintf(stderr, "elbowsim: usage: elbowsim schema [--markdown]\n");
            return ELBOW_EXIT_USAGE;
        }
        scene_print_reference(stdout, argc == 3);
        return 0;
    }
    if (!strcmp(cmd, "paper-report")) {
        const char *dir = "scenes";
        int markdown = 0;
        for (int i = 2; i < argc; i++) {
            if (!strcmp(argv[i], "--markdown")) markdown = 1;
            else if (!strcmp(argv[i], "--scenes") && i + 1 < argc) dir = argv[++i];
            else {
                fprintf(stderr, "elbowsim: usage: elbowsim paper-report [--markdown] [--scenes DIR] (DIR holds "
                                "biceps_impulse.yaml, pronation.yaml, combined.yaml and paper_geometry/; default "
                                "scenes, from the repository root)\n");
                return ELBOW_EXIT_USAGE;
            }
        }
        PaperReport *rep = calloc(1, sizeof *rep);
        if (!rep) return ELBOW_EXIT_INTERNAL;
        ElbowError perr = {0, ""};
        int rc = paper_report_run(dir, rep, &perr);
        if (rc) fprintf(stderr, "elbowsim: error: %s\n", perr.msg);
        else paper_report_print(stdout, rep, markdown);
        free(rep);
        return rc;
    }
    if (!strcmp(cmd, "plot")) {
        if (argc != 3 || argv[2][0] == '-') {
            fprintf(stderr, "elbowsim: usage: elbowsim plot <run-folder>\n");
            return ELBOW_EXIT_USAGE;
        }
        ElbowError perr = {0, ""};
        PlotFiles made;
        memset(&made, 0, sizeof made);
        struct stat st;
        int rc = 0;
        if (stat(argv[2], &st) == 0 && !S_ISDIR(st.st_mode)) rc = elbow_fail(&perr, ELBOW_EXIT_USAGE, "%s is not a run folder", argv[2]);
        else if (lstat(argv[2], &st) == 0 && S_ISDIR(st.st_mode) && !output_is_run_folder(argv[2], NULL, 0))
            /* plot replaces the figures it makes, and elbowsim replaces files only in folders it
             * made (issue 10): a folder without the marker is never written to */
            rc = elbow_fail(&perr, ELBOW_EXIT_OUTPUT,
                            "%s is not a folder elbowsim made (its metadata.yaml has no 'format: " OUTPUT_FORMAT
                            "' line), so plot will not write or replace figures in it; copy timeseries.csv with "
                            "its metadata.yaml, or plot the run folder itself",
                            argv[2]);
        else if (lstat(argv[2], &st) == 0 && S_ISLNK(st.st_mode))
            rc = elbow_fail(&perr, ELBOW_EXIT_OUTPUT,
                            "%s is a symbolic link; plot writes only into a run folder named by its real path",
                            argv[2]);
        else {
            /* a sweep folder has sweep.csv; a run folder timeseries.csv */
            char sweep[4096];
            snprintf(sweep, sizeof sweep, "%s/sweep.csv", argv[2]);
            if (stat(sweep, &st) == 0) rc = plot_sweep_files(argv[2], &made, &perr);
            else rc = plot_run_files(argv[2], &made, &perr);
        }
        if (rc) {
            fprintf(stderr, "elbowsim: error: %s\n", perr.msg);
            return rc;
        }
        for (int i = 0; i < made.n; i++) printf("%s/%s\n", argv[2], made.name[i]);
        return 0;
    }
    if (!strcmp(cmd, "inverse-dynamics") || !strcmp(cmd, "static-opt")) return study_main(cmd, argc, argv);
    if (!strcmp(cmd, "register")) return register_main(argc, argv);
    if (strcmp(cmd, "run") && strcmp(cmd, "check") && strcmp(cmd, "moment-arms") && strcmp(cmd, "lengths")) {
        fprintf(stderr, "elbowsim: unknown command '%s'\n", cmd);
        usage(stderr);
        return ELBOW_EXIT_USAGE;
    }
    const char *scene = NULL;
    const char *overrides[MAX_OVERRIDES];
    int noverrides = 0, force = 0, allow_large = 0, quiet = 0, coordinate = 0, frames = 0, video = 0, plots = 1;
    double step_deg = 10;
    const char *pose = NULL;
    static char format_set[128]; /* --format a,b -> "output.format=[a, b]", applied after every --set */
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--format") || !strncmp(a, "--format=", 9)) {
            const char *v = a[8] == '=' ? a + 9 : (i + 1 < argc ? argv[++i] : NULL);
            if (format_set_from_list(v, format_set, sizeof format_set)) return ELBOW_EXIT_USAGE;
        } else if (!strcmp(a, "--set") || !strncmp(a, "--set=", 6)) {
            const char *v = a[5] == '=' ? a + 6 : (i + 1 < argc ? argv[++i] : NULL);
            if (!v) {
                fprintf(stderr, "elbowsim: --set needs key.path=value\n");
                return ELBOW_EXIT_USAGE;
            }
            if (noverrides >= MAX_OVERRIDES) {
                fprintf(stderr, "elbowsim: at most %d --set overrides\n", MAX_OVERRIDES);
                return ELBOW_EXIT_USAGE;
            }
            overrides[noverrides++] = v;
        } else if (!strcmp(a, "--coordinate") && i + 1 < argc) {
            const char *c = argv[++i];
            coordinate = model_enum_index(coordinate_names, COORDINATE_COUNT, c);
            if (coordinate < 0) {
                fprintf(stderr, "elbowsim: --coordinate takes %s or %s, not '%s'\n", coordinate_names[0],
                        coordinate_names[1], c);
                return ELBOW_EXIT_USAGE;
            }
        } else if (!strcmp(a, "--step") && i + 1 < argc) {
            char *end;
            step_deg = strtod(argv[++i], &end);
            if (*end || !(step_deg > 0.01 && step_deg <= 90)) {
                fprintf(stderr, "elbowsim: --step takes degrees in (0.01, 90]\n");
                return ELBOW_EXIT_USAGE;
            }
        } else if (!strcmp(a, "--pose") && i + 1 < argc && !strcmp(cmd, "lengths")) {
            pose = argv[++i];
        } else if (!strcmp(a, "--no-plots")) {
            plots = 0;
        } else if (!strcmp(a, "--frames")) {
            frames = 1;
        } else if (!strcmp(a, "--video")) {
            video = 1;
        } else if (!strcmp(a, "--allow-large")) {
            allow_large = 1;
        } else if (!strcmp(a, "--force")) {
            force = 1;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            quiet = 1;
        } else if (a[0] == '-') {
            fprintf(stderr, "elbowsim: unknown option '%s'\n", a);
            usage(stderr);
            return ELBOW_EXIT_USAGE;
        } else if (!scene) {
            scene = a;
        } else {
            fprintf(stderr, "elbowsim: one scene file at a time (got '%s' and '%s')\n", scene, a);
            return ELBOW_EXIT_USAGE;
        }
    }
    if (format_set[0]) {
        if (noverrides >= MAX_OVERRIDES) {
            fprintf(stderr, "elbowsim: at most %d --set overrides\n", MAX_OVERRIDES);
            return ELBOW_EXIT_USAGE;
        }
        overrides[noverrides++] = format_set;
    }
    if (!scene) {
        fprintf(stderr, "elbowsim: %s needs a scene file\n", cmd);
        usage(stderr);
        return ELBOW_EXIT_USAGE;
    }
    ElbowError err = {0, ""};
    if (!strcmp(cmd, "moment-arms")) {
        ElbowModel *m = calloc(1, sizeof *m);
        if (!m) return ELBOW_EXIT_INTERNAL;
        int rc = run_load_model(scene, overrides, noverrides, m, &err);
        if (!rc) rc = run_moment_arm_table(m, coordinate, step_deg, stdout, &err);
        if (rc) fprintf(stderr, "elbowsim: error: %s\n", err.msg);
        model_free(m);
        free(m);
        return rc;
    }
    if (!strcmp(cmd, "lengths")) {
        ElbowModel *m = calloc(1, sizeof *m);
        if (!m) return ELBOW_EXIT_INTERNAL;
        RunPoseRange range[2];
        int rc = run_load_model(scene, overrides, noverrides, m, &err);
        if (!rc) rc = run_parse_pose(pose ? pose : "", m, range, &err);
        if (!rc) rc = run_lengths_table(m, range, stdout, &err);
        if (rc) fprintf(stderr, "elbowsim: error: %s\n", err.msg);
        model_free(m);
        free(m);
        return rc;
    }
    if (!strcmp(cmd, "check")) {
        ElbowModel *m = calloc(1, sizeof *m);
        if (!m) return ELBOW_EXIT_INTERNAL;
        int rc = run_load_model(scene, overrides, noverrides, m, &err);
        if (!rc) rc = run_check_sweep(scene, overrides, noverrides, m, &err); /* as `run` checks them */
        if (rc) fprintf(stderr, "elbowsim: error: %s\n", err.msg);
        else {
            for (int i = 0; i < m->nwarnings; i++) fprintf(stderr, "elbowsim: warning: %s\n", m->warnings[i]);
            printf("elbowsim: %s is valid: %d bodies, %d loads\n", scene, m->nbodies, m->nloads);
            printf("model_report:    # elbowsim check: mass properties with their sources\n");
            model_report_write(stdout, m, 2);
        }
        model_free(m);
        free(m);
        return rc;
    }
    /* a signal while the scene and meshes load ends the process at once (nothing written
     * yet); from the first output on it ends the run as <name>.interrupted */
    elbow_interrupt_set_loading(1);
    run_install_signal_handlers();
    RunOptions opt = {scene, overrides, noverrides, force, quiet, 1, frames, video, plots, allow_large};
    RunResult res;
    int rc = run_scene(&opt, &res, &err);
    if (rc) {
        fprintf(stderr, "elbowsim: error: %s\n", err.msg);
        if (res.out_dir[0]) fprintf(stderr, "elbowsim: partial output kept in %s/ (metadata.yaml says why)\n", res.out_dir);
    }
    return rc;
}
