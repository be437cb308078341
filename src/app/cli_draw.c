/* cli_draw.c - `motornet draw`: one realization (the options of `realize`) drawn as an SVG like
 * the paper's Fig. 1 (filaments, crosslinks as black dots, motors as red dumbbells, the
 * periodic box) or, with --field, like its Fig. 7 (the non-affine displacement of every
 * crosslink as an arrow shaded by magnitude); a PNG beside it when rsvg-convert is installed;
 * optionally an extended-XYZ file that OVITO opens. A one-line JSON summary on stdout. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "err.h"
#include "job.h"
#include "json_out.h"
#include "names.h"
#include "realize.h"
#include "realize_cmd.h"
#include "realize_opts.h"
#include "relax.h"
#include "store.h"

/* The sheared periodic box: a = (Lx, 0), b = (gamma Ly, Ly). */
typedef struct {
    double Lx, Ly, g;
    double x0, sc, m; /* leftmost x of the box, px per l0, margin (px) */
    double h;         /* height of the drawing in px (without the caption) */
} frame;

static void box_wrap(const frame *f, double x, double y, double *wx, double *wy)
{
    double v = y / f->Ly;
    double u = (x - v * f->g * f->Ly) / f->Lx;
    u -= floor(u);
    v -= floor(v);
    *wx = u * f->Lx + v * f->g * f->Ly;
    *wy = v * f->Ly;
}

static double px(const frame *f, double x)
{
    return f->m + (x - f->x0) * f->sc;
}
static double py(const frame *f, double y)
{
    return f->m + (f->Ly - y) * f->sc;
}

/* A segment from node a to a + d, drawn from a's wrapped position and, where it leaves the box,
 * once more ending at c's wrapped position; the clip path cuts both at the boundary. */
static void svg_segment(FILE *out, const frame *f, const double *ra, const double *rc, double dx,
                        double dy, const char *attrs)
{
    double ax, ay, cx, cy;
    box_wrap(f, ra[0], ra[1], &ax, &ay);
    box_wrap(f, rc[0], rc[1], &cx, &cy);
    fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" %s/>\n", px(f, ax),
            py(f, ay), px(f, ax + dx), py(f, ay + dy), attrs);
    if (fabs(ax + dx - cx) > 1e-6 || fabs(ay + dy - cy) > 1e-6)
        fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" %s/>\n", px(f, cx - dx),
                py(f, cy - dy), px(f, cx), py(f, cy), attrs);
}

/* Greyscale of a non-affine magnitude: black at >= ref, light grey (0.8) at <= ref/10,
 * interpolated in log. */
static int grey_level(double mag, double ref)
{
    double t = mag > 0 && ref > 0 ? log10(mag / ref) + 1 : 0; /* 0 at ref/10, 1 at ref */
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return (int)lround(255 * 0.8 * (1 - t));
}

static const char *const palette[] = {"#4a6fa5", "#6b8e6b", "#8c6d9e",
                                      "#a5804a", "#5f9ea0", "#7d7d7d"};

typedef struct {
    const net *n;
    const realize_result *r;
    const realize_params *p;
    int field;
    double arrow_scale; /* l0 of arrow per (l0 per unit strain) of non-affine displacement */
} drawing;

/* The drawing's frame: the sheared box scaled to 760 px wide plus margins. */
static frame svg_frame(const drawing *dw)
{
    frame f = {.Lx = dw->n->Lx, .Ly = dw->n->Ly, .g = dw->p->gamma, .m = 16};
    double shear = f.g * f.Ly;
    f.x0 = shear < 0 ? shear : 0;
    f.sc = 760.0 / (f.Lx + fabs(shear));
    f.h = f.Ly * f.sc + 2 * f.m;
    return f;
}

