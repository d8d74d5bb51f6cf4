/* The run report page (report.h): one self-contained report.html per run folder. */
#include "report.h"

#include <dirent.h>
#include <limits.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "muscle_law.h"
#include "output.h"
#include "run.h"
#include "vec3.h"

/* the whole of a small text file, NUL-terminated (NULL if it cannot be read) */
static char *read_text(const char *path, size_t max) {
    FILE *f = fopen(path, "r");
    if (!f) return NULL;
    char *buf = malloc(max + 1);
    size_t n = buf ? fread(buf, 1, max, f) : 0;
    fclose(f);
    if (buf) buf[n] = '\0';
    return buf;
}

static void html_text(FILE *f, const char *s) {
    for (; s && *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '&': fputs("&amp;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
    }
}

/* a relative URL of a file name made by elbowsim (letters, digits, _-.): percent-encode the rest */
static void html_url(FILE *f, const char *s) {
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
            c == '.' || c == '/')
            fputc(c, f);
        else fprintf(f, "%%%02X", c);
    }
}

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* the figures: every *.png directly in the run folder, sorted by name */
static int list_figures(const char *dir, char ***names) {
    *names = NULL;
    DIR *d = opendir(dir);
    if (!d) return 0;
    int n = 0, cap = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        size_t len = strlen(e->d_name);
        if (len < 5 || strcmp(e->d_name + len - 4, ".png") || e->d_name[0] == '.') continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 16;
            char **g = realloc(*names, (size_t)cap * sizeof *g);
            if (!g) break;
            *names = g;
        }
        (*names)[n] = strdup(e->d_name);
        if ((*names)[n]) n++;
    }
    closedir(d);
    if (n) qsort(*names, (size_t)n, sizeof **names, by_name);
    return n;
}

/* frames/frame_000001.png ... as the run writes them: the count of consecutive ones */
static long count_frames(const char *dir) {
    char path[ELBOW_PATH_MAX + 64];
    struct stat st;
    long n = 0;
    for (;;) {
        snprintf(path, sizeof path, "%s/frames/frame_%06ld.png", dir, n + 1);
        if (stat(path, &st) != 0) return n;
        n++;
    }
}

static const char report_css[] =
    "body{font-family:sans-serif;margin:1.5em auto;max-width:1100px;color:#222;background:#fff}"
    "h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:1.6em}"
    "table{border-collapse:collapse;font-size:.85em}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
    "th:first-child,td:first-child{text-align:left}pre{background:#f6f6f6;padding:.6em;overflow:auto;max-height:28em;"
    "font-size:.8em}.fig figure{display:inline-block;width:47%;margin:.5em 1%;vertical-align:top}.fig img{max-width:100%;border:1px solid #ddd;margin:.3em 0}.warn{color:#a40}"
    "#player img{max-width:100%;border:1px solid #ddd;display:block}#player input{width:70%}"
    "video{max-width:100%;border:1px solid #ddd;display:block}#selftest{font-family:monospace}";

/* the page's script: the frame scrubber (slider + play/pause at the run's fps) and, when the
 * page is opened as report.html#selftest, a self-test that writes its verdict into #selftest
 * (every image loaded, the scrubber changes the frame, play advances it, frames.mp4 decodes, lasts
 * its frames at the run's fps and its last frame decodes after a seek) for headless checks */
static const char report_js[] =
    "(function(){'use strict';\n"
    "var errors=[];window.addEventListener('error',function(e){\n"
    "  if(e.target&&e.target!==window&&e.target.tagName)return;/* an image or the video: checked on its own below */\n"
    "  errors.push(String(e.message||e));},true);\n"
    "var consoleError=console.error;console.error=function(){errors.push(Array.prototype.join.call(arguments,' '));\n"
    "  return consoleError.apply(console,arguments);};\n"
    "var P=document.getElementById('player'),img=null,slider=null,btn=null,label=null,timer=null,n=0,fps=10;\n"
    "function name(i){var s=String(i);while(s.length<6)s='0'+s;return 'frames/frame_'+s+'.png';}\n"
    "function show(i){i=Math.max(1,Math.min(n,i|0));slider.value=String(i);img.src=name(i);\n"
    "  label.textContent='frame '+i+' of '+n+' (t = '+((i-1)/fps).toFixed(3)+' s)';}\n"
    "function play(){if(timer)return;btn.textContent='pause';timer=setInterval(function(){\n"
    "  var i=(slider.value|0)+1;if(i>n)i=1;show(i);},1000/fps);}\n"
    "function pause(){if(timer)clearInterval(timer);timer=null;btn.textContent='play';}\n"
    "if(P){n=parseInt(P.getAttribute('data-frames'),10);fps=parseFloat(P.getAttribute('data-fps'))||10;\n"
    "  img=document.getElementById('frame');slider=document.getElementById('scrub');btn=document.getElementById('play');\n"
    "  label=document.getElementById('framelabel');\n"
    "  slider.addEventListener('input',function(){pause();show(slider.value|0);});\n"
    "  btn.addEventListener('click',function(){if(timer)pause();else play();});show(1);}\n"
    "function loaded(im){return new Promise(function(res){if(im.complete)res(im.naturalWidth>0);\n"
    "  else{im.addEventListener('load',function(){res(im.naturalWidth>0);});im.addEventListener('error',function(){res(false);});}});}\n"
    ;
