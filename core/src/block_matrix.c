/* Block-sparse symmetric matrices and Jacobi-preconditioned CG. */
#include "stepbench/block_matrix.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sb_block_matrix_init(sb_block_matrix *A, int dim, size_t n, size_t m)
{
    memset(A, 0, sizeof *A);
    A->dim = dim;
    A->n = n;
    A->m = m;
    const size_t bb = (size_t)(dim * dim);
    A->diag = calloc(n ? n * bb : 1, sizeof(double));
    A->off = calloc(m ? m * bb : 1, sizeof(double));
    A->row = calloc(m ? m : 1, sizeof(uint32_t));
    A->col = calloc(m ? m : 1, sizeof(uint32_t));
    if (!A->diag || !A->off || !A->row || !A->col) {
        sb_block_matrix_free(A);
        return -1;
    }
    return 0;
}

void sb_block_matrix_free(sb_block_matrix *A)
{
    free(A->diag);
    free(A->off);
    free(A->row);
    free(A->col);
    memset(A, 0, sizeof *A);
}

/* y = A x with the block size known at compile time: the loops unroll and
 * each off-diagonal block is read once for both of its products. Springs
 * come grouped by their first particle (the generators emit them so), so
 * the row-a sums stay in registers while a repeats, instead of a
 * read-modify-write of y per block. */
#define APPLY_BLOCKS(D)                                                         \
    do {                                                                        \
        for (size_t i = 0; i < A->n; ++i) {                                     \
            const double *B = A->diag + i * D * D;                              \
            const double *xi = x + i * D;                                       \
            double *yi = y + i * D;                                             \
            for (size_t r = 0; r < D; ++r) {                                    \
                double s = 0.0;                                                 \
                for (size_t c = 0; c < D; ++c)                                  \
                    s += B[r * D + c] * xi[c];                                  \
                yi[r] = s;                                                      \
            }                                                                   \
        }                                                                       \
        double sa[D] = {0};                                                     \
        size_t current = A->m ? A->row[0] : 0;                                  \
        for (size_t k = 0; k < A->m; ++k) {                                     \
            const size_t a = A->row[k];                                         \
            if (a != current) {                                                 \
                for (size_t r = 0; r < D; ++r) {                                \
                    y[current * D + r] += sa[r];                                \
                    sa[r] = 0.0;                                                \
                }                                                               \
                current = a;                                                    \
            }                                                                   \
            const double *O = A->off + k * D * D;                               \
            const double *xa = x + a * D;                                       \
            const double *xb = x + (size_t)A->col[k] * D;                       \
            double *yb = y + (size_t)A->col[k] * D;                             \
            double sb[D] = {0};                                                 \
            for (size_t r = 0; r < D; ++r)                                      \
                for (size_t c = 0; c < D; ++c) {                                \
                    sa[r] += O[r * D + c] * xb[c]; /* block (a, b) = O   */     \
                    sb[c] += O[r * D + c] * xa[r]; /* block (b, a) = O^T */     \
                }                                                               \
            for (size_t r = 0; r < D; ++r)                                      \
                yb[r] += sb[r];                                                 \
        }                                                                       \
        for (size_t r = 0; r < D && A->m; ++r)                                  \
            y[current * D + r] += sa[r];                                        \
    } while (0)

