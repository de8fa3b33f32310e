/* The peer harness of issue 6: the same shading work as PROOF's, done by Mesa's llvmpipe through
 * OpenGL, headless (EGL), so that `cargo bench -p proof-bench` can print our figure beside a
 * well-known software rasterizer's. docs/bench.md describes the modes, the files and the output.
 *
 *   peer shade WORKLOAD.bin OUT.bin [--frames N] [--warmup N]
 *       One full-screen GLSL pass per frame shades all o objects of every pixel (equations (1)-(3)
 *       of the paper, in float, as crates/reference does), into o RGBA32F colour attachments.
 *   peer mesh MESH.ply WIDTH HEIGHT SAMPLES OUT.ppm [--frames N] [--warmup N] [--config FILE]
 *       A PLY mesh with per-pixel Blinn-Phong (directional lights, constant E), SAMPLES-times
 *       MSAA through a multisample renderbuffer and a resolve blit; writes an sRGB PPM. With
 *       `lighting fixed-function` in the config: the OpenGL 1.x lighting equations per pixel
 *       instead (directional, positional and spot lights, attenuation, a local viewer).
 *
 * Output: `key=value` lines on stdout (the Rust side parses them); errors on stderr as
 * `peer: STEP: MESSAGE` and exit status 1.
 *
 * Desktop OpenGL 3.3 core (Mesa's llvmpipe offers 4.5), every entry point through
 * eglGetProcAddress, so the harness links only libEGL.
 */
#define _POSIX_C_SOURCE 200809L
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PI 3.14159265358979323846

/* ------------------------------------------------------------------------------------------ */
/* Errors                                                                                      */

static void die(const char *step, const char *fmt, ...) {
    va_list ap;
    fprintf(stderr, "peer: %s: ", step);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(1);
}

static void *xmalloc(size_t n, const char *what) {
    void *p = malloc(n ? n : 1);
    if (!p) die("memory", "cannot allocate %zu bytes for %s", n, what);
    return p;
}

static double now_ms(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

/* ------------------------------------------------------------------------------------------ */
/* GL entry points                                                                             */

#define GL_FUNCTIONS(X)                                                                        \
    X(PFNGLGETSTRINGPROC, glGetString)                                                         \
    X(PFNGLGETERRORPROC, glGetError)                                                           \
    X(PFNGLGETINTEGERVPROC, glGetIntegerv)                                                     \
    X(PFNGLFINISHPROC, glFinish)                                                               \
    X(PFNGLVIEWPORTPROC, glViewport)                                                           \
    X(PFNGLCLEARCOLORPROC, glClearColor)                                                       \
    X(PFNGLCLEARPROC, glClear)                                                                 \
    X(PFNGLENABLEPROC, glEnable)                                                               \
    X(PFNGLDISABLEPROC, glDisable)                                                             \
    X(PFNGLPIXELSTOREIPROC, glPixelStorei)                                                     \
    X(PFNGLREADPIXELSPROC, glReadPixels)                                                       \
    X(PFNGLREADBUFFERPROC, glReadBuffer)                                                       \
    X(PFNGLDRAWBUFFERSPROC, glDrawBuffers)                                                     \
    X(PFNGLDRAWARRAYSPROC, glDrawArrays)                                                       \
    X(PFNGLDRAWELEMENTSPROC, glDrawElements)                                                   \
    X(PFNGLGENTEXTURESPROC, glGenTextures)                                                     \
    X(PFNGLBINDTEXTUREPROC, glBindTexture)                                                     \
    X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                                                 \
    X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                                                 \
    X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                                                       \
    X(PFNGLTEXIMAGE3DPROC, glTexImage3D)                                                       \
    X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                                             \
    X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                                             \
    X(PFNGLFRAMEBUFFERTEXTURE2DPROC, glFramebufferTexture2D)                                   \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer)                             \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)                               \
    X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers)                                           \
    X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer)                                           \
    X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, glRenderbufferStorageMultisample)               \
    X(PFNGLBLITFRAMEBUFFERPROC, glBlitFramebuffer)                                             \
    X(PFNGLCREATESHADERPROC, glCreateShader)                                                   \
    X(PFNGLSHADERSOURCEPROC, glShaderSource)                                                   \
    X(PFNGLCOMPILESHADERPROC, glCompileShader)                                                 \
    X(PFNGLGETSHADERIVPROC, glGetShaderiv)                                                     \
    X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)                                           \
    X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                                                 \
    X(PFNGLATTACHSHADERPROC, glAttachShader)                                                   \
    X(PFNGLLINKPROGRAMPROC, glLinkProgram)                                                     \
    X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                                                   \
    X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)                                         \
    X(PFNGLUSEPROGRAMPROC, glUseProgram)                                                       \
    X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)                                       \
    X(PFNGLUNIFORM1IPROC, glUniform1i)                                                         \
    X(PFNGLUNIFORM1FPROC, glUniform1f)                                                         \
    X(PFNGLUNIFORM3FPROC, glUniform3f)                                                         \
    X(PFNGLUNIFORM1FVPROC, glUniform1fv)                                                       \
    X(PFNGLUNIFORM3FVPROC, glUniform3fv)                                                       \
    X(PFNGLUNIFORM4FVPROC, glUniform4fv)                                                       \
    X(PFNGLUNIFORMMATRIX3FVPROC, glUniformMatrix3fv)                                           \
    X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)                                           \
    X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                                             \
    X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                                             \
    X(PFNGLGENBUFFERSPROC, glGenBuffers)                                                       \
    X(PFNGLBINDBUFFERPROC, glBindBuffer)                                                       \
    X(PFNGLBUFFERDATAPROC, glBufferData)                                                       \
    X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)                                     \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray)

#define DECLARE(type, name) static type p_##name;
GL_FUNCTIONS(DECLARE)
#undef DECLARE

static void load_gl(void) {
#define LOAD(type, name)                                                                       \
    p_##name = (type)eglGetProcAddress(#name);                                                 \
    if (!p_##name) die("GL entry points", "eglGetProcAddress(\"%s\") returned NULL", #name);
    GL_FUNCTIONS(LOAD)
#undef LOAD
}

#define glGetString p_glGetString
#define glGetError p_glGetError
#define glGetIntegerv p_glGetIntegerv
#define glFinish p_glFinish
#define glViewport p_glViewport
#define glClearColor p_glClearColor
#define glClear p_glClear
#define glEnable p_glEnable
#define glDisable p_glDisable
#define glPixelStorei p_glPixelStorei
#define glReadPixels p_glReadPixels
#define glReadBuffer p_glReadBuffer
#define glDrawBuffers p_glDrawBuffers
#define glDrawArrays p_glDrawArrays
#define glDrawElements p_glDrawElements
#define glGenTextures p_glGenTextures
#define glBindTexture p_glBindTexture
#define glActiveTexture p_glActiveTexture
#define glTexParameteri p_glTexParameteri
#define glTexImage2D p_glTexImage2D
#define glTexImage3D p_glTexImage3D
#define glGenFramebuffers p_glGenFramebuffers
#define glBindFramebuffer p_glBindFramebuffer
#define glFramebufferTexture2D p_glFramebufferTexture2D
#define glFramebufferRenderbuffer p_glFramebufferRenderbuffer
#define glCheckFramebufferStatus p_glCheckFramebufferStatus
#define glGenRenderbuffers p_glGenRenderbuffers
#define glBindRenderbuffer p_glBindRenderbuffer
#define glRenderbufferStorageMultisample p_glRenderbufferStorageMultisample
#define glBlitFramebuffer p_glBlitFramebuffer
#define glCreateShader p_glCreateShader
#define glShaderSource p_glShaderSource
#define glCompileShader p_glCompileShader
#define glGetShaderiv p_glGetShaderiv
#define glGetShaderInfoLog p_glGetShaderInfoLog
#define glCreateProgram p_glCreateProgram
#define glAttachShader p_glAttachShader
#define glLinkProgram p_glLinkProgram
#define glGetProgramiv p_glGetProgramiv
#define glGetProgramInfoLog p_glGetProgramInfoLog
#define glUseProgram p_glUseProgram
#define glGetUniformLocation p_glGetUniformLocation
#define glUniform1i p_glUniform1i
#define glUniform1f p_glUniform1f
#define glUniform3f p_glUniform3f
#define glUniform1fv p_glUniform1fv
#define glUniform3fv p_glUniform3fv
#define glUniform4fv p_glUniform4fv
#define glUniformMatrix3fv p_glUniformMatrix3fv
#define glUniformMatrix4fv p_glUniformMatrix4fv
#define glGenVertexArrays p_glGenVertexArrays
#define glBindVertexArray p_glBindVertexArray
#define glGenBuffers p_glGenBuffers
#define glBindBuffer p_glBindBuffer
#define glBufferData p_glBufferData
#define glVertexAttribPointer p_glVertexAttribPointer
#define glEnableVertexAttribArray p_glEnableVertexAttribArray

static void check_gl(const char *step) {
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) die(step, "OpenGL error 0x%04x", (unsigned)e);
}

/* ------------------------------------------------------------------------------------------ */
/* EGL: a headless desktop-GL context on llvmpipe                                              */

