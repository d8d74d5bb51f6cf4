/* PLplot figures of a run folder and of a parameter sweep (see plot.h). */
#include "plot.h"

#include "model.h" /* coordinate_names */

#include <errno.h>
#include <math.h>
#include <plplot.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "interrupt.h"
#include "output.h"

#define PLOT_PATH_MAX 4096
#define CSV_READ_BUFFER (1 << 20)

/* cmap0: 0 background, 1 axes and text, 2 grid, 3.. the lines */
#define COL_BG 0
#define COL_FG 1
#define COL_GRID 2
#define COL_LINE0 3
#define NLINE_COLOURS 10

/* the plot area in normalised page coordinates; the legend goes right of it, so the
 * right edge moves left for long labels (measured: 9.6 px per character of legend text,
 * plus ~100 px for the line sample, margins and box); longer labels are shortened */
#define PANEL_X0 0.10
#define PANEL_X1_MAX 0.80
#define PANEL_X1_MIN 0.55
#define LEGEND_PX_PER_CHAR 9.6
#define LEGEND_PX_FIXED 110.0
#define LEGEND_MAX_CHARS 34
#define LEGEND_GAP 0.012 /* between the axes and the legend, as a fraction of the figure width */

static const int line_rgb[NLINE_COLOURS][3] = {
    {31, 119, 180},  /* blue */
    {214, 39, 40},   /* red */
    {44, 160, 44},   /* green */
    {255, 127, 14},  /* orange */
    {148, 103, 189}, /* purple */
    {140, 86, 75},   /* brown */
    {227, 119, 194}, /* pink */
    {23, 190, 207},  /* cyan */
    {188, 189, 34},  /* olive */
    {110, 110, 110}, /* grey */
};

/* symbols for the sweep figures (UTF-8, drawn by plstring and in the legend) */
static const char *const sweep_symbols[] = {"\xe2\x97\x8f", "\xe2\x96\xa0", "\xe2\x96\xb2",
                                            "\xe2\x97\x86", "\xe2\x96\xbc", "\xe2\x97\x8b",
                                            "\xe2\x96\xa1", "\xe2\x96\xb3"};
#define NSYMBOLS ((int)(sizeof sweep_symbols / sizeof sweep_symbols[0]))

int plot_available(void) { return 1; }

void plot_line_rgb(int i, int rgb[3]) {
    if (i < 0) i = 0;
    for (int k = 0; k < 3; k++) rgb[k] = line_rgb[i % NLINE_COLOURS][k];
}

/* ------------------------------------------------------------------------------------ */
/* CSV: a header of names, then rows of numbers; only the kept columns are stored        */

typedef struct {
    char path[PLOT_PATH_MAX];
    FILE *f;
    char *iobuf;
    char *line;      /* getline buffer */
    size_t line_cap;
    long lineno;     /* of the last line read */
    int ncols;
    char **names;    /* ncols, pointing into header */
    char *header;
    int *slot;       /* per column: index into col[], or -1 = parsed but not kept */
    int nslots;
    double **col;    /* per slot: nrows values */
    size_t nrows, cap;
} Csv;

static void csv_free(Csv *c) {
    if (c->f) fclose(c->f);
    free(c->iobuf);
    free(c->line);
    free(c->names);
    free(c->header);
    free(c->slot);
    if (c->col)
        for (int i = 0; i < c->nslots; i++) free(c->col[i]);
    free(c->col);
    memset(c, 0, sizeof *c);
}

/* strips the line end (\n, \r\n) and trailing blanks; returns the new length */
static size_t chomp(char *s, size_t n) {
    while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
    return n;
}

static int csv_open(Csv *c, const char *path, ElbowError *err) {
    memset(c, 0, sizeof *c);
    snprintf(c->path, sizeof c->path, "%s", path);
    c->f = fopen(path, "rb");
    if (!c->f) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot open: %s", path, strerror(errno));
    c->iobuf = malloc(CSV_READ_BUFFER);
    if (c->iobuf) setvbuf(c->f, c->iobuf, _IOFBF, CSV_READ_BUFFER);
    errno = 0;
    ssize_t got = getline(&c->line, &c->line_cap, c->f);
    c->lineno = 1;
    /* leading "# " comment lines (the study tables state their filter and method) */
    while (got >= 2 && c->line[0] == '#' && c->line[1] == ' ') {
        got = getline(&c->line, &c->line_cap, c->f);
        c->lineno++;
    }
    if (got < 0) {
        if (ferror(c->f))
            return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot read: %s", path, strerror(errno));
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:1: the file is empty (expected a header line)", path);
    }
    size_t n = chomp(c->line, (size_t)got);
    if (n == 0) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:1: empty header line", path);
    if (memchr(c->line, '\0', n))
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:1: the header contains a NUL byte (not a CSV file?)", path);
    c->header = malloc(n + 1);
    if (!c->header) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: out of memory", path);
    memcpy(c->header, c->line, n + 1);
    int ncols = 1;
    for (size_t i = 0; i < n; i++) ncols += c->header[i] == ',';
    c->names = calloc((size_t)ncols, sizeof *c->names);
    c->slot = malloc((size_t)ncols * sizeof *c->slot);
    if (!c->names || !c->slot) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: out of memory", path);
    c->ncols = ncols;
    char *p = c->header;
    for (int j = 0; j < ncols; j++) {
        char *end = strchr(p, ',');
        if (end) *end = '\0';
        while (*p == ' ' || *p == '\t') p++;
        size_t len = strlen(p);
        while (len > 0 && (p[len - 1] == ' ' || p[len - 1] == '\t')) p[--len] = '\0';
        if (len == 0)
            return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:1: column %d has an empty name", path, j + 1);
        for (size_t k = 0; k < len; k++) {
            unsigned char ch = (unsigned char)p[k];
            if (ch < 0x20 || ch == '"')
                return elbow_fail(err, ELBOW_EXIT_OUTPUT,
                                  "%s:1: column %d: unexpected character in the name '%s'", path, j + 1, p);
        }
        for (int k = 0; k < j; k++)
            if (strcmp(c->names[k], p) == 0)
                return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:1: column %d: duplicate column name '%s'",
                                  path, j + 1, p);
        c->names[j] = p;
        c->slot[j] = -1;
        p = end ? end + 1 : p + len;
    }
    return 0;
}

static int csv_find(const Csv *c, const char *name) {
    for (int j = 0; j < c->ncols; j++)
        if (strcmp(c->names[j], name) == 0) return j;
    return -1;
}