/* The box's four corners, counter-clockwise from the origin. */
static void box_corners(const frame *f, double bx[4], double by[4])
{
    double shear = f->g * f->Ly;
    bx[0] = 0, bx[1] = f->Lx, bx[2] = f->Lx + shear, bx[3] = shear;
    by[0] = by[1] = 0, by[2] = by[3] = f->Ly;
}

static void svg_polygon_points(FILE *out, const frame *f)
{
    double bx[4], by[4];
    box_corners(f, bx, by);
    for (int k = 0; k < 4; k++)
        fprintf(out, "%s%.2f,%.2f", k ? " " : "", px(f, bx[k]), py(f, by[k]));
}

/* Bond b drawn in the minimum image with the given attributes. */
static void svg_bond(FILE *out, const frame *f, const net *n, const double *pos, int b,
                     const char *attrs)
{
    double dx, dy;
    net_image_vector(n, pos, f->g, n->bond_a[b], n->bond_c[b], n->bond_nx[b], n->bond_ny[b], &dx,
                     &dy);
    svg_segment(out, f, pos + 2 * n->bond_a[b], pos + 2 * n->bond_c[b], dx, dy, attrs);
}

/* Filaments, bond by bond, coloured by piece; then the bonds of motor strands highlighted. */
static void svg_filaments(FILE *out, const frame *f, const drawing *dw, double lw)
{
    const net *n = dw->n;
    const double *pos = dw->r->pos;
    char attrs[160];
    fprintf(out, "<g stroke-linecap=\"round\" stroke-width=\"%.2f\"%s>\n", lw,
            dw->field ? " opacity=\"0.35\"" : "");
    for (int b = 0; b < n->n_bonds; b++) {
        int fil = n->bond_fil ? n->bond_fil[b] : 0;
        snprintf(attrs, sizeof attrs, "stroke=\"%s\"",
                 palette[(fil < 0 ? -fil : fil) % (int)(sizeof palette / sizeof palette[0])]);
        svg_bond(out, f, n, pos, b, attrs);
    }
    fputs("</g>\n", out);
    fprintf(out, "<g stroke=\"#f08a8a\" stroke-linecap=\"round\" stroke-width=\"%.2f\"%s>\n",
            2.2 * lw, dw->field ? " opacity=\"0.35\"" : "");
    for (int m = 0; m < n->n_motors; m++) {
        int k = n->motor_strand[m];
        if (k < 0 || k >= n->n_strands)
            continue;
        for (int q = n->strand_ptr[k]; q < n->strand_ptr[k + 1]; q++)
            svg_bond(out, f, n, pos, n->strand_bonds[q], "");
    }
    fputs("</g>\n", out);
}

static void svg_crosslinks(FILE *out, const frame *f, const drawing *dw, double rdot)
{
    const net *n = dw->n;
    const double *pos = dw->r->pos;
    fputs("<g fill=\"black\">\n", out);
    for (int i = 0; i < n->n_nodes; i++)
        if (n->is_crosslink[i]) {
            double x, y;
            box_wrap(f, pos[2 * i], pos[2 * i + 1], &x, &y);
            fprintf(out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\"/>\n", px(f, x), py(f, y),
                    dw->field ? 0.6 * rdot : rdot);
        }
    fputs("</g>\n", out);
}

/* Motors: red dumbbells between their two crosslinks (the ends of the strand). */
static void svg_motors(FILE *out, const frame *f, const drawing *dw, double lw, double rdot)
{
    const net *n = dw->n;
    const double *pos = dw->r->pos;
    fprintf(out, "<g stroke=\"#d01010\" fill=\"#d01010\" stroke-width=\"%.2f\">\n", 1.8 * lw);
    for (int m = 0; m < n->n_motors; m++) {
        const double *ri = pos + 2 * n->motor_i[m], *rj = pos + 2 * n->motor_j[m];
        double dx, dy;
        net_image_vector(n, pos, f->g, n->motor_i[m], n->motor_j[m], n->motor_nx[m], n->motor_ny[m],
                         &dx, &dy);
        svg_segment(out, f, ri, rj, dx, dy, "");
        for (int e = 0; e < 2; e++) {
            double x, y;
            const double *r = e ? rj : ri;
            box_wrap(f, r[0], r[1], &x, &y);
            fprintf(out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" stroke=\"none\"/>\n", px(f, x),
                    py(f, y), 1.5 * rdot);
        }
    }
    fputs("</g>\n", out);
}