/* the rest of the script (two literals: C99 compilers need only 4095 characters in one) */
static const char report_js_checks[] =
    "function videoLoaded(v){return new Promise(function(res){if(v.error)res({ok:false,why:'error '+v.error.code});\n"
    "  else if(v.readyState>=2)res({ok:true});else{v.addEventListener('loadeddata',function(){res({ok:true});});\n"
    "  v.addEventListener('error',function(){res({ok:false,why:'error '+(v.error?v.error.code:'?')});});v.load();}});}\n"
    "function videoSeek(v,t){return new Promise(function(res){v.currentTime=t;var k=0,h=setInterval(function(){k++;\n"
    "  if(v.error){clearInterval(h);res({ok:false,why:'error '+v.error.code});}\n"
    "  else if(!v.seeking&&v.readyState>=2){clearInterval(h);res({ok:true});}\n"
    "  else if(k>2500){clearInterval(h);res({ok:false,why:'seek to '+t.toFixed(3)+' s did not finish in 50 s'});}},20);});}\n"
    "function wait(ms){return new Promise(function(r){setTimeout(r,ms);});}\n"
    "async function selftest(){var out=document.getElementById('selftest'),fail=[];\n"
    "  var imgs=Array.prototype.slice.call(document.images),ok=0;\n"
    "  for(var k=0;k<imgs.length;k++){if(await loaded(imgs[k]))ok++;else fail.push('image did not load: '+imgs[k].getAttribute('src'));}\n"
    "  var scrub='no frames';\n"
    "  if(P&&n>1){var before=img.src;slider.value=String(n);slider.dispatchEvent(new Event('input'));\n"
    "    if(img.src===before)fail.push('the scrubber did not change the frame');\n"
    "    else if(!(await loaded(img)))fail.push('frame '+n+' did not load');\n"
    "    show(1);btn.click();await wait(3000/fps);var at=slider.value|0;btn.click();\n"
    "    if(!(at>1))fail.push('play did not advance the frame');if(timer)fail.push('pause did not stop');\n"
    "    scrub='scrubbed to '+n+', played to '+at;}\n"
    "  var V=document.getElementById('video'),vid='';\n"
    "  if(V){var r=await videoLoaded(V);if(!r.ok)fail.push('video did not load: '+r.why);else{\n"
    "    var vfps=parseFloat(V.getAttribute('data-fps'))||10,vn=parseInt(V.getAttribute('data-frames'),10)||0,want=vn/vfps;\n"
    "    if(!(V.videoWidth>0&&V.videoHeight>0))fail.push('video has no picture');\n"
    "    if(!(vn>0))fail.push('metadata.yaml gives no frame count for the video');\n"
    "    else if(!(Math.abs(V.duration-want)<=1.5/vfps+0.05))fail.push('video lasts '+V.duration+' s, metadata says '+want+' s');\n"
    "    var s=await videoSeek(V,Math.max(0,V.duration-0.5/vfps));if(!s.ok)fail.push('the last frame does not decode: '+s.why);\n"
    "    vid='; video '+V.videoWidth+'x'+V.videoHeight+', '+V.duration.toFixed(3)+' s'+(s.ok?', last frame decoded':'');}}\n"
    "  if(errors.length)fail.push('script errors: '+errors.join('; '));\n"
    "  out.textContent=(fail.length?'SELFTEST FAIL ':'SELFTEST PASS ')+ok+'/'+imgs.length+' images loaded; '+scrub+\n"
    "    vid+(fail.length?'; '+fail.join('; '):'');}\n"
    "if(location.hash==='#selftest')window.addEventListener('load',function(){selftest();});\n"
    "})();\n";