/* marks column j to be stored; returns its slot */
static int csv_keep(Csv *c, int j) {
    if (c->slot[j] < 0) c->slot[j] = c->nslots++;
    return c->slot[j];
}

static int csv_grow(Csv *c) {
    size_t cap = c->cap ? 2 * c->cap : 4096;
    for (int s = 0; s < c->nslots; s++) {
        double *p = realloc(c->col[s], cap * sizeof *p);
        if (!p) return -1;
        c->col[s] = p;
    }
    c->cap = cap;
    return 0;
}

/* reads every row in one pass; every field must be a number (nan/inf allowed) */
static int csv_read_rows(Csv *c, ElbowError *err) {
    c->col = calloc((size_t)(c->nslots ? c->nslots : 1), sizeof *c->col);
    if (!c->col) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: out of memory", c->path);
    long blank_line = 0; /* first blank line seen: fine only at the end */
    for (;;) {
        errno = 0;
        ssize_t got = getline(&c->line, &c->line_cap, c->f);
        if (got < 0) {
            if (ferror(c->f))
                return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:%ld: read error: %s", c->path, c->lineno + 1,
                                  strerror(errno));
            break;
        }
        c->lineno++;
        if ((c->lineno & 4095) == 0 && elbow_interrupted())
            return elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "interrupted by signal while reading %s", c->path);
        size_t n = chomp(c->line, (size_t)got);
        if (n == 0) {
            if (!blank_line) blank_line = c->lineno;
            continue;
        }
        if (blank_line)
            return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:%ld: blank line inside the data", c->path, blank_line);
        if (memchr(c->line, '\0', n))
            return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:%ld: the line contains a NUL byte", c->path, c->lineno);
        int nfields = 1;
        for (const char *q = c->line; (q = memchr(q, ',', (size_t)(c->line + n - q))) != NULL; q++) nfields++;
        if (nfields != c->ncols)
            return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:%ld: expected %d fields (as in the header), found %d",
                              c->path, c->lineno, c->ncols, nfields);
        if (c->nrows == c->cap && csv_grow(c))
            return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: out of memory at line %ld", c->path, c->lineno);
        const char *p = c->line;
        for (int j = 0; j < c->ncols; j++) {
            char *end;
            double v = strtod(p, &end);
            while (*end == ' ' || *end == '\t') end++;
            if (end == p || (*end != ',' && *end != '\0')) {
                const char *fe = strchr(p, ',');
                int flen = fe ? (int)(fe - p) : (int)strlen(p);
                if (flen > 40) flen = 40;
                return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:%ld: field %d (%s): '%.*s' is not a number",
                                  c->path, c->lineno, j + 1, c->names[j], flen, p);
            }
            if (c->slot[j] >= 0) c->col[c->slot[j]][c->nrows] = v;
            p = *end ? end + 1 : end;
        }
        c->nrows++;
    }
    if (c->nrows == 0)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: the header has no data rows below it", c->path);
    return 0;
}

/* ------------------------------------------------------------------------------------ */
/* series: decimation and ranges                                                          */

typedef struct {
    double *x, *y;
    int n;
    const char *label;
} Series;

static void series_free(Series *s) {
    free(s->x);
    free(s->y);
    s->x = s->y = NULL;
    s->n = 0;
}

static int finite_pt(double x, double y) { return isfinite(x) && isfinite(y); }

/* copies (x, y) into s, min/max decimating to at most PLOT_MAX_POINTS points: each bucket
 * keeps its smallest and largest value in time order, so spikes and envelopes survive; a
 * bucket holding non-finite values ends with a NaN (a gap in the line) */
static int series_make(Series *s, const double *x, const double *y, size_t n, const char *label) {
    memset(s, 0, sizeof *s);
    s->label = label;
    size_t out = n <= PLOT_MAX_POINTS ? n : (size_t)PLOT_MAX_POINTS + PLOT_MAX_POINTS / 2;
    s->x = malloc((out ? out : 1) * sizeof *s->x);
    s->y = malloc((out ? out : 1) * sizeof *s->y);
    if (!s->x || !s->y) return -1;
    if (n <= PLOT_MAX_POINTS) {
        memcpy(s->x, x, n * sizeof *x);
        memcpy(s->y, y, n * sizeof *y);
        s->n = (int)n;
        return 0;
    }
    /* at most 2 points + 1 gap per bucket; PLOT_MAX_POINTS/2 buckets */
    size_t nb = PLOT_MAX_POINTS / 2, k = 0;
    for (size_t b = 0; b < nb; b++) {
        size_t i0 = b * n / nb, i1 = (b + 1) * n / nb;
        size_t imin = SIZE_MAX, imax = SIZE_MAX;
        int gap = 0;
        for (size_t i = i0; i < i1; i++) {
            if (!finite_pt(x[i], y[i])) {
                gap = 1;
                continue;
            }
            if (imin == SIZE_MAX || y[i] < y[imin]) imin = i;
            if (imax == SIZE_MAX || y[i] > y[imax]) imax = i;
        }
        if (imin != SIZE_MAX) {
            size_t a = imin < imax ? imin : imax, c = imin < imax ? imax : imin;
            s->x[k] = x[a], s->y[k] = y[a], k++;
            if (c != a) s->x[k] = x[c], s->y[k] = y[c], k++;
        }
        if (gap) s->x[k] = NAN, s->y[k] = NAN, k++;
    }
    s->n = (int)k;
    return 0;
}

/* finite range of the y values of every series; returns 0 if there is none */
static int series_yrange(const Series *s, int ns, double *lo, double *hi) {
    int any = 0;
    for (int i = 0; i < ns; i++)
        for (int k = 0; k < s[i].n; k++) {
            if (!finite_pt(s[i].x[k], s[i].y[k])) continue;
            if (!any || s[i].y[k] < *lo) *lo = s[i].y[k];
            if (!any || s[i].y[k] > *hi) *hi = s[i].y[k];
            any = 1;
        }
    return any;
}

static int series_xrange(const Series *s, int ns, double *lo, double *hi) {
    int any = 0;
    for (int i = 0; i < ns; i++)
        for (int k = 0; k < s[i].n; k++) {
            if (!isfinite(s[i].x[k])) continue;
            if (!any || s[i].x[k] < *lo) *lo = s[i].x[k];
            if (!any || s[i].x[k] > *hi) *hi = s[i].x[k];
            any = 1;
        }
    return any;
}

/* ------------------------------------------------------------------------------------ */
/* figures                                                                                */