/* The non-affine field: one arrow per crosslink, shaded by magnitude against ref. */
static void svg_field(FILE *out, const frame *f, const drawing *dw, double lw, double ref)
{
    fputs("<g>\n", out);
    for (int k = 0; k < dw->r->n_na; k++) {
        const double *v = dw->r->na_field + 4 * k;
        double mag = hypot(v[2], v[3]);
        double len = mag * dw->arrow_scale;
        if (!(len * f->sc > 0.5))
            continue;
        double x, y;
        box_wrap(f, v[0], v[1], &x, &y);
        double ux = v[2] / mag, uy = v[3] / mag, hl = fmin(0.35 * len, 0.6);
        double tx = x + len * ux, ty = y + len * uy, bxh = tx - hl * ux, byh = ty - hl * uy;
        int gl = grey_level(mag, ref);
        fprintf(out,
                "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                "stroke=\"rgb(%d,%d,%d)\" stroke-width=\"%.2f\"/>\n",
                px(f, x), py(f, y), px(f, bxh), py(f, byh), gl, gl, gl, 1.2 * lw);
        fprintf(out, "<polygon points=\"%.2f,%.2f %.2f,%.2f %.2f,%.2f\" fill=\"rgb(%d,%d,%d)\"/>\n",
                px(f, tx), py(f, ty), px(f, bxh - 0.45 * hl * uy), py(f, byh + 0.45 * hl * ux),
                px(f, bxh + 0.45 * hl * uy), py(f, byh - 0.45 * hl * ux), gl, gl, gl);
    }
    fputs("</g>\n", out);
}

enum { CAPTION_MAX = 8, CAPTION_LEN = 200 };

/* Appends text to the caption lines, wrapped at spaces to at most max_chars a line (12 px
 * sans-serif: about 6.8 px a character at most). Returns the new number of lines. */
static int wrap_into(char lines[][CAPTION_LEN], int n, const char *text, int max_chars)
{
    const char *t = text;
    while (*t && n < CAPTION_MAX) {
        int len = (int)strlen(t);
        int cut = len;
        if (len > max_chars) {
            cut = max_chars;
            while (cut > 0 && t[cut] != ' ')
                cut--;
            if (cut == 0)
                cut = max_chars; /* one long word: cut it */
        }
        snprintf(lines[n++], CAPTION_LEN, "%.*s", cut < CAPTION_LEN - 1 ? cut : CAPTION_LEN - 1, t);
        t += cut;
        while (*t == ' ')
            t++;
    }
    return n;
}

/* The caption under the picture, wrapped to max_chars a line: parameters, counts and (with
 * --field) the arrows' key. Returns the number of lines. */
static int caption(const drawing *dw, double ref, int max_chars, char lines[][CAPTION_LEN])
{
    const net *n = dw->n;
    const net_params *np = &dw->p->net;
    char t[512];
    snprintf(t, sizeof t,
             "W = %d, Q = %g, kappa = %g, rho_M = %g, f0 = %g, %s motors on %ss, n_sub = %d, "
             "seed = %llu, gamma = %g",
             np->W, np->Q, np->kappa, np->rho_m, np->f0,
             np->motor == MOTOR_DIPOLE ? "dipole" : "restlength", span_name(np->span), np->n_sub,
             (unsigned long long)np->seed, dw->p->gamma);
    int k = wrap_into(lines, 0, t, max_chars);
    snprintf(t, sizeof t,
             "%d crosslinks (black), %d motors (red, their strands pink; mean span %.2f l0, folded "
             "fraction %.2f); box %.4g x %.4g l0, periodic",
             n->n_crosslinks, n->n_motors, n->n_motors ? net_motor_length_mean(n) : 0.0,
             dw->r->folded_fraction, n->Lx, n->Ly);
    k = wrap_into(lines, k, t, max_chars);
    if (dw->field) {
        snprintf(t, sizeof t,
                 "non-affine displacement per unit strain, Gamma = %.4g; arrow = %.3g x "
                 "|dr_NA/dgamma|; black &gt;= %.3g, light grey &lt;= %.3g",
                 dw->r->Gamma, dw->arrow_scale, ref, ref / 10);
        k = wrap_into(lines, k, t, max_chars);
    }
    return k;
}

