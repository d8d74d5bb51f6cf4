/* elbowsim command line: a thin driver over run.c (no physics here). */
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "errors.h"
#include "interrupt.h"
#include "output.h"
#include "plot.h"
#include "run.h"
#include "scene.h"
#include "study.h"
#include "gather.h"
#include "sweep.h"

#define MAX_OVERRIDES 256

static void usage(FILE *f) {
    fprintf(f,
            "usage: elbowsim run <scene.yaml> [--set key.path=value]... [--force] [--quiet] [--frames] [--video] [--allow-large]\n"
            "       elbowsim check <scene.yaml> [--set key.path=value]...\n"
            "       elbowsim moment-arms <scene.yaml> [--coordinate flexion|pronation] [--step DEG]\n"
            "       elbowsim inverse-dynamics <scene.yaml> --motion FILE.{csv,mot,sto} [--cutoff HZ] [--passive] [--set ...] [--force]\n"
            "       elbowsim static-opt <scene.yaml> [--motion FILE | --pose flexion=DEG,pronation=DEG] [--exponent P] [--cutoff HZ] [--set ...] [--force]\n"
            "       elbowsim sweep <scene.yaml> [--jobs N] [--slurm [--submit] [--slurm-opts 'OPTS'] [--chunk K] [--max-parallel M]]\n"
            "                      [--set ...] [--force] [--no-gather] [--no-plots] [--quiet]\n"
            "       elbowsim run <scene.yaml> --sweep-index ROWS   rows (3, 0-9, 1,4,7-9) of the scene's sweep design (what workers and Slurm tasks run)\n"
            "       elbowsim sweep-status <sweep-folder>      done, failed, running and missing rows\n"
            "       elbowsim gather <sweep-folder> [--series COL,...] [--every N] [--response COL] [--no-plots]\n"
            "       elbowsim plot <run-folder>     remake the figures from a run's timeseries.csv\n"
            "       elbowsim schema [--markdown]   every scene key: unit, default, range, meaning\n"
            "       elbowsim --version | --help\n"
            "\n"
            "  run     simulate the scene; outputs go to <output.root>/<output.name>/\n"
            "  check   validate the scene and its meshes without simulating\n"
            "  --set   override one scene value, e.g. --set experiment.duration=2\n"
            "          --set 'experiment.gravity=[0, 0, -9.81]'\n"
            "  --force replace an existing run folder of the same name\n"
            "  --frames render PNG frames to <run folder>/frames/ (render.* keys set size, fps, camera)\n"
            "  --video also assemble frames.mp4 with ffmpeg, if installed\n"
            "  --no-plots skip the PNG figures (made by default next to timeseries.csv)\n"
            "  --allow-large run even if the estimated output is larger than the free disk space\n"
            "  inverse-dynamics  net flexion/pronation moments of a motion (and the joint reactions)\n"
            "  static-opt        muscle activations minimising sum a^P (default 2) for those moments;\n"
            "                    without --motion or --pose: the scene's initial pose (a sweep: one case per value)\n"
            "  sweep   run the scene's sweep: design (grid, zip, random, lhs) in design.csv, one run folder\n"
            "          per row under <output.root>/<output.name>/; rerunning resumes (only missing or failed rows)\n"
            "  --jobs N   local worker processes (default 1)\n"
            "  --slurm    write a Slurm job-array script for the rows left (slurm/array_NNN.sbatch);\n"
            "             --submit also submits it with sbatch; --slurm-opts passes #SBATCH options\n"
            "             (e.g. '--partition=short --time=00:10:00 --mem=1G'); --chunk K rows per task;\n"
            "             --max-parallel M tasks at once (%%M)\n"
            "  gather  sweep.csv: one row per run (design values, summary measures, status), figures,\n"
            "          sensitivity.csv; --series adds sweep_series.csv with those timeseries columns\n"
            "  --cutoff  low-pass cut-off of the motion [Hz], default 6 (zero-lag 4th-order Butterworth); 0 = none\n"
            "  --passive inverse dynamics: include the passive muscle forces and the joint damping\n"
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

/* sweep-status and gather: a sweep folder and options */
static int sweep_folder_main(const char *cmd, int argc, char **argv) {
    const char *dir = NULL;
    GatherOptions g = {0};
    g.plots = 1;
    g.every = 1;
    int is_gather = !strcmp(cmd, "gather");
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (is_gather && !strcmp(a, "--series") && v) {
            g.series = v, i++;
        } else if (is_gather && !strcmp(a, "--response") && v) {
            g.response = v, i++;
        } else if (is_gather && !strcmp(a, "--every") && v) {
            char *end;
            long n = strtol(v, &end, 10);
            if (*end || n < 1 || n > 1000000000L) {
                fprintf(stderr, "elbowsim: --every takes a whole number >= 1, not '%s'\n", v);
                return ELBOW_EXIT_USAGE;
            }
            g.every = (int)n, i++;
        } else if (is_gather && !strcmp(a, "--no-plots")) {
            g.plots = 0;
        } else if (is_gather && (!strcmp(a, "--quiet") || !strcmp(a, "-q"))) {
            g.quiet = 1;
        } else if (a[0] == '-' || dir) {
            fprintf(stderr, "elbowsim: %s: unexpected argument '%s'\n", cmd, a);
            usage(stderr);
            return ELBOW_EXIT_USAGE;
        } else {
            dir = a;
        }
    }
    if (!dir) {
        fprintf(stderr, "elbowsim: %s needs a sweep folder\n", cmd);
        return ELBOW_EXIT_USAGE;
    }
    ElbowError err = {0, ""};
    run_install_signal_handlers();
    int rc = is_gather ? gather_sweep(dir, &g, &err) : sweep_status(dir, stdout, &err);
    if (rc) fprintf(stderr, "elbowsim: error: %s\n", err.msg);
    return rc;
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
            char design[4096];
            snprintf(design, sizeof design, "%s/design.csv", argv[2]);
            if (stat(design, &st) == 0) { /* a sweep folder: gathered anew, with its figures */
                GatherOptions g = {0};
                g.plots = 1;
                g.quiet = 1;
                g.every = 1;
                rc = gather_sweep(argv[2], &g, &perr);
                DIR *dd = rc ? NULL : opendir(argv[2]);
                for (struct dirent *e; dd && (e = readdir(dd)) != NULL;) {
                    size_t l = strlen(e->d_name);
                    if (!strncmp(e->d_name, "sweep_", 6) && l > 4 && !strcmp(e->d_name + l - 4, ".png") && made.n < PLOT_MAX_FILES)
                        snprintf(made.name[made.n++], sizeof made.name[0], "%s", e->d_name);
                }
                if (dd) closedir(dd);
            } else if (stat(sweep, &st) == 0) rc = plot_sweep_files(argv[2], &made, &perr);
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
    if (!strcmp(cmd, "sweep-status") || !strcmp(cmd, "gather")) return sweep_folder_main(cmd, argc, argv);
    if (strcmp(cmd, "run") && strcmp(cmd, "check") && strcmp(cmd, "moment-arms") && strcmp(cmd, "sweep")) {
        fprintf(stderr, "elbowsim: unknown command '%s'\n", cmd);
        usage(stderr);
        return ELBOW_EXIT_USAGE;
    }
    const char *scene = NULL;
    const char *overrides[MAX_OVERRIDES];
    int noverrides = 0, force = 0, allow_large = 0, quiet = 0, coordinate = 0, frames = 0, video = 0, plots = 1;
    double step_deg = 10;
    const char *sweep_index = NULL;
    SweepOptions so = {0};
    so.jobs = 1;
    so.chunk = 1;
    so.gather = 1;
    int is_sweep = !strcmp(cmd, "sweep");
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(cmd, "run") && !strcmp(a, "--sweep-index")) {
            if (!v) {
                fprintf(stderr, "elbowsim: --sweep-index takes design rows: 3, 0-9 or 1,4,7-9\n");
                return ELBOW_EXIT_USAGE;
            }
            sweep_index = v;
            i++;
            continue;
        }
        if ((is_sweep && (!strcmp(a, "--jobs") || !strcmp(a, "--chunk") || !strcmp(a, "--max-parallel")))) {
            char *end;
            long n = v ? strtol(v, &end, 10) : -1;
            long lo = strcmp(a, "--max-parallel") == 0 ? 0 : 1;
            if (!v || *end || n < lo || n > 10000000L) {
                fprintf(stderr, "elbowsim: %s takes a whole number >= %ld, not '%s'\n", a, lo, v ? v : "");
                return ELBOW_EXIT_USAGE;
            }
            if (!strcmp(a, "--jobs")) so.jobs = (int)(n > 1024 ? 1024 : n);
            else if (!strcmp(a, "--chunk")) so.chunk = (int)n;
            else so.max_parallel = (int)n;
            i++;
            continue;
        }
        if (is_sweep && !strcmp(a, "--slurm")) {
            so.slurm = 1;
            continue;
        }
        if (is_sweep && !strcmp(a, "--submit")) {
            so.submit = 1;
            continue;
        }
        if (is_sweep && !strcmp(a, "--no-gather")) {
            so.gather = 0;
            continue;
        }
        if (is_sweep && !strcmp(a, "--slurm-opts") && v) {
            so.slurm_opts = v;
            i++;
            continue;
        }
        if (!strcmp(a, "--set") || !strncmp(a, "--set=", 6)) {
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
    if (!strcmp(cmd, "check")) {
        ElbowModel *m = calloc(1, sizeof *m);
        if (!m) return ELBOW_EXIT_INTERNAL;
        int rc = run_load_model(scene, overrides, noverrides, m, &err);
        if (!rc) rc = sweep_check(scene, overrides, noverrides, m, &err); /* as `sweep` checks them */
        if (rc) fprintf(stderr, "elbowsim: error: %s\n", err.msg);
        else {
            for (int i = 0; i < m->nwarnings; i++) fprintf(stderr, "elbowsim: warning: %s\n", m->warnings[i]);
            printf("elbowsim: %s is valid: %d bodies, %d loads\n", scene, m->nbodies, m->nloads);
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
    memset(&res, 0, sizeof res);
    if (so.submit && !so.slurm) {
        fprintf(stderr, "elbowsim: --submit goes with --slurm\n");
        return ELBOW_EXIT_USAGE;
    }
    int rc;
    if (sweep_index) {
        rc = sweep_run_index(&opt, sweep_index, &res, &err);
    } else {
        /* a scene with a sweep: `run` runs its whole design, as `sweep` does */
        int has = sweep_scene_has_sweep(scene, overrides, noverrides, &err);
        if (has < 0) rc = -has;
        else if (has || is_sweep) {
            so.run = opt;
            rc = sweep_run(&so, &err);
        } else {
            rc = run_scene(&opt, &res, &err);
        }
    }
    if (rc) {
        fprintf(stderr, "elbowsim: error: %s\n", err.msg);
        if (res.out_dir[0]) fprintf(stderr, "elbowsim: partial output kept in %s/ (metadata.yaml says why)\n", res.out_dir);
    }
    return rc;
}