typedef struct {
    const char *ylabel;
    Series *ser;
    int nser;
    int logy;        /* y holds log10 values; decade axis */
    int first_colour;/* line colour index of ser[0] */
    int symbols;     /* mark every point too (sweeps) */
    const char *empty_note; /* shown when no series has a finite point */
    int no_legend;   /* the series are named in another panel's legend (same colours) */
} Panel;

typedef struct {
    char dir[PLOT_PATH_MAX];
    char file[32];
    char priv[PLOT_PATH_MAX + 40];  /* dir/.plot-XXXXXX: a private folder (mkdtemp, 0700) */
    char tmp[PLOT_PATH_MAX + 80];   /* priv/file: PLplot writes here */
    char final[PLOT_PATH_MAX + 80];
    PLINT stream;
} Fig;

/* characters (not bytes) of UTF-8 text */
static int utf8_chars(const char *s) {
    int n = 0;
    for (; *s; s++) n += ((unsigned char)*s & 0xc0) != 0x80;
    return n;
}

/* copies text for PLplot, which treats '#' as its escape character; keeps at most
 * max_chars characters (0 = all), ending a shortened text with an ellipsis */
static void pl_text_n(char *dst, size_t cap, const char *src, int max_chars) {
    size_t k = 0;
    int chars = 0, total = utf8_chars(src);
    int keep = (max_chars > 0 && total > max_chars) ? max_chars - 1 : total;
    for (; *src && k + 5 < cap; src++) {
        int starts = ((unsigned char)*src & 0xc0) != 0x80;
        if (starts && chars == keep) break;
        chars += starts;
        if (*src == '#') dst[k++] = '#';
        dst[k++] = *src;
    }
    if (keep < total) {
        memcpy(dst + k, "\xe2\x80\xa6", 3);
        k += 3;
    }
    dst[k] = '\0';
}

static void pl_text(char *dst, size_t cap, const char *src) { pl_text_n(dst, cap, src, 0); }

static void set_palette(void) {
    plscmap0n(16);
    plscol0(COL_BG, 255, 255, 255);
    plscol0(COL_FG, 0, 0, 0);
    plscol0(COL_GRID, 225, 225, 225);
    for (int i = 0; i < NLINE_COLOURS; i++) plscol0(COL_LINE0 + i, line_rgb[i][0], line_rgb[i][1], line_rgb[i][2]);
    for (int i = COL_LINE0 + NLINE_COLOURS; i < 16; i++) plscol0(i, 0, 0, 0);
}

static int line_colour(int i) { return COL_LINE0 + i % NLINE_COLOURS; }
/* past the palette, lines repeat its colours with the next of PLplot's 8 line styles (1 solid,
 * 2..8 dashed and dotted patterns): 80 series stay distinguishable */
static int line_style(int i) { return 1 + (i / NLINE_COLOURS) % 8; }

int plot_line_style(int i) { return i < 0 ? 1 : line_style(i); }

/* PLplot opens its file by name and would follow a symlink planted there, so it writes into
 * a private folder nobody else can write (mkdtemp), and the finished PNG is renamed into
 * place (rename replaces a symlink at the final name, never its target) */
static int fig_begin(Fig *g, const char *dir, const char *file, ElbowError *err) {
    memset(g, 0, sizeof *g);
    snprintf(g->dir, sizeof g->dir, "%s", dir);
    snprintf(g->file, sizeof g->file, "%s", file);
    if ((size_t)snprintf(g->final, sizeof g->final, "%s/%s", dir, file) >= sizeof g->final ||
        (size_t)snprintf(g->priv, sizeof g->priv, "%s/.plot-XXXXXX", dir) >= sizeof g->priv)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: path too long", dir);
    if (!mkdtemp(g->priv)) {
        int e = errno;
        g->priv[0] = '\0';
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create a temporary folder for %s: %s", dir, file, strerror(e));
    }
    snprintf(g->tmp, sizeof g->tmp, "%s/%s", g->priv, file);
    /* PLplot exits the process when it cannot open its file: find out first */
    int fd = output_create_file(g->tmp);
    if (fd < 0 || close(fd) != 0) {
        int e = errno;
        unlink(g->tmp);
        rmdir(g->priv);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot write: %s", g->tmp, strerror(e));
    }
    plmkstrm(&g->stream);
    plsdev("pngcairo");
    plsfnam(g->tmp);
    plspage(0, 0, PLOT_WIDTH_PX, PLOT_HEIGHT_PX, 0, 0);
    plsori(0);
    set_palette();
    plinit();
    plschr(0.0, 1.05);
    plwidth(1.0);
    plcol0(COL_FG);
    return 0;
}

/* ends the stream; checks the PNG is complete and renames it into place */
static int fig_end(Fig *g, PlotFiles *made, ElbowError *err) {
    plend1();
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    unsigned char head[8], tail[12];
    int ok = 0;
    FILE *f = fopen(g->tmp, "rb");
    if (f) {
        ok = fread(head, 1, 8, f) == 8 && memcmp(head, sig, 8) == 0 && fseek(f, -12, SEEK_END) == 0 &&
             fread(tail, 1, 12, f) == 12 && memcmp(tail, iend, 12) == 0;
        fclose(f);
    }
    if (!ok) {
        unlink(g->tmp);
        rmdir(g->priv);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: PLplot did not write a complete PNG (disk full?)", g->final);
    }
    if (rename(g->tmp, g->final)) {
        int e = errno;
        unlink(g->tmp);
        rmdir(g->priv);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "cannot rename %s to %s: %s", g->tmp, g->final, strerror(e));
    }
    rmdir(g->priv);
    if (made && made->n < PLOT_MAX_FILES) snprintf(made->name[made->n++], sizeof made->name[0], "%s", g->file);
    return 0;
}

/* draws one series as lines between consecutive finite points (isolated points as dots) */
static void draw_series(const Series *s, int colour, int style, int symbol) {
    plcol0(colour);
    pllsty(style);
    plwidth(2.0);
    int k = 0;
    while (k < s->n) {
        while (k < s->n && !finite_pt(s->x[k], s->y[k])) k++;
        int k0 = k;
        while (k < s->n && finite_pt(s->x[k], s->y[k])) k++;
        int len = k - k0;
        if (len >= 2) plline(len, s->x + k0, s->y + k0);
        else if (len == 1 && symbol < 0) plstring(1, s->x + k0, s->y + k0, "\xe2\x80\xa2");
        if (symbol >= 0 && len > 0) {
            plschr(0.0, 0.8);
            plstring(len, s->x + k0, s->y + k0, sweep_symbols[symbol % NSYMBOLS]);
            plschr(0.0, 1.05);
        }
    }
    pllsty(1);
    plwidth(1.0);
}

