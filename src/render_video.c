/* render_video: frames.mp4 from a run's PNG frames through ffmpeg (render.h's
 * render_assemble_video). No GL: it lives in the library itself, not in the renderer module
 * (render_loader.c), so that it sees the process's interrupt flag. */
#include "render.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "interrupt.h"

extern char **environ;

/* full path of an executable on PATH, or 0 */
static int find_on_path(const char *name, char *out, size_t n) {
    const char *path = getenv("PATH");
    if (!path) return 0;
    const char *p = path;
    for (;;) {
        const char *end = strchr(p, ':');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        if (len == 0) snprintf(out, n, "./%s", name);
        else snprintf(out, n, "%.*s/%s", (int)len, p, name);
        struct stat st;
        if (stat(out, &st) == 0 && S_ISREG(st.st_mode) && access(out, X_OK) == 0) return 1;
        if (!end) break;
        p = end + 1;
    }
    return 0;
}

/* lowest N of frame_NNNNNN.png in dir, -1 if none, -2 if the folder cannot be read */
static long first_frame(const char *dir) {
    DIR *dp = opendir(dir);
    if (!dp) return -2;
    long best = -1;
    struct dirent *e;
    while ((e = readdir(dp))) {
        const char *nm = e->d_name;
        if (strlen(nm) != 16 || strncmp(nm, "frame_", 6) || strcmp(nm + 12, ".png")) continue;
        long v = 0;
        int ok = 1;
        for (int k = 6; k < 12; k++) {
            if (nm[k] < '0' || nm[k] > '9') ok = 0;
            v = v * 10 + (nm[k] - '0');
        }
        if (ok && (best < 0 || v < best)) best = v;
    }
    closedir(dp);
    return best;
}

