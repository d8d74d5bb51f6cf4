/* render: OSMesa offscreen frames of (const model, const state), PNG writing, ffmpeg video.
 *
 * The only module that includes GL headers. Link only libOSMesa for GL: it
 * exports every gl* symbol, and libGL/libOpenGL linked before it turns each call into a
 * silent no-op, which render_create detects through
 * glGetString(GL_RENDERER) == NULL.
 *
 * Frame pipeline (render_draw): camera from the RenderDef and the state (pose framing refits
 * it) -> the rectangle this frame can draw into (drawn_region) -> clear -> grid -> bones (one
 * display list per mesh, compiled once at render_create, placed with the body's pose; GL
 * rotates the normals with the modelview) -> muscle tubes -> load arrows -> joint axes -> wrap
 * surfaces -> path points and joint centres -> read back -> supersampled buffer box-filtered
 * into the frame -> load labels, text and colour bar written into the pixels on the CPU.
 *
 * Speed (llvmpipe, 2 cores, 640x480): the meshes are static in their reference frame, so
 * each is recorded once into a display list (Mesa keeps it as an indexed vertex buffer: a VBO
 * with glDrawElements measured no faster) and placed per frame by the modelview. Back faces
 * are culled for the bones (closed, counter-clockwise solids; a mesh with holes, accepted for
 * drawing, is drawn two-sided) and the muscle tubes, which halves llvmpipe's triangle work.
 * Muscle tubes are generated on the CPU each frame into one glBegin/glEnd batch (a
 * display-list call per segment costs more than the triangles); arrows and axes are unit
 * shapes in display lists, stretched by the modelview (GL_NORMALIZE restores unit normals).
 * GL draws into a framebuffer object where the GL has what that takes (setup_fbo): only the
 * rectangle where this frame or the last one can have drawn is cleared, read back and
 * box-filtered (the arm covers 15-50 % of the frame), instead of llvmpipe clearing the whole
 * supersampled buffer tile by tile and OSMesa copying all of it out; the pixels are the same
 * (test_render test_fbo_same_pixels). What is left is llvmpipe's own per-triangle and
 * per-sample work (bench/results.md, "Frames, third pass").
 *
 * The OSMesa buffer is bottom-up by default; OSMESA_Y_UP = 0 makes it top row first, the
 * order of render_pixels() and of PNG rows (the framebuffer object's textures are top row
 * first through the upper-left clip origin). */
#include "render.h"
#include "frame_writer.h"
#include "scene_schema.h"
#include "interrupt.h"
#include "output.h"

#define GL_GLEXT_PROTOTYPES 1 /* glext.h (through osmesa.h): the GL 3-4.4 entry points libOSMesa exports */
#include <GL/osmesa.h>
#include <png.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include "kinematics.h"
#include "path.h"
#include "vec3.h"

extern char **environ;

#define RENDER_TUBE_SIDES 12       /* segments around a muscle tube / axis / arrow shaft */
#define RENDER_SPHERE_STACKS 8     /* latitude bands of a joint sphere */
#define RENDER_LOAD_M_PER_N 0.01   /* [m/N] arrow length per newton */
#define RENDER_LOAD_MAX_LEN 0.25   /* [m] longest arrow */
#define RENDER_TARGET_DROP 0.05    /* [m] without meshes, named views look this far below the trochlea */
#define RENDER_MAX_POLYLINE 256    /* points of one drawn muscle path */
#define RENDER_MAX_MARKS (8 + ELBOW_MAX_LOADS) /* overlay rectangles of one frame (text, colour bar, load labels) */

/* LeakSanitizer hook (ASan builds, .ci/run uses detect_leaks=1): OSMesa in Mesa 22 never
 * frees the framebuffer it makes in OSMesaMakeCurrent and a few driver objects; those are
 * Mesa's, not ours, so they are suppressed for every program that links the renderer. */
const char *__lsan_default_suppressions(void);
/* visible despite -fvisibility=hidden (CMakeLists.txt): the sanitizer runtime looks it up */
__attribute__((visibility("default"))) const char *__lsan_default_suppressions(void) {
    return "leak:libOSMesa.so\n";
}

/* [px] a rectangle of the GL buffer, top row first: columns x0 <= x < x1, rows y0 <= y < y1 */
typedef struct {
    int x0, y0, x1, y1;
} PxRect;

struct Renderer {
    OSMesaContext ctx;
    unsigned char *pixels;               /* [width*height*4] RGBA frame, top row first */
    int width, height;
    int ss;                              /* supersampling factor per axis (1 = GL draws into pixels) */
    unsigned char *glbuf;                /* [ss*width * ss*height * 4] RGBA GL buffer (samples), top row first */
    int gl_w, gl_h;                      /* [px] GL buffer size */
    int nlabels;                         /* load labels of the frame being drawn */
    double label_at[ELBOW_MAX_LOADS][3]; /* [m] world: arrow tips */
    double label_newton[ELBOW_MAX_LOADS]; /* [N] magnitudes */
    int band_top, band_bottom;           /* [px] overlay bands: text on top, colour bar at the bottom */
    int box[4];                          /* [px] x0, y0, x1, y1: the region named views frame the arm in */
    double fixed_distance;               /* [m] the RenderDef's distance (0 = fit) */
    RenderDef def;                       /* copied at create */
    const ElbowModel *model;             /* borrowed: the model the lists were built from */
    GLuint body_list[ELBOW_MAX_BODIES];  /* display list per body mesh, 0 = no mesh */
    GLuint tube_list;                    /* unit open cylinder: radius 1, z in [0, 1] */
    GLuint sphere_list;                  /* unit sphere */
    GLuint cone_list;                    /* unit cone: base radius 1 at z = 0, apex at z = 1, closed */
    double view[16], proj[16];           /* column-major camera of the last frame */
    double center[3];                    /* [m] world: named views aim here (frame_view) */
    double grid_y;                       /* [m] world height of the ground grid */
    double near_m;                       /* [m] near plane of the last frame's projection */
    /* Drawing into a framebuffer object (render_create sets it up when GL has
     * ARB_clip_control and ARB_clear_texture; 0 = OSMesa's own buffer, cleared whole): colour
     * and depth textures of gl_w x gl_h, top row first (clip origin upper left), cleared and
     * read back only where this frame or the last one drew (see render_draw). */
    GLuint fbo, color_tex, depth_tex;
    unsigned char winsys_px[4];          /* OSMesa's own 1x1 buffer when drawing into fbo */
    PxRect drawn;                        /* [px, GL buffer] where the last frame could draw */
    int drawn_valid;                     /* 1: the last frame was drawn whole into fbo, glbuf and pixels */
    PxRect marks[RENDER_MAX_MARKS];      /* [px, frame] where the overlay wrote into pixels this frame */
    int nmarks;                          /* RENDER_MAX_MARKS + 1: more than fit (the next frame filters all) */
    double mesh_lo[ELBOW_MAX_BODIES][3], mesh_hi[ELBOW_MAX_BODIES][3]; /* [m, body frame] mesh boxes */
    double *pose_pts;                    /* [pose_cap][3] frame_pose's points, allocated at create */
    int pose_cap;
};

/* ------------------------------------------------------------------ bitmap font --- */

/* 5x7 glyphs on a 5x9 cell (rows top to bottom, the last two are descenders, NULL = blank),
 * '#' = ink. Upper case without its own glyph (all but N) is drawn as lower case; characters
 * not listed are blank. */
#define FONT_ROWS 9
typedef struct {
    char c;
    const char *rows[FONT_ROWS];
} Glyph;