static const char *egl_error_name(EGLint e) {
    switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return "an unknown EGL error";
    }
}

/* Start EGL and make a GL 3.3+ core context current; print which renderer it is. */
static void start_gl(void) {
    /* Force Mesa's software rasterizer, whatever hardware the machine has. */
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1);

    /* 1. A display: the surfaceless platform, else the default display. */
    const char *how = "EGL_PLATFORM_SURFACELESS_MESA";
    EGLDisplay dpy = EGL_NO_DISPLAY;
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (get_platform_display)
        dpy = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    EGLint major = 0, minor = 0;
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor)) {
        how = "EGL_DEFAULT_DISPLAY";
        dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
        if (dpy == EGL_NO_DISPLAY)
            die("EGL display", "neither the surfaceless platform nor EGL_DEFAULT_DISPLAY gave a "
                               "display (is libegl-mesa0 installed? run scripts/peer-deps)");
        if (!eglInitialize(dpy, &major, &minor))
            die("EGL initialize", "%s on %s", egl_error_name(eglGetError()), how);
    }

    /* 2. Desktop OpenGL, a config that can also make a pbuffer (for the fallback). */
    if (!eglBindAPI(EGL_OPENGL_API))
        die("EGL bind API", "EGL_OPENGL_API refused: %s", egl_error_name(eglGetError()));
    /* EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which a headless display has none of. */
    EGLConfig config;
    EGLint n = 0;
    const EGLint surface_types[] = {EGL_PBUFFER_BIT, 0};
    for (int i = 0; i < 2 && n < 1; i++) {
        const EGLint config_attribs[] = {EGL_SURFACE_TYPE, surface_types[i], EGL_RENDERABLE_TYPE,
                                         EGL_OPENGL_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8,
                                         EGL_BLUE_SIZE, 8, EGL_NONE};
        if (!eglChooseConfig(dpy, config_attribs, &config, 1, &n)) n = 0;
    }
    if (n < 1)
        die("EGL config", "no config renders desktop OpenGL on %s (%s)", how,
            egl_error_name(eglGetError()));

    /* 3. A core context: 4.5, else 3.3. */
    EGLContext ctx = EGL_NO_CONTEXT;
    const EGLint versions[][2] = {{4, 5}, {3, 3}};
    for (int i = 0; i < 2 && ctx == EGL_NO_CONTEXT; i++) {
        const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, versions[i][0],
                                      EGL_CONTEXT_MINOR_VERSION, versions[i][1],
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx_attribs);
    }
    if (ctx == EGL_NO_CONTEXT)
        die("EGL context", "no OpenGL 3.3 core context: %s", egl_error_name(eglGetError()));

    /* 4. Current without a surface (EGL_KHR_surfaceless_context), else with a 1x1 pbuffer;
     *    every frame goes to our own framebuffer objects anyway. */
    const char *surface = "none (surfaceless)";
    if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
        const EGLint pb_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
        EGLSurface pb = eglCreatePbufferSurface(dpy, config, pb_attribs);
        if (pb == EGL_NO_SURFACE)
            die("EGL pbuffer", "no surfaceless context and no pbuffer: %s",
                egl_error_name(eglGetError()));
        if (!eglMakeCurrent(dpy, pb, pb, ctx))
            die("EGL make current", "%s", egl_error_name(eglGetError()));
        surface = "1x1 pbuffer";
    }
    load_gl();
    printf("egl_display=%s\n", how);
    printf("egl_version=%d.%d\n", major, minor);
    printf("egl_surface=%s\n", surface);
    printf("gl_renderer=%s\n", (const char *)glGetString(GL_RENDERER));
    printf("gl_version=%s\n", (const char *)glGetString(GL_VERSION));
    const char *threads = getenv("LP_NUM_THREADS");
    printf("lp_num_threads=%s\n", threads ? threads : "default");
    check_gl("GL start");
}

/* ------------------------------------------------------------------------------------------ */
/* Shaders                                                                                     */

static GLuint compile(GLenum kind, const char *src, const char *what) {
    GLuint s = glCreateShader(kind);
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetShaderInfoLog(s, sizeof log, NULL, log);
        die("shader compile", "%s: %s", what, log);
    }
    return s;
}

static GLuint program(const char *vs, const char *fs, const char *what) {
    GLuint p = glCreateProgram();
    glAttachShader(p, compile(GL_VERTEX_SHADER, vs, what));
    glAttachShader(p, compile(GL_FRAGMENT_SHADER, fs, what));
    glLinkProgram(p);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetProgramInfoLog(p, sizeof log, NULL, log);
        die("shader link", "%s: %s", what, log);
    }
    return p;
}

static GLint uniform(GLuint prog, const char *name) {
    /* A uniform the compiler removed (unused) has location -1, which glUniform ignores. */
    return glGetUniformLocation(prog, name);
}

/* A triangle covering the viewport, from gl_VertexID alone (no vertex buffer). */
static const char *FULLSCREEN_VS = "#version 330 core\n"
                                   "void main() {\n"
                                   "    vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0,\n"
                                   "                  float((gl_VertexID & 2) << 1) - 1.0);\n"
                                   "    gl_Position = vec4(p, 0.0, 1.0);\n"
                                   "}\n";

/* ------------------------------------------------------------------------------------------ */
/* Timing                                                                                      */

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(const double *v, int n) {
    double *s = xmalloc(sizeof(double) * (size_t)n, "median");
    memcpy(s, v, sizeof(double) * (size_t)n);
    qsort(s, (size_t)n, sizeof(double), cmp_double);
    double m = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    free(s);
    return m;
}

static void print_times(const double *ms, int frames) {
    printf("frame_ms=");
    for (int i = 0; i < frames; i++) printf("%s%.4f", i ? " " : "", ms[i]);
    printf("\n");
    printf("median_frame_ms=%.4f\n", median(ms, frames));
}

/* ------------------------------------------------------------------------------------------ */
/* Reading files                                                                               */

typedef struct {
    const unsigned char *p, *end;
    const char *file;
} Reader;

static void need(Reader *r, size_t n, const char *what) {
    if ((size_t)(r->end - r->p) < n)
        die("read workload", "%s: file ends inside %s", r->file, what);
}

static uint32_t rd_u32(Reader *r, const char *what) {
    need(r, 4, what);
    uint32_t v = (uint32_t)r->p[0] | (uint32_t)r->p[1] << 8 | (uint32_t)r->p[2] << 16 |
                 (uint32_t)r->p[3] << 24;
    r->p += 4;
    return v;
}

static uint64_t rd_u64(Reader *r, const char *what) {
    uint64_t lo = rd_u32(r, what);
    uint64_t hi = rd_u32(r, what);
    return lo | hi << 32;
}

static double rd_f64(Reader *r, const char *what) {
    uint64_t b = rd_u64(r, what);
    double d;
    memcpy(&d, &b, sizeof d);
    return d;
}

static void rd_vec(Reader *r, double v[3], const char *what) {
    for (int i = 0; i < 3; i++) v[i] = rd_f64(r, what);
}

static unsigned char *slurp(const char *path, size_t *len, const char *step) {
    FILE *f = fopen(path, "rb");
    if (!f) die(step, "cannot open %s", path);
    if (fseek(f, 0, SEEK_END) != 0) die(step, "cannot seek in %s", path);
    long n = ftell(f);
    if (n < 0) die(step, "cannot size %s", path);
    rewind(f);
    unsigned char *buf = xmalloc((size_t)n + 1, path);
    if (fread(buf, 1, (size_t)n, f) != (size_t)n) die(step, "cannot read %s", path);
    buf[n] = 0;
    fclose(f);
    *len = (size_t)n;
    return buf;
}

/* ------------------------------------------------------------------------------------------ */
/* shade: the paper's workload (docs/bench.md, "The workload file")                            */

#define MAX_LIGHTS 64

typedef struct {
    uint32_t width, height, objects, r, p;
    double eye[3], ambient[3], ka[3], kd[3], ks[3], m;
    double dir[MAX_LIGHTS][3], dir_i[MAX_LIGHTS][3];
    double pos[MAX_LIGHTS][3], pos_i[MAX_LIGHTS][3];
    uint64_t fragments;
    const float *normals, *points; /* fragments x 3, pixel-major, straight from the file */
} Workload;