/* The 3-D case written out: the hot loop of every CG iteration. */
static void apply3(const sb_block_matrix *A, const double *restrict x, double *restrict y)
{
    for (size_t i = 0; i < A->n; ++i) {
        const double *B = A->diag + 9 * i;
        const double x0 = x[3 * i], x1 = x[3 * i + 1], x2 = x[3 * i + 2];
        y[3 * i] = B[0] * x0 + B[1] * x1 + B[2] * x2;
        y[3 * i + 1] = B[3] * x0 + B[4] * x1 + B[5] * x2;
        y[3 * i + 2] = B[6] * x0 + B[7] * x1 + B[8] * x2;
    }
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    size_t current = A->m ? A->row[0] : 0;
    for (size_t k = 0; k < A->m; ++k) {
        const size_t a = A->row[k], b = A->col[k];
        if (a != current) {
            y[3 * current] += s0;
            y[3 * current + 1] += s1;
            y[3 * current + 2] += s2;
            s0 = s1 = s2 = 0.0;
            current = a;
        }
        const double *O = A->off + 9 * k;
        const double a0 = x[3 * a], a1 = x[3 * a + 1], a2 = x[3 * a + 2];
        const double b0 = x[3 * b], b1 = x[3 * b + 1], b2 = x[3 * b + 2];
        s0 += O[0] * b0 + O[1] * b1 + O[2] * b2;
        s1 += O[3] * b0 + O[4] * b1 + O[5] * b2;
        s2 += O[6] * b0 + O[7] * b1 + O[8] * b2;
        y[3 * b] += O[0] * a0 + O[3] * a1 + O[6] * a2;
        y[3 * b + 1] += O[1] * a0 + O[4] * a1 + O[7] * a2;
        y[3 * b + 2] += O[2] * a0 + O[5] * a1 + O[8] * a2;
    }
    if (A->m) {
        y[3 * current] += s0;
        y[3 * current + 1] += s1;
        y[3 * current + 2] += s2;
    }
}

void sb_block_matrix_apply(const sb_block_matrix *A, const double *x, double *y)
{
    if (A->dim == 3)
        apply3(A, x, y);
    else
        APPLY_BLOCKS(2);
}

void sb_block_matrix_dense(const sb_block_matrix *A, double *out)
{
    const size_t d = (size_t)A->dim, N = A->n * d, bb = d * d;
    memset(out, 0, sizeof(double) * N * N);
    for (size_t i = 0; i < A->n; ++i)
        for (size_t r = 0; r < d; ++r)
            for (size_t c = 0; c < d; ++c)
                out[(i * d + r) * N + i * d + c] += A->diag[i * bb + r * d + c];
    for (size_t k = 0; k < A->m; ++k) {
        const size_t a = A->row[k] * d, b = A->col[k] * d;
        for (size_t r = 0; r < d; ++r) {
            for (size_t c = 0; c < d; ++c) {
                out[(a + r) * N + b + c] += A->off[k * bb + r * d + c];
                out[(b + c) * N + a + r] += A->off[k * bb + r * d + c];
            }
        }
    }
}

static double dot(const double *a, const double *b, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; ++i)
        s += a[i] * b[i];
    return s;
}

/* Preconditioned conjugate gradients (Hestenes–Stiefel with M^-1 = diag(A)^-1):
 *     r0 = b - A x0, z0 = M^-1 r0, p0 = z0
 *     alpha = (r.z) / (p.Ap);  x += alpha p;  r -= alpha Ap
 *     z = M^-1 r;  beta = (r.z)_new / (r.z)_old;  p = z + beta p
 * For SPD A this minimises the A-norm of the error over the growing Krylov
 * space, so p.Ap > 0 always; p.Ap <= 0 proves A is not positive definite. */