static const Glyph FONT[] = {
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
    {'a', {".....", ".....", ".###.", "....#", ".####", "#...#", ".####"}},
    {'b', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "####."}},
    {'c', {".....", ".....", ".###.", "#....", "#....", "#...#", ".###."}},
    {'d', {"....#", "....#", ".##.#", "#..##", "#...#", "#...#", ".####"}},
    {'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."}},
    {'f', {"..##.", ".#..#", ".#...", "###..", ".#...", ".#...", ".#..."}},
    {'g', {".....", ".....", ".####", "#...#", "#...#", "#...#", ".####", "....#", ".###."}},
    {'h', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'i', {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."}},
    {'j', {"...#.", ".....", "..##.", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'k', {"#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#."}},
    {'l', {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'m', {".....", ".....", "##.#.", "#.#.#", "#.#.#", "#...#", "#...#"}},
    {'n', {".....", ".....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'o', {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."}},
    {'p', {".....", ".....", "####.", "#...#", "#...#", "#...#", "####.", "#....", "#...."}},
    {'q', {".....", ".....", ".####", "#...#", "#...#", "#...#", ".####", "....#", "....#"}},
    {'r', {".....", ".....", "#.##.", "##..#", "#....", "#....", "#...."}},
    {'s', {".....", ".....", ".###.", "#....", ".###.", "....#", "####."}},
    {'t', {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."}},
    {'u', {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#"}},
    {'v', {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'w', {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#."}},
    {'x', {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#"}},
    {'y', {".....", ".....", "#...#", "#...#", "#...#", "#...#", ".####", "....#", ".###."}},
    {'z', {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####"}},
    {'N', {"#...#", "##..#", "##..#", "#.#.#", "#..##", "#..##", "#...#"}}, /* newton */
};

/* the glyph of a character, NULL = blank */
static const Glyph *font_glyph(char c) {
    for (size_t i = 0; i < sizeof FONT / sizeof FONT[0]; i++)
        if (FONT[i].c == c) return &FONT[i];
    if (c >= 'A' && c <= 'Z') return font_glyph((char)(c - 'A' + 'a'));
    return NULL;
}

/* 1 if cell (row r, column c) of a glyph is inked; outside the cell is blank */
static int glyph_ink(const Glyph *g, int r, int c) {
    return g && r >= 0 && r < FONT_ROWS && c >= 0 && c < 5 && g->rows[r] && g->rows[r][c] == '#';
}

/* writes text into the RGBA buffer (top row first) at (x0, y0) with integer pixel scale: a
 * one-cell halo in the halo colour first (readable over bones and muscles), then the ink;
 * clipped to the frame. Each glyph's cells, rows -1..FONT_ROWS and columns -1..5, are bit
 * rows (bit c + 1 = column c): the ink, and for the halo the ink grown by one cell each way
 * (the cells with ink among their 3x3 neighbours, glyph_ink's test). */
static void draw_text(unsigned char *px, int w, int h, int x0, int y0, int scale, const char *text,
                      const unsigned char ink[3], const unsigned char halo[3]) {
    enum { ROWS = FONT_ROWS + 2 };
    for (int pass = 0; pass < 2; pass++)
        for (int k = 0; text[k]; k++) {
            const Glyph *g = font_glyph(text[k]);
            if (!g) continue;
            unsigned bits[ROWS] = {0}, on[ROWS];
            for (int r = 0; r < FONT_ROWS; r++)
                for (int c = 0; c < 5; c++)
                    if (glyph_ink(g, r, c)) bits[r + 1] |= 1u << (c + 1);
            for (int i = 0; i < ROWS; i++) {
                unsigned v = bits[i];
                if (pass == 0) {
                    v |= (i > 0 ? bits[i - 1] : 0u) | (i + 1 < ROWS ? bits[i + 1] : 0u);
                    v = (v | (v << 1) | (v >> 1)) & 0x7Fu;
                }
                on[i] = v;
            }
            const unsigned char *col = pass == 0 ? halo : ink;
            int gx = x0 + k * 6 * scale;
            for (int r = -1; r <= FONT_ROWS; r++)
                for (int c = -1; c <= 5; c++) {
                    if (!((on[r + 1] >> (c + 1)) & 1u)) continue;
                    for (int dy = 0; dy < scale; dy++)
                        for (int dx = 0; dx < scale; dx++) {
                            int x = gx + c * scale + dx, y = y0 + r * scale + dy;
                            if (x < 0 || y < 0 || x >= w || y >= h) continue;
                            unsigned char *p = px + ((size_t)y * (size_t)w + (size_t)x) * 4;
                            p[0] = col[0];
                            p[1] = col[1];
                            p[2] = col[2];
                            p[3] = 255;
                        }
                }
        }
}

/* notes that the overlay writes into the frame's rectangle [x0, x1) x [y0, y1) (render_draw
 * box-filters it anew the next frame) */
static void mark_overlay(Renderer *rd, int x0, int y0, int x1, int y1) {
    if (rd->nmarks < RENDER_MAX_MARKS) {
        PxRect r = {x0, y0, x1, y1};
        rd->marks[rd->nmarks++] = r;
    } else {
        rd->nmarks = RENDER_MAX_MARKS + 1;
    }
}

/* draw_text into the frame, noted for the next frame */
static void overlay_text(Renderer *rd, int x0, int y0, int scale, const char *text, const unsigned char ink[3],
                         const unsigned char halo[3]) {
    /* glyph cells with their halo: columns -1..5 of each 6-wide cell, rows -1..FONT_ROWS */
    mark_overlay(rd, x0 - scale, y0 - scale, x0 + (int)strlen(text) * 6 * scale + scale, y0 + (FONT_ROWS + 1) * scale);
    draw_text(rd->pixels, rd->width, rd->height, x0, y0, scale, text, ink, halo);
}

/* ------------------------------------------------------------------- colour map --- */

/* viridis, the perceptually uniform colour map of matplotlib (van der Walt and Smith, 2015;
 * matplotlib's _cm_listed.py _viridis_data): all 256 published entries, sRGB in 0..1 */
static const float VIRIDIS[256][3] = {
    {0.267004, 0.004874, 0.329415}, {0.268510, 0.009605, 0.335427}, {0.269944, 0.014625, 0.341379}, {0.271305, 0.019942, 0.347269},
    {0.272594, 0.025563, 0.353093}, {0.273809, 0.031497, 0.358853}, {0.274952, 0.037752, 0.364543}, {0.276022, 0.044167, 0.370164},
    {0.277018, 0.050344, 0.375715}, {0.277941, 0.056324, 0.381191}, {0.278791, 0.062145, 0.386592}, {0.279566, 0.067836, 0.391917},
    {0.280267, 0.073417, 0.397163}, {0.280894, 0.078907, 0.402329}, {0.281446, 0.084320, 0.407414}, {0.281924, 0.089666, 0.412415},
    {0.282327, 0.094955, 0.417331}, {0.282656, 0.100196, 0.422160}, {0.282910, 0.105393, 0.426902}, {0.283091, 0.110553, 0.431554},
    {0.283197, 0.115680, 0.436115}, {0.283229, 0.120777, 0.440584}, {0.283187, 0.125848, 0.444960}, {0.283072, 0.130895, 0.449241},
    {0.282884, 0.135920, 0.453427}, {0.282623, 0.140926, 0.457517}, {0.282290, 0.145912, 0.461510}, {0.281887, 0.150881, 0.465405},
    {0.281412, 0.155834, 0.469201}, {0.280868, 0.160771, 0.472899}, {0.280255, 0.165693, 0.476498}, {0.279574, 0.170599, 0.479997},
    {0.278826, 0.175490, 0.483397}, {0.278012, 0.180367, 0.486697}, {0.277134, 0.185228, 0.489898}, {0.276194, 0.190074, 0.493001},
    {0.275191, 0.194905, 0.496005}, {0.274128, 0.199721, 0.498911}, {0.273006, 0.204520, 0.501721}, {0.271828, 0.209303, 0.504434},
    {0.270595, 0.214069, 0.507052}, {0.269308, 0.218818, 0.509577}, {0.267968, 0.223549, 0.512008}, {0.266580, 0.228262, 0.514349},
    {0.265145, 0.232956, 0.516599}, {0.263663, 0.237631, 0.518762}, {0.262138, 0.242286, 0.520837}, {0.260571, 0.246922, 0.522828},
    {0.258965, 0.251537, 0.524736}, {0.257322, 0.256130, 0.526563}, {0.255645, 0.260703, 0.528312}, {0.253935, 0.265254, 0.529983},
    {0.252194, 0.269783, 0.531579}, {0.250425, 0.274290, 0.533103}, {0.248629, 0.278775, 0.534556}, {0.246811, 0.283237, 0.535941},
    {0.244972, 0.287675, 0.537260}, {0.243113, 0.292092, 0.538516}, {0.241237, 0.296485, 0.539709}, {0.239346, 0.300855, 0.540844},
    {0.237441, 0.305202, 0.541921}, {0.235526, 0.309527, 0.542944}, {0.233603, 0.313828, 0.543914}, {0.231674, 0.318106, 0.544834},
    {0.229739, 0.322361, 0.545706}, {0.227802, 0.326594, 0.546532}, {0.225863, 0.330805, 0.547314}, {0.223925, 0.334994, 0.548053},
    {0.221989, 0.339161, 0.548752}, {0.220057, 0.343307, 0.549413}, {0.218130, 0.347432, 0.550038}, {0.216210, 0.351535, 0.550627},
    {0.214298, 0.355619, 0.551184}, {0.212395, 0.359683, 0.551710}, {0.210503, 0.363727, 0.552206}, {0.208623, 0.367752, 0.552675},
    {0.206756, 0.371758, 0.553117}, {0.204903, 0.375746, 0.553533}, {0.203063, 0.379716, 0.553925}, {0.201239, 0.383670, 0.554294},
    {0.199430, 0.387607, 0.554642}, {0.197636, 0.391528, 0.554969}, {0.195860, 0.395433, 0.555276}, {0.194100, 0.399323, 0.555565},
    {0.192357, 0.403199, 0.555836}, {0.190631, 0.407061, 0.556089}, {0.188923, 0.410910, 0.556326}, {0.187231, 0.414746, 0.556547},
    {0.185556, 0.418570, 0.556753}, {0.183898, 0.422383, 0.556944}, {0.182256, 0.426184, 0.557120}, {0.180629, 0.429975, 0.557282},
    {0.179019, 0.433756, 0.557430}, {0.177423, 0.437527, 0.557565}, {0.175841, 0.441290, 0.557685}, {0.174274, 0.445044, 0.557792},
    {0.172719, 0.448791, 0.557885}, {0.171176, 0.452530, 0.557965}, {0.169646, 0.456262, 0.558030}, {0.168126, 0.459988, 0.558082},
    {0.166617, 0.463708, 0.558119}, {0.165117, 0.467423, 0.558141}, {0.163625, 0.471133, 0.558148}, {0.162142, 0.474838, 0.558140},
    {0.160665, 0.478540, 0.558115}, {0.159194, 0.482237, 0.558073}, {0.157729, 0.485932, 0.558013}, {0.156270, 0.489624, 0.557936},
    {0.154815, 0.493313, 0.557840}, {0.153364, 0.497000, 0.557724}, {0.151918, 0.500685, 0.557587}, {0.150476, 0.504369, 0.557430},
    {0.149039, 0.508051, 0.557250}, {0.147607, 0.511733, 0.557049}, {0.146180, 0.515413, 0.556823}, {0.144759, 0.519093, 0.556572},
    {0.143343, 0.522773, 0.556295}, {0.141935, 0.526453, 0.555991}, {0.140536, 0.530132, 0.555659}, {0.139147, 0.533812, 0.555298},
    {0.137770, 0.537492, 0.554906}, {0.136408, 0.541173, 0.554483}, {0.135066, 0.544853, 0.554029}, {0.133743, 0.548535, 0.553541},
    {0.132444, 0.552216, 0.553018}, {0.131172, 0.555899, 0.552459}, {0.129933, 0.559582, 0.551864}, {0.128729, 0.563265, 0.551229},
    {0.127568, 0.566949, 0.550556}, {0.126453, 0.570633, 0.549841}, {0.125394, 0.574318, 0.549086}, {0.124395, 0.578002, 0.548287},
    {0.123463, 0.581687, 0.547445}, {0.122606, 0.585371, 0.546557}, {0.121831, 0.589055, 0.545623}, {0.121148, 0.592739, 0.544641},
    {0.120565, 0.596422, 0.543611}, {0.120092, 0.600104, 0.542530}, {0.119738, 0.603785, 0.541400}, {0.119512, 0.607464, 0.540218},
    {0.119423, 0.611141, 0.538982}, {0.119483, 0.614817, 0.537692}, {0.119699, 0.618490, 0.536347}, {0.120081, 0.622161, 0.534946},
    {0.120638, 0.625828, 0.533488}, {0.121380, 0.629492, 0.531973}, {0.122312, 0.633153, 0.530398}, {0.123444, 0.636809, 0.528763},
    {0.124780, 0.640461, 0.527068}, {0.126326, 0.644107, 0.525311}, {0.128087, 0.647749, 0.523491}, {0.130067, 0.651384, 0.521608},
    {0.132268, 0.655014, 0.519661}, {0.134692, 0.658636, 0.517649}, {0.137339, 0.662252, 0.515571}, {0.140210, 0.665859, 0.513427},
    {0.143303, 0.669459, 0.511215}, {0.146616, 0.673050, 0.508936}, {0.150148, 0.676631, 0.506589}, {0.153894, 0.680203, 0.504172},
    {0.157851, 0.683765, 0.501686}, {0.162016, 0.687316, 0.499129}, {0.166383, 0.690856, 0.496502}, {0.170948, 0.694384, 0.493803},
    {0.175707, 0.697900, 0.491033}, {0.180653, 0.701402, 0.488189}, {0.185783, 0.704891, 0.485273}, {0.191090, 0.708366, 0.482284},
    {0.196571, 0.711827, 0.479221}, {0.202219, 0.715272, 0.476084}, {0.208030, 0.718701, 0.472873}, {0.214000, 0.722114, 0.469588},
    {0.220124, 0.725509, 0.466226}, {0.226397, 0.728888, 0.462789}, {0.232815, 0.732247, 0.459277}, {0.239374, 0.735588, 0.455688},
    {0.246070, 0.738910, 0.452024}, {0.252899, 0.742211, 0.448284}, {0.259857, 0.745492, 0.444467}, {0.266941, 0.748751, 0.440573},
    {0.274149, 0.751988, 0.436601}, {0.281477, 0.755203, 0.432552}, {0.288921, 0.758394, 0.428426}, {0.296479, 0.761561, 0.424223},
    {0.304148, 0.764704, 0.419943}, {0.311925, 0.767822, 0.415586}, {0.319809, 0.770914, 0.411152}, {0.327796, 0.773980, 0.406640},
    {0.335885, 0.777018, 0.402049}, {0.344074, 0.780029, 0.397381}, {0.352360, 0.783011, 0.392636}, {0.360741, 0.785964, 0.387814},
    {0.369214, 0.788888, 0.382914}, {0.377779, 0.791781, 0.377939}, {0.386433, 0.794644, 0.372886}, {0.395174, 0.797475, 0.367757},
    {0.404001, 0.800275, 0.362552}, {0.412913, 0.803041, 0.357269}, {0.421908, 0.805774, 0.351910}, {0.430983, 0.808473, 0.346476},
    {0.440137, 0.811138, 0.340967}, {0.449368, 0.813768, 0.335384}, {0.458674, 0.816363, 0.329727}, {0.468053, 0.818921, 0.323998},
    {0.477504, 0.821444, 0.318195}, {0.487026, 0.823929, 0.312321}, {0.496615, 0.826376, 0.306377}, {0.506271, 0.828786, 0.300362},
    {0.515992, 0.831158, 0.294279}, {0.525776, 0.833491, 0.288127}, {0.535621, 0.835785, 0.281908}, {0.545524, 0.838039, 0.275626},
    {0.555484, 0.840254, 0.269281}, {0.565498, 0.842430, 0.262877}, {0.575563, 0.844566, 0.256415}, {0.585678, 0.846661, 0.249897},
    {0.595839, 0.848717, 0.243329}, {0.606045, 0.850733, 0.236712}, {0.616293, 0.852709, 0.230052}, {0.626579, 0.854645, 0.223353},
    {0.636902, 0.856542, 0.216620}, {0.647257, 0.858400, 0.209861}, {0.657642, 0.860219, 0.203082}, {0.668054, 0.861999, 0.196293},
    {0.678489, 0.863742, 0.189503}, {0.688944, 0.865448, 0.182725}, {0.699415, 0.867117, 0.175971}, {0.709898, 0.868751, 0.169257},
    {0.720391, 0.870350, 0.162603}, {0.730889, 0.871916, 0.156029}, {0.741388, 0.873449, 0.149561}, {0.751884, 0.874951, 0.143228},
    {0.762373, 0.876424, 0.137064}, {0.772852, 0.877868, 0.131109}, {0.783315, 0.879285, 0.125405}, {0.793760, 0.880678, 0.120005},
    {0.804182, 0.882046, 0.114965}, {0.814576, 0.883393, 0.110347}, {0.824940, 0.884720, 0.106217}, {0.835270, 0.886029, 0.102646},
    {0.845561, 0.887322, 0.099702}, {0.855810, 0.888601, 0.097452}, {0.866013, 0.889868, 0.095953}, {0.876168, 0.891125, 0.095250},
    {0.886271, 0.892374, 0.095374}, {0.896320, 0.893616, 0.096335}, {0.906311, 0.894855, 0.098125}, {0.916242, 0.896091, 0.100717},
    {0.926106, 0.897330, 0.104071}, {0.935904, 0.898570, 0.108131}, {0.945636, 0.899815, 0.112838}, {0.955300, 0.901065, 0.118128},
    {0.964894, 0.902323, 0.123941}, {0.974417, 0.903590, 0.130215}, {0.983868, 0.904867, 0.136897}, {0.993248, 0.906157, 0.143936},
};

/* activation 0..1 -> viridis (linear between table entries; NaN and below 0 = 0, above 1 = 1) */
static void activation_color(double a, double c[3]) {
    if (!(a > 0.0)) a = 0.0;
    if (a > 1.0) a = 1.0;
    double x = a * 255.0;
    int i = (int)floor(x);
    if (i > 254) i = 254;
    double t = x - i;
    for (int k = 0; k < 3; k++) c[k] = (1.0 - t) * VIRIDIS[i][k] + t * VIRIDIS[i + 1][k];
}

/* ---------------------------------------------------------------- validation --- */

/* 1 if all three components are finite */
static int finite3(const double v[3]) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

/* the scene schema's render section (scene_schema.c) and the camera rule: the checks a scene
 * file's render keys get from the reader, for a RenderDef that may have been built in code */
int render_check_def(const RenderDef *r, ElbowError *err) {
    if (schema_check_struct(&scene_render_schema, r, "render", err)) return err->code;
    const char *key;
    const char *why = r->view == VIEW_CUSTOM ? model_camera_problem(r, &key) : NULL;
    if (why) return elbow_fail(err, ELBOW_EXIT_SCENE, "render.camera.%s: %s", key, why);
    return 0;
}

/* -------------------------------------------------------------------- camera --- */

/* column-major 4x4 helpers; M[col*4 + row] */
static void m4_identity(double M[16]) {
    for (int k = 0; k < 16; k++) M[k] = (k % 5 == 0) ? 1.0 : 0.0;
}

/* the view matrix of gluLookAt */
static void m4_look_at(double M[16], const double eye[3], const double target[3], const double up[3]) {
    double f[3], s[3], u[3];
    v3_sub(f, target, eye);
    v3_normalize(f);
    v3_cross(s, f, up);
    v3_normalize(s);
    v3_cross(u, s, f);
    m4_identity(M);
    M[0] = s[0]; M[4] = s[1]; M[8] = s[2];
    M[1] = u[0]; M[5] = u[1]; M[9] = u[2];
    M[2] = -f[0]; M[6] = -f[1]; M[10] = -f[2];
    M[12] = -v3_dot(s, eye);
    M[13] = -v3_dot(u, eye);
    M[14] = v3_dot(f, eye);
}

/* the projection matrix of glFrustum, symmetric, vertical fov */
static void m4_perspective(double M[16], double fov_deg, double aspect, double n, double f) {
    double top = n * tan(DEG2RAD(fov_deg) * 0.5), right = top * aspect;
    for (int k = 0; k < 16; k++) M[k] = 0.0;
    M[0] = n / right;
    M[5] = n / top;
    M[10] = -(f + n) / (f - n);
    M[11] = -1.0;
    M[14] = -2.0 * f * n / (f - n);
}

/* pose (R row-major, t) -> column-major 4x4 */
static void m4_from_pose(double M[16], const double R[9], const double t[3]) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[j * 4 + i] = R[3 * i + j];
    M[3] = M[7] = M[11] = 0.0;
    M[12] = t[0]; M[13] = t[1]; M[14] = t[2]; M[15] = 1.0;
}

/* world point of a reference-frame point on the humerus at its model placement */
static void humerus_placed(const ElbowModel *m, const double p[3], double out[3]) {
    m3_mulv(out, m->elbow.humerus_rotation, p);
    v3_add(out, out, m->elbow.humerus_translation);
}

/* grows the box [lo, hi] to contain x */
/* fmin and fmax as glibc computes them, bit for bit (a NaN argument gives the other one; of
 * two equal values, -0 and +0 included, the second), but inlined: the pose framing calls them
 * 10^5 times a frame */
static inline double min_of(double a, double b) { return (a < b || isnan(b)) ? a : b; }
static inline double max_of(double a, double b) { return (a > b || isnan(b)) ? a : b; }

static void box_add(double lo[3], double hi[3], const double x[3]) {
    for (int k = 0; k < 3; k++) {
        lo[k] = min_of(lo[k], x[k]);
        hi[k] = max_of(hi[k], x[k]);
    }
}

/* the drawn arrow of force f [N] at point a ends at tip: 1 cm/N up to 25 cm (a if f is 0) */
static void arrow_tip(const double a[3], const double f[3], double tip[3]) {
    double mag = v3_norm(f);
    v3_copy(tip, a);
    if (mag > 1e-9 && isfinite(mag)) v3_madd(tip, a, f, fmin(RENDER_LOAD_M_PER_N * mag, RENDER_LOAD_MAX_LEN) / mag);
}

/* the largest force [N, world] a load's profile reaches: its full force, or the table row of
 * largest magnitude */
static void load_peak(const LoadDef *l, double f[3]) {
    v3_copy(f, l->force);
    if (l->profile != LOAD_TABLE || !l->table) return;
    double best = -1.0;
    for (int r = 0; r < l->ntable; r++) {
        const double *row = l->table + 4 * r + 1;
        if (v3_norm(row) > best) {
            best = v3_norm(row);
            v3_copy(f, row);
        }
    }
}

/* Sample points of the arm over its range of motion (and the load arrows' tips at each load's
 * peak force): the mesh vertices (every vertex, up to 5000 per
 * body) at 9 flexion angles from flexion_min to flexion_max and pronation_min, 0 and
 * pronation_max, placed by the arm's kinematics (kinematics.h, as sim_set_coordinates places
 * them). With rel = 1 each point is taken relative to its pose's trochlea-DRUJ midpoint (the
 * follow view's target). Without meshes: the single point 5 cm below the trochlea. Returns the
 * number of points in *out (malloc'd, [n][3]; NULL and 0 when out of memory), *meshed = 1 if a
 * mesh contributed. */
static int arm_samples(const ElbowModel *m, int rel, double **out, int *meshed) {
    const ElbowDef *d = &m->elbow;
    int per_pose = 0;
    for (int i = 0; i < m->nbodies; i++) {
        const Mesh *me = &m->meshes[i];
        int stride = me->nvertices / 5000 + 1;
        if (me->nvertices > 0 && me->vertices) per_pose += (me->nvertices + stride - 1) / stride;
    }
    *meshed = per_pose > 0;
    if (per_pose > 0) per_pose += m->nloads;
    int cap = per_pose > 0 ? 27 * per_pose : 1, n = 0;
    double *p = malloc((size_t)cap * 3 * sizeof *p);
    *out = p;
    if (!p) return 0;
    if (per_pose == 0) {
        humerus_placed(m, d->trochlea, p);
        p[1] -= RENDER_TARGET_DROP;
        if (rel) {
            double c[3], druj[3];
            humerus_placed(m, d->druj, druj);
            humerus_placed(m, d->trochlea, c);
            v3_add(c, c, druj);
            v3_scale(c, c, 0.5);
            v3_sub(p, p, c);
        }
        return 1;
    }
    for (int fi = 0; fi < 9; fi++) {
        double flex = d->flexion_min + (d->flexion_max - d->flexion_min) * fi / 8.0;
        for (int pi = 0; pi < 3; pi++) {
            double pro = pi == 0 ? d->pronation_min : pi == 1 ? 0.0 : d->pronation_max;
            ArmPose P;
            kinematics_pose(m, flex, pro, 0.0, 0.0, &P);
            double uw[3], c[3] = {0, 0, 0};
            if (rel) { /* the follow view's target: trochlea-DRUJ midpoint (the ulna's DRUJ) */
                m3_mulv(uw, P.R[d->ulna], d->druj);
                v3_add(uw, uw, P.t[d->ulna]);
                v3_add(c, P.trochlea, uw);
                v3_scale(c, c, 0.5);
            }
            for (int i = 0; i < m->nbodies; i++) {
                const Mesh *me = &m->meshes[i];
                if (me->nvertices <= 0 || !me->vertices) continue;
                int stride = me->nvertices / 5000 + 1;
                for (int v = 0; v < me->nvertices && n < cap; v += stride) {
                    double *w = p + 3 * n++;
                    m3_mulv(w, P.R[i], me->vertices + 3 * v);
                    v3_add(w, w, P.t[i]);
                    v3_sub(w, w, c);
                }
            }
            for (int k = 0; k < m->nloads && n < cap; k++) { /* the load arrows' tips at full force */
                double f[3], w[3];
                load_peak(&m->loads[k], f);
                m3_mulv(w, P.R[m->loads[k].body], m->loads[k].point);
                v3_add(w, w, P.t[m->loads[k].body]);
                arrow_tip(w, f, p + 3 * n);
                v3_sub(p + 3 * n, p + 3 * n, c);
                n++;
            }
        }
    }
    return n;
}

/* text scale of the overlay [px per font pixel]: 1 up to 479 px high, 2 from 480, ... */
static int overlay_scale(int height) { return height / 240 > 1 ? height / 240 : 1; }

/* overlay bands [px]: the text line on top and the activation colour bar at the bottom (when
 * muscles are drawn); the region named views frame the arm in (box: x0, y0, x1, y1) lies
 * between them with a 3% margin all round */
static void layout_frame(const ElbowModel *m, const RenderDef *r, int *top, int *bottom, int box[4]) {
    int sc = overlay_scale(r->height);
    *top = r->draw_overlay ? (FONT_ROWS + 4) * sc : 0;
    *bottom = (r->draw_overlay && r->draw_muscles && m->nmuscles > 0) ? (FONT_ROWS + 4) * sc : 0;
    int margin = (int)lround(0.03 * r->height);
    box[0] = margin;
    box[1] = *top + margin;
    box[2] = r->width - margin;
    box[3] = r->height - *bottom - margin;
    if (box[3] <= box[1] + 4) { /* tiny frames: no room for bands */
        box[1] = margin;
        box[3] = r->height - margin;
    }
}

/* the direction from the target to the eye and the up vector of a named view */
static void view_dirs(CameraView v, double back[3], double up[3]) {
    switch (v) {
    case VIEW_FRONT: v3_set(back, 1, 0, 0); v3_set(up, 0, 1, 0); break;
    case VIEW_TOP: v3_set(back, 0, 1, 0); v3_set(up, 1, 0, 0); break;
    default: v3_set(back, 0, 0, 1); v3_set(up, 0, 1, 0); break; /* side, follow, custom */
    }
}

/* Fits a named view to the sample points: the target (moved only when shift) and the distance
 * (only when *dist is 0 on entry) such that every point projects into the box (pixels) and
 * the points' projected bounding box is centred in it. Deterministic fixed-point iteration on
 * the exact perspective projection of about 4000 of the points, then the distance grows until
 * every point is inside. */
static void fit_view(const double *p, int n, const RenderDef *r, const int box[4], int shift, double target[3],
                     double *dist) {
    double b[3], up[3], s[3], u[3];
    view_dirs(r->view, b, up);
    v3_cross(s, up, b); /* screen right = f x up with f = -b */
    v3_normalize(s);
    v3_cross(u, b, s);
    double tv = tan(DEG2RAD((r->fov_deg > 1.0 && r->fov_deg < 170.0) ? r->fov_deg : 35.0) * 0.5);
    double aspect = (double)r->width / r->height;
    double xl = -1.0 + 2.0 * box[0] / r->width, xr = -1.0 + 2.0 * box[2] / r->width;
    double yt = 1.0 - 2.0 * box[1] / r->height, yb = 1.0 - 2.0 * box[3] / r->height;
    int fit_d = !(*dist > 0.0);
    double D = fit_d ? 1.0 : *dist;
    int stride = n / 4000 + 1;
    for (int it = 0; it < 60; it++) {
        double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
        int behind = 0;
        int step = it >= 40 ? 1 : stride; /* the fit on a subsample, the final check on all */
        for (int k = 0; k < n; k += step) {
            double e[3];
            v3_sub(e, p + 3 * k, target);
            double z = D - v3_dot(e, b);
            if (!(z > 0.05 * D)) {
                behind = 1;
                continue;
            }
            double x = v3_dot(e, s) / (z * tv * aspect), y = v3_dot(e, u) / (z * tv);
            x0 = min_of(x0, x); x1 = max_of(x1, x);
            y0 = min_of(y0, y); y1 = max_of(y1, y);
        }
        int inside = !behind && x0 >= xl && x1 <= xr && y0 >= yb && y1 <= yt;
        if (it >= 40) { /* settle: grow until everything is inside */
            if (inside || !fit_d) break;
            D *= 1.005;
            continue;
        }
        if (behind) {
            if (fit_d) D *= 2.0;
            continue;
        }
        double dx = 0.5 * (x0 + x1) - 0.5 * (xl + xr), dy = 0.5 * (y0 + y1) - 0.5 * (yb + yt);
        double k = fmax((x1 - x0) / (xr - xl), (y1 - y0) / (yt - yb));
        if (!shift) /* the target stays put: the farthest side from it decides */
            k = fmax(fmax(x1 / xr, x0 / xl), fmax(y1 / yt, y0 / yb));
        /* converged to well under a pixel (NDC 1e-4 = 0.03 px at 640) */
        if ((!fit_d || fabs(k - 1.0) < 1e-4) && (!shift || (fabs(dx) < 1e-4 && fabs(dy) < 1e-4))) it = 39;
        if (shift) {
            v3_madd(target, target, s, dx * D * tv * aspect);
            v3_madd(target, target, u, dy * D * tv);
        }
        if (fit_d && k > 0.0 && isfinite(k)) D *= k;
    }
    if (fit_d) *dist = D > 0.05 ? D : 0.05;
}

/* target and distance of a named view: the given distance (0 = fit) */
static void frame_view(const ElbowModel *m, const RenderDef *r, double target[3], double *dist) {
    int top, bottom, box[4], meshed;
    layout_frame(m, r, &top, &bottom, box);
    double *p = NULL;
    int follow = r->view == VIEW_FOLLOW;
    int n = arm_samples(m, follow, &p, &meshed);
    *dist = r->distance;
    if (follow) {
        v3_set(target, 0, 0, 0); /* relative to the moving target */
        if (n > 0) fit_view(p, n, r, box, 0, target, dist);
    } else {
        /* start from the centre of the points' box */
        double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (int k = 0; k < n; k++) box_add(lo, hi, p + 3 * k);
        if (n > 0) {
            v3_add(target, lo, hi);
            v3_scale(target, target, 0.5);
            fit_view(p, n, r, box, 1, target, dist);
        } else {
            humerus_placed(m, m->elbow.trochlea, target);
        }
    }
    if (!(*dist > 0.0)) *dist = 1.0; /* out of memory for the samples */
    free(p);
}

double render_fit_distance(const ElbowModel *m, const RenderDef *r) {
    RenderDef q = *r;
    if (q.view == VIEW_CUSTOM) q.view = VIEW_SIDE;
    q.distance = 0.0;
    double target[3], d;
    frame_view(m, &q, target, &d);
    return d;
}

static void load_now(const ElbowModel *m, const SimState *s, int k, double f[3]);

/* framing: pose: the named view (front, side, top) fitted to the mesh vertices of the current
 * pose (every vertex, up to 5000 per body), from the range-of-motion target; the distance is refitted unless
 * the RenderDef gives one */
/* the number of points frame_pose fits: the sampled mesh vertices and the load arrows' tips
 * (0 without meshes) */
static int pose_points(const ElbowModel *m) {
    int n = 0;
    for (int i = 0; i < m->nbodies; i++)
        if (m->meshes[i].nvertices > 0 && m->meshes[i].vertices) {
            int stride = m->meshes[i].nvertices / 5000 + 1;
            n += (m->meshes[i].nvertices + stride - 1) / stride;
        }
    return n > 0 ? n + m->nloads : 0;
}

static void frame_pose(Renderer *rd, const ElbowModel *m, const SimState *s) {
    const RenderDef *r = &rd->def;
    int n = pose_points(m);
    if (n == 0 || n > rd->pose_cap) return; /* no meshes, or out of memory at create: the last camera */
    double *p = rd->pose_pts;
    int k = 0;
    for (int l = 0; l < m->nloads; l++) { /* the load arrows drawn in this frame */
        double f[3], a[3];
        load_now(m, s, l, f);
        sim_point_world(s, m->loads[l].body, m->loads[l].point, a);
        if (finite3(a) && finite3(f)) arrow_tip(a, f, p + 3 * k++);
    }
    for (int i = 0; i < m->nbodies; i++) {
        const Mesh *me = &m->meshes[i];
        if (me->nvertices <= 0 || !me->vertices) continue;
        int stride = me->nvertices / 5000 + 1;
        double R[9], t[3];
        sim_body_pose(s, i, R, t);
        for (int v = 0; v < me->nvertices && k < n; v += stride, k++) {
            m3_mulv(p + 3 * k, R, me->vertices + 3 * v);
            v3_add(p + 3 * k, p + 3 * k, t);
        }
    }
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int j = 0; j < k; j++) box_add(lo, hi, p + 3 * j);
    v3_add(rd->center, lo, hi);
    v3_scale(rd->center, rd->center, 0.5);
    rd->def.distance = rd->fixed_distance;
    fit_view(p, k, r, rd->box, 1, rd->center, &rd->def.distance);
}

/* camera matrices: named views aim at rd->center, follow at the midpoint of the trochlea
 * and DRUJ world positions, custom at the def's target */
static void camera_set(Renderer *rd, const double troch[3], const double druj[3]) {
    const RenderDef *r = &rd->def;
    double eye[3], target[3], up[3], back[3];
    v3_copy(target, rd->center);
    view_dirs(r->view, back, up);
    if (r->view == VIEW_FOLLOW) {
        v3_add(target, troch, druj);
        v3_scale(target, target, 0.5);
    }
    v3_madd(eye, target, back, r->distance);
    if (r->view == VIEW_CUSTOM) {
        v3_copy(eye, r->eye);
        v3_copy(target, r->target);
        v3_copy(up, r->up);
    }
    double dist = v3_dist(eye, target);
    double n = fmax(0.002, 0.02 * dist), f = 4.0 * dist + 3.0;
    rd->near_m = n;
    m4_look_at(rd->view, eye, target, up);
    m4_perspective(rd->proj, r->fov_deg, (double)rd->width / (double)rd->height, n, f);
}

void render_view_target(const Renderer *rd, double target[3]) { v3_copy(target, rd->center); }

void render_frame_box(const Renderer *rd, int box[4], int *band_top, int *band_bottom) {
    for (int k = 0; k < 4; k++) box[k] = rd->box[k];
    if (band_top) *band_top = rd->band_top;
    if (band_bottom) *band_bottom = rd->band_bottom;
}

int render_project(const Renderer *rd, const double world[3], double *px, double *py) {
    double e[4], c[4];
    for (int i = 0; i < 4; i++)
        e[i] = rd->view[i] * world[0] + rd->view[4 + i] * world[1] + rd->view[8 + i] * world[2] + rd->view[12 + i];
    for (int i = 0; i < 4; i++)
        c[i] = rd->proj[i] * e[0] + rd->proj[4 + i] * e[1] + rd->proj[8 + i] * e[2] + rd->proj[12 + i] * e[3];
    if (!(c[3] > 1e-12)) return 0;
    *px = (c[0] / c[3] + 1.0) * 0.5 * rd->width;
    *py = (1.0 - c[1] / c[3]) * 0.5 * rd->height;
    return 1;
}

/* ------------------------------------------------------------ static geometry --- */

/* display list of a mesh with its smooth vertex normals (flat ones if it has none) */
static GLuint compile_mesh(const Mesh *me) {
    GLuint l = glGenLists(1);
    if (!l) return 0;
    glNewList(l, GL_COMPILE);
    glBegin(GL_TRIANGLES);
    for (int t = 0; t < me->ntriangles; t++) {
        const uint32_t *ix = me->indices + 3 * t;
        if (!me->normals) { /* flat normal */
            double a[3], b[3], n[3];
            v3_sub(a, me->vertices + 3 * ix[1], me->vertices + 3 * ix[0]);
            v3_sub(b, me->vertices + 3 * ix[2], me->vertices + 3 * ix[0]);
            v3_cross(n, a, b);
            v3_normalize(n);
            glNormal3dv(n);
        }
        for (int k = 0; k < 3; k++) {
            if (me->normals) glNormal3dv(me->normals + 3 * ix[k]);
            glVertex3dv(me->vertices + 3 * ix[k]);
        }
    }
    glEnd();
    glEndList();
    return l;
}

/* display list of the unit open cylinder: radius 1 about z, z in [0, 1] */
static GLuint compile_tube(void) {
    GLuint l = glGenLists(1);
    glNewList(l, GL_COMPILE);
    glBegin(GL_QUAD_STRIP);
    for (int i = 0; i <= RENDER_TUBE_SIDES; i++) {
        double a = 2.0 * ELBOW_PI * (double)(i % RENDER_TUBE_SIDES) / RENDER_TUBE_SIDES;
        double c = cos(a), s = sin(a);
        glNormal3d(c, s, 0.0);
        glVertex3d(c, s, 1.0);
        glVertex3d(c, s, 0.0);
    }
    glEnd();
    glEndList();
    return l;
}

/* display list of the unit sphere */
static GLuint compile_sphere(void) {
    GLuint l = glGenLists(1);
    glNewList(l, GL_COMPILE);
    for (int j = 0; j < RENDER_SPHERE_STACKS; j++) {
        double t0 = ELBOW_PI * (double)j / RENDER_SPHERE_STACKS - 0.5 * ELBOW_PI;
        double t1 = ELBOW_PI * (double)(j + 1) / RENDER_SPHERE_STACKS - 0.5 * ELBOW_PI;
        glBegin(GL_QUAD_STRIP);
        for (int i = 0; i <= RENDER_TUBE_SIDES; i++) {
            double a = 2.0 * ELBOW_PI * (double)(i % RENDER_TUBE_SIDES) / RENDER_TUBE_SIDES;
            double p1[3] = {cos(t1) * cos(a), cos(t1) * sin(a), sin(t1)};
            double p0[3] = {cos(t0) * cos(a), cos(t0) * sin(a), sin(t0)};
            glNormal3dv(p1);
            glVertex3dv(p1);
            glNormal3dv(p0);
            glVertex3dv(p0);
        }
        glEnd();
    }
    glEndList();
    return l;
}

/* display list of the unit cone: base radius 1 at z = 0 (closed), apex at z = 1 */
static GLuint compile_cone(void) {
    GLuint l = glGenLists(1);
    const double k = 1.0 / sqrt(2.0);
    glNewList(l, GL_COMPILE);
    glBegin(GL_TRIANGLES);
    for (int i = 0; i < RENDER_TUBE_SIDES; i++) {
        double a0 = 2.0 * ELBOW_PI * (double)i / RENDER_TUBE_SIDES;
        double a1 = 2.0 * ELBOW_PI * (double)((i + 1) % RENDER_TUBE_SIDES) / RENDER_TUBE_SIDES;
        double am = 0.5 * (a0 + 2.0 * ELBOW_PI * (double)(i + 1) / RENDER_TUBE_SIDES);
        /* side */
        glNormal3d(cos(a0) * k, sin(a0) * k, k);
        glVertex3d(cos(a0), sin(a0), 0.0);
        glNormal3d(cos(a1) * k, sin(a1) * k, k);
        glVertex3d(cos(a1), sin(a1), 0.0);
        glNormal3d(cos(am) * k, sin(am) * k, k);
        glVertex3d(0.0, 0.0, 1.0);
        /* base */
        glNormal3d(0.0, 0.0, -1.0);
        glVertex3d(0.0, 0.0, 0.0);
        glVertex3d(cos(a1), sin(a1), 0.0);
        glVertex3d(cos(a0), sin(a0), 0.0);
    }
    glEnd();
    glEndList();
    return l;
}

/* -------------------------------------------------------------- create/destroy --- */

static int make_current(Renderer *rd, ElbowError *err);

/* deletes the framebuffer object, the display lists and the context */
static void release_gl(Renderer *rd) {
    if (!rd->ctx) return;
    if (!make_current(rd, NULL)) {
        if (rd->fbo) glDeleteFramebuffers(1, &rd->fbo);
        if (rd->color_tex) glDeleteTextures(1, &rd->color_tex);
        if (rd->depth_tex) glDeleteTextures(1, &rd->depth_tex);
        for (int i = 0; i < ELBOW_MAX_BODIES; i++)
            if (rd->body_list[i]) glDeleteLists(rd->body_list[i], 1);
        if (rd->tube_list) glDeleteLists(rd->tube_list, 1);
        if (rd->sphere_list) glDeleteLists(rd->sphere_list, 1);
        if (rd->cone_list) glDeleteLists(rd->cone_list, 1);
        OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    }
    OSMesaDestroyContext(rd->ctx);
    rd->ctx = NULL;
}

void render_destroy(Renderer *rd) {
    if (!rd) return;
    release_gl(rd);
    free(rd->glbuf);
    free(rd->pose_pts);
    free(rd->pixels);
    free(rd);
}

/* makes the renderer's context current: drawing into its framebuffer object (OSMesa's own
 * buffer is then 1x1 and unused), else into glbuf top row first; err may be NULL */
static int make_current(Renderer *rd, ElbowError *err) {
    int ok = rd->fbo ? OSMesaMakeCurrent(rd->ctx, rd->winsys_px, GL_UNSIGNED_BYTE, 1, 1)
                     : OSMesaMakeCurrent(rd->ctx, rd->glbuf, GL_UNSIGNED_BYTE, rd->gl_w, rd->gl_h);
    if (!ok) {
        if (err) elbow_fail(err, ELBOW_EXIT_RENDER, "render: OSMesaMakeCurrent failed for a %dx%d frame", rd->gl_w, rd->gl_h);
        return ELBOW_EXIT_RENDER;
    }
    if (rd->fbo) glBindFramebuffer(GL_FRAMEBUFFER, rd->fbo);
    else OSMesaPixelStore(OSMESA_Y_UP, 0);
    return 0;
}

/* 1 if the GL extension is in the context's list */
static int has_extension(const char *name) {
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; i++) {
        const GLubyte *e = glGetStringi(GL_EXTENSIONS, (GLuint)i);
        if (e && strcmp((const char *)e, name) == 0) return 1;
    }
    return 0;
}

/* Draws into a framebuffer object instead of OSMesa's buffer, when the GL has what it takes
 * (else leaves rd->fbo 0 and GL's state as it was). Why: llvmpipe clears OSMesa's buffer whole,
 * tile by tile, and OSMesa copies all of it out at glFinish; with textures, render_draw clears
 * (glClearTexSubImage) and reads back (glReadPixels) only the rectangle the arm can have
 * drawn in this frame or the last (bench/results.md, "Frames, third pass"). The pixels are the
 * same: with the clip origin upper left (ARB_clip_control) GL's viewport transform, fill
 * rule and face orientation for the texture are those it uses for OSMesa's top-row-first
 * buffer, and row 0 of the texture is the frame's top row (test_render test_fbo_same_pixels). */
static void setup_fbo(Renderer *rd) {
    typedef void (*ClipControlFn)(GLenum, GLenum);
    ClipControlFn clip_control = (ClipControlFn)OSMesaGetProcAddress("glClipControl");
    if (!clip_control || !has_extension("GL_ARB_clip_control") || !has_extension("GL_ARB_clear_texture") ||
        !has_extension("GL_ARB_texture_storage") || !has_extension("GL_ARB_framebuffer_object")) {
        /* has_extension's queries (GL_NUM_EXTENSIONS, glGetStringi) raise an error on a GL
         * before 3.0: none may be left for render_draw's error check */
        while (glGetError() != GL_NO_ERROR) {}
        return;
    }
    while (glGetError() != GL_NO_ERROR) {}
    GLuint tex[2] = {0, 0}, fbo = 0;
    glGenTextures(2, tex);
    glBindTexture(GL_TEXTURE_2D, tex[0]);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, rd->gl_w, rd->gl_h);
    glBindTexture(GL_TEXTURE_2D, tex[1]);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT24, rd->gl_w, rd->gl_h);
    glBindTexture(GL_TEXTURE_2D, 0);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex[0], 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, tex[1], 0);
    int complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    if (complete) clip_control(GL_UPPER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
    if (!complete || glGetError() != GL_NO_ERROR) {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glDeleteFramebuffers(1, &fbo);
        glDeleteTextures(2, tex);
        clip_control(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
        while (glGetError() != GL_NO_ERROR) {}
        return;
    }
    rd->fbo = fbo;
    rd->color_tex = tex[0];
    rd->depth_tex = tex[1];
    rd->drawn_valid = 0;
}

Renderer *render_create(const ElbowModel *m, const RenderDef *r, ElbowError *err) {
    if (render_check_def(r, err)) return NULL;
    Renderer *rd = calloc(1, sizeof *rd);
    if (!rd) {
        elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        return NULL;
    }
    rd->def = *r;
    rd->fixed_distance = r->distance;
    rd->model = m;
    rd->width = r->width;
    rd->height = r->height;
    rd->pixels = calloc((size_t)r->width * (size_t)r->height, 4);
    if (!rd->pixels) {
        elbow_fail(err, ELBOW_EXIT_RENDER, "render: out of memory for a %dx%d frame", r->width, r->height);
        render_destroy(rd);
        return NULL;
    }
    /* anti-aliasing: supersampling, GL draws ss x ss samples per pixel into glbuf, which
     * frame_box_filter() (frame_writer.h) box-filters into the frame (measured faster on llvmpipe than a 4x
     * multisampled framebuffer resolved by glBlitFramebuffer: README, Frames). The factor is
     * capped so that the GL buffer stays within 16384 px a side and 64 Mpx. */
    int want = r->antialias > 1 ? r->antialias : 1;
    rd->ss = 1;
    while (rd->ss < want && (long long)(rd->ss + 1) * r->width <= 16384 && (long long)(rd->ss + 1) * r->height <= 16384 &&
           (long long)(rd->ss + 1) * (rd->ss + 1) * r->width * r->height <= (64LL << 20))
        rd->ss++;
    rd->gl_w = rd->ss * r->width;
    rd->gl_h = rd->ss * r->height;
    /* a buffer of its own even at ss = 1: render_draw reads back only part of it (the
     * overlay is written into pixels) */
    rd->glbuf = malloc((size_t)rd->gl_w * (size_t)rd->gl_h * 4);
    if (!rd->glbuf) {
        elbow_fail(err, ELBOW_EXIT_RENDER, "render: out of memory for a %dx%d supersampled frame", rd->gl_w, rd->gl_h);
        render_destroy(rd);
        return NULL;
    }
    int npose = pose_points(m); /* frame_pose's points, not allocated per frame */
    if (npose > 0 && r->framing == FRAMING_POSE) {
        rd->pose_pts = malloc((size_t)npose * 3 * sizeof *rd->pose_pts);
        if (!rd->pose_pts) {
            elbow_fail(err, ELBOW_EXIT_RENDER, "render: out of memory for the pose framing's %d points", npose);
            render_destroy(rd);
            return NULL;
        }
        rd->pose_cap = npose;
    }
    rd->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    if (!rd->ctx) {
        elbow_fail(err, ELBOW_EXIT_RENDER,
                   "render: cannot create an OSMesa context (RGBA, 24-bit depth); is libOSMesa "
                   "(libosmesa6) installed and working?");
        render_destroy(rd);
        return NULL;
    }
    if (make_current(rd, err)) {
        render_destroy(rd);
        return NULL;
    }
    const GLubyte *renderer = glGetString(GL_RENDERER);
    if (!renderer) {
        elbow_fail(err, ELBOW_EXIT_RENDER,
                   "render: glGetString(GL_RENDERER) is NULL: GL calls are not reaching OSMesa "
                   "(was libGL or libOpenGL linked before libOSMesa? link only OSMesa)");
        render_destroy(rd);
        return NULL;
    }
    /* ELBOW_RENDER_FBO: unset = the framebuffer object where GL has what it takes, "0" =
     * OSMesa's own buffer, "1" = the framebuffer object or an error (test_render compares the
     * two paths) */
    const char *use_fbo = getenv("ELBOW_RENDER_FBO");
    if (!use_fbo || strcmp(use_fbo, "0") != 0) {
        setup_fbo(rd);
        if (!rd->fbo && use_fbo && strcmp(use_fbo, "1") == 0) {
            elbow_fail(err, ELBOW_EXIT_RENDER,
                       "render: ELBOW_RENDER_FBO=1 but this GL (%s) cannot draw into a framebuffer object "
                       "(it needs ARB_clip_control, ARB_clear_texture, ARB_texture_storage and ARB_framebuffer_object)",
                       (const char *)renderer);
            render_destroy(rd);
            return NULL;
        }
        if (rd->fbo && make_current(rd, err)) {
            render_destroy(rd);
            return NULL;
        }
    }
    /* static geometry, and each mesh's box in its body frame (drawn_region) */
    for (int i = 0; i < m->nbodies; i++) {
        const Mesh *me = &m->meshes[i];
        if (me->ntriangles <= 0) continue;
        rd->body_list[i] = compile_mesh(me);
        for (int k = 0; k < 3; k++) {
            rd->mesh_lo[i][k] = INFINITY;
            rd->mesh_hi[i][k] = -INFINITY;
        }
        for (int v = 0; v < me->nvertices; v++) box_add(rd->mesh_lo[i], rd->mesh_hi[i], me->vertices + 3 * v);
    }
    rd->tube_list = compile_tube();
    rd->sphere_list = compile_sphere();
    rd->cone_list = compile_cone();
    GLenum ge = glGetError();
    if (ge != GL_NO_ERROR) {
        elbow_fail(err, ELBOW_EXIT_RENDER, "render: GL error 0x%04x while compiling the meshes", (unsigned)ge);
        render_destroy(rd);
        return NULL;
    }
    /* named views frame the arm's range of motion in rd->box; the ground grid lies 2 cm below
     * its lowest point (45 cm below the trochlea without meshes) */
    layout_frame(m, r, &rd->band_top, &rd->band_bottom, rd->box);
    if (r->view != VIEW_CUSTOM) frame_view(m, r, rd->center, &rd->def.distance);
    double troch[3], druj[3], *pts = NULL;
    int meshed = 0, npts = arm_samples(m, 0, &pts, &meshed);
    double low = INFINITY;
    for (int k = 0; k < npts; k++) low = fmin(low, pts[3 * k + 1]);
    free(pts);
    humerus_placed(m, m->elbow.trochlea, troch);
    humerus_placed(m, m->elbow.druj, druj);
    rd->grid_y = (meshed && isfinite(low)) ? low - 0.02 : troch[1] - 0.45;
    camera_set(rd, troch, druj);
    return rd;
}

const unsigned char *render_pixels(const Renderer *rd) { return rd->pixels; }
int render_width(const Renderer *rd) { return rd->width; }
int render_height(const Renderer *rd) { return rd->height; }

/* ---------------------------------------------------------------------- draw --- */

/* a unit vector perpendicular to unit w, from the world axis least aligned with it */
static void perpendicular(const double w[3], double u[3]) {
    double ax[3] = {0, 0, 0};
    int k = fabs(w[0]) < fabs(w[1]) ? (fabs(w[0]) < fabs(w[2]) ? 0 : 2) : (fabs(w[1]) < fabs(w[2]) ? 1 : 2);
    ax[k] = 1.0;
    v3_cross(u, w, ax);
    v3_normalize(u);
}

/* a lit unit shape placed with axis a -> b and radius r (tube, cone) */
static void draw_along(GLuint list, const double a[3], const double b[3], double r) {
    double d[3], w[3], u[3], v[3], M[16];
    v3_sub(d, b, a);
    double len = v3_norm(d);
    if (!(len > 1e-9)) return;
    v3_scale(w, d, 1.0 / len);
    perpendicular(w, u);
    v3_cross(v, w, u);
    for (int i = 0; i < 3; i++) {
        M[i] = u[i] * r;
        M[4 + i] = v[i] * r;
        M[8 + i] = d[i];
        M[12 + i] = a[i];
    }
    M[3] = M[7] = M[11] = 0.0;
    M[15] = 1.0;
    glPushMatrix();
    glMultMatrixd(M);
    glCallList(list);
    glPopMatrix();
}

/* a lit sphere of radius r at c */
static void draw_sphere(const Renderer *rd, const double c[3], double r) {
    glPushMatrix();
    glTranslated(c[0], c[1], c[2]);
    glScaled(r, r, r);
    glCallList(rd->sphere_list);
    glPopMatrix();
}

/* the drawn path of muscle i: its active points with each wrap arc sampled (path.h) */
static int muscle_polyline(const SimState *s, int i, double (*out)[3], int max) {
    return path_polyline(s, i, out, max);
}

/* the tension [N] that draws the full muscle_width_by_force radius (100 N if unknown) */
static double muscle_max_force(const MuscleDef *md) {
    double f = muscle_law_class(md->law)->max_force(model_law_params(md, md->law));
    return (isfinite(f) && f > 0.0) ? f : 100.0;
}

/* Emits (inside glBegin(GL_TRIANGLES)) a closed tube of radius r along the polyline p[0..n-1]:
 * one ring of RENDER_TUBE_SIDES vertices per point, in the plane bisecting the two segments
 * (stretched there so the tube keeps its radius through the bend), ring frames carried along
 * by parallel transport so the tube does not twist, flat end caps. Counter-clockwise seen
 * from outside. Consecutive points closer than 1e-6 m are merged. */
static void emit_tube(const double (*p)[3], int n, double r) {
    double q[RENDER_MAX_POLYLINE][3];
    int m = 0;
    for (int k = 0; k < n && m < RENDER_MAX_POLYLINE; k++)
        if (m == 0 || v3_dist(p[k], q[m - 1]) > 1e-6) v3_copy(q[m++], p[k]);
    if (m < 2) return;
    double ring[2][RENDER_TUBE_SIDES][3], nrm[2][RENDER_TUBE_SIDES][3], u[3], t[3], t0[3];
    for (int k = 0; k < m; k++) {
        double din[3] = {0, 0, 0}, dout[3] = {0, 0, 0}, v[3];
        if (k > 0) { v3_sub(din, q[k], q[k - 1]); v3_normalize(din); }
        if (k + 1 < m) { v3_sub(dout, q[k + 1], q[k]); v3_normalize(dout); }
        const double *dseg = k + 1 < m ? dout : din;
        v3_add(t, din, dout);
        if (v3_normalize(t) < 1e-6) v3_copy(t, dseg); /* a reversal: ring across the next segment */
        if (k == 0) {
            perpendicular(t, u);
            v3_copy(t0, t);
        } else {
            v3_madd(u, u, t, -v3_dot(u, t));
            if (v3_normalize(u) < 1e-6) perpendicular(t, u);
        }
        v3_cross(v, t, u);
        int cur = k & 1;
        for (int j = 0; j < RENDER_TUBE_SIDES; j++) {
            double a = 2.0 * ELBOW_PI * j / RENDER_TUBE_SIDES, o[3];
            v3_scale(o, u, cos(a));
            v3_madd(o, o, v, sin(a));
            double od = v3_dot(o, dseg);
            double sc = r / sqrt(fmax(0.25, 1.0 - od * od));
            v3_madd(ring[cur][j], q[k], o, sc);
            v3_copy(nrm[cur][j], o);
        }
        if (k == 0) { /* start cap, facing back along the tube */
            glNormal3d(-t0[0], -t0[1], -t0[2]);
            for (int j = 0; j < RENDER_TUBE_SIDES; j++) {
                glVertex3dv(q[0]);
                glVertex3dv(ring[0][(j + 1) % RENDER_TUBE_SIDES]);
                glVertex3dv(ring[0][j]);
            }
            continue;
        }
        int prev = cur ^ 1;
        for (int j = 0; j < RENDER_TUBE_SIDES; j++) {
            int j1 = (j + 1) % RENDER_TUBE_SIDES;
            glNormal3dv(nrm[prev][j]);  glVertex3dv(ring[prev][j]);
            glNormal3dv(nrm[prev][j1]); glVertex3dv(ring[prev][j1]);
            glNormal3dv(nrm[cur][j1]);  glVertex3dv(ring[cur][j1]);
            glNormal3dv(nrm[prev][j]);  glVertex3dv(ring[prev][j]);
            glNormal3dv(nrm[cur][j1]);  glVertex3dv(ring[cur][j1]);
            glNormal3dv(nrm[cur][j]);   glVertex3dv(ring[cur][j]);
        }
        if (k == m - 1) { /* end cap */
            glNormal3dv(t);
            for (int j = 0; j < RENDER_TUBE_SIDES; j++) {
                glVertex3dv(q[k]);
                glVertex3dv(ring[cur][j]);
                glVertex3dv(ring[cur][(j + 1) % RENDER_TUBE_SIDES]);
            }
        }
    }
}

/* the tube radius [m] muscle i is drawn with: render.muscle_radius, scaled by its tension with
 * muscle_width_by_force */
static double muscle_draw_radius(const Renderer *rd, const ElbowModel *m, const SimState *s, int i) {
    double r = rd->def.muscle_radius;
    if (rd->def.muscle_width_by_force) {
        double f = s->muscle[i].tension / muscle_max_force(&m->muscles[i]);
        if (!(f > 0.0)) f = 0.0;
        if (f > 1.5) f = 1.5;
        r *= 0.5 + 1.5 * sqrt(f); /* half the radius slack, twice at max force, 2.3 x at most */
    }
    return r;
}

/* every muscle as a tube along its path, coloured by activation */
static void draw_muscles(const Renderer *rd, const ElbowModel *m, const SimState *s) {
    double pts[RENDER_MAX_POLYLINE][3], col[3];
    glBegin(GL_TRIANGLES);
    for (int i = 0; i < m->nmuscles; i++) {
        const MuscleState *ms = &s->muscle[i];
        int n = muscle_polyline(s, i, pts, RENDER_MAX_POLYLINE), finite = n >= 2;
        for (int k = 0; k < n && finite; k++) finite = finite3(pts[k]);
        if (!finite) continue;
        double r = muscle_draw_radius(rd, m, s, i);
        activation_color(ms->activation, col);
        glColor3dv(col);
        emit_tube((const double (*)[3])pts, n, r);
    }
    glEnd();
}

/* the force [N, world] load k applies at the state's time: the API override, else its profile
 * (sim_load_at), so that a load acting from t = 0 shows in the first frame */
static void load_now(const ElbowModel *m, const SimState *s, int k, double f[3]) {
    if (s->load_override[k]) v3_copy(f, s->load_override_force[k]);
    else sim_load_at(&m->loads[k], s->time, f);
}

/* each external load as an arrow from its point along its force, 1 cm/N up to 25 cm; the
 * tips and magnitudes are kept for the labels (draw_load_labels) */
static void draw_loads(Renderer *rd, const ElbowModel *m, const SimState *s) {
    glColor3d(0.10, 0.62, 0.18);
    rd->nlabels = 0;
    for (int k = 0; k < m->nloads; k++) {
        double f[3];
        load_now(m, s, k, f);
        double mag = v3_norm(f), p[3], dir[3], q[3], tip[3];
        if (!(mag > 1e-9) || !isfinite(mag)) continue;
        sim_point_world(s, m->loads[k].body, m->loads[k].point, p);
        double len = fmin(RENDER_LOAD_M_PER_N * mag, RENDER_LOAD_MAX_LEN);
        double head = fmin(0.35 * len, 0.03);
        v3_scale(dir, f, 1.0 / mag);
        v3_madd(q, p, dir, len - head);
        v3_madd(tip, p, dir, len);
        draw_along(rd->tube_list, p, q, 0.0025);
        draw_along(rd->cone_list, q, tip, fmax(0.006, 0.3 * head));
        v3_copy(rd->label_at[rd->nlabels], tip);
        rd->label_newton[rd->nlabels++] = mag;
    }
}

/* the magnitude of each drawn load, "12.3 N", beside its arrow tip */
static void draw_load_labels(Renderer *rd) {
    int sc = overlay_scale(rd->height);
    const unsigned char ink[3] = {10, 90, 25};
    unsigned char halo[3];
    for (int k = 0; k < 3; k++) halo[k] = (unsigned char)lround(255.0 * rd->def.background[k]);
    for (int k = 0; k < rd->nlabels; k++) {
        double px, py;
        if (!render_project(rd, rd->label_at[k], &px, &py)) continue;
        char text[32];
        double f = rd->label_newton[k];
        snprintf(text, sizeof text, f < 9.95 ? "%.1f N" : "%.0f N", f);
        int x = (int)lround(px) + 5 * sc, y = (int)lround(py) - (FONT_ROWS * sc) / 2;
        int w = (int)strlen(text) * 6 * sc;
        if (x + w > rd->width - 2 * sc) x = (int)lround(px) - 5 * sc - w; /* left of the tip near the edge */
        overlay_text(rd, x, y, sc, text, ink, halo);
    }
}

/* every muscle's wrap surfaces, translucent: a cylinder 4 radii long (at least 3 cm) about
 * its axis through its centre, or the sphere */
static void draw_wraps(const Renderer *rd, const ElbowModel *m, const SimState *s) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glColor4d(0.30, 0.62, 0.92, 0.40);
    for (int i = 0; i < m->nmuscles; i++)
        for (int w = 0; w < m->muscles[i].nwraps; w++) {
            const WrapDef *wd = &m->muscles[i].wraps[w];
            double c[3], R[9], t[3], ax[3], a[3], b[3];
            sim_point_world(s, wd->body, wd->center, c);
            if (!finite3(c)) continue;
            if (wd->kind == WRAP_SPHERE) {
                draw_sphere(rd, c, wd->radius);
                continue;
            }
            sim_body_pose(s, wd->body, R, t);
            m3_mulv(ax, R, wd->axis);
            v3_normalize(ax);
            double half = fmax(2.0 * wd->radius, 0.015);
            v3_madd(a, c, ax, -half);
            v3_madd(b, c, ax, half);
            draw_along(rd->tube_list, a, b, wd->radius);
        }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
}

/* every muscle's path points (origin, via points, insertion; conditional ones too) as small
 * dark spheres, and the joint centres (trochlea, capitulum on the humerus, DRUJ on the ulna)
 * as larger red ones, drawn over everything so that points inside a bone show */
static void draw_marks(const Renderer *rd, const ElbowModel *m, const SimState *s) {
    glDisable(GL_DEPTH_TEST);
    if (rd->def.draw_points) {
        double r = 1.35 * rd->def.muscle_radius;
        glColor3d(0.12, 0.12, 0.12);
        for (int i = 0; i < m->nmuscles; i++)
            for (int k = 0; k < m->muscles[i].npoints; k++) {
                const PathPointDef *pp = &m->muscles[i].points[k];
                double w[3];
                sim_point_world(s, pp->body, pp->point, w);
                if (finite3(w)) draw_sphere(rd, w, r);
            }
    }
    if (rd->def.draw_joints) {
        const ElbowDef *d = &m->elbow;
        double w[3];
        glColor3d(0.85, 0.10, 0.25);
        sim_point_world(s, d->humerus, d->trochlea, w);
        draw_sphere(rd, w, 0.006);
        sim_point_world(s, d->humerus, d->capitulum, w);
        draw_sphere(rd, w, 0.006);
        sim_point_world(s, d->ulna, d->druj, w);
        draw_sphere(rd, w, 0.006);
    }
    glEnable(GL_DEPTH_TEST);
}

/* the flexion and pronation axes in the current pose */
static void draw_axes(const Renderer *rd, const ElbowModel *m, const SimState *s) {
    const ElbowDef *d = &m->elbow;
    double c[3], ax[3], a[3], b[3];
    /* flexion axis through the trochlea, fixed on the humerus */
    sim_point_world(s, d->humerus, d->trochlea, c);
    sim_flexion_axis_world(s, ax);
    v3_madd(a, c, ax, -0.07);
    v3_madd(b, c, ax, 0.07);
    glColor3d(1.0, 0.55, 0.0);
    draw_along(rd->tube_list, a, b, 0.002);
    draw_sphere(rd, a, 0.002);
    draw_sphere(rd, b, 0.002);
    /* pronation axis capitulum -> DRUJ, fixed on the ulna, 2 cm beyond both ends */
    sim_point_world(s, d->ulna, d->capitulum, a);
    sim_point_world(s, d->ulna, d->druj, b);
    v3_sub(ax, a, b);
    v3_normalize(ax);
    v3_madd(a, a, ax, 0.02);
    v3_madd(b, b, ax, -0.02);
    glColor3d(0.60, 0.20, 0.80);
    draw_along(rd->tube_list, a, b, 0.002);
    draw_sphere(rd, a, 0.002);
    draw_sphere(rd, b, 0.002);
}

/* a 1.2 m ground grid of 10 cm squares under the arm, a shade off the background */
static void draw_grid(const Renderer *rd, const double center[3]) {
    const double *bg = rd->def.background;
    double lum = 0.3 * bg[0] + 0.59 * bg[1] + 0.11 * bg[2];
    double g = lum > 0.5 ? lum - 0.25 : lum + 0.25;
    double cx = 0.1 * floor(center[0] / 0.1 + 0.5), cz = 0.1 * floor(center[2] / 0.1 + 0.5);
    glDisable(GL_LIGHTING);
    glColor3d(g, g, g);
    glBegin(GL_LINES);
    for (int i = -6; i <= 6; i++) {
        glVertex3d(cx + 0.1 * i, rd->grid_y, cz - 0.6);
        glVertex3d(cx + 0.1 * i, rd->grid_y, cz + 0.6);
        glVertex3d(cx - 0.6, rd->grid_y, cz + 0.1 * i);
        glVertex3d(cx + 0.6, rd->grid_y, cz + 0.1 * i);
    }
    glEnd();
    glEnable(GL_LIGHTING);
}

/* lights fixed to the camera: a key light from the upper left, a weak fill from the lower right */
static void setup_lights(void) {
    static const GLfloat key_pos[4] = {-0.45f, 0.65f, 0.62f, 0.0f};
    static const GLfloat key_diffuse[4] = {0.68f, 0.68f, 0.68f, 1.0f};
    static const GLfloat key_specular[4] = {0.22f, 0.22f, 0.22f, 1.0f};
    static const GLfloat fill_pos[4] = {0.6f, -0.35f, 0.5f, 0.0f};
    static const GLfloat fill_diffuse[4] = {0.22f, 0.22f, 0.22f, 1.0f};
    static const GLfloat none[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    static const GLfloat ambient[4] = {0.24f, 0.24f, 0.24f, 1.0f};
    static const GLfloat mat_specular[4] = {0.35f, 0.35f, 0.35f, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glLightfv(GL_LIGHT0, GL_POSITION, key_pos);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
    glLightfv(GL_LIGHT0, GL_SPECULAR, key_specular);
    glLightfv(GL_LIGHT0, GL_AMBIENT, none);
    glLightfv(GL_LIGHT1, GL_POSITION, fill_pos);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
    glLightfv(GL_LIGHT1, GL_SPECULAR, none);
    glLightfv(GL_LIGHT1, GL_AMBIENT, none);
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, mat_specular);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 24.0f);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    glEnable(GL_LIGHTING);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
}

/* formats a rounded angle without "-0.0" */
static double tidy_deg(double rad) {
    double d = RAD2DEG(rad);
    if (!isfinite(d)) return d;
    return fabs(d) < 0.05 ? 0.0 : d;
}

/* fills the rectangle [x0, x1) x [y0, y1) of the frame with colour c (clipped) */
static void fill_rect(Renderer *rd, int x0, int y0, int x1, int y1, const unsigned char c[3]) {
    for (int y = y0 > 0 ? y0 : 0; y < y1 && y < rd->height; y++)
        for (int x = x0 > 0 ? x0 : 0; x < x1 && x < rd->width; x++) {
            unsigned char *p = rd->pixels + ((size_t)y * (size_t)rd->width + (size_t)x) * 4;
            p[0] = c[0];
            p[1] = c[1];
            p[2] = c[2];
        }
}

/* The overlay, written into the frame after anti-aliasing: the time and angles in the top
 * band, left; when muscles are drawn, the activation colour bar in the bottom band, right:
 * "activation 0 [viridis ramp] 1"; and the load labels. Named views keep the arm out of both
 * bands (layout_frame). */
static void draw_overlay(Renderer *rd, const ElbowModel *m, const SimState *s) {
    char text[160];
    snprintf(text, sizeof text, "t=%.3f s  flex %.1f deg  pro %.1f deg", s->time + 0.0, tidy_deg(s->flexion),
             tidy_deg(s->pronation));
    const double *bg = rd->def.background;
    double lum = 0.3 * bg[0] + 0.59 * bg[1] + 0.11 * bg[2];
    const unsigned char dark[3] = {20, 20, 20}, light[3] = {240, 240, 240};
    const unsigned char *ink = lum > 0.5 ? dark : light;
    unsigned char bgc[3];
    for (int k = 0; k < 3; k++) bgc[k] = (unsigned char)lround(255.0 * bg[k]);
    int sc = overlay_scale(rd->height);
    overlay_text(rd, 4 * sc, 2 * sc, sc, text, ink, bgc);
    if (rd->band_bottom > 0 && rd->def.draw_muscles && m->nmuscles > 0) {
        int cw = 6 * sc, bar_w = 64 * sc, bar_h = 5 * sc;
        int y_text = rd->height - rd->band_bottom + 2 * sc;
        int x1 = rd->width - 4 * sc - cw;   /* "1" */
        int bx1 = x1 - 2 * sc, bx0 = bx1 - bar_w; /* the ramp */
        int x0 = bx0 - 2 * sc - cw;          /* "0" */
        int xl = x0 - 11 * cw;               /* "activation " */
        overlay_text(rd, xl, y_text, sc, "activation", ink, bgc);
        overlay_text(rd, x0, y_text, sc, "0", ink, bgc);
        overlay_text(rd, x1, y_text, sc, "1", ink, bgc);
        int by0 = y_text + sc, by1 = by0 + bar_h;
        mark_overlay(rd, bx0 - 1, by0 - 1, bx1 + 1, by1 + 1); /* the ramp lies within its frame */
        fill_rect(rd, bx0 - 1, by0 - 1, bx1 + 1, by1 + 1, ink); /* frame */
        for (int x = bx0; x < bx1; x++) {
            double c[3];
            activation_color((x - bx0 + 0.5) / bar_w, c);
            unsigned char uc[3] = {(unsigned char)lround(255.0 * c[0]), (unsigned char)lround(255.0 * c[1]),
                                   (unsigned char)lround(255.0 * c[2])};
            fill_rect(rd, x, by0, x + 1, by1, uc);
        }
    }
}

/* ------------------------------------------------------------- drawn region --- */

/* The rectangle of the GL buffer a frame can draw into, from boxes that contain everything
 * drawn (convex hulls: a box's projection lies within the bounding rectangle of its projected
 * corners while all of them are in front of the near plane). full = 1 when that cannot be
 * said (a point behind the near plane or not finite, the ground grid); then the whole buffer. */
typedef struct {
    double x0, y0, x1, y1; /* [px, GL buffer] */
    int full;
} RegionAcc;

/* adds point w [m, world] */
static void region_point(const Renderer *rd, RegionAcc *a, const double w[3]) {
    double e[4], c[4];
    for (int i = 0; i < 4; i++)
        e[i] = rd->view[i] * w[0] + rd->view[4 + i] * w[1] + rd->view[8 + i] * w[2] + rd->view[12 + i];
    for (int i = 0; i < 4; i++)
        c[i] = rd->proj[i] * e[0] + rd->proj[4 + i] * e[1] + rd->proj[8 + i] * e[2] + rd->proj[12 + i] * e[3];
    /* clip w = the eye-space depth: in front of the near plane, with a margin for rounding */
    if (!(c[3] > 1.001 * rd->near_m) || !isfinite(c[0]) || !isfinite(c[1])) {
        a->full = 1;
        return;
    }
    double x = (c[0] / c[3] + 1.0) * 0.5 * rd->gl_w, y = (1.0 - c[1] / c[3]) * 0.5 * rd->gl_h;
    a->x0 = min_of(a->x0, x);
    a->x1 = max_of(a->x1, x);
    a->y0 = min_of(a->y0, y);
    a->y1 = max_of(a->y1, y);
}

/* adds the cube of half side r [m] about c [m, world] (it contains the ball of radius r) */
static void region_cube(const Renderer *rd, RegionAcc *a, const double c[3], double r) {
    if (!finite3(c) || !isfinite(r)) {
        a->full = 1;
        return;
    }
    for (int k = 0; k < 8; k++) {
        double w[3] = {c[0] + ((k & 1) ? r : -r), c[1] + ((k & 2) ? r : -r), c[2] + ((k & 4) ? r : -r)};
        region_point(rd, a, w);
    }
}

/* where render_draw can draw this frame: the bones' mesh boxes in their poses, every drawn
 * muscle polyline point with twice its tube radius (emit_tube stretches rings in bends by at
 * most 2), the load arrows, axes, wrap surfaces and marks; 2 px more on each side (lines are
 * ss px wide; pixels whose centre is covered); clamped to the buffer */
static PxRect drawn_region(const Renderer *rd, const ElbowModel *m, const SimState *s) {
    const RenderDef *r = &rd->def;
    RegionAcc a = {INFINITY, INFINITY, -INFINITY, -INFINITY, r->draw_grid};
    for (int i = 0; i < m->nbodies && !a.full; i++) {
        if (!rd->body_list[i]) continue;
        double R[9], t[3];
        sim_body_pose(s, i, R, t);
        for (int k = 0; k < 8; k++) {
            double b[3], w[3];
            for (int j = 0; j < 3; j++) b[j] = ((k >> j) & 1) ? rd->mesh_hi[i][j] : rd->mesh_lo[i][j];
            m3_mulv(w, R, b);
            v3_add(w, w, t);
            region_point(rd, &a, w);
        }
    }
    if (r->draw_muscles && m->nmuscles > 0 && s->muscle) {
        double pts[RENDER_MAX_POLYLINE][3];
        for (int i = 0; i < m->nmuscles && !a.full; i++) {
            int n = muscle_polyline(s, i, pts, RENDER_MAX_POLYLINE), finite = n >= 2;
            for (int k = 0; k < n && finite; k++) finite = finite3(pts[k]);
            if (!finite) continue; /* draw_muscles skips it too */
            double rr = 2.0 * muscle_draw_radius(rd, m, s, i);
            for (int k = 0; k < n && !a.full; k++) region_cube(rd, &a, pts[k], rr);
        }
    }
    if (r->draw_loads)
        for (int k = 0; k < m->nloads && !a.full; k++) {
            double f[3], p[3], tip[3];
            load_now(m, s, k, f);
            double mag = v3_norm(f);
            if (!(mag > 1e-9) || !isfinite(mag)) continue;
            sim_point_world(s, m->loads[k].body, m->loads[k].point, p);
            double len = fmin(RENDER_LOAD_M_PER_N * mag, RENDER_LOAD_MAX_LEN);
            v3_madd(tip, p, f, len / mag);
            double rr = fmax(0.006, 0.3 * fmin(0.35 * len, 0.03)); /* the cone's base, wider than the shaft */
            region_cube(rd, &a, p, rr);
            region_cube(rd, &a, tip, rr);
        }
    if (r->draw_axes && !a.full) {
        const ElbowDef *d = &m->elbow;
        double c[3], ax[3], p[3], q[3];
        sim_point_world(s, d->humerus, d->trochlea, c);
        sim_flexion_axis_world(s, ax);
        v3_madd(p, c, ax, -0.07);
        v3_madd(q, c, ax, 0.07);
        region_cube(rd, &a, p, 0.002);
        region_cube(rd, &a, q, 0.002);
        sim_point_world(s, d->ulna, d->capitulum, p);
        sim_point_world(s, d->ulna, d->druj, q);
        region_cube(rd, &a, p, 0.02 + 0.002);
        region_cube(rd, &a, q, 0.02 + 0.002);
    }
    if (r->draw_wraps)
        for (int i = 0; i < m->nmuscles && !a.full; i++)
            for (int w = 0; w < m->muscles[i].nwraps; w++) {
                const WrapDef *wd = &m->muscles[i].wraps[w];
                double c[3];
                sim_point_world(s, wd->body, wd->center, c);
                if (!finite3(c)) continue; /* draw_wraps skips it too */
                /* a cylinder reaches max(2 radius, 1.5 cm) along its axis and radius across */
                region_cube(rd, &a, c, wd->kind == WRAP_SPHERE ? wd->radius : fmax(2.0 * wd->radius, 0.015) + wd->radius);
            }
    if (r->draw_points)
        for (int i = 0; i < m->nmuscles && !a.full; i++)
            for (int k = 0; k < m->muscles[i].npoints; k++) {
                const PathPointDef *pp = &m->muscles[i].points[k];
                double w[3];
                sim_point_world(s, pp->body, pp->point, w);
                if (finite3(w)) region_cube(rd, &a, w, 1.35 * r->muscle_radius);
            }
    if (r->draw_joints && !a.full) {
        const ElbowDef *d = &m->elbow;
        double w[3];
        sim_point_world(s, d->humerus, d->trochlea, w);
        region_cube(rd, &a, w, 0.006);
        sim_point_world(s, d->humerus, d->capitulum, w);
        region_cube(rd, &a, w, 0.006);
        sim_point_world(s, d->ulna, d->druj, w);
        region_cube(rd, &a, w, 0.006);
    }
    PxRect out = {0, 0, rd->gl_w, rd->gl_h};
    if (a.full) return out;
    if (!(a.x0 <= a.x1) || !(a.y0 <= a.y1)) { /* nothing drawn */
        out.x1 = out.y1 = 0;
        return out;
    }
    const double pad = 2.0 + rd->ss;
    out.x0 = a.x0 - pad > 0.0 ? (int)floor(a.x0 - pad) : 0;
    out.y0 = a.y0 - pad > 0.0 ? (int)floor(a.y0 - pad) : 0;
    out.x1 = a.x1 + pad < rd->gl_w ? (int)ceil(a.x1 + pad) : rd->gl_w;
    out.y1 = a.y1 + pad < rd->gl_h ? (int)ceil(a.y1 + pad) : rd->gl_h;
    if (out.x1 < out.x0) out.x1 = out.x0;
    if (out.y1 < out.y0) out.y1 = out.y0;
    return out;
}

/* the smallest rectangle containing both (an empty one adds nothing) */
static PxRect rect_union(PxRect a, PxRect b) {
    if (a.x1 <= a.x0 || a.y1 <= a.y0) return b;
    if (b.x1 <= b.x0 || b.y1 <= b.y0) return a;
    PxRect u = {a.x0 < b.x0 ? a.x0 : b.x0, a.y0 < b.y0 ? a.y0 : b.y0, a.x1 > b.x1 ? a.x1 : b.x1, a.y1 > b.y1 ? a.y1 : b.y1};
    return u;
}

int render_draw(Renderer *rd, const ElbowModel *m, const SimState *s, ElbowError *err) {
    if (m != rd->model || s->model != m)
        return elbow_fail(err, ELBOW_EXIT_INTERNAL,
                          "render_draw: the model differs from the one given to render_create "
                          "(the meshes were compiled from that one); this is a bug");
    if (make_current(rd, err)) return err->code;
    const ElbowDef *d = &m->elbow;
    double troch[3], druj[3];
    sim_point_world(s, d->humerus, d->trochlea, troch);
    sim_point_world(s, d->ulna, d->druj, druj);
    if (rd->def.framing == FRAMING_POSE && rd->def.view != VIEW_FOLLOW && rd->def.view != VIEW_CUSTOM)
        frame_pose(rd, m, s);
    camera_set(rd, troch, druj);
    const RenderDef *r = &rd->def;

    /* frame setup */
    glViewport(0, 0, rd->gl_w, rd->gl_h);
    glLineWidth((GLfloat)rd->ss);
    glClearColor((GLclampf)r->background[0], (GLclampf)r->background[1], (GLclampf)r->background[2], 1.0f);
    glClearDepth(1.0);
    PxRect region = {0, 0, rd->gl_w, rd->gl_h}, fresh = region;
    int region_only = 0; /* 1: only region of glbuf changes (the rest holds the last frame's samples) */
    if (rd->fbo) {
        /* Outside the rectangle the last frame could draw into, the textures still hold the
         * background and depth 1 (and glbuf the background): clear, draw and read back only
         * the union of the last frame's rectangle and this one's, the drawing scissored to
         * this one's. The first frame, and any after an error, clears the whole buffer. */
        fresh = drawn_region(rd, m, s);
        if (rd->drawn_valid) region = rect_union(rd->drawn, fresh);
        region_only = rd->drawn_valid;
        rd->drawn_valid = 0;
        int w = region.x1 - region.x0, h = region.y1 - region.y0;
        if (w > 0 && h > 0) {
            const GLfloat bg[4] = {(GLfloat)(GLclampf)r->background[0], (GLfloat)(GLclampf)r->background[1],
                                   (GLfloat)(GLclampf)r->background[2], 1.0f};
            const GLfloat one = 1.0f;
            glClearTexSubImage(rd->color_tex, 0, region.x0, region.y0, 0, w, h, 1, GL_RGBA, GL_FLOAT, bg);
            glClearTexSubImage(rd->depth_tex, 0, region.x0, region.y0, 0, w, h, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &one);
        }
        glEnable(GL_SCISSOR_TEST);
        glScissor(fresh.x0, fresh.y0, fresh.x1 - fresh.x0, fresh.y1 - fresh.y0); /* FBO rows: top first, as the texture's */
    } else {
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glShadeModel(GL_SMOOTH);
    glEnable(GL_NORMALIZE);
    /* bones (closed solids, counter-clockwise, but the open ones) and muscle tubes are closed: skip
     * their back faces, which halves llvmpipe's triangle work */
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    glDisable(GL_DITHER);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(rd->proj);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    setup_lights();
    glLoadMatrixd(rd->view);

    /* ground grid */
    if (r->draw_grid) draw_grid(rd, rd->center);

    /* bones */
    for (int i = 0; i < m->nbodies; i++) {
        if (!rd->body_list[i]) continue;
        double R[9], t[3], M[16];
        sim_body_pose(s, i, R, t);
        m4_from_pose(M, R, t);
        glColor3dv(m->bodies[i].color);
        /* a mesh that is not a closed solid (accepted for drawing, model_finalize) is drawn
         * two-sided: through its holes the inside shows instead of nothing */
        int open_mesh = mesh_defects_any(&m->mesh_defects[i]);
        if (open_mesh) glDisable(GL_CULL_FACE);
        glPushMatrix();
        glMultMatrixd(M);
        glCallList(rd->body_list[i]);
        glPopMatrix();
        if (open_mesh) glEnable(GL_CULL_FACE);
    }

    /* muscles, then loads and axes (unit shapes, drawn two-sided) */
    if (r->draw_muscles && m->nmuscles > 0 && s->muscle) draw_muscles(rd, m, s);
    glDisable(GL_CULL_FACE);
    rd->nlabels = 0;
    if (r->draw_loads) draw_loads(rd, m, s);
    if (r->draw_axes) draw_axes(rd, m, s);
    if (r->draw_wraps) draw_wraps(rd, m, s);
    if (r->draw_points || r->draw_joints) draw_marks(rd, m, s);

    if (rd->fbo) {
        glDisable(GL_SCISSOR_TEST);
        int w = region.x1 - region.x0, h = region.y1 - region.y0;
        if (w > 0 && h > 0) { /* waits for llvmpipe; rows top first into glbuf's rows */
            glPixelStorei(GL_PACK_ALIGNMENT, 4);
            glPixelStorei(GL_PACK_ROW_LENGTH, rd->gl_w);
            glReadPixels(region.x0, region.y0, w, h, GL_RGBA, GL_UNSIGNED_BYTE,
                         rd->glbuf + ((size_t)region.y0 * (size_t)rd->gl_w + (size_t)region.x0) * 4);
            glPixelStorei(GL_PACK_ROW_LENGTH, 0);
        }
    } else {
        glFinish();
    }
    GLenum ge = glGetError();
    if (ge != GL_NO_ERROR)
        return elbow_fail(err, ELBOW_EXIT_RENDER, "render: GL error 0x%04x while drawing t = %g s", (unsigned)ge, s->time);
    /* the ss x ss samples box-filtered into the frame, opaque whatever GL left in alpha: where
     * glbuf changed and where the last frame's overlay was (elsewhere pixels hold the same
     * filtered samples already), else all */
    if (region_only && rd->nmarks <= RENDER_MAX_MARKS) {
        const int f = rd->ss;
        frame_box_filter_rect(rd->glbuf, f, rd->width, rd->height, rd->pixels, region.x0 / f, region.y0 / f,
                              (region.x1 + f - 1) / f, (region.y1 + f - 1) / f);
        for (int k = 0; k < rd->nmarks; k++)
            frame_box_filter_rect(rd->glbuf, f, rd->width, rd->height, rd->pixels, rd->marks[k].x0, rd->marks[k].y0,
                                  rd->marks[k].x1, rd->marks[k].y1);
    } else {
        frame_box_filter(rd->glbuf, rd->ss, rd->width, rd->height, rd->pixels);
    }
    rd->nmarks = 0;
    if (r->draw_loads) draw_load_labels(rd);
    if (r->draw_overlay) draw_overlay(rd, m, s);
    if (rd->fbo) {
        rd->drawn = fresh;
        rd->drawn_valid = 1;
    }
    return 0;
}

/* ----------------------------------------------------------------------- PNG --- */

/* the encoding (libpng, zlib level and filters) is frame_writer.c's: the same bytes from
 * here and from its worker threads */
int render_write_png(const Renderer *rd, const char *path, ElbowError *err) {
    return frame_png_write(rd->pixels, rd->width, rd->height, path, err);
}

/* the video (render_assemble_video, ffmpeg) is in render_video.c: it needs no GL, and the
 * renderer itself is a module loaded on first use (render_loader.c) */