static void svg_caption(FILE *out, const frame *f, char lines[][CAPTION_LEN], int n)
{
    fputs("<g font-family=\"sans-serif\" font-size=\"12\" fill=\"black\">\n", out);
    for (int k = 0; k < n; k++)
        fprintf(out, "<text x=\"%.0f\" y=\"%.0f\">%s</text>\n", f->m, f->h + 12 + 16 * k, lines[k]);
    fputs("</g>\n", out);
}

static int write_svg(const char *path, const drawing *dw, char *err, size_t errlen)
{
    frame f = svg_frame(dw);
    double W_px = (f.Lx + fabs(f.g * f.Ly)) * f.sc + 2 * f.m;
    double ref = dw->arrow_scale > 0 ? 2.0 / dw->arrow_scale : 0;
    char cap[CAPTION_MAX][CAPTION_LEN];
    int n_cap = caption(dw, ref, (int)((W_px - 2 * f.m) / 6.8), cap);
    double H_px = f.h + 16 * n_cap + 4;
    FILE *out = fopen(path, "w");
    if (!out) {
        err_set(err, errlen, "cannot write '%s'", path);
        return -1;
    }
    fprintf(out,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
            "viewBox=\"0 0 %.0f %.0f\">\n"
            "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
            W_px, H_px, W_px, H_px);
    /* the box: clip path, the drawing inside it, then the outline */
    fputs("<defs><clipPath id=\"box\"><polygon points=\"", out);
    svg_polygon_points(out, &f);
    fputs("\"/></clipPath></defs>\n<g clip-path=\"url(#box)\">\n", out);
    double lw = fmax(0.05 * f.sc, 0.6), rdot = fmax(0.11 * f.sc, 1.0);
    svg_filaments(out, &f, dw, lw);
    svg_crosslinks(out, &f, dw, rdot);
    svg_motors(out, &f, dw, lw, rdot);
    if (dw->field && dw->r->na_field)
        svg_field(out, &f, dw, lw, ref);
    fputs("</g>\n<polygon fill=\"none\" stroke=\"black\" stroke-width=\"1.5\" points=\"", out);
    svg_polygon_points(out, &f);
    fputs("\"/>\n", out);
    svg_caption(out, &f, cap, n_cap);
    fputs("</svg>\n", out);
    if (fclose(out) != 0) {
        err_set(err, errlen, "error writing '%s'", path);
        return -1;
    }
    return 0;
}