/* the legend just right of the panel's axes (vx1, a small gap), its top level with the
 * panel's top (vy1) */
static void draw_legend(const Panel *p, double vx1, double vy1) {
    int n = p->nser;
    if (n <= 0 || p->no_legend) return;
    PLINT *opt = calloc((size_t)n, sizeof *opt), *tcol = calloc((size_t)n, sizeof *tcol),
          *lcol = calloc((size_t)n, sizeof *lcol), *lsty = calloc((size_t)n, sizeof *lsty),
          *snum = calloc((size_t)n, sizeof *snum);
    PLFLT *lw = calloc((size_t)n, sizeof *lw), *ssc = calloc((size_t)n, sizeof *ssc);
    const char **text = calloc((size_t)n, sizeof *text), **sym = calloc((size_t)n, sizeof *sym);
    char(*buf)[96] = calloc((size_t)n, sizeof *buf);
    if (opt && tcol && lcol && lsty && snum && lw && ssc && text && sym && buf) {
        for (int i = 0; i < n; i++) {
            int li = p->first_colour + i;
            opt[i] = PL_LEGEND_LINE | (p->symbols ? PL_LEGEND_SYMBOL : 0);
            tcol[i] = COL_FG;
            lcol[i] = line_colour(li);
            lsty[i] = line_style(li);
            lw[i] = 2.0;
            ssc[i] = 0.8;
            snum[i] = 1;
            sym[i] = sweep_symbols[i % NSYMBOLS];
            pl_text_n(buf[i], sizeof buf[i], p->ser[i].label, LEGEND_MAX_CHARS);
            text[i] = buf[i];
        }
        PLFLT w, h;
        plwidth(1.0);
        pllsty(1);
        pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
                 PL_POSITION_LEFT | PL_POSITION_TOP | PL_POSITION_INSIDE | PL_POSITION_SUBPAGE, vx1 + LEGEND_GAP,
                 1.0 - vy1, 0.05, COL_BG, COL_FG, 1, 0, 0, n, opt, 0.8, 0.75, 1.8, 0.0, tcol, text, NULL, NULL, NULL, NULL,
                 lcol, lsty, lw, p->symbols ? lcol : NULL, p->symbols ? ssc : NULL, p->symbols ? snum : NULL,
                 p->symbols ? sym : NULL);
    }
    free(opt), free(tcol), free(lcol), free(lsty), free(snum), free(lw), free(ssc), free(text), free(sym),
        free(buf);
}

static void decade_label(PLINT axis, PLFLT value, char *label, PLINT length, PLPointer data) {
    (void)axis, (void)data;
    snprintf(label, (size_t)length, "10#u%d#d", (int)lround(value));
}

static void draw_panel(const Panel *p, double x0, double x1, double vx1, double vy0, double vy1,
                       const char *xlabel, const char *title) {
    double lo = 0, hi = 1;
    int any = series_yrange(p->ser, p->nser, &lo, &hi);
    if (!any) {
        lo = p->logy ? -1 : 0;
        hi = p->logy ? 0 : 1;
    } else if (p->logy) {
        lo = floor(lo);
        hi = ceil(hi);
        if (hi <= lo) hi = lo + 1;
    } else if (hi - lo <= 1e-12 * fmax(fabs(lo), fabs(hi))) {
        double pad = fabs(lo) > 0 ? 0.1 * fabs(lo) : 1.0;
        lo -= pad;
        hi += pad;
    } else {
        double pad = 0.05 * (hi - lo);
        lo -= pad;
        hi += pad;
    }
    /* log axis: PLplot labels every decade of a log axis; with many decades that crowds,
     * so the y axis is drawn linear in log10 with "10^n" labels every `step` decades */
    double ytick = 0.0;
    int nysub = 0;
    if (p->logy) {
        double step = fmax(1.0, ceil((hi - lo) / 7.0));
        lo = step * floor(lo / step);
        hi = step * ceil(hi / step);
        if (hi <= lo) hi = lo + step;
        ytick = step;
        nysub = 1;
        plslabelfunc(decade_label, NULL);
    }
    plvpor(PANEL_X0, vx1, vy0, vy1);
    plwind(x0, x1, lo, hi);
    plcol0(COL_GRID);
    plwidth(1.0);
    plbox("g", 0.0, 0, "g", ytick, nysub);
    for (int i = 0; i < p->nser; i++) {
        int li = p->first_colour + i;
        draw_series(&p->ser[i], line_colour(li), line_style(li), p->symbols ? i : -1);
    }
    plcol0(COL_FG);
    plwidth(1.0);
    plbox(xlabel ? "bcnst" : "bcst", 0.0, 0, p->logy ? "bcntvo" : "bcnstv", ytick, nysub);
    if (p->logy) plslabelfunc(NULL, NULL);
    char yl[256], tt[512];
    pl_text(yl, sizeof yl, p->ylabel);
    pl_text(tt, sizeof tt, title ? title : "");
    pllab(xlabel ? xlabel : "", "", tt);
    plmtex("l", p->logy ? 5.0 : 4.2, 0.5, 0.5, yl);
    if (!any && p->empty_note) plmtex("t", -2.0, 0.5, 0.5, p->empty_note);
    draw_legend(p, vx1, vy1);
}

/* one figure of one to three stacked panels sharing the x axis (three: time numbers only on
 * the bottom one, like the paper's stacked figures) */