int render_assemble_video(const char *frames_dir, double fps, const char *out_mp4, ElbowError *err) {
    char ffmpeg[4096];
    if (!find_on_path("ffmpeg", ffmpeg, sizeof ffmpeg)) {
        elbow_fail(err, ELBOW_EXIT_RENDER,
                   "video: ffmpeg was not found on PATH, so no video was made; the PNG frames are "
                   "kept in %s (install ffmpeg, or run: ffmpeg -framerate %g -i %s/frame_%%06d.png "
                   "-c:v libx264 -pix_fmt yuv420p %s)",
                   frames_dir, fps, frames_dir, out_mp4);
        return 1;
    }
    if (!(isfinite(fps) && fps > 0.0))
        return elbow_fail(err, ELBOW_EXIT_RENDER, "video: frame rate must be positive, got %g", fps);
    long start = first_frame(frames_dir);
    if (start == -2)
        return elbow_fail(err, ELBOW_EXIT_RENDER, "video: cannot read the frames folder '%s': %s", frames_dir, strerror(errno));
    if (start < 0)
        return elbow_fail(err, ELBOW_EXIT_RENDER, "video: no frame_NNNNNN.png files in '%s'", frames_dir);
    /* ffmpeg writes into a private folder next to out_mp4 (mkdtemp, 0700: nothing can be
     * planted there), and the finished file is renamed over out_mp4 (rename replaces a
     * symlink at that name, never its target) */
    char priv[ELBOW_PATH_MAX + 64], tmp_mp4[ELBOW_PATH_MAX + 96];
    {
        const char *slash = strrchr(out_mp4, '/');
        int dl = slash ? (int)(slash - out_mp4) : 1;
        if ((size_t)snprintf(priv, sizeof priv, "%.*s/.video-XXXXXX", dl, slash ? out_mp4 : ".") >= sizeof priv)
            return elbow_fail(err, ELBOW_EXIT_OUTPUT, "video: path too long: %s", out_mp4);
    }
    if (!mkdtemp(priv))
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "video: cannot create a temporary folder next to '%s': %s", out_mp4,
                          strerror(errno));
    snprintf(tmp_mp4, sizeof tmp_mp4, "%s/video.mp4", priv);
    char rate[64], startnum[32], input[ELBOW_PATH_MAX + 64], output[ELBOW_PATH_MAX + 112];
    snprintf(rate, sizeof rate, "%.17g", fps);
    snprintf(startnum, sizeof startnum, "%ld", start);
    /* "file:" keeps ffmpeg from reading a ':' in the path as a protocol name */
    snprintf(input, sizeof input, "file:%s/frame_%%06d.png", frames_dir);
    snprintf(output, sizeof output, "file:%s", tmp_mp4);
    char *argv[] = {ffmpeg, "-hide_banner", "-nostdin", "-loglevel", "error", "-n",
                    "-framerate", rate, "-start_number", startnum, "-i", input,
                    "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
                    "-fflags", "+bitexact", "-flags:v", "+bitexact", "-map_metadata", "-1",
                    "-f", "mp4", output, NULL};
    int pfd[2];
    if (pipe(pfd) != 0) {
        int e = errno;
        rmdir(priv);
        return elbow_fail(err, ELBOW_EXIT_RENDER, "video: pipe failed: %s", strerror(e));
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, pfd[1], 2);
    posix_spawn_file_actions_addclose(&fa, pfd[0]);
    posix_spawn_file_actions_addclose(&fa, pfd[1]);
    pid_t pid;
    int rc = posix_spawn(&pid, ffmpeg, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    close(pfd[1]);
    if (rc != 0) {
        close(pfd[0]);
        rmdir(priv);
        return elbow_fail(err, ELBOW_EXIT_RENDER, "video: cannot start %s: %s", ffmpeg, strerror(rc));
    }
    /* keep the tail of ffmpeg's messages for the error report; poll so that SIGINT/SIGTERM
     * stop ffmpeg at once */
    char tail[1024];
    size_t nt = 0;
    char buf[512];
    int interrupted = 0;
    for (;;) {
        if (elbow_interrupted()) {
            interrupted = 1;
            kill(pid, SIGTERM);
            break;
        }
        struct pollfd pf = {pfd[0], POLLIN, 0};
        int pr = poll(&pf, 1, 100);
        if (pr < 0 && errno == EINTR) continue;
        if (pr <= 0) {
            if (pr < 0) break;
            continue;
        }
        ssize_t got = read(pfd[0], buf, sizeof buf);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) break;
        size_t cap = sizeof tail - 1, g = (size_t)got;
        const char *src = buf;
        if (g > cap) {
            src += g - cap;
            g = cap;
        }
        if (nt + g > cap) {
            size_t drop = nt + g - cap;
            memmove(tail, tail + drop, nt - drop);
            nt -= drop;
        }
        memcpy(tail + nt, src, g);
        nt += g;
    }
    tail[nt] = '\0';
    close(pfd[0]);
    int status = 0;
    for (;;) {
        pid_t w = waitpid(pid, &status, 0);
        if (w == pid) break;
        if (w < 0 && errno != EINTR) {
            int e = errno;
            unlink(tmp_mp4);
            rmdir(priv);
            return elbow_fail(err, ELBOW_EXIT_RENDER, "video: waitpid failed: %s", strerror(e));
        }
        /* a signal while waiting: ffmpeg is stopped too */
        if (elbow_interrupted() && !interrupted) {
            interrupted = 1;
            kill(pid, SIGTERM);
        }
    }
    if (interrupted || elbow_interrupted()) {
        unlink(tmp_mp4);
        rmdir(priv);
        return elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "video: interrupted by signal; ffmpeg stopped");
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        unlink(tmp_mp4);
        rmdir(priv);
        while (nt > 0 && (tail[nt - 1] == '\n' || tail[nt - 1] == '\r')) tail[--nt] = '\0';
        return elbow_fail(err, ELBOW_EXIT_RENDER, "video: ffmpeg failed (%s %d) making '%s' from %s/frame_%%06d.png: %s",
                          WIFEXITED(status) ? "exit status" : "signal",
                          WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status), out_mp4, frames_dir,
                          nt ? tail : "(no message)");
    }
    struct stat vst;
    if (lstat(tmp_mp4, &vst) != 0 || !S_ISREG(vst.st_mode)) {
        unlink(tmp_mp4);
        rmdir(priv);
        return elbow_fail(err, ELBOW_EXIT_RENDER, "video: ffmpeg reported success but wrote no file for '%s'", out_mp4);
    }
    if (rename(tmp_mp4, out_mp4) != 0) {
        int e = errno;
        unlink(tmp_mp4);
        rmdir(priv);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "video: cannot rename %s to %s: %s", tmp_mp4, out_mp4, strerror(e));
    }
    rmdir(priv);
    return 0;
}
