/* A sweep folder's files and rows as they are on disk (app layer; see sweep.h): what is
 * done, failed, running or missing, design.csv read back, and `elbowsim sweep-status`. Used by
 * the sweep driver (sweep.c) and by gather (gather.c). */
#include "sweep_folder.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "output.h"

static int plain_name(const char *s) {
    if (!*s) return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') || *s == '.' ||
              *s == '-' || *s == '_'))
            return 0;
    return 1;
}

long sweep_read_file(const char *path, char **out) {
    *out = NULL;
    int fd = open(path, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return -1;
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > (64L << 20)) {
        close(fd);
        errno = EINVAL;
        return -1;
    }
    char *buf = malloc((size_t)st.st_size + 1);
    long n = 0;
    while (buf && n < st.st_size) {
        ssize_t got = read(fd, buf + n, (size_t)(st.st_size - n));
        if (got <= 0) break;
        n += got;
    }
    close(fd);
    if (!buf) return -1;
    buf[n] = '\0';
    *out = buf;
    return n;
}

/* the value of a top-level "key: value" line of metadata.yaml (quotes removed) */
int sweep_meta_value(const char *text, const char *key, char *out, size_t cap) {
    size_t kl = strlen(key);
    for (const char *l = text; l && *l; l = strchr(l, '\n'), l = l ? l + 1 : NULL) {
        if (strncmp(l, key, kl) || l[kl] != ':') continue;
        const char *v = l + kl + 1;
        while (*v == ' ') v++;
        size_t n = strcspn(v, "\n");
        int quoted = n >= 2 && v[0] == '"';
        const char *s = v + quoted;
        size_t o = 0;
        for (size_t i = 0; i < n - (size_t)quoted && o + 1 < cap; i++) {
            if (quoted && s[i] == '"') break;
            if (quoted && s[i] == '\\' && i + 1 < n) i++;
            else if (!quoted && (s[i] == '#' && i > 0 && s[i - 1] == ' ')) break;
            out[o++] = s[i];
        }
        while (o > 0 && out[o - 1] == ' ') o--;
        out[o] = '\0';
        return 1;
    }
    return 0;
}

int sweep_is_folder(const char *dir) {
    char path[ELBOW_PATH_MAX + 40], *text, kind[32] = "";
    snprintf(path, sizeof path, "%s/metadata.yaml", dir);
    if (!output_is_run_folder(dir, NULL, 0) || sweep_read_file(path, &text) < 0) return 0;
    sweep_meta_value(text, "kind", kind, sizeof kind);
    free(text);
    return !strcmp(kind, "sweep");
}

/* ------------------------------------------------------------ row states --- */

static int pid_alive(long pid) { return pid > 0 && (kill((pid_t)pid, 0) == 0 || errno == EPERM); }

/* the newest modification time of the files directly in dir */
static time_t newest_mtime(const char *dir) {
    static const char *const names[] = {"metadata.yaml", "timeseries.csv", "frames"};
    time_t t = 0;
    char path[ELBOW_PATH_MAX + 200];
    struct stat st;
    if (stat(dir, &st) == 0) t = st.st_mtime;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        if (lstat(path, &st) == 0 && st.st_mtime > t) t = st.st_mtime;
    }
    return t;
}



int sweep_find_tmp(const char *dir, const char *folder, char *tmp, size_t cap) {
    DIR *dd = opendir(dir);
    if (!dd) return 0;
    char prefix[200];
    snprintf(prefix, sizeof prefix, ".%s.tmp-", folder);
    size_t pl = strlen(prefix);
    int found = 0;
    for (struct dirent *e; (e = readdir(dd)) != NULL;)
        if (!strncmp(e->d_name, prefix, pl)) {
            snprintf(tmp, cap, "%s/%s", dir, e->d_name);
            found = 1;
            break;
        }
    closedir(dd);
    return found;
}