static int figure(const char *dir, const char *file, const char *title, const char *xlabel, Panel *panels,
                  int np, PlotFiles *made, ElbowError *err) {
    double x0 = 0, x1 = 1;
    int anyx = 0;
    for (int i = 0; i < np; i++) {
        double a = 0, b = 1;
        if (series_xrange(panels[i].ser, panels[i].nser, &a, &b)) {
            if (!anyx || a < x0) x0 = a;
            if (!anyx || b > x1) x1 = b;
            anyx = 1;
        }
    }
    if (x1 <= x0) {
        double pad = fabs(x0) > 0 ? 0.1 * fabs(x0) : 1.0;
        x0 -= pad, x1 += pad;
    } else if (panels[0].symbols) { /* keep the end markers whole */
        double pad = 0.03 * (x1 - x0);
        x0 -= pad, x1 += pad;
    }
    int maxc = 0;
    for (int i = 0; i < np; i++)
        for (int k = 0; k < panels[i].nser; k++) {
            int c = utf8_chars(panels[i].ser[k].label);
            if (c > maxc) maxc = c;
        }
    if (maxc > LEGEND_MAX_CHARS) maxc = LEGEND_MAX_CHARS;
    double vx1 = (PLOT_WIDTH_PX - LEGEND_PX_FIXED - LEGEND_PX_PER_CHAR * maxc) / PLOT_WIDTH_PX;
    vx1 = fmin(PANEL_X1_MAX, fmax(PANEL_X1_MIN, vx1));
    if (elbow_interrupted()) return elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "interrupted by signal while plotting");
    Fig g;
    int rc = fig_begin(&g, dir, file, err);
    if (rc) return rc;
    pladv(0);
    if (np == 1) {
        draw_panel(&panels[0], x0, x1, vx1, 0.11, 0.91, xlabel, title);
    } else if (np == 2) {
        draw_panel(&panels[0], x0, x1, vx1, 0.57, 0.91, "", title);
        draw_panel(&panels[1], x0, x1, vx1, 0.11, 0.45, xlabel, "");
    } else {
        draw_panel(&panels[0], x0, x1, vx1, 0.665, 0.92, NULL, title);
        draw_panel(&panels[1], x0, x1, vx1, 0.39, 0.645, NULL, "");
        draw_panel(&panels[2], x0, x1, vx1, 0.10, 0.37, xlabel, "");
    }
    return fig_end(&g, made, err);
}

/* ------------------------------------------------------------------------------------ */

static int ends_with(const char *s, const char *suffix) {
    size_t n = strlen(s), m = strlen(suffix);
    return n > m && strcmp(s + n - m, suffix) == 0;
}

/* the run folder's own name for titles ("out/elbow/" -> "elbow") */
static void run_name(const char *dir, char *out, size_t cap) {
    char tmp[PLOT_PATH_MAX];
    snprintf(tmp, sizeof tmp, "%s", dir);
    size_t n = strlen(tmp);
    while (n > 1 && tmp[n - 1] == '/') tmp[--n] = '\0';
    const char *b = strrchr(tmp, '/');
    b = b ? b + 1 : tmp;
    if (strcmp(b, ".") == 0 || strcmp(b, "..") == 0 || !*b) b = "";
    size_t len = strlen(b);
    /* a run being written lives in ".<name>.tmp-<pid>-<n>" (output.c): its final name */
    const char *tm = b[0] == '.' ? strstr(b, ".tmp-") : NULL;
    if (tm && tm > b + 1) {
        len = (size_t)(tm - b - 1);
        b++;
    }
    if (len >= cap) len = cap - 1;
    memcpy(out, b, len);
    out[len] = '\0';
}

static void title_for(char *out, size_t cap, const char *what, const char *run) {
    if (run[0]) snprintf(out, cap, "%s  (%s)", what, run);
    else snprintf(out, cap, "%s", what);
}

static int check_dir(const char *dir, ElbowError *err) {
    struct stat st;
    if (!dir || !dir[0]) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "no folder given");
    if (stat(dir, &st) != 0) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: %s", dir, strerror(errno));
    if (!S_ISDIR(st.st_mode)) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: not a folder", dir);
    return 0;
}

#define MAX_MUSCLES 64

int plot_run_files(const char *run_dir, PlotFiles *made, ElbowError *err) {
    if (made) made->n = 0;
    int rc = check_dir(run_dir, err);
    if (rc) return rc;
    char path[PLOT_PATH_MAX + 32];
    if ((size_t)snprintf(path, sizeof path, "%s/timeseries.csv", run_dir) >= sizeof path)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: path too long", run_dir);
    Csv c;
    rc = csv_open(&c, path, err);
    if (rc) {
        csv_free(&c);
        return rc;
    }
    int jt = csv_find(&c, "time_s");
    if (jt != 0) {
        elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:1: the first column must be time_s (found '%s')", path, c.names[0]);
        csv_free(&c);
        return ELBOW_EXIT_OUTPUT;
    }
    /* columns wanted, as slots (-1 = absent) */
    int s_time = csv_keep(&c, jt);
    static const char *const res_cols[4] = {"eq3_humeroradial_gap_m", "eq4_humeroulnar_gap_m",
                                            "eq5_radioulnar_gap_m", "eq6_ulna_axial_rotation_rad"};
    static const char *const res_labels[4] = {"eq3 humeroradial gap", "eq4 humeroulnar gap",
                                              "eq5 radioulnar gap", "eq6 ulna axial rotation"};
    static const char *const ang_cols[2] = {"flexion_deg", "pronation_deg"};
    const char *const *ang_labels = coordinate_names;
    int s_res[4], s_ang[2], s_elev;
    for (int i = 0; i < 4; i++) {
        int j = csv_find(&c, res_cols[i]);
        s_res[i] = j >= 0 ? csv_keep(&c, j) : -1;
    }
    for (int i = 0; i < 2; i++) {
        int j = csv_find(&c, ang_cols[i]);
        s_ang[i] = j >= 0 ? csv_keep(&c, j) : -1;
    }
    {
        int j = csv_find(&c, "forearm_elevation_deg");
        s_elev = j >= 0 ? csv_keep(&c, j) : -1;
    }
    char mname[MAX_MUSCLES][96];
    int s_ten[MAX_MUSCLES], s_len[MAX_MUSCLES], nm = 0;
    for (int j = 0; j < c.ncols && nm < MAX_MUSCLES; j++) {
        if (!ends_with(c.names[j], "_tension_N")) continue;
        size_t plen = strlen(c.names[j]) - strlen("_tension_N");
        if (plen >= sizeof mname[0]) continue;
        memcpy(mname[nm], c.names[j], plen);
        mname[nm][plen] = '\0';
        char lname[160];
        snprintf(lname, sizeof lname, "%s_length_m", mname[nm]);
        int jl = csv_find(&c, lname);
        s_ten[nm] = csv_keep(&c, j);
        s_len[nm] = jl >= 0 ? csv_keep(&c, jl) : -1;
        nm++;
    }
    /* joint reactions (reactions.h): magnitude and compression of each articulation, named
     * for the ball formulation or the hinge one */
    static const char *const rx_names[2][3] = {{"humeroulnar", "humeroradial", "druj"},
                                               {"elbow_hinge", "humeroradial", "radius_pivot"}};
    static const char *const rx_labels[2][3] = {{"humeroulnar (trochlea)", "humeroradial (capitulum)", "DRUJ"},
                                                {"elbow hinge (whole elbow)", "humeroradial", "radius pivot"}};
    int s_rf[3] = {-1, -1, -1}, s_rcmp[3] = {-1, -1, -1}, rx_kind = 0;
    for (int kind = 0; kind < 2; kind++) {
        char nm1[64];
        snprintf(nm1, sizeof nm1, "%s_force_N", rx_names[kind][0]);
        if (csv_find(&c, nm1) >= 0) rx_kind = kind;
    }
    for (int i = 0; i < 3; i++) {
        char nm1[64], nm2[64];
        snprintf(nm1, sizeof nm1, "%s_force_N", rx_names[rx_kind][i]);
        snprintf(nm2, sizeof nm2, "%s_compression_N", rx_names[rx_kind][i]);
        int j1 = csv_find(&c, nm1), j2 = csv_find(&c, nm2);
        s_rf[i] = j1 >= 0 ? csv_keep(&c, j1) : -1;
        s_rcmp[i] = j2 >= 0 ? csv_keep(&c, j2) : -1;
    }
    rc = csv_read_rows(&c, err);
    if (rc) {
        csv_free(&c);
        return rc;
    }

    const size_t n = c.nrows;
    const double *t = c.col[s_time];
    char run[256], title[512];
    run_name(run_dir, run, sizeof run);
    Series ser[2 * MAX_MUSCLES + 1];
    int ns = 0;
    double *work = malloc(n * sizeof *work);
    if (!work) rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "out of memory");