static void read_workload(const unsigned char *buf, size_t len, const char *path, Workload *w) {
    Reader r = {buf, buf + len, path};
    need(&r, 8, "the magic");
    if (memcmp(r.p, "PROOFWL1", 8) != 0)
        die("read workload", "%s is not a PROOF workload file (no PROOFWL1 magic)", path);
    r.p += 8;
    uint32_t version = rd_u32(&r, "the version");
    if (version != 1) die("read workload", "%s: format version %u, this harness reads 1", path, version);
    w->width = rd_u32(&r, "the width");
    w->height = rd_u32(&r, "the height");
    w->objects = rd_u32(&r, "objects per pixel");
    w->r = rd_u32(&r, "the directional light count");
    w->p = rd_u32(&r, "the positional light count");
    if (w->width == 0 || w->height == 0 || w->width > 16384 || w->height > 16384)
        die("read workload", "%s: %ux%u pixels is outside 1..16384", path, w->width, w->height);
    if (w->objects == 0 || w->objects > 8)
        die("read workload", "%s: %u objects per pixel is outside 1..8 (one colour attachment each)",
            path, w->objects);
    if (w->r > MAX_LIGHTS || w->p > MAX_LIGHTS)
        die("read workload", "%s: more than %d lights of a kind", path, MAX_LIGHTS);
    rd_vec(&r, w->eye, "the eye");
    rd_vec(&r, w->ambient, "the ambient light");
    rd_vec(&r, w->ka, "k_a");
    rd_vec(&r, w->kd, "k_d");
    rd_vec(&r, w->ks, "k_s");
    w->m = rd_f64(&r, "m");
    for (uint32_t l = 0; l < w->r; l++) {
        rd_vec(&r, w->dir[l], "a directional light");
        rd_vec(&r, w->dir_i[l], "a directional light");
    }
    for (uint32_t l = 0; l < w->p; l++) {
        rd_vec(&r, w->pos[l], "a positional light");
        rd_vec(&r, w->pos_i[l], "a positional light");
    }
    w->fragments = rd_u64(&r, "the fragment count");
    uint64_t expect = (uint64_t)w->width * w->height * w->objects;
    if (w->fragments != expect)
        die("read workload", "%s: %llu fragments, but %ux%u pixels x %u objects is %llu", path,
            (unsigned long long)w->fragments, w->width, w->height, w->objects,
            (unsigned long long)expect);
    size_t bytes = (size_t)w->fragments * 12;
    need(&r, bytes, "the normals");
    w->normals = (const float *)r.p; /* little-endian f32, as on every machine this runs on */
    r.p += bytes;
    need(&r, bytes, "the points");
    w->points = (const float *)r.p;
    r.p += bytes;
    if (r.p != r.end) die("read workload", "%s: %zu bytes after the points", path, (size_t)(r.end - r.p));
}

static void normalize3(const double v[3], double out[3]) {
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; i++) out[i] = l > 0 ? v[i] / l : 0.0;
}

/* The fragment shader: one invocation per pixel shades the pixel's OBJECTS objects. Everything
 * constant over a frame is computed by the host (as PROOF's loading mode does): L_d and
 * H_d = normalize(L_d + E), k_d I and k_s I per light, k_a I_a. Per object: N normalized,
 * directional terms, positional L = normalize(P_p - P) and H = normalize(E + P_p - P) (equation
 * (3) as printed, E a unit vector), non-positive dot products contributing nothing. */
static char *shade_fragment_source(const Workload *w) {
    size_t cap = 16384;
    char *s = xmalloc(cap, "shader source");
    int n = snprintf(s, cap,
        "#version 330 core\n"
        "#define R %u\n#define P %u\n"
        "uniform sampler2DArray normals;\n"
        "uniform sampler2DArray points;\n"
        "uniform vec3 eye;\n"
        "uniform vec3 ambient_term;\n"
        "uniform float m;\n"
        "#if R > 0\n"
        "uniform vec3 dir_l[R]; uniform vec3 dir_h[R]; uniform vec3 dir_kd[R]; uniform vec3 dir_ks[R];\n"
        "#endif\n"
        "#if P > 0\n"
        "uniform vec3 pos_p[P]; uniform vec3 pos_kd[P]; uniform vec3 pos_ks[P];\n"
        "#endif\n",
        w->r, w->p);
    for (uint32_t k = 0; k < w->objects; k++)
        n += snprintf(s + n, cap - (size_t)n, "layout(location = %u) out vec4 colour%u;\n", k, k);
    n += snprintf(s + n, cap - (size_t)n,
        "vec3 unit(vec3 v) { float l = length(v); return l > 0.0 ? v / l : vec3(0.0); }\n"
        "float spec(float d) { return d > 0.0 ? pow(d, m) : 0.0; }\n"
        "vec3 shade(ivec2 px, int k) {\n"
        "    vec3 n = unit(texelFetch(normals, ivec3(px, k), 0).xyz);\n"
        "    vec3 p = texelFetch(points, ivec3(px, k), 0).xyz;\n"
        "    vec3 c = ambient_term;\n"
        "#if R > 0\n"
        "    for (int l = 0; l < R; ++l)\n"
        "        c += dir_kd[l] * max(dot(n, dir_l[l]), 0.0) + dir_ks[l] * spec(dot(n, dir_h[l]));\n"
        "#endif\n"
        "#if P > 0\n"
        "    for (int l = 0; l < P; ++l) {\n"
        "        vec3 v = pos_p[l] - p;\n"
        "        c += pos_kd[l] * max(dot(n, unit(v)), 0.0) + pos_ks[l] * spec(dot(n, unit(eye + v)));\n"
        "    }\n"
        "#endif\n"
        "    return c;\n"
        "}\n"
        "void main() {\n"
        "    ivec2 px = ivec2(gl_FragCoord.xy);\n");
    for (uint32_t k = 0; k < w->objects; k++)
        n += snprintf(s + n, cap - (size_t)n, "    colour%u = vec4(shade(px, %u), 1.0);\n", k, k);
    snprintf(s + n, cap - (size_t)n, "}\n");
    return s;
}

/* A 2D array texture of one RGB32F layer per object, from the pixel-major fragment array. */
static GLuint layered_texture(const Workload *w, const float *src, GLenum unit_index) {
    size_t pixels = (size_t)w->width * w->height;
    float *layers = xmalloc(sizeof(float) * 3 * pixels * w->objects, "texture layers");
    for (size_t px = 0; px < pixels; px++)
        for (uint32_t k = 0; k < w->objects; k++)
            memcpy(&layers[3 * (k * pixels + px)], &src[3 * (px * w->objects + k)], 12);
    GLuint t;
    glGenTextures(1, &t);
    glActiveTexture(GL_TEXTURE0 + unit_index);
    glBindTexture(GL_TEXTURE_2D_ARRAY, t);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGB32F, (GLsizei)w->width, (GLsizei)w->height,
                 (GLsizei)w->objects, 0, GL_RGB, GL_FLOAT, layers);
    free(layers);
    check_gl("upload textures");
    return t;
}

static void put_u32(FILE *f, uint32_t v) {
    unsigned char b[4] = {(unsigned char)v, (unsigned char)(v >> 8), (unsigned char)(v >> 16),
                          (unsigned char)(v >> 24)};
    fwrite(b, 1, 4, f);
}