/* 1 alive, 0 dead (why says how it was recognised) */
int sweep_tmp_alive(const char *tmp, char *why, size_t cap) {
    char path[ELBOW_PATH_MAX + 240], *text = NULL, host[256] = "", pid[32] = "", me[256] = "";
    snprintf(path, sizeof path, "%s/metadata.yaml", tmp);
    if (sweep_read_file(path, &text) < 0) {
        if (why) snprintf(why, cap, "left %s without metadata", tmp);
        return 0;
    }
    sweep_meta_value(text, "host", host, sizeof host);
    sweep_meta_value(text, "pid", pid, sizeof pid);
    free(text);
    if (gethostname(me, sizeof me - 1) != 0) me[0] = '\0';
    if (host[0] && !strcmp(host, me)) {
        if (pid_alive(atol(pid))) return 1;
        if (why) snprintf(why, cap, "its process %s on %s is gone (killed?); it left %s", pid, host, tmp);
        return 0;
    }
    time_t age = time(NULL) - newest_mtime(tmp);
    if (age < SWEEP_STALE_SECONDS) return 1;
    if (why) snprintf(why, cap, "nothing written for %ld s by process %s on %s (killed?); it left %s", (long)age, pid, host, tmp);
    return 0;
}

SweepRowState sweep_row_state(const char *dir, const char *folder, char *why, size_t cap) {
    char path[ELBOW_PATH_MAX + 240], status[32] = "";
    if (why && cap) why[0] = '\0';
    snprintf(path, sizeof path, "%s/%s", dir, folder);
    if (output_is_run_folder(path, status, sizeof status) && !strcmp(status, "complete")) return SWEEP_ROW_DONE;
    char tmp[ELBOW_PATH_MAX + 240];
    if (sweep_find_tmp(dir, folder, tmp, sizeof tmp)) {
        if (sweep_tmp_alive(tmp, why, cap)) return SWEEP_ROW_RUNNING;
        return SWEEP_ROW_FAILED;
    }
    static const char *const ends[] = {"failed", "interrupted"};
    for (int i = 0; i < 2; i++) {
        snprintf(path, sizeof path, "%s/%s.%s", dir, folder, ends[i]);
        if (!output_is_run_folder(path, NULL, 0)) continue;
        if (why) {
            char mp[ELBOW_PATH_MAX + 260], *text = NULL, msg[1024] = "";
            snprintf(mp, sizeof mp, "%s/metadata.yaml", path);
            if (sweep_read_file(mp, &text) >= 0) sweep_meta_value(text, "message", msg, sizeof msg);
            free(text);
            snprintf(why, cap, "%s: %s", ends[i], msg[0] ? msg : "(no message)");
        }
        return SWEEP_ROW_FAILED;
    }
    return SWEEP_ROW_MISSING;
}

/* ---------------------------------------------------------- design.csv --- */

/* splits one CSV line (RFC 4180 quoting) into fields; returns the count or -1 */
static int csv_split(char *line, char **fields, int cap) {
    int n = 0;
    char *p = line;
    for (;;) {
        if (n >= cap) return -1;
        if (*p == '"') {
            char *o = ++p;
            fields[n++] = o;
            for (;;) {
                if (!*p) return -1;
                if (*p == '"' && p[1] == '"') {
                    *o++ = '"';
                    p += 2;
                } else if (*p == '"') {
                    p++;
                    break;
                } else {
                    *o++ = *p++;
                }
            }
            *o = '\0';
            if (*p == ',') {
                p++;
                continue;
            }
            return *p ? -1 : n;
        }
        fields[n++] = p;
        char *c = strchr(p, ',');
        if (!c) return n;
        *c = '\0';
        p = c + 1;
    }
}