#define SERIES(yv, lab)                                                                  \
    do {                                                                                 \
        if (series_make(&ser[ns], t, (yv), n, (lab))) {                                  \
            series_free(&ser[ns]);                                                       \
            rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "out of memory");                    \
        } else {                                                                         \
            ns++;                                                                        \
        }                                                                                \
    } while (0)
#define CLEAR_SERIES()                                          \
    do {                                                        \
        for (int i_ = 0; i_ < ns; i_++) series_free(&ser[i_]); \
        ns = 0;                                                 \
    } while (0)

    /* muscle tension */
    if (!rc && nm > 0) {
        for (int m = 0; m < nm && !rc; m++) SERIES(c.col[s_ten[m]], mname[m]);
        Panel p = {"tension [N]", ser, ns, 0, 0, 0, NULL, 0};
        title_for(title, sizeof title, "Muscle tension", run);
        if (!rc) rc = figure(run_dir, "muscle_tension.png", title, "time [s]", &p, 1, made, err);
        CLEAR_SERIES();
    }
    /* muscle length change from t=0, cm; colours stay those of the tension figure */
    int have_len = 0;
    for (int m = 0; m < nm; m++) have_len |= s_len[m] >= 0;
    if (!rc && have_len) {
        for (int m = 0; m < nm && !rc; m++) {
            const double *L = s_len[m] >= 0 ? c.col[s_len[m]] : NULL;
            double L0 = NAN;
            for (size_t i = 0; L && i < n && !isfinite(L0); i++) L0 = L[i];
            for (size_t i = 0; i < n; i++) work[i] = L ? 100.0 * (L[i] - L0) : NAN;
            SERIES(work, mname[m]);
        }
        Panel p = {"length change from t=0 [cm]", ser, ns, 0, 0, 0, NULL, 0};
        title_for(title, sizeof title, "Muscle path length", run);
        if (!rc) rc = figure(run_dir, "muscle_length.png", title, "time [s]", &p, 1, made, err);
        CLEAR_SERIES();
    }
    /* forearm angle to the horizontal (paper Fig. 18) */
    if (!rc && s_elev >= 0) {
        SERIES(c.col[s_elev], "forearm elevation");
        Panel p = {"forearm angle to the horizontal [deg]", ser, ns, 0, 0, 0, NULL, 0};
        title_for(title, sizeof title, "Forearm angle to the horizontal", run);
        if (!rc) rc = figure(run_dir, "forearm_angle.png", title, "time [s]", &p, 1, made, err);
        CLEAR_SERIES();
    }
    /* joint angles */
    if (!rc && (s_ang[0] >= 0 || s_ang[1] >= 0)) {
        for (int i = 0; i < 2 && !rc; i++)
            if (s_ang[i] >= 0) SERIES(c.col[s_ang[i]], ang_labels[i]);
        Panel p = {"joint angle [deg]", ser, ns, 0, 0, 0, NULL, 0};
        title_for(title, sizeof title, "Joint angles", run);
        if (!rc) rc = figure(run_dir, "joint_angles.png", title, "time [s]", &p, 1, made, err);
        CLEAR_SERIES();
    }
    /* constraint residuals, log10 |r|, zeros skipped: gaps [m] on top, rotation [rad] below */
    int ntop = 0, nbot = 0;
    for (int i = 0; i < 3; i++) ntop += s_res[i] >= 0;
    nbot = s_res[3] >= 0;
    if (!rc && ntop + nbot > 0) {
        int top_colour = 0;
        for (int i = 0; i < 4 && !rc; i++) {
            if (s_res[i] < 0) continue;
            const double *r = c.col[s_res[i]];
            for (size_t k = 0; k < n; k++) work[k] = fabs(r[k]) > 0 && isfinite(r[k]) ? log10(fabs(r[k])) : NAN;
            SERIES(work, res_labels[i]);
        }
        Panel p[2] = {{"|residual| [m]", ser, ntop, 1, top_colour, 0, "all residuals are exactly zero", 0},
                      {"|residual| [rad]", ser + ntop, nbot, 1, 3, 0, "all residuals are exactly zero", 0}};
        title_for(title, sizeof title, "Constraint residuals (zeros not shown)", run);
        if (!rc) {
            if (ntop && nbot) rc = figure(run_dir, "residuals.png", title, "time [s]", p, 2, made, err);
            else rc = figure(run_dir, "residuals.png", title, "time [s]", ntop ? &p[0] : &p[1], 1, made, err);
        }
        CLEAR_SERIES();
    }
    /* joint reactions: |force| on top, compression along the distal bone below (NaN columns,
     * the hinge's humeroradial, are gaps) */
    int nrf = 0, nrc = 0;
    for (int i = 0; i < 3; i++) nrf += s_rf[i] >= 0, nrc += s_rcmp[i] >= 0;
    if (!rc && nrf > 0) {
        for (int i = 0; i < 3 && !rc; i++)
            if (s_rf[i] >= 0) SERIES(c.col[s_rf[i]], rx_labels[rx_kind][i]);
        for (int i = 0; i < 3 && !rc; i++)
            if (s_rcmp[i] >= 0) SERIES(c.col[s_rcmp[i]], rx_labels[rx_kind][i]);
        Panel p[2] = {{"joint reaction |F| [N]", ser, nrf, 0, 0, 0, NULL, 0},
                      {"compression [N]", ser + nrf, nrc, 0, 0, 0, NULL, 0}};
        title_for(title, sizeof title, "Joint reaction forces", run);
        if (!rc) rc = figure(run_dir, "joint_reactions.png", title, "time [s]", p, nrc ? 2 : 1, made, err);
        CLEAR_SERIES();
    }
    /* summary, laid out like the paper's Figs. 17, 18 and 20: tension, length change and the
     * forearm angle stacked on one time axis (muscles named once, beside the tension panel) */
    if (!rc && nm > 0 && (have_len || s_elev >= 0)) {
        for (int m = 0; m < nm && !rc; m++) SERIES(c.col[s_ten[m]], mname[m]);
        int nlen = 0;
        for (int m = 0; m < nm && !rc && have_len; m++, nlen++) {
            const double *L = s_len[m] >= 0 ? c.col[s_len[m]] : NULL;
            double L0 = NAN;
            for (size_t i = 0; L && i < n && !isfinite(L0); i++) L0 = L[i];
            for (size_t i = 0; i < n; i++) work[i] = L ? 100.0 * (L[i] - L0) : NAN;
            SERIES(work, mname[m]);
        }
        int nel = 0;
        if (!rc && s_elev >= 0) {
            SERIES(c.col[s_elev], "forearm elevation");
            nel = 1;
        }
        Panel p[3] = {{"tension [N]", ser, nm, 0, 0, 0, NULL, 0},
                      {"\xce\x94 length [cm]", ser + nm, nlen, 0, 0, 0, NULL, 1},
                      {"forearm [deg]", ser + nm + nlen, nel, 0, 0, 0, NULL, 0}};
        /* a missing panel (no lengths or no forearm angle) leaves two */
        Panel q[3];
        int np = 0;
        for (int i = 0; i < 3; i++)
            if (p[i].nser > 0) q[np++] = p[i];
        title_for(title, sizeof title, "Tension, length change, forearm angle", run);
        if (!rc) rc = figure(run_dir, "summary.png", title, "time [s]", q, np, made, err);
        CLEAR_SERIES();
    }