static int mode_shade(const char *in, const char *out, int frames, int warmup) {
    /* 1. The workload. */
    size_t len;
    unsigned char *buf = slurp(in, &len, "read workload");
    Workload *w = xmalloc(sizeof *w, "workload");
    read_workload(buf, len, in, w);
    printf("mode=shade\nwidth=%u\nheight=%u\nobjects_per_pixel=%u\ndirectional=%u\npositional=%u\n",
           w->width, w->height, w->objects, w->r, w->p);
    printf("fragments=%llu\n", (unsigned long long)w->fragments);

    /* 2. GL, the program and its frame constants. */
    start_gl();
    GLint max_draw = 0;
    glGetIntegerv(GL_MAX_DRAW_BUFFERS, &max_draw);
    if ((GLint)w->objects > max_draw)
        die("framebuffer", "%u objects per pixel need %u colour attachments; the driver has %d",
            w->objects, w->objects, max_draw);
    char *fs = shade_fragment_source(w);
    GLuint prog = program(FULLSCREEN_VS, fs, "shade pass");
    free(fs);
    glUseProgram(prog);
    double e[3];
    normalize3(w->eye, e);
    glUniform3f(uniform(prog, "eye"), (float)e[0], (float)e[1], (float)e[2]);
    glUniform3f(uniform(prog, "ambient_term"), (float)(w->ka[0] * w->ambient[0]),
                (float)(w->ka[1] * w->ambient[1]), (float)(w->ka[2] * w->ambient[2]));
    glUniform1f(uniform(prog, "m"), (float)w->m);
    float dir_l[MAX_LIGHTS][3], dir_h[MAX_LIGHTS][3], dir_kd[MAX_LIGHTS][3], dir_ks[MAX_LIGHTS][3];
    for (uint32_t l = 0; l < w->r; l++) {
        double ld[3], h[3], sum[3];
        normalize3(w->dir[l], ld);
        for (int i = 0; i < 3; i++) sum[i] = ld[i] + e[i];
        normalize3(sum, h);
        for (int i = 0; i < 3; i++) {
            dir_l[l][i] = (float)ld[i];
            dir_h[l][i] = (float)h[i];
            dir_kd[l][i] = (float)(w->kd[i] * w->dir_i[l][i]);
            dir_ks[l][i] = (float)(w->ks[i] * w->dir_i[l][i]);
        }
    }
    float pos_p[MAX_LIGHTS][3], pos_kd[MAX_LIGHTS][3], pos_ks[MAX_LIGHTS][3];
    for (uint32_t l = 0; l < w->p; l++)
        for (int i = 0; i < 3; i++) {
            pos_p[l][i] = (float)w->pos[l][i];
            pos_kd[l][i] = (float)(w->kd[i] * w->pos_i[l][i]);
            pos_ks[l][i] = (float)(w->ks[i] * w->pos_i[l][i]);
        }
    if (w->r) {
        glUniform3fv(uniform(prog, "dir_l"), (GLsizei)w->r, &dir_l[0][0]);
        glUniform3fv(uniform(prog, "dir_h"), (GLsizei)w->r, &dir_h[0][0]);
        glUniform3fv(uniform(prog, "dir_kd"), (GLsizei)w->r, &dir_kd[0][0]);
        glUniform3fv(uniform(prog, "dir_ks"), (GLsizei)w->r, &dir_ks[0][0]);
    }
    if (w->p) {
        glUniform3fv(uniform(prog, "pos_p"), (GLsizei)w->p, &pos_p[0][0]);
        glUniform3fv(uniform(prog, "pos_kd"), (GLsizei)w->p, &pos_kd[0][0]);
        glUniform3fv(uniform(prog, "pos_ks"), (GLsizei)w->p, &pos_ks[0][0]);
    }
    check_gl("shade uniforms");

    /* 3. Normals and points as textures, one layer per object. */
    layered_texture(w, w->normals, 0);
    layered_texture(w, w->points, 1);
    glUniform1i(uniform(prog, "normals"), 0);
    glUniform1i(uniform(prog, "points"), 1);
    free(buf);

    /* 4. o RGBA32F colour attachments: unclamped results, as the reference's sums are. */
    GLuint fbo;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    GLenum bufs[8];
    for (uint32_t k = 0; k < w->objects; k++) {
        GLuint t;
        glGenTextures(1, &t);
        glActiveTexture(GL_TEXTURE2 + k);
        glBindTexture(GL_TEXTURE_2D, t);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, (GLsizei)w->width, (GLsizei)w->height, 0,
                     GL_RGBA, GL_FLOAT, NULL);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + k, GL_TEXTURE_2D, t, 0);
        bufs[k] = GL_COLOR_ATTACHMENT0 + k;
    }
    glDrawBuffers((GLsizei)w->objects, bufs);
    GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        die("framebuffer", "%u RGBA32F attachments incomplete (status 0x%04x)", w->objects,
            (unsigned)status);
    GLuint vao;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glViewport(0, 0, (GLsizei)w->width, (GLsizei)w->height);
    check_gl("shade setup");

    /* 5. Frames: warm-up (shader JIT, first-touch of the attachments) excluded, each timed
     *    frame ends in glFinish. */
    double *ms = xmalloc(sizeof(double) * (size_t)frames, "frame times");
    for (int f = -warmup; f < frames; f++) {
        double t0 = now_ms();
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glFinish();
        if (f >= 0) ms[f] = now_ms() - t0;
    }
    check_gl("shade frames");
    print_times(ms, frames);
    printf("fragments_per_second=%.1f\n", (double)w->fragments / (median(ms, frames) * 1e-3));

    /* 6. The results, pixel-major like the workload (docs/bench.md, "The peer's result file"). */
    size_t pixels = (size_t)w->width * w->height;
    float *rgba = xmalloc(sizeof(float) * 4 * pixels, "read-back");
    float *rgb = xmalloc(sizeof(float) * 3 * pixels * w->objects, "results");
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    for (uint32_t k = 0; k < w->objects; k++) {
        glReadBuffer(GL_COLOR_ATTACHMENT0 + k);
        glReadPixels(0, 0, (GLsizei)w->width, (GLsizei)w->height, GL_RGBA, GL_FLOAT, rgba);
        for (size_t px = 0; px < pixels; px++)
            memcpy(&rgb[3 * (px * w->objects + k)], &rgba[4 * px], 12);
    }
    check_gl("read back");
    FILE *f = fopen(out, "wb");
    if (!f) die("write results", "cannot create %s", out);
    fwrite("PROOFPR1", 1, 8, f);
    put_u32(f, w->width);
    put_u32(f, w->height);
    put_u32(f, w->objects);
    size_t n = 3 * pixels * w->objects;
    if (fwrite(rgb, sizeof(float), n, f) != n || fclose(f) != 0)
        die("write results", "cannot write %s", out);
    printf("results=%s\n", out);
    free(rgba);
    free(rgb);
    free(ms);
    free(w);
    return 0;
}

/* ------------------------------------------------------------------------------------------ */
/* mesh: a PLY mesh with per-pixel Blinn-Phong and MSAA                                        */

typedef struct {
    float *pos;       /* vertices x 3 */
    float *normal;    /* vertices x 3, area-weighted smooth normals */
    uint32_t *index;  /* triangles x 3 */
    size_t vertices, triangles;
} Mesh;

typedef enum { T_CHAR, T_UCHAR, T_SHORT, T_USHORT, T_INT, T_UINT, T_FLOAT, T_DOUBLE, T_BAD } PlyType;

static PlyType ply_type(const char *s) {
    static const char *names[][2] = {{"char", "int8"},     {"uchar", "uint8"},  {"short", "int16"},
                                     {"ushort", "uint16"}, {"int", "int32"},    {"uint", "uint32"},
                                     {"float", "float32"}, {"double", "float64"}};
    for (int i = 0; i < 8; i++)
        if (!strcmp(s, names[i][0]) || !strcmp(s, names[i][1])) return (PlyType)i;
    return T_BAD;
}

static size_t ply_size(PlyType t) {
    static const size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
    return sizes[t];
}

/* One scalar of type t: binary little-endian at *p, or the next ASCII token. */
static double ply_value(const char **p, const char *end, PlyType t, int ascii, const char *path) {
    if (ascii) {
        while (*p < end && (**p == ' ' || **p == '\t' || **p == '\n' || **p == '\r')) (*p)++;
        if (*p >= end) die("read mesh", "%s: file ends inside the data", path);
        char *after;
        double v = strtod(*p, &after);
        if (after == *p) die("read mesh", "%s: `%.12s` is not a number", path, *p);
        *p = after;
        return v;
    }
    size_t n = ply_size(t);
    if ((size_t)(end - *p) < n) die("read mesh", "%s: file ends inside the data", path);
    unsigned char b[8];
    memcpy(b, *p, n);
    *p += n;
    switch (t) {
    case T_CHAR: return (int8_t)b[0];
    case T_UCHAR: return b[0];
    case T_SHORT: { int16_t v; memcpy(&v, b, 2); return v; }
    case T_USHORT: { uint16_t v; memcpy(&v, b, 2); return v; }
    case T_INT: { int32_t v; memcpy(&v, b, 4); return v; }
    case T_UINT: { uint32_t v; memcpy(&v, b, 4); return v; }
    case T_FLOAT: { float v; memcpy(&v, b, 4); return v; }
    case T_DOUBLE: { double v; memcpy(&v, b, 8); return v; }
    default: return 0;
    }
}

#define PLY_MAX_PROPS 32

/* PLY, ASCII or binary little-endian: `vertex` with x y z (other properties skipped), `face`
 * with a vertex_indices list (fan-triangulated); other elements skipped. Smooth normals are
 * area-weighted (the sum of the unnormalized face normals), as crates/scene computes them for
 * a mesh without normals; file normals are ignored, as that mesh has none. */