int sweep_table_read(const char *dir, SweepTable *t, ElbowError *err) {
    memset(t, 0, sizeof *t);
    char path[ELBOW_PATH_MAX + 40], *text = NULL;
    snprintf(path, sizeof path, "%s/design.csv", dir);
    if (!sweep_is_folder(dir))
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s is not a sweep folder (no metadata.yaml with 'format: %s' and 'kind: sweep')",
                          dir, OUTPUT_FORMAT);
    if (sweep_read_file(path, &text) < 0) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot read: %s", path, strerror(errno));
    long lines = 0;
    for (char *c = text; *c; c++) lines += *c == '\n';
    char *fields[ELBOW_MAX_SWEEP_KEYS + 3];
    char *save = NULL, *line = strtok_r(text, "\n", &save);
    int rc = 0;
    int nf = line ? csv_split(line, fields, ELBOW_MAX_SWEEP_KEYS + 3) : -1;
    if (nf < 3 || strcmp(fields[0], "run") || strcmp(fields[1], "folder"))
        rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:1: expected the header run,folder,<keys...>", path);
    if (!rc) {
        t->nkeys = nf - 2;
        t->keys = calloc((size_t)t->nkeys, sizeof *t->keys);
        t->folder = calloc((size_t)lines + 1, sizeof *t->folder);
        t->value = calloc(((size_t)lines + 1) * (size_t)t->nkeys, sizeof *t->value);
        if (!t->keys || !t->folder || !t->value) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        for (int k = 0; k < t->nkeys && !rc; k++)
            if (!(t->keys[k] = strdup(fields[k + 2]))) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    long ln = 1;
    while (!rc && (line = strtok_r(NULL, "\n", &save)) != NULL) {
        ln++;
        nf = csv_split(line, fields, ELBOW_MAX_SWEEP_KEYS + 3);
        if (nf != t->nkeys + 2 || atol(fields[0]) != t->nrows || !plain_name(fields[1])) {
            rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:%ld: expected row %ld with its folder and %d values", path, ln,
                            t->nrows, t->nkeys);
            break;
        }
        long r = t->nrows;
        if (!(t->folder[r] = strdup(fields[1]))) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        for (int k = 0; k < t->nkeys && !rc; k++)
            if (!(t->value[r * t->nkeys + k] = strdup(fields[k + 2]))) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        t->nrows++;
    }
    free(text);
    if (rc) sweep_table_free(t);
    return rc;
}

void sweep_table_free(SweepTable *t) {
    for (int k = 0; k < t->nkeys && t->keys; k++) free(t->keys[k]);
    for (long r = 0; r < t->nrows; r++) {
        free(t->folder[r]);
        for (int k = 0; k < t->nkeys; k++) free(t->value[r * t->nkeys + k]);
    }
    free(t->keys);
    free(t->folder);
    free(t->value);
    memset(t, 0, sizeof *t);
}

/* --------------------------------------------------------------- status --- */

int sweep_status(const char *dir, FILE *out, ElbowError *err) {
    SweepTable t;
    if (sweep_table_read(dir, &t, err)) return err->code;
    long count[4] = {0, 0, 0, 0};
    char why[1200];
    SweepRowState *st = malloc(((size_t)t.nrows + 1) * sizeof *st);
    if (!st) {
        sweep_table_free(&t);
        return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    for (long r = 0; r < t.nrows; r++) count[st[r] = sweep_row_state(dir, t.folder[r], NULL, 0)]++;
    fprintf(out, "sweep %s: %ld runs: %ld done, %ld failed, %ld running, %ld missing\n", dir, t.nrows,
            count[SWEEP_ROW_DONE], count[SWEEP_ROW_FAILED], count[SWEEP_ROW_RUNNING], count[SWEEP_ROW_MISSING]);
    if (count[SWEEP_ROW_FAILED]) fputs("failed:\n", out);
    for (long r = 0; r < t.nrows; r++) {
        if (st[r] != SWEEP_ROW_FAILED) continue;
        sweep_row_state(dir, t.folder[r], why, sizeof why);
        why[strcspn(why, "\n")] = '\0';
        fprintf(out, "  %ld %s (", r, t.folder[r]);
        for (int k = 0; k < t.nkeys; k++) fprintf(out, "%s%s = %s", k ? ", " : "", t.keys[k], t.value[r * t.nkeys + k]);
        fprintf(out, "): %s\n", why);
    }
    free(st);
    sweep_table_free(&t);
    errno = 0;
    if (fflush(out) != 0 || ferror(out))
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "writing the status failed: %s", strerror(errno ? errno : EIO));
    return 0;
}