#undef SERIES
#undef CLEAR_SERIES
    free(work);
    csv_free(&c);
    return rc;
}

int plot_run(const char *run_dir, ElbowError *err) { return plot_run_files(run_dir, NULL, err); }

/* ------------------------------------------------------------------------------------ */
/* sweeps                                                                                 */

/* "load_kg" -> "load [kg]", "settled_flexion_deg" -> "settled flexion [deg]" */
static void unit_label(const char *name, char *out, size_t cap, int with_unit) {
    static const char *const suf[][2] = {
        {"_deg_s", "deg/s"}, {"_rad_s", "rad/s"}, {"_m_s", "m/s"}, {"_deg", "deg"}, {"_rad", "rad"},
        {"_kg", "kg"},       {"_nA", "nA"},       {"_mV", "mV"},   {"_ms", "ms"},   {"_mm", "mm"},
        {"_cm", "cm"},       {"_Nm", "N m"},      {"_Hz", "Hz"},   {"_N", "N"},     {"_m", "m"},
        {"_s", "s"},         {"_J", "J"},         {"_W", "W"},     {"_pct", "%"},
    };
    const char *unit = NULL;
    size_t base = strlen(name), best = 0;
    for (size_t i = 0; i < sizeof suf / sizeof suf[0]; i++)
        if (ends_with(name, suf[i][0]) && strlen(suf[i][0]) > best) {
            best = strlen(suf[i][0]);
            unit = suf[i][1];
        }
    if (unit) base -= best;
    char tmp[256];
    if (base >= sizeof tmp) base = sizeof tmp - 1;
    memcpy(tmp, name, base);
    tmp[base] = '\0';
    for (char *p = tmp; *p; p++)
        if (*p == '_') *p = ' ';
    if (unit && with_unit) snprintf(out, cap, "%s [%s]", tmp, unit);
    else snprintf(out, cap, "%s", tmp);
}

static const double *sort_key_;
static int by_key(const void *a, const void *b) {
    size_t i = *(const size_t *)a, j = *(const size_t *)b;
    double x = sort_key_[i], y = sort_key_[j];
    int fx = isfinite(x), fy = isfinite(y);
    if (fx != fy) return fx ? -1 : 1;
    if (fx && x < y) return -1;
    if (fx && x > y) return 1;
    return i < j ? -1 : i > j;
}

#define MAX_SWEEP_COLS 64

/* one figure per column suffix present, against the first column: the sweep table, or a
 * static-optimisation table over time (prefix names the files, symbols marks the points) */
static int plot_table(const char *dir, const char *csvname, const char *prefix, int symbols, PlotFiles *made,
                      ElbowError *err);

int plot_sweep_files(const char *dir, PlotFiles *made, ElbowError *err) {
    return plot_table(dir, "sweep.csv", "sweep", 1, made, err);
}

int plot_static_opt_files(const char *dir, PlotFiles *made, ElbowError *err) {
    return plot_table(dir, "static_opt.csv", "static_opt", 0, made, err);
}