/* Extended XYZ (OVITO, ASE): the sheared cell as Lattice, nodes wrapped into it. */
static int write_xyz(const char *path, const drawing *dw, char *err, size_t errlen)
{
    const net *n = dw->n;
    const double *pos = dw->r->pos;
    frame f = {.Lx = n->Lx, .Ly = n->Ly, .g = dw->p->gamma};
    FILE *out = fopen(path, "w");
    if (!out) {
        err_set(err, errlen, "cannot write '%s'", path);
        return -1;
    }
    int *motor_end = calloc((size_t)n->n_nodes + 1, sizeof *motor_end);
    double *na = calloc(2 * (size_t)n->n_nodes + 1, sizeof *na);
    if (!motor_end || !na) {
        free(motor_end);
        free(na);
        fclose(out);
        err_set(err, errlen, "out of memory");
        return -1;
    }
    for (int m = 0; m < n->n_motors; m++)
        motor_end[n->motor_i[m]] = motor_end[n->motor_j[m]] = m + 1;
    int with_field = dw->field && dw->r->na_field;
    if (with_field)
        for (int i = 0, k = 0; i < n->n_nodes && k < dw->r->n_na; i++)
            if (n->is_crosslink[i]) {
                na[2 * i] = dw->r->na_field[4 * k + 2];
                na[2 * i + 1] = dw->r->na_field[4 * k + 3];
                k++;
            }
    const net_params *np = &dw->p->net;
    fprintf(out, "%d\n", n->n_nodes);
    fprintf(out,
            "Lattice=\"%.17g 0 0 %.17g %.17g 0 0 0 1\" Origin=\"0 0 -0.5\" "
            "Properties=species:S:1:pos:R:3:crosslink:I:1:filament:I:1:motor:I:1%s "
            "pbc=\"T T F\" gamma=%.17g W=%d Q=%.17g kappa=%.17g rho_m=%.17g f0=%.17g "
            "motor=%s motor_span=%s n_sub=%d seed=%llu folded_fraction=%.6g\n",
            f.Lx, f.g * f.Ly, f.Ly, with_field ? ":nonaffine:R:3" : "", f.g, np->W, np->Q,
            np->kappa, np->rho_m, np->f0, np->motor == MOTOR_DIPOLE ? "dipole" : "restlength",
            span_name(np->span), np->n_sub, (unsigned long long)np->seed, dw->r->folded_fraction);
    for (int i = 0; i < n->n_nodes; i++) {
        double x, y;
        box_wrap(&f, pos[2 * i], pos[2 * i + 1], &x, &y);
        fprintf(out, "%s %.10g %.10g 0 %d %d %d", n->is_crosslink[i] ? "X" : "B", x, y,
                n->is_crosslink[i] ? 1 : 0, n->node_fil ? n->node_fil[i] : 0, motor_end[i]);
        if (with_field)
            fprintf(out, " %.10g %.10g 0", na[2 * i], na[2 * i + 1]);
        fputc('\n', out);
    }
    free(motor_end);
    free(na);
    if (fclose(out) != 0) {
        err_set(err, errlen, "error writing '%s'", path);
        return -1;
    }
    return 0;
}

/* The parameters and seed of a stored realization (--db with --realization, or --point and
 * --idx) into *p: its point re-expanded from the campaign's job files, found by its hash.
 * Returns 0, or the exit status after the message. */
static int stored_params(const char *db, long long rid, long long pid, int idx, realize_params *p)
{
    char err[1024];
    store *s = NULL;
    if (store_open(db, STORE_READONLY, &s, err, sizeof err)) {
        cli_error("draw", "%s", err);
        return 1;
    }
    store_realization sr;
    int rc = store_find_realization(s, rid, pid, idx, &sr, err, sizeof err);
    store_close(s);
    if (rc <= 0) {
        if (rc == 0 && rid >= 0)
            cli_error("draw", "%s: no realization with id %lld", db, rid);
        else if (rc == 0)
            cli_error("draw", "%s: point %lld has no realization %d", db, pid, idx);
        else
            cli_error("draw", "%s: %s", db, err);
        return rc == 0 ? 2 : 1;
    }
    int found = job_point_find((const char *const *)sr.yaml, sr.n_yaml, sr.hash, sr.seed, p);
    if (!found)
        cli_error("draw",
                  "%s: realization %lld: its point %s is in none of the job files "
                  "of campaign '%s' as this motornet expands them",
                  db, sr.realization_id, sr.hash, sr.campaign);
    else
        cli_error("draw", "realization %lld (point %lld, idx %d, seed %llu) of campaign '%s'",
                  sr.realization_id, sr.point_id, sr.idx, (unsigned long long)sr.seed, sr.campaign);
    store_realization_free(&sr);
    return found ? 0 : 1;
}