static void read_ply(const char *path, Mesh *mesh) {
    size_t len;
    char *buf = (char *)slurp(path, &len, "read mesh");
    const char *end = buf + len;
    if (len < 4 || memcmp(buf, "ply", 3) != 0) die("read mesh", "%s is not a PLY file", path);
    char *hend = strstr(buf, "end_header");
    if (!hend) die("read mesh", "%s: no end_header", path);
    const char *data = strchr(hend, '\n');
    if (!data) die("read mesh", "%s: nothing after end_header", path);
    data++;

    /* 1. The header: elements and their properties. */
    int ascii = -1;
    struct { char name[32]; size_t count; int nprops; PlyType type[PLY_MAX_PROPS], count_type[PLY_MAX_PROPS];
             int is_list[PLY_MAX_PROPS]; char prop[PLY_MAX_PROPS][32]; } el[8];
    int nel = 0;
    for (char *line = buf; line < hend;) {
        char *nl = strchr(line, '\n');
        if (!nl) break;
        *nl = 0;
        char a[64] = "", b[64] = "", c[64] = "", d[64] = "", e[64] = "";
        int k = sscanf(line, "%63s %63s %63s %63s %63s", a, b, c, d, e);
        if (k >= 2 && !strcmp(a, "format")) {
            if (!strcmp(b, "ascii")) ascii = 1;
            else if (!strcmp(b, "binary_little_endian")) ascii = 0;
            else die("read mesh", "%s: format %s is not supported (ascii or binary_little_endian)", path, b);
        } else if (k >= 3 && !strcmp(a, "element")) {
            if (nel == 8) die("read mesh", "%s: more than 8 elements", path);
            snprintf(el[nel].name, sizeof el[nel].name, "%s", b);
            el[nel].count = strtoull(c, NULL, 10);
            el[nel].nprops = 0;
            nel++;
        } else if (k >= 3 && !strcmp(a, "property") && nel > 0) {
            int i = el[nel - 1].nprops++;
            if (i >= PLY_MAX_PROPS) die("read mesh", "%s: too many properties", path);
            if (!strcmp(b, "list")) {
                if (k < 5) die("read mesh", "%s: malformed list property", path);
                el[nel - 1].is_list[i] = 1;
                el[nel - 1].count_type[i] = ply_type(c);
                el[nel - 1].type[i] = ply_type(d);
                snprintf(el[nel - 1].prop[i], 32, "%s", e);
                if (ply_type(c) == T_BAD || ply_type(d) == T_BAD)
                    die("read mesh", "%s: unknown type in `%s`", path, line);
            } else {
                el[nel - 1].is_list[i] = 0;
                el[nel - 1].type[i] = ply_type(b);
                snprintf(el[nel - 1].prop[i], 32, "%s", c);
                if (ply_type(b) == T_BAD) die("read mesh", "%s: unknown type in `%s`", path, line);
            }
        }
        line = nl + 1;
    }
    if (ascii < 0) die("read mesh", "%s: no format line", path);

    /* 2. The data, element by element. */
    const char *p = data;
    size_t cap_tri = 0;
    mesh->vertices = mesh->triangles = 0;
    mesh->pos = NULL;
    mesh->index = NULL;
    for (int i = 0; i < nel; i++) {
        int is_vertex = !strcmp(el[i].name, "vertex"), is_face = !strcmp(el[i].name, "face");
        if (el[i].count > len) die("read mesh", "%s: element %s claims %zu entries", path, el[i].name, el[i].count);
        if (is_vertex) {
            mesh->vertices = el[i].count;
            mesh->pos = xmalloc(sizeof(float) * 3 * el[i].count, "vertices");
        }
        if (is_face) {
            cap_tri = el[i].count * 2 + 16;
            mesh->index = xmalloc(sizeof(uint32_t) * 3 * cap_tri, "triangles");
        }
        for (size_t j = 0; j < el[i].count; j++) {
            double xyz[3] = {0, 0, 0};
            for (int q = 0; q < el[i].nprops; q++) {
                if (!el[i].is_list[q]) {
                    double v = ply_value(&p, end, el[i].type[q], ascii, path);
                    if (is_vertex && el[i].prop[q][1] == 0 && el[i].prop[q][0] >= 'x' && el[i].prop[q][0] <= 'z')
                        xyz[el[i].prop[q][0] - 'x'] = v;
                    continue;
                }
                double cnt = ply_value(&p, end, el[i].count_type[q], ascii, path);
                if (cnt < 0 || cnt > 1024) die("read mesh", "%s: a list of %g entries", path, cnt);
                uint32_t corner[1024];
                int use = is_face && (!strcmp(el[i].prop[q], "vertex_indices") || !strcmp(el[i].prop[q], "vertex_index"));
                for (int c = 0; c < (int)cnt; c++) {
                    double v = ply_value(&p, end, el[i].type[q], ascii, path);
                    if (use && (v < 0 || v >= (double)mesh->vertices))
                        die("read mesh", "%s: face %zu refers to vertex %g of %zu", path, j, v, mesh->vertices);
                    corner[c] = (uint32_t)v;
                }
                for (int c = 1; use && c + 1 < (int)cnt; c++) {
                    uint32_t a = corner[0], b = corner[c], d = corner[c + 1];
                    if (a == b || b == d || a == d) continue; /* covers nothing */
                    if (mesh->triangles == cap_tri) {
                        cap_tri *= 2;
                        mesh->index = realloc(mesh->index, sizeof(uint32_t) * 3 * cap_tri);
                        if (!mesh->index) die("memory", "triangles");
                    }
                    uint32_t *t = &mesh->index[3 * mesh->triangles++];
                    t[0] = a; t[1] = b; t[2] = d;
                }
            }
            if (is_vertex)
                for (int c = 0; c < 3; c++) {
                    if (!isfinite(xyz[c])) die("read mesh", "%s: vertex %zu is not finite", path, j);
                    mesh->pos[3 * j + c] = (float)xyz[c];
                }
        }
    }
    if (!mesh->vertices || !mesh->triangles) die("read mesh", "%s: no vertices or no triangles", path);

    /* 3. Area-weighted smooth normals (in double, then unit). */
    double *acc = calloc(3 * mesh->vertices, sizeof(double));
    if (!acc) die("memory", "normals");
    for (size_t t = 0; t < mesh->triangles; t++) {
        const uint32_t *ix = &mesh->index[3 * t];
        double a[3], b[3], c[3], u[3], v[3], n[3];
        for (int i = 0; i < 3; i++) {
            a[i] = mesh->pos[3 * ix[0] + i];
            b[i] = mesh->pos[3 * ix[1] + i];
            c[i] = mesh->pos[3 * ix[2] + i];
            u[i] = b[i] - a[i];
            v[i] = c[i] - a[i];
        }
        n[0] = u[1] * v[2] - u[2] * v[1];
        n[1] = u[2] * v[0] - u[0] * v[2];
        n[2] = u[0] * v[1] - u[1] * v[0];
        for (int k = 0; k < 3; k++)
            for (int i = 0; i < 3; i++) acc[3 * ix[k] + i] += n[i];
    }
    mesh->normal = xmalloc(sizeof(float) * 3 * mesh->vertices, "normals");
    for (size_t i = 0; i < mesh->vertices; i++) {
        double n[3];
        normalize3(&acc[3 * i], n);
        if (n[0] == 0 && n[1] == 0 && n[2] == 0) n[2] = 1; /* an unused or degenerate vertex */
        for (int c = 0; c < 3; c++) mesh->normal[3 * i + c] = (float)n[c];
    }
    free(acc);
    free(buf);
}

/* One light of the fixed-function pass, as glLightfv takes it (before the modelview): position
 * (w = 0: a direction towards the light), intensity (GL_DIFFUSE = GL_SPECULAR), GL_SPOT_DIRECTION,
 * GL_SPOT_EXPONENT, GL_SPOT_CUTOFF (degrees, 180: no cone) and GL_CONSTANT/LINEAR/QUADRATIC_
 * ATTENUATION (1, 0, 0 unless given). */
typedef struct {
    double position[4], intensity[3], spot_direction[3], spot_exponent, spot_cutoff, attenuation[3];
} GlLight;

/* GL_MAX_LIGHTS of OpenGL 1.x. */
#define MAX_GL_LIGHTS 8

typedef struct {
    double eye[3], target[3], up[3], fov_y, near, far;
    double background[3], ambient[3], ka[3], kd[3], ks[3], m;
    int lights, have_eye;
    double dir[8][3], dir_i[8][3];
    /* `lighting fixed-function`: the OpenGL 1.x lighting equations per pixel, with the lights
     * below (directional, positional, spot) and GL_LIGHT_MODEL_LOCAL_VIEWER. */
    int fixed_function, local_viewer, gl_lights;
    GlLight gl[MAX_GL_LIGHTS];
} MeshConfig;

/* Defaults: the mesh framed from +z (slightly above), grey plastic, 5 directional lights. */
static void default_config(MeshConfig *c) {
    memset(c, 0, sizeof *c);
    c->up[1] = 1;
    c->fov_y = 30;
    c->ambient[0] = c->ambient[1] = c->ambient[2] = 0.08;
    for (int i = 0; i < 3; i++) { c->ka[i] = 0.7; c->kd[i] = 0.7; c->ks[i] = 0.3; }
    c->m = 32;
    const double dirs[5][6] = {{-0.6, 1.0, 0.5, 0.30, 0.28, 0.25}, {0.8, 0.9, 0.4, 0.05, 0.10, 0.22},
                               {0.1, 1.5, -0.8, 0.12, 0.12, 0.10}, {-1.0, 0.6, -0.3, 0.14, 0.04, 0.10},
                               {0.4, 0.7, 1.0, 0.10, 0.10, 0.03}};
    c->lights = 5;
    for (int l = 0; l < 5; l++)
        for (int i = 0; i < 3; i++) { c->dir[l][i] = dirs[l][i]; c->dir_i[l][i] = dirs[l][3 + i]; }
}

/* A fixed-function light with GL's defaults: no cone, no attenuation. */
static GlLight *new_gl_light(MeshConfig *c, const char *path) {
    if (c->gl_lights == MAX_GL_LIGHTS) die("read config", "%s: more than %d lights (GL_MAX_LIGHTS)", path, MAX_GL_LIGHTS);
    GlLight *l = &c->gl[c->gl_lights++];
    memset(l, 0, sizeof *l);
    l->spot_direction[2] = -1;
    l->spot_cutoff = 180;
    l->attenuation[0] = 1;
    return l;
}

/* The config file: one `key values...` per line, `#` comments (docs/bench.md). A `directional`
 * line replaces the default lights (the first one clears them). `positional`, `spot`,
 * `attenuation` and `viewer` belong to `lighting fixed-function`, which must come first. */