static int plot_table(const char *dir, const char *csvname, const char *prefix, int symbols, PlotFiles *made,
                      ElbowError *err) {
    if (made) made->n = 0;
    int rc = check_dir(dir, err);
    if (rc) return rc;
    char path[PLOT_PATH_MAX + 32];
    if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, csvname) >= sizeof path)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: path too long", dir);
    Csv c;
    rc = csv_open(&c, path, err);
    if (rc) {
        csv_free(&c);
        return rc;
    }
    if (c.ncols < 2) {
        csv_free(&c);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:1: expected the swept value and at least one more column",
                          path);
    }
    for (int j = 0; j < c.ncols; j++) csv_keep(&c, j);
    rc = csv_read_rows(&c, err);
    if (rc) {
        csv_free(&c);
        return rc;
    }
    size_t n = c.nrows;
    size_t *order = malloc(n * sizeof *order);
    double *xs = malloc(n * sizeof *xs), *ys = malloc(n * sizeof *ys);
    char labels[MAX_SWEEP_COLS][128];
    Series ser[MAX_SWEEP_COLS];
    if (!order || !xs || !ys) rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "out of memory");
    if (!rc) {
        for (size_t i = 0; i < n; i++) order[i] = i;
        sort_key_ = c.col[0];
        qsort(order, n, sizeof *order, by_key);
        for (size_t i = 0; i < n; i++) xs[i] = c.col[0][order[i]];
    }
    char xlabel[256];
    unit_label(c.names[0], xlabel, sizeof xlabel, 1);
    /* one figure per column suffix present (the load study's sweep.csv, study.c, adds the
     * activations, the joint reactions and the moments) */
    static const struct {
        const char *suffix, *ylabel, *what, *file;
    } FIGS[] = {
        {"_deg", "angle [deg]", "Angles", "angle"},
        {"_tension_N", "tension [N]", "Muscle tension", "tension"},
        {"_activation", "activation [0..1]", "Muscle activation", "activation"},
        {"_force_N", "force [N]", "Joint reaction force", "reactions"},
        {"_Nm", "moment [N m]", "Moments (net needed, reserves, eq. 6 row)", "moment"},
    };
    for (int fig = 0; fig < (int)(sizeof FIGS / sizeof FIGS[0]) && !rc; fig++) {
        const char *suffix = FIGS[fig].suffix;
        int ns = 0;
        for (int j = 1; j < c.ncols && ns < MAX_SWEEP_COLS && !rc; j++) {
            if (!ends_with(c.names[j], suffix)) continue;
            if (fig == 0) {
                unit_label(c.names[j], labels[ns], sizeof labels[ns], 0);
            } else {
                size_t plen = strlen(c.names[j]) - strlen(suffix);
                if (plen >= sizeof labels[ns]) plen = sizeof labels[ns] - 1;
                memcpy(labels[ns], c.names[j], plen);
                labels[ns][plen] = '\0';
            }
            for (size_t i = 0; i < n; i++) ys[i] = c.col[j][order[i]];
            if (series_make(&ser[ns], xs, ys, n, labels[ns])) {
                series_free(&ser[ns]);
                rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "out of memory");
            } else {
                ns++;
            }
        }
        if (!rc && ns > 0) {
            char xl[256], title[512];
            snprintf(xl, sizeof xl, "%s", xlabel);
            unit_label(c.names[0], title, sizeof title, 0);
            char t2[600];
            snprintf(t2, sizeof t2, "%s vs %s", FIGS[fig].what, title);
            Panel p = {FIGS[fig].ylabel, ser, ns, 0, 0, symbols, NULL, 0};
            char file[64];
            snprintf(file, sizeof file, "%s_%s.png", prefix, FIGS[fig].file);
            rc = figure(dir, file, t2, xl, &p, 1, made, err);
        }
        for (int i = 0; i < ns; i++) series_free(&ser[i]);
    }
    free(order);
    free(xs);
    free(ys);
    csv_free(&c);
    return rc;
}

int plot_sweep(const char *dir, ElbowError *err) { return plot_sweep_files(dir, NULL, err); }

/* ------------------------------------------------------------------------------------ */
/* gathered sweeps (gather.c computes the numbers)                                        */

int plot_points(const char *dir, const char *file, const char *title, const char *xlabel, const char *ylabel,
                const double *x, const double *const *ys, const char *const *labels, int nser, size_t n,
                PlotFiles *made, ElbowError *err) {
    int rc = check_dir(dir, err);
    if (rc) return rc;
    if (nser > MAX_SWEEP_COLS) nser = MAX_SWEEP_COLS;
    Series ser[MAX_SWEEP_COLS];
    int ns = 0;
    for (int i = 0; i < nser && !rc; i++) {
        if (series_make(&ser[ns], x, ys[i], n, labels[i])) rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "out of memory");
        else ns++;
    }
    if (!rc && ns > 0) {
        char t[600], xl[300];
        pl_text_n(t, sizeof t, title, 0);
        pl_text_n(xl, sizeof xl, xlabel, 0);
        Panel p = {ylabel, ser, ns, 0, 0, 1, "no finished run has a value", 0};
        rc = figure(dir, file, t, xl, &p, 1, made, err);
    }
    for (int i = 0; i < ns; i++) series_free(&ser[i]);
    return rc;
}

int plot_tornado(const char *dir, const char *file, const char *title, const char *xlabel,
                 const char *const *labels, const double *effect, int n, PlotFiles *made, ElbowError *err) {
    int rc = check_dir(dir, err);
    if (rc) return rc;
    if (n < 1) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: no effects to draw", file);
    double m = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(effect[i])) m = fmax(m, fabs(effect[i]));
    if (!(m > 0)) m = 1;
    m *= 1.15;
    if (elbow_interrupted()) return elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "interrupted by signal while plotting");
    Fig g;
    rc = fig_begin(&g, dir, file, err);
    if (rc) return rc;
    pladv(0);
    /* the labels sit left of the bars: the widest one sets the left edge */
    int maxc = 8;
    for (int i = 0; i < n; i++) maxc = utf8_chars(labels[i]) > maxc ? utf8_chars(labels[i]) : maxc;
    if (maxc > 48) maxc = 48;
    double vx0 = fmin(0.55, 0.05 + 0.0105 * maxc);
    plvpor(vx0, 0.95, 0.12, 0.90);
    plwind(-m, m, 0, n);
    plcol0(COL_GRID);
    plbox("g", 0, 0, "", 0, 0);
    plcol0(COL_FG);
    plbox("bcnst", 0, 0, "bc", 0, 0);
    char t[600], xl[300], lab[200];
    pl_text_n(xl, sizeof xl, xlabel, 0);
    pl_text_n(t, sizeof t, title, 0);
    pllab(xl, "", t);
    for (int i = 0; i < n; i++) {
        double y0 = n - i - 1 + 0.2, y1 = n - i - 0.2; /* the first (largest) on top */
        double e = isfinite(effect[i]) ? effect[i] : 0;
        PLFLT bx[4] = {0, e, e, 0}, by[4] = {y0, y0, y1, y1};
        plcol0(e >= 0 ? COL_LINE0 : COL_LINE0 + 1);
        plfill(4, bx, by);
        plcol0(COL_FG);
        pl_text_n(lab, sizeof lab, labels[i], 48);
        plptex(-m, 0.5 * (y0 + y1), 1, 0, 1.02, lab);
        char v[64];
        snprintf(v, sizeof v, isfinite(effect[i]) ? "%.3f" : "n/a", effect[i]);
        plptex(e >= 0 ? e : e, 0.5 * (y0 + y1), 1, 0, e >= 0 ? -0.1 : 1.1, v);
    }
    pljoin(0, 0, 0, n);
    return fig_end(&g, made, err);
}