/* the model part of the page: bodies and masses, muscles, the moment-arm table */
static void model_section(FILE *f, const ElbowModel *m) {
    fputs("<h2>Model</h2>\n<table><tr><th>body</th><th>mass [kg]</th><th>centre of mass [m]</th><th>mesh</th></tr>\n", f);
    for (int i = 0; i < m->nbodies; i++) {
        const MassProps *mp = &m->own_mass[i];
        fputs("<tr><td>", f);
        html_text(f, m->bodies[i].name);
        fprintf(f, "</td><td>%.4g</td><td>%.4f, %.4f, %.4f</td><td>", mp->mass, mp->com[0], mp->com[1], mp->com[2]);
        html_text(f, m->bodies[i].mesh_path);
        fputs("</td></tr>\n", f);
    }
    fputs("</table>\n<h3>Muscles</h3>\n<table><tr><th>muscle</th><th>law</th><th>path points</th><th>wraps</th>"
          "<th>neuron</th></tr>\n",
          f);
    for (int i = 0; i < m->nmuscles; i++) {
        const MuscleDef *md = &m->muscles[i];
        fputs("<tr><td>", f);
        html_text(f, md->name);
        fputs("</td><td>", f);
        html_text(f, md->law >= 0 && md->law < MUSCLE_LAW_COUNT ? muscle_law_names[md->law] : "?");
        fprintf(f, "</td><td>%d</td><td>%d</td><td>", md->npoints, md->nwraps);
        html_text(f, md->neuron >= 0 ? m->neurons[md->neuron].name : "none");
        fputs("</td></tr>\n", f);
    }
    fputs("</table>\n", f);
    if (m->nmuscles == 0) return;
    for (int c = 0; c < COORDINATE_COUNT; c++) {
        ElbowError err = {0, ""};
        long rows = run_moment_arms(m, c, 15.0, NULL, NULL, 0, &err);
        double *q = rows > 0 ? malloc((size_t)rows * sizeof *q) : NULL;
        double *arms = rows > 0 ? malloc((size_t)rows * (size_t)m->nmuscles * sizeof *arms) : NULL;
        if (q && arms && run_moment_arms(m, c, 15.0, q, arms, rows, &err) == rows) {
            fprintf(f, "<h3>Moment arms over %s [cm] (positive = %s)</h3>\n<table><tr><th>%s [deg]</th>",
                    coordinate_name((Coordinate)c), c == COORD_FLEXION ? "flexor" : "pronator",
                    coordinate_name((Coordinate)c));
            for (int i = 0; i < m->nmuscles; i++) {
                fputs("<th>", f);
                html_text(f, m->muscles[i].name);
                fputs("</th>", f);
            }
            fputs("</tr>\n", f);
            for (long r = 0; r < rows; r++) {
                fprintf(f, "<tr><td>%.1f</td>", RAD2DEG(q[r]));
                for (int i = 0; i < m->nmuscles; i++) fprintf(f, "<td>%.2f</td>", 100.0 * arms[r * m->nmuscles + i]);
                fputs("</tr>\n", f);
            }
            fputs("</table>\n", f);
        } else {
            fputs("<p class=\"warn\">moment arms: ", f);
            html_text(f, err.msg);
            fputs("</p>\n", f);
        }
        free(q);
        free(arms);
    }
}

/* the "frames: N" line of metadata.yaml (frames drawn: piped to frames.mp4 and/or written as PNG);
 * 0 when it is missing */
static long metadata_frames(const char *meta) {
    const char *p = meta ? strstr(meta, "\nframes: ") : NULL;
    return p ? strtol(p + 9, NULL, 10) : 0;
}

/* the warnings block of metadata.yaml: the kinds that happened (count > 0) */
static int metadata_warnings(FILE *f, const char *meta) {
    const char *w = meta ? strstr(meta, "\nwarnings:\n") : NULL;
    int n = 0;
    if (!w) return 0;
    for (const char *p = w + 11; *p == ' '; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : p + strlen(p)) {
        const char *end = strchr(p, '\n');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        char line[512];
        snprintf(line, sizeof line, "%.*s", (int)(len < sizeof line - 1 ? len : sizeof line - 1), p);
        if (!strstr(line, "{count: 0,")) {
            fputs("<li>simulation: ", f);
            html_text(f, line + strspn(line, " "));
            fputs("</li>\n", f);
            n++;
        }
        if (!end) break;
    }
    return n;
}