int sb_pcg_solve_in(sb_pcg_workspace *ws, const sb_block_matrix *A, const double *b, double *x,
                    double tol, int max_iterations, sb_solve_stats *st)
{
    const size_t N = A->n * (size_t)A->dim, d = (size_t)A->dim, bb = d * d;
    memset(st, 0, sizeof *st);
    if (ws->capacity < 5 * N) {
        double *grown = realloc(ws->buffer, sizeof(double) * 5 * (N ? N : 1));
        if (!grown) {
            snprintf(st->message, sizeof st->message, "out of memory for CG vectors (%zu)", N);
            return -1;
        }
        ws->buffer = grown;
        ws->capacity = 5 * (N ? N : 1);
    }
    double *r = ws->buffer, *z = r + N, *p = z + N, *q = p + N, *inv_diag = q + N;
    int status = -1;
    for (size_t i = 0; i < A->n; ++i) {
        for (size_t c = 0; c < d; ++c) {
            const double a = A->diag[i * bb + c * d + c];
            inv_diag[i * d + c] = a > 0.0 ? 1.0 / a : 1.0;
        }
    }
    double b_max = 0.0;
    for (size_t i = 0; i < N; ++i)
        b_max = fmax(b_max, fabs(b[i]));
    if (b_max == 0.0) {
        for (size_t i = 0; i < N; ++i)
            x[i] = 0.0;
        st->converged = 1;
        status = 0;
        goto done;
    }
    /* CG is invariant under scaling b and x by the same factor, but its dot
     * products are not invariant under underflow: a right-hand side near
     * 1e-160 (a Newton correction for a particle at rest) squares to zero
     * and p.Ap = 0 would read as "not positive definite". Solve for
     * x / s with |b / s| ~ 1, s a power of two so the scaling is exact. */
    int b_exponent;
    frexp(b_max, &b_exponent);
    /* the power of two as a factor: a multiply per element instead of an
     * ldexp call (a quarter of a small system's solve); exact alike, and
     * representable for every b_max of at least 2^-1000 (else ldexp) */
    const int as_factor = b_exponent > -1000 && b_exponent < 1000;
    const double down = as_factor ? ldexp(1.0, -b_exponent) : 1.0, up = as_factor ? ldexp(1.0, b_exponent) : 1.0;
    for (size_t i = 0; i < N; ++i)
        x[i] = as_factor ? x[i] * down : ldexp(x[i], -b_exponent);
    /* r = b/s - A x0/s from the caller's initial guess in x */
    sb_block_matrix_apply(A, x, q);
    double scaled_b_norm = 0.0;
    for (size_t i = 0; i < N; ++i) {
        const double scaled_b = as_factor ? b[i] * down : ldexp(b[i], -b_exponent);
        scaled_b_norm += scaled_b * scaled_b;
        r[i] = scaled_b - q[i];
        z[i] = inv_diag[i] * r[i];
        p[i] = z[i];
    }
    scaled_b_norm = sqrt(scaled_b_norm);
    double rz = dot(r, z, N), rr = dot(r, r, N);
    for (int it = 0;; ++it) {
        st->iterations = it;
        st->relative_residual = sqrt(rr) / scaled_b_norm;
        if (st->relative_residual <= tol) {
            st->converged = 1;
            status = 0;
            break;
        }
        if (it >= max_iterations) {
            snprintf(st->message, sizeof st->message,
                     "CG did not converge in %d iterations (relative residual %.3g > %.3g)",
                     max_iterations, st->relative_residual, tol);
            break;
        }
        sb_block_matrix_apply(A, p, q);
        const double pq = dot(p, q, N);
        if (!(pq > 0.0)) {
            snprintf(st->message, sizeof st->message,
                     "matrix is not positive definite (p^T A p = %.3g at CG iteration %d)", pq, it);
            break;
        }
        const double alpha = rz / pq;
        /* one pass: update x and r, precondition, and both dot products */
        double rz_new = 0.0, rr_new = 0.0;
        for (size_t i = 0; i < N; ++i) {
            x[i] += alpha * p[i];
            r[i] -= alpha * q[i];
            z[i] = inv_diag[i] * r[i];
            rz_new += r[i] * z[i];
            rr_new += r[i] * r[i];
        }
        const double beta = rz_new / rz;
        rz = rz_new;
        rr = rr_new;
        for (size_t i = 0; i < N; ++i)
            p[i] = z[i] + beta * p[i];
    }
    for (size_t i = 0; i < N; ++i)
        x[i] = as_factor ? x[i] * up : ldexp(x[i], b_exponent);
done:
    return status;
}

void sb_pcg_workspace_free(sb_pcg_workspace *ws)
{
    free(ws->buffer);
    ws->buffer = NULL;
    ws->capacity = 0;
}

int sb_pcg_solve(const sb_block_matrix *A, const double *b, double *x, double tol,
                 int max_iterations, sb_solve_stats *stats)
{
    sb_pcg_workspace ws = {NULL, 0};
    const int rc = sb_pcg_solve_in(&ws, A, b, x, tol, max_iterations, stats);
    sb_pcg_workspace_free(&ws);
    return rc;
}

static int pcg_adapter(void *context, const sb_block_matrix *A, const double *b, double *x,
                       double tol, int max_iterations, sb_solve_stats *stats)
{
    if (!context)
        return sb_pcg_solve(A, b, x, tol, max_iterations, stats);
    return sb_pcg_solve_in((sb_pcg_workspace *)context, A, b, x, tol, max_iterations, stats);
}

sb_linear_solver sb_pcg_solver(sb_pcg_workspace *workspace)
{
    sb_linear_solver s = {"pcg", workspace, pcg_adapter};
    return s;
}