static void read_config(const char *path, MeshConfig *c) {
    size_t len;
    char *buf = (char *)slurp(path, &len, "read config");
    int cleared = 0, lineno = 0;
    for (char *line = strtok(buf, "\n"); line; line = strtok(NULL, "\n")) {
        lineno++;
        char key[32], word[32];
        double v[12];
        char *hash = strchr(line, '#');
        if (hash) *hash = 0;
        int k = sscanf(line, "%31s %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", key, &v[0], &v[1], &v[2],
                       &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &v[11]);
        if (k <= 0) continue;
        int n = k - 1;
        /* The two keys that take a word. */
        int words = sscanf(line, "%31s %31s", key, word);
        if (!strcmp(key, "lighting") || !strcmp(key, "viewer")) {
            if (words != 2) die("read config", "%s:%d: `%s` takes a word", path, lineno, key);
            if (!strcmp(key, "lighting") && !strcmp(word, "fixed-function")) {
                if (cleared) die("read config", "%s:%d: `lighting` must come before the lights", path, lineno);
                c->fixed_function = 1;
            } else if (!strcmp(key, "lighting") && !strcmp(word, "blinn-phong")) c->fixed_function = 0;
            else if (!strcmp(key, "viewer") && c->fixed_function && (!strcmp(word, "local") || !strcmp(word, "infinite")))
                c->local_viewer = !strcmp(word, "local");
            else die("read config", "%s:%d: `%s %s`: expected `lighting blinn-phong|fixed-function` or, after `lighting fixed-function`, `viewer infinite|local`", path, lineno, key, word);
            continue;
        }
#define VEC3(name, dst) else if (!strcmp(key, name)) { if (n != 3) die("read config", "%s: `%s` takes 3 numbers", path, name); memcpy(dst, v, sizeof(double) * 3); }
#define NUM(name, dst) else if (!strcmp(key, name)) { if (n != 1) die("read config", "%s: `%s` takes 1 number", path, name); dst = v[0]; }
        if (0) {}
        VEC3("eye", c->eye) VEC3("target", c->target) VEC3("up", c->up) NUM("fov_y", c->fov_y)
        NUM("near", c->near) NUM("far", c->far) VEC3("background", c->background)
        VEC3("ambient", c->ambient) VEC3("ka", c->ka) VEC3("kd", c->kd) VEC3("ks", c->ks) NUM("m", c->m)
        else if (!strcmp(key, "directional") && !c->fixed_function) {
            if (n != 6) die("read config", "%s: `directional` takes a direction and an intensity (6 numbers)", path);
            if (!cleared) { c->lights = 0; cleared = 1; }
            if (c->lights == 8) die("read config", "%s: more than 8 directional lights", path);
            memcpy(c->dir[c->lights], v, sizeof(double) * 3);
            memcpy(c->dir_i[c->lights], v + 3, sizeof(double) * 3);
            c->lights++;
        } else if (c->fixed_function && (!strcmp(key, "directional") || !strcmp(key, "positional"))) {
            if (n != 6) die("read config", "%s:%d: `%s` takes a vector and an intensity (6 numbers)", path, lineno, key);
            GlLight *l = new_gl_light(c, path);
            memcpy(l->position, v, sizeof(double) * 3);
            l->position[3] = !strcmp(key, "positional");
            memcpy(l->intensity, v + 3, sizeof(double) * 3);
            cleared = 1;
        } else if (c->fixed_function && !strcmp(key, "spot")) {
            if (n != 11) die("read config", "%s:%d: `spot` takes a position, a direction, an intensity, an exponent and a cutoff (11 numbers)", path, lineno);
            if (v[9] < 0 || v[9] > 128) die("read config", "%s:%d: spot exponent %g outside [0, 128] (GL_SPOT_EXPONENT)", path, lineno, v[9]);
            if (!((v[10] >= 0 && v[10] <= 90) || v[10] == 180))
                die("read config", "%s:%d: spot cutoff %g: [0, 90] or 180 (GL_SPOT_CUTOFF)", path, lineno, v[10]);
            GlLight *l = new_gl_light(c, path);
            memcpy(l->position, v, sizeof(double) * 3);
            l->position[3] = 1;
            memcpy(l->spot_direction, v + 3, sizeof(double) * 3);
            memcpy(l->intensity, v + 6, sizeof(double) * 3);
            l->spot_exponent = v[9];
            l->spot_cutoff = v[10];
            cleared = 1;
        } else if (c->fixed_function && !strcmp(key, "attenuation")) {
            if (n != 3) die("read config", "%s:%d: `attenuation` takes k_c k_l k_q", path, lineno);
            if (!c->gl_lights || c->gl[c->gl_lights - 1].position[3] == 0)
                die("read config", "%s:%d: `attenuation` follows a positional or spot light", path, lineno);
            if (v[0] < 0 || v[1] < 0 || v[2] < 0) die("read config", "%s:%d: negative attenuation", path, lineno);
            memcpy(c->gl[c->gl_lights - 1].attenuation, v, sizeof(double) * 3);
        } else die("read config", "%s:%d: unknown key `%s`%s", path, lineno, key,
                   c->fixed_function ? "" : " (positional, spot and attenuation need `lighting fixed-function`)");
#undef VEC3
#undef NUM
        if (!strcmp(key, "eye")) c->have_eye = 1;
    }
    free(buf);
}

/* gluLookAt and gluPerspective, column-major for glUniformMatrix4fv. */
static void look_at(const double eye[3], const double target[3], const double up[3], double m[16]) {
    double f[3], s[3], u[3], fs[3] = {target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]};
    normalize3(fs, f);
    double sx[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
    normalize3(sx, s);
    u[0] = s[1] * f[2] - s[2] * f[1];
    u[1] = s[2] * f[0] - s[0] * f[2];
    u[2] = s[0] * f[1] - s[1] * f[0];
    double r[4][4] = {{s[0], s[1], s[2], -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2])},
                      {u[0], u[1], u[2], -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2])},
                      {-f[0], -f[1], -f[2], f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2]},
                      {0, 0, 0, 1}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) m[4 * j + i] = r[i][j];
}

static void perspective(double fov_y, double aspect, double near, double far, double m[16]) {
    double f = 1.0 / tan(fov_y * PI / 360.0);
    memset(m, 0, sizeof(double) * 16);
    m[0] = f / aspect;
    m[5] = f;
    m[10] = (far + near) / (near - far);
    m[11] = -1;
    m[14] = 2 * far * near / (near - far);
}

static void mat_mul(const double a[16], const double b[16], double out[16]) {
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0;
            for (int k = 0; k < 4; k++) s += a[4 * k + i] * b[4 * j + k];
            out[4 * j + i] = s;
        }
}

static const char *MESH_VS = "#version 330 core\n"
                             "layout(location = 0) in vec3 position;\n"
                             "layout(location = 1) in vec3 normal;\n"
                             "uniform mat4 mvp;\n"
                             "out vec3 v_normal;\n"
                             "void main() {\n"
                             "    v_normal = normal;\n"
                             "    gl_Position = mvp * vec4(position, 1.0);\n"
                             "}\n";

/* Per-pixel Blinn-Phong: the interpolated normal normalized per fragment (the normalizing
 * processor), E constant (normalize(eye - target)), H_d = normalize(L_d + E) from the host, the
 * sum clamped to [0, 1] (the intensity bus saturates at 1.0). The light count is compiled in
 * (a loop over a uniform count runs several times slower on llvmpipe). */
static const char *MESH_FS =
    "#version 330 core\n"
    "#define R %d\n"
    "in vec3 v_normal;\n"
    "uniform vec3 ambient_term;\n"
    "uniform float m;\n"
    "uniform vec3 dir_l[R]; uniform vec3 dir_h[R]; uniform vec3 dir_kd[R]; uniform vec3 dir_ks[R];\n"
    "layout(location = 0) out vec4 colour;\n"
    "void main() {\n"
    "    float len = length(v_normal);\n"
    "    vec3 n = len > 0.0 ? v_normal / len : vec3(0.0);\n"
    "    vec3 c = ambient_term;\n"
    "    for (int l = 0; l < R; ++l) {\n"
    "        float s = dot(n, dir_h[l]);\n"
    "        c += dir_kd[l] * max(dot(n, dir_l[l]), 0.0) + dir_ks[l] * (s > 0.0 ? pow(s, m) : 0.0);\n"
    "    }\n"
    "    colour = vec4(clamp(c, 0.0, 1.0), 1.0);\n"
    "}\n";

/* The fixed-function pass (`lighting fixed-function`): the lighting equations of OpenGL 1.x (the
 * OpenGL 2.1 specification, section 2.14.1) evaluated per pixel instead of per vertex, in eye
 * coordinates as GL lights: positions and spot directions are taken through the modelview when
 * they are specified (here by the host), the normal through the normal matrix and then
 * normalized (GL_NORMALIZE) per vertex, interpolated, and normalized again per pixel. Per light
 * i, with VP = the unit vector from the point to the light (a directional light's w = 0 gives
 * it directly), d its distance:
 *   att_i  = 1 / (k_c + k_l d + k_q d^2)              (1 for a directional light)
 *   spot_i = 1 for cutoff 180; else (max(-VP . s_d, 0))^s_e inside the cone (-VP . s_d >=
 *            cos cutoff), 0 outside (s_d the unit spot direction)
 *   h_i    = normalize(VP + VE), VE = normalize(-P) (GL_LIGHT_MODEL_LOCAL_VIEWER) or (0, 0, 1)
 *   f_i    = 1 where n . VP > 0, else 0
 *   c     += att_i spot_i (d_cm d_cli max(n . VP, 0) + f_i s_cm s_cli max(n . h_i, 0)^s_rm)
 * after the scene's ambient a_cm a_cs; no emission, no per-light ambient; the sum clamped to
 * [0, 1] as GL clamps the lit colour. The light count and the viewer are compiled in. */