int report_write(const char *dir, int quiet, ElbowError *err) {
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return elbow_fail(err, ELBOW_EXIT_USAGE, "%s is not a run folder (no such folder)", dir);
    if (!output_is_run_folder(dir, NULL, 0))
        return elbow_fail(err, ELBOW_EXIT_OUTPUT,
                          "%s is not a folder elbowsim made (its metadata.yaml has no 'format: " OUTPUT_FORMAT
                          "' line), so report will not write report.html into it",
                          dir);
    char path[ELBOW_PATH_MAX + 200], tmp[ELBOW_PATH_MAX + 240];
    snprintf(path, sizeof path, "%s/metadata.yaml", dir);
    char *meta = read_text(path, 1 << 20);
    snprintf(path, sizeof path, "%s/scene.resolved.yaml", dir);
    char *scene = read_text(path, 4 << 20);
    /* the model, from the resolved scene (its meshes are in the folder) */
    ElbowModel *m = scene ? calloc(1, sizeof *m) : NULL;
    ElbowError merr = {0, ""};
    int have_model = m && run_load_model(path, NULL, 0, m, &merr) == 0;
    char **figs = NULL;
    int nfigs = list_figures(dir, &figs);
    long nframes = count_frames(dir);
    /* frames.mp4 (--video): a regular file, and the frame count metadata.yaml gives for it */
    snprintf(path, sizeof path, "%s/frames.mp4", dir);
    int have_video = stat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
    long video_frames = metadata_frames(meta);
    snprintf(tmp, sizeof tmp, "%s/.report.html.tmp-%ld", dir, (long)getpid());
    unlink(tmp); /* a leftover of this pid */
    FILE *f = output_fopen_new(tmp);
    int rc = 0;
    if (!f) rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", tmp, strerror(errno));
    if (!rc) {
        char real[PATH_MAX];
        const char *named = realpath(dir, real) ? real : dir;
        const char *base = strrchr(named, '/');
        base = base && base[1] ? base + 1 : named;
        fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>elbowsim run: ", f);
        html_text(f, base);
        fprintf(f, "</title>\n<style>%s</style>\n</head><body>\n<h1>elbowsim run: ", report_css);
        html_text(f, base);
        fputs("</h1>\n<p id=\"selftest\"></p>\n", f);
        /* warnings first: they are what a reader must not miss */
        fputs("<h2>Warnings</h2>\n<ul class=\"warn\">\n", f);
        int nw = 0;
        if (have_model)
            for (int i = 0; i < m->nwarnings; i++, nw++) {
                fputs("<li>model: ", f);
                html_text(f, m->warnings[i]);
                fputs("</li>\n", f);
            }
        else if (scene) {
            fputs("<li>the model could not be loaded from scene.resolved.yaml: ", f);
            html_text(f, merr.msg);
            fputs("</li>\n", f);
            nw++;
        }
        nw += metadata_warnings(f, meta);
        if (!nw) fputs("<li style=\"color:#080\">none</li>\n", f);
        fputs("</ul>\n", f);
        if (nframes > 0) {
            double fps = have_model && m->render.fps > 0 ? m->render.fps : 10.0;
            fprintf(f, "<h2>Frames</h2>\n<div id=\"player\" data-frames=\"%ld\" data-fps=\"%.9g\">\n"
                       "<img id=\"frame\" src=\"frames/frame_000001.png\" alt=\"frame\">\n"
                       "<button id=\"play\" type=\"button\">play</button> "
                       "<input id=\"scrub\" type=\"range\" min=\"1\" max=\"%ld\" value=\"1\" step=\"1\"> "
                       "<span id=\"framelabel\"></span>\n</div>\n",
                    nframes, fps, nframes);
        }
        if (have_video) {
            /* the run's frames.mp4 (H.264, --video); the self-test checks that it decodes */
            fprintf(f, "<h2>Video</h2>\n<video id=\"video\" src=\"frames.mp4\" controls preload=\"auto\" muted"
                       " playsinline data-frames=\"%ld\" data-fps=\"%.9g\"></video>\n",
                    video_frames, have_model && m->render.fps > 0 ? m->render.fps : 10.0);
        }
        if (nfigs) {
            fputs("<h2>Figures</h2>\n<div class=\"fig\">\n", f);
            for (int i = 0; i < nfigs; i++) {
                fputs("<figure><img src=\"", f);
                html_url(f, figs[i]);
                fputs("\" alt=\"", f);
                html_text(f, figs[i]);
                fputs("\"><figcaption>", f);
                html_text(f, figs[i]);
                fputs("</figcaption></figure>\n", f);
            }
            fputs("</div>\n", f);
        }
        if (have_model) model_section(f, m);
        fputs("<h2>Metadata (metadata.yaml)</h2>\n<pre>", f);
        html_text(f, meta ? meta : "(missing)");
        fputs("</pre>\n<h2>Resolved scene (scene.resolved.yaml)</h2>\n<pre>", f);
        /* a sweep folder has none: each of its runs has its own */
        html_text(f, scene ? scene : "(none here: a sweep's runs each have theirs, in their own folders)");
        fprintf(f, "</pre>\n<script>\n%s%s</script>\n</body></html>\n", report_js, report_js_checks);
        rc = output_fclose_checked(f, tmp, err);
        snprintf(path, sizeof path, "%s/report.html", dir);
        if (!rc && rename(tmp, path) != 0)
            rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot put in place: %s", path, strerror(errno));
        if (rc) unlink(tmp);
        else if (!quiet) printf("%s\n", path);
    }
    for (int i = 0; i < nfigs; i++) free(figs[i]);
    free(figs);
    if (m) model_free(m);
    free(m);
    free(meta);
    free(scene);
    return rc;
}