/* --db: the stored realization's parameters, measured as its point was (without a ramp; with
 * the non-affinity for --field). Returns 0, or the exit status after the message. */
static int from_store(const char *db, int rid, int pid, int idx, int field, realize_params *p)
{
    if ((rid >= 0) == (pid >= 0 || idx >= 0) || (pid >= 0) != (idx >= 0)) {
        cli_error("draw", "--db needs either --realization ID or --point ID --idx I");
        return 2;
    }
    int rc = stored_params(db, rid, pid, idx, p);
    if (rc)
        return rc;
    realize_cmd_stored(p, field);
    return 0;
}

/* Runs `rsvg-convert -o png svg`; 1 if it made the PNG, 0 if it failed, -1 if rsvg-convert is
 * not installed. */
static int svg_to_png(const char *svg, const char *png)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0)
        return 0;
    if (pid == 0) {
        execlp("rsvg-convert", "rsvg-convert", "-b", "white", "-o", png, svg, (char *)NULL);
        _exit(127);
    }
    int status;
    if (waitpid(pid, &status, 0) != pid)
        return 0;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
        return -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

/* The PNG beside the SVG svg (NAME.svg -> NAME.png), made by rsvg-convert: its name (free
 * it), or NULL after saying on stderr why none was written. */
static char *png_beside(const char *svg)
{
    size_t len = strlen(svg);
    char *png = malloc(len + 1);
    if (!png)
        return NULL;
    memcpy(png, svg, len - 4);
    memcpy(png + len - 4, ".png", 5);
    int made = svg_to_png(svg, png);
    if (made > 0)
        return png;
    if (made < 0)
        cli_error("draw",
                  "wrote no PNG: rsvg-convert is not installed (make deps installs "
                  "librsvg2-bin); the SVG is %s",
                  svg);
    else
        cli_error("draw", "wrote no PNG: rsvg-convert failed; the SVG is %s", svg);
    free(png);
    return NULL;
}

/* The one-line JSON summary on stdout. */
static void print_summary(const char *out_path, const char *png, const char *xyz_path, const net *n,
                          const realize_result *r, int field, double arrow_scale)
{
    fputc('{', stdout);
    json_str(stdout, "svg", out_path, 1);
    json_str(stdout, "png", png, 1);
    json_str(stdout, "xyz", xyz_path, 1);
    json_int(stdout, "n_nodes", n->n_nodes, 1);
    json_int(stdout, "n_bonds", n->n_bonds, 1);
    json_int(stdout, "n_crosslinks", n->n_crosslinks, 1);
    json_int(stdout, "n_motors", n->n_motors, 1);
    json_str(stdout, "motor_span", span_name(n->span), 1);
    json_num(stdout, "motor_length_mean", r->motor_length_mean, 1);
    json_num(stdout, "folded_fraction", r->folded_fraction, 1);
    json_num(stdout, "G", r->G, 1);
    json_num(stdout, "G0", r->G0, 1);
    json_num(stdout, "Gamma", r->Gamma, 1);
    json_num(stdout, "arrow_scale", field ? arrow_scale : NAN, 1);
    json_bool(stdout, "converged", r->converged, 0);
    fputs("}\n", stdout);
}