static const char *FIXED_VS = "#version 330 core\n"
                              "layout(location = 0) in vec3 position;\n"
                              "layout(location = 1) in vec3 normal;\n"
                              "uniform mat4 modelview;\n"
                              "uniform mat4 projection;\n"
                              "uniform mat3 normal_matrix;\n"
                              "out vec3 v_eye_normal;\n"
                              "out vec3 v_eye_position;\n"
                              "void main() {\n"
                              "    vec4 p = modelview * vec4(position, 1.0);\n"
                              "    v_eye_position = p.xyz / p.w;\n"
                              "    v_eye_normal = normalize(normal_matrix * normal);\n"
                              "    gl_Position = projection * p;\n"
                              "}\n";

static const char *FIXED_FS =
    "#version 330 core\n"
    "#define LIGHTS %d\n"
    "#define LOCAL_VIEWER %d\n"
    "in vec3 v_eye_normal;\n"
    "in vec3 v_eye_position;\n"
    "uniform vec3 scene_ambient;\n"
    "uniform float shininess;\n"
    "uniform vec4 light_position[LIGHTS];\n"
    "uniform vec3 light_diffuse[LIGHTS];\n"
    "uniform vec3 light_specular[LIGHTS];\n"
    "uniform vec3 spot_direction[LIGHTS];\n"
    "uniform float spot_exponent[LIGHTS];\n"
    "uniform float spot_cutoff[LIGHTS];\n"
    "uniform float spot_cos_cutoff[LIGHTS];\n"
    "uniform vec3 attenuation[LIGHTS];\n"
    "layout(location = 0) out vec4 colour;\n"
    "void main() {\n"
    "    float len = length(v_eye_normal);\n"
    "    vec3 n = len > 0.0 ? v_eye_normal / len : vec3(0.0);\n"
    "#if LOCAL_VIEWER\n"
    "    vec3 ve = normalize(-v_eye_position);\n"
    "#else\n"
    "    vec3 ve = vec3(0.0, 0.0, 1.0);\n"
    "#endif\n"
    "    vec3 c = scene_ambient;\n"
    "    for (int i = 0; i < LIGHTS; ++i) {\n"
    "        vec3 vp;\n"
    "        float att = 1.0, spot = 1.0;\n"
    "        if (light_position[i].w == 0.0) {\n"
    "            vp = normalize(light_position[i].xyz);\n"
    "        } else {\n"
    "            vec3 to_light = light_position[i].xyz / light_position[i].w - v_eye_position;\n"
    "            float d = length(to_light);\n"
    "            vp = to_light / d;\n"
    "            att = 1.0 / (attenuation[i].x + attenuation[i].y * d + attenuation[i].z * d * d);\n"
    "            if (spot_cutoff[i] != 180.0) {\n"
    "                float sd = dot(-vp, spot_direction[i]);\n"
    "                spot = sd < spot_cos_cutoff[i] ? 0.0\n"
    "                     : spot_exponent[i] == 0.0 ? 1.0 : pow(max(sd, 0.0), spot_exponent[i]);\n"
    "            }\n"
    "        }\n"
    "        float n_vp = dot(n, vp);\n"
    "        float n_h = dot(n, normalize(vp + ve));\n"
    "        float diffuse = max(n_vp, 0.0);\n"
    "        float specular = n_vp > 0.0 && n_h > 0.0 ? pow(n_h, shininess) : 0.0;\n"
    "        c += att * spot * (light_diffuse[i] * diffuse + light_specular[i] * specular);\n"
    "    }\n"
    "    colour = vec4(clamp(c, 0.0, 1.0), 1.0);\n"
    "}\n";

static unsigned char srgb8(float linear) {
    double x = linear < 0 ? 0 : linear > 1 ? 1 : linear;
    double s = x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
    return (unsigned char)floor(s * 255 + 0.5);
}

/* The Blinn-Phong pass's program and uniforms (the benchmarks' pass). */
static void blinn_phong_program(const MeshConfig *c, int width, int height) {
    if (c->lights < 1) die("mesh", "no directional light");
    char fs[2048];
    snprintf(fs, sizeof fs, MESH_FS, c->lights);
    GLuint prog = program(MESH_VS, fs, "mesh pass");
    glUseProgram(prog);
    double view[16], proj[16], mvp[16];
    look_at(c->eye, c->target, c->up, view);
    perspective(c->fov_y, (double)width / height, c->near, c->far, proj);
    mat_mul(proj, view, mvp);
    float mvpf[16];
    for (int i = 0; i < 16; i++) mvpf[i] = (float)mvp[i];
    glUniformMatrix4fv(uniform(prog, "mvp"), 1, GL_FALSE, mvpf);
    double e[3], es[3] = {c->eye[0] - c->target[0], c->eye[1] - c->target[1], c->eye[2] - c->target[2]};
    normalize3(es, e);
    glUniform3f(uniform(prog, "ambient_term"), (float)(c->ka[0] * c->ambient[0]),
                (float)(c->ka[1] * c->ambient[1]), (float)(c->ka[2] * c->ambient[2]));
    glUniform1f(uniform(prog, "m"), (float)c->m);
    float dl[8][3] = {{0}}, dh[8][3] = {{0}}, dkd[8][3] = {{0}}, dks[8][3] = {{0}};
    for (int l = 0; l < c->lights; l++) {
        double ld[3], h[3], s[3];
        normalize3(c->dir[l], ld);
        for (int i = 0; i < 3; i++) s[i] = ld[i] + e[i];
        normalize3(s, h);
        for (int i = 0; i < 3; i++) {
            dl[l][i] = (float)ld[i];
            dh[l][i] = (float)h[i];
            dkd[l][i] = (float)(c->kd[i] * c->dir_i[l][i]);
            dks[l][i] = (float)(c->ks[i] * c->dir_i[l][i]);
        }
    }
    glUniform3fv(uniform(prog, "dir_l"), c->lights, &dl[0][0]);
    glUniform3fv(uniform(prog, "dir_h"), c->lights, &dh[0][0]);
    glUniform3fv(uniform(prog, "dir_kd"), c->lights, &dkd[0][0]);
    glUniform3fv(uniform(prog, "dir_ks"), c->lights, &dks[0][0]);
}

/* The fixed-function pass's program and uniforms: the lights taken into eye coordinates by the
 * modelview, as glLightfv does with the modelview current when it is called. */
static void fixed_function_program(const MeshConfig *c, int width, int height) {
    if (c->gl_lights < 1) die("mesh", "no light");
    char fs[8192];
    snprintf(fs, sizeof fs, FIXED_FS, c->gl_lights, c->local_viewer);
    GLuint prog = program(FIXED_VS, fs, "fixed-function pass");
    glUseProgram(prog);
    double view[16], proj[16];
    look_at(c->eye, c->target, c->up, view);
    perspective(c->fov_y, (double)width / height, c->near, c->far, proj);
    float viewf[16], projf[16], normalf[9];
    for (int i = 0; i < 16; i++) {
        viewf[i] = (float)view[i];
        projf[i] = (float)proj[i];
    }
    /* The normal matrix: the inverse transpose of the modelview's 3 x 3 part, which for
     * gluLookAt (a rotation and a translation) is that part itself. */
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++) normalf[3 * j + i] = (float)view[4 * j + i];
    glUniformMatrix4fv(uniform(prog, "modelview"), 1, GL_FALSE, viewf);
    glUniformMatrix4fv(uniform(prog, "projection"), 1, GL_FALSE, projf);
    glUniformMatrix3fv(uniform(prog, "normal_matrix"), 1, GL_FALSE, normalf);
    glUniform3f(uniform(prog, "scene_ambient"), (float)(c->ka[0] * c->ambient[0]),
                (float)(c->ka[1] * c->ambient[1]), (float)(c->ka[2] * c->ambient[2]));
    glUniform1f(uniform(prog, "shininess"), (float)c->m);
    float pos[MAX_GL_LIGHTS][4], dif[MAX_GL_LIGHTS][3], spe[MAX_GL_LIGHTS][3], sdir[MAX_GL_LIGHTS][3],
        sexp[MAX_GL_LIGHTS], scut[MAX_GL_LIGHTS], scos[MAX_GL_LIGHTS], att[MAX_GL_LIGHTS][3];
    for (int l = 0; l < c->gl_lights; l++) {
        const GlLight *g = &c->gl[l];
        /* The position through the whole modelview (w kept), the spot direction through its
         * 3 x 3 part, then normalized. */
        for (int i = 0; i < 4; i++) {
            double s = 0;
            for (int k = 0; k < 4; k++) s += view[4 * k + i] * g->position[k];
            pos[l][i] = (float)s;
        }
        double d[3], du[3];
        for (int i = 0; i < 3; i++) {
            d[i] = 0;
            for (int k = 0; k < 3; k++) d[i] += view[4 * k + i] * g->spot_direction[k];
        }
        normalize3(d, du);
        for (int i = 0; i < 3; i++) {
            dif[l][i] = (float)(c->kd[i] * g->intensity[i]);
            spe[l][i] = (float)(c->ks[i] * g->intensity[i]);
            sdir[l][i] = (float)du[i];
            att[l][i] = (float)g->attenuation[i];
        }
        sexp[l] = (float)g->spot_exponent;
        scut[l] = (float)g->spot_cutoff;
        scos[l] = (float)cos(g->spot_cutoff * PI / 180.0);
    }
    glUniform4fv(uniform(prog, "light_position"), c->gl_lights, &pos[0][0]);
    glUniform3fv(uniform(prog, "light_diffuse"), c->gl_lights, &dif[0][0]);
    glUniform3fv(uniform(prog, "light_specular"), c->gl_lights, &spe[0][0]);
    glUniform3fv(uniform(prog, "spot_direction"), c->gl_lights, &sdir[0][0]);
    glUniform1fv(uniform(prog, "spot_exponent"), c->gl_lights, sexp);
    glUniform1fv(uniform(prog, "spot_cutoff"), c->gl_lights, scut);
    glUniform1fv(uniform(prog, "spot_cos_cutoff"), c->gl_lights, scos);
    glUniform3fv(uniform(prog, "attenuation"), c->gl_lights, &att[0][0]);
    check_gl("fixed-function uniforms");
}