int cmd_draw(int argc, char **argv)
{
    realize_opts o;
    realize_opts_init(&o);
    int field = 0, help = 0, no_png = 0;
    double arrow_scale = 0;
    const char *out_path = "network.svg", *xyz_path = NULL, *db = NULL;
    int rid = -1, pid = -1, idx = -1;
    opt opts[REALIZE_OPTS_MAX];
    int n_opts = realize_opts_table(&o, opts);
    const opt own[] = {
        {"--field", OPT_FLAG, &field, "draw the non-affine displacement field (Fig. 7)", NULL,
         NULL},
        {"--arrow-scale", OPT_DOUBLE, &arrow_scale,
         "arrow length per unit non-affine displacement per strain (0: longest = 2 l0)", NULL,
         NULL},
        {"--out", OPT_TEXT, &out_path, "the SVG file (PNG beside it if rsvg-convert exists)", NULL,
         NULL},
        {"--no-png", OPT_FLAG, &no_png, "do not convert the SVG to PNG", NULL, NULL},
        {"--xyz", OPT_TEXT, &xyz_path, "also write an extended-XYZ file (OVITO)", NULL, NULL},
        {"--db", OPT_TEXT, &db,
         "draw a realization of this store, with its own parameters "
         "and seed (the options above are then ignored)",
         NULL, NULL},
        {"--realization", OPT_INT, &rid, "with --db: the realization's id", NULL, NULL},
        {"--point", OPT_INT, &pid, "with --db: the point's id (with --idx)", NULL, NULL},
        {"--idx", OPT_INT, &idx, "with --db and --point: the realization's index", NULL, NULL},
        {"--help", OPT_FLAG, &help, "this text", NULL, NULL},
    };
    for (size_t k = 0; k < sizeof own / sizeof own[0]; k++)
        opts[n_opts++] = own[k];
    if (opts_parse("draw", opts, n_opts, argc, argv) != 0)
        return 2;
    if (help) {
        printf("usage: motornet draw [OPTIONS]\n"
               "Builds and relaxes one network realization (the options of realize) and draws\n"
               "it as an SVG: filaments, crosslinks (black), motors (red dumbbells), the box;\n"
               "with --field the non-affine displacement of a small shear as arrows; with --db a\n"
               "realization of a store, with its own parameters and seed.\n\n");
        opts_help(stdout, opts, n_opts);
        printf("\nrelaxers: %s\n", relax_method_names());
        return 0;
    }
    if (field && !o.measure)
        o.measure = "linear,nonaffine";
    int rc =
        db ? from_store(db, rid, pid, idx, field, &o.p) : realize_opts_finish(&o, "draw", "none");
    if (rc)
        return rc;
    if (field && !(o.p.measure & MEASURE_NONAFFINE)) {
        cli_error("draw", "--field needs --measure to include nonaffine");
        return 2;
    }
    if (arrow_scale < 0) {
        cli_error("draw", "--arrow-scale must be >= 0");
        return 2;
    }
    size_t len = strlen(out_path);
    if (len < 5 || strcmp(out_path + len - 4, ".svg")) {
        cli_error("draw", "--out must name a .svg file (got '%s')", out_path);
        return 2;
    }
    char err[256];
    realize_result r;
    if (realize_run(&o.p, &r, err, sizeof err) != 0) {
        cli_error("draw", "%s", err);
        return 1;
    }
    net *n = net_build(&o.p.net, err, sizeof err);
    if (!n) {
        cli_error("draw", "%s", err);
        realize_result_free(&r);
        return 1;
    }
    if (field && r.na_field && !(arrow_scale > 0)) {
        double vmax = 0;
        for (int k = 0; k < r.n_na; k++)
            vmax = fmax(vmax, hypot(r.na_field[4 * k + 2], r.na_field[4 * k + 3]));
        arrow_scale = vmax > 0 ? 2.0 / vmax : 1.0;
    }
    drawing dw = {.n = n, .r = &r, .p = &o.p, .field = field, .arrow_scale = arrow_scale};
    char *png = NULL;
    if (write_svg(out_path, &dw, err, sizeof err) != 0 ||
        (xyz_path && write_xyz(xyz_path, &dw, err, sizeof err) != 0)) {
        cli_error("draw", "%s", err);
        rc = 1;
    } else if (!no_png) {
        png = png_beside(out_path);
    }
    if (rc == 0)
        print_summary(out_path, png, xyz_path, n, &r, field, arrow_scale);
    free(png);
    net_free(n);
    realize_result_free(&r);
    return rc;
}