static int mode_mesh(const char *ply, int width, int height, int samples, const char *out,
                     int frames, int warmup, const char *config) {
    /* 1. The mesh, the camera and the lights. */
    Mesh mesh;
    read_ply(ply, &mesh);
    MeshConfig c;
    default_config(&c);
    if (config) read_config(config, &c);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < mesh.vertices; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], mesh.pos[3 * i + k]);
            hi[k] = fmax(hi[k], mesh.pos[3 * i + k]);
        }
    double radius = 0.5 * sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                               (hi[2] - lo[2]) * (hi[2] - lo[2]));
    if (!c.have_eye) {
        /* Frame the bounding sphere: far enough that it fills the vertical field of view. */
        double d = radius / sin(c.fov_y * PI / 360.0) * 1.02;
        for (int k = 0; k < 3; k++) c.target[k] = 0.5 * (lo[k] + hi[k]);
        double dir[3] = {0, 0.35, 1}, u[3];
        normalize3(dir, u);
        for (int k = 0; k < 3; k++) c.eye[k] = c.target[k] + d * u[k];
    }
    double dist = sqrt((c.eye[0] - c.target[0]) * (c.eye[0] - c.target[0]) +
                       (c.eye[1] - c.target[1]) * (c.eye[1] - c.target[1]) +
                       (c.eye[2] - c.target[2]) * (c.eye[2] - c.target[2]));
    if (c.near <= 0) c.near = fmax(dist - 1.5 * radius, dist * 1e-3);
    if (c.far <= c.near) c.far = dist + 1.5 * radius;
    printf("mode=mesh\nmesh=%s\nvertices=%zu\ntriangles=%zu\nwidth=%d\nheight=%d\nsamples=%d\n", ply,
           mesh.vertices, mesh.triangles, width, height, samples);
    printf("camera_eye=%.6g %.6g %.6g\ncamera_target=%.6g %.6g %.6g\nfov_y=%g\nnear=%g\nfar=%g\n",
           c.eye[0], c.eye[1], c.eye[2], c.target[0], c.target[1], c.target[2], c.fov_y, c.near, c.far);
    if (c.fixed_function)
        printf("lighting=fixed-function\nlights=%d\nviewer=%s\n", c.gl_lights, c.local_viewer ? "local" : "infinite");
    else
        printf("directional=%d\n", c.lights);

    /* 2. GL: program, uniforms, buffers. */
    start_gl();
    if (c.fixed_function) fixed_function_program(&c, width, height);
    else blinn_phong_program(&c, width, height);
    GLuint vao, vbo[2], ibo;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(2, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(float) * 3 * mesh.vertices), mesh.pos, GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(float) * 3 * mesh.vertices), mesh.normal, GL_STATIC_DRAW);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(1);
    glGenBuffers(1, &ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(sizeof(uint32_t) * 3 * mesh.triangles), mesh.index, GL_STATIC_DRAW);
    check_gl("mesh buffers");

    /* 3. Framebuffers: the render target (multisample renderbuffers when SAMPLES > 1) and a
     *    single-sample RGBA16F resolve target; float so that the resolve averages linear
     *    intensities without 8-bit banding, as PROOF's filter stage does. */
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (samples > 1 && samples > max_samples)
        die("framebuffer", "%d samples asked, the driver offers at most %d", samples, max_samples);
    GLuint resolve_fbo, resolve_rb[2];
    glGenFramebuffers(1, &resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glGenRenderbuffers(2, resolve_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_rb[0]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA16F, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_rb[0]);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_rb[1]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, resolve_rb[1]);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        die("framebuffer", "the %dx%d RGBA16F target is incomplete", width, height);
    GLuint draw_fbo = resolve_fbo;
    if (samples > 1) {
        GLuint rb[2];
        glGenFramebuffers(1, &draw_fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
        glGenRenderbuffers(2, rb);
        glBindRenderbuffer(GL_RENDERBUFFER, rb[0]);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA16F, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[0]);
        glBindRenderbuffer(GL_RENDERBUFFER, rb[1]);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb[1]);
        GLenum st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
        if (st != GL_FRAMEBUFFER_COMPLETE)
            die("framebuffer", "the %d-sample RGBA16F target is incomplete (status 0x%04x)", samples, (unsigned)st);
    }
    check_gl("mesh framebuffers");
    glEnable(GL_DEPTH_TEST);
    glViewport(0, 0, width, height);
    glClearColor((float)c.background[0], (float)c.background[1], (float)c.background[2], 1);

    /* 4. Frames: clear, draw, resolve, glFinish. */
    double *ms = xmalloc(sizeof(double) * (size_t)frames, "frame times");
    for (int f = -warmup; f < frames; f++) {
        double t0 = now_ms();
        glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glDrawElements(GL_TRIANGLES, (GLsizei)(3 * mesh.triangles), GL_UNSIGNED_INT, 0);
        if (samples > 1) {
            glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo);
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
            glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        }
        glFinish();
        if (f >= 0) ms[f] = now_ms() - t0;
    }
    check_gl("mesh frames");
    print_times(ms, frames);
    double med = median(ms, frames);
    printf("frames_per_second=%.3f\n", 1e3 / med);
    printf("triangles_per_second=%.1f\n", (double)mesh.triangles / (med * 1e-3));

    /* 5. The image: rows flipped (GL's first row is the bottom), sRGB-encoded 8-bit PPM. */
    float *rgba = xmalloc(sizeof(float) * 4 * (size_t)width * (size_t)height, "read-back");
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rgba);
    check_gl("read back");
    FILE *f = fopen(out, "wb");
    if (!f) die("write image", "cannot create %s", out);
    fprintf(f, "P6\n%d %d\n255\n", width, height);
    unsigned char *row = xmalloc((size_t)width * 3, "row");
    for (int y = height - 1; y >= 0; y--) {
        for (int x = 0; x < width; x++)
            for (int k = 0; k < 3; k++) row[3 * x + k] = srgb8(rgba[4 * ((size_t)y * width + x) + k]);
        fwrite(row, 1, (size_t)width * 3, f);
    }
    if (fclose(f) != 0) die("write image", "cannot write %s", out);
    printf("image=%s\n", out);
    free(row);
    free(rgba);
    free(ms);
    return 0;
}

/* ------------------------------------------------------------------------------------------ */

static void usage(void) {
    fprintf(stderr,
            "usage: peer shade WORKLOAD.bin OUT.bin [--frames N] [--warmup N]\n"
            "       peer mesh MESH.ply WIDTH HEIGHT SAMPLES OUT.ppm [--frames N] [--warmup N] [--config FILE]\n");
    exit(2);
}

static int parse_int(const char *s, const char *what, int lo, int hi) {
    char *end;
    long v = strtol(s, &end, 10);
    if (*s == 0 || *end != 0 || v < lo || v > hi)
        die("arguments", "%s must be an integer in %d..%d, not `%s`", what, lo, hi, s);
    return (int)v;
}

int main(int argc, char **argv) {
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (argc < 2) usage();
    int frames = 10, warmup = 2;
    const char *config = NULL;
    int positional = !strcmp(argv[1], "shade") ? 2 : !strcmp(argv[1], "mesh") ? 5 : -1;
    if (positional < 0 || argc < 2 + positional) usage();
    for (int i = 2 + positional; i < argc; i++) {
        if (!strcmp(argv[i], "--frames") && i + 1 < argc) frames = parse_int(argv[++i], "--frames", 1, 100000);
        else if (!strcmp(argv[i], "--warmup") && i + 1 < argc) warmup = parse_int(argv[++i], "--warmup", 0, 100000);
        else if (!strcmp(argv[i], "--config") && i + 1 < argc) config = argv[++i];
        else die("arguments", "unknown argument `%s`", argv[i]);
    }
    if (positional == 2) return mode_shade(argv[2], argv[3], frames, warmup);
    int w = parse_int(argv[3], "WIDTH", 1, 16384), h = parse_int(argv[4], "HEIGHT", 1, 16384);
    int s = parse_int(argv[5], "SAMPLES", 1, 64);
    return mode_mesh(argv[2], w, h, s, argv[6], frames, warmup, config);
}
