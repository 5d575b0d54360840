/* stepbench — symmetric block-sparse matrices (dim x dim blocks) and the
 * Jacobi-preconditioned conjugate-gradient solver over them.
 *
 * The implicit steppers' matrix A = M - ck dF/dx - cd dF/dv has one
 * diagonal block per particle and one off-diagonal block per spring: the
 * spring list is the sparsity pattern, so the matrix stores exactly that.
 * Off-diagonal block k sits at (row[k], col[k]) and its transpose at
 * (col[k], row[k]); duplicates add. A constrained (pinned) block row and
 * column are those of the identity, and the right-hand side is zero there,
 * so the solution does not move a pinned particle.
 */
#ifndef STEPBENCH_BLOCK_MATRIX_H
#define STEPBENCH_BLOCK_MATRIX_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_block_matrix {
    int dim;                     ///< block size, 2 or 3
    size_t n;                    ///< block rows (particles)
    size_t m;                    ///< off-diagonal blocks (springs)
    double *diag;                ///< n blocks, row-major dim x dim each
    double *off;                 ///< m blocks
    uint32_t *row, *col;         ///< m each: the off-diagonal block positions
    const unsigned char *constrained; ///< n flags (borrowed); may be NULL
} sb_block_matrix;

/// Allocates storage for n block rows and m off-diagonal blocks; 0 on success.
int sb_block_matrix_init(sb_block_matrix *A, int dim, size_t n, size_t m);
void sb_block_matrix_free(sb_block_matrix *A);

/// y = A x (vectors of n * dim).
void sb_block_matrix_apply(const sb_block_matrix *A, const double *x, double *y);

/// Dense copy (n dim)^2, row-major, for tests.
void sb_block_matrix_dense(const sb_block_matrix *A, double *out);

typedef struct sb_solve_stats {
    int iterations;
    double relative_residual;  ///< |b - A x| / |b| when the solve ended
    int converged;
    char message[160];         ///< why not, when !converged
} sb_solve_stats;

/// Scratch vectors reused across solves (zero-initialise; grows as needed).
typedef struct sb_pcg_workspace {
    double *buffer;
    size_t capacity;
} sb_pcg_workspace;
void sb_pcg_workspace_free(sb_pcg_workspace *workspace);

/// Solves A x = b by conjugate gradients with a Jacobi (diagonal)
/// preconditioner, from the initial guess in x (zero it for none), until
/// |r| <= tol |b| or max_iterations.
/// A must be symmetric positive definite; a direction with p^T A p <= 0
/// ends the solve with a message saying so. Returns 0 when converged.
int sb_pcg_solve(const sb_block_matrix *A, const double *b, double *x, double tol,
                 int max_iterations, sb_solve_stats *stats);
/// The same with caller-owned scratch.
int sb_pcg_solve_in(sb_pcg_workspace *workspace, const sb_block_matrix *A, const double *b,
                    double *x, double tol, int max_iterations, sb_solve_stats *stats);

/// A linear solver as the implicit steppers see it (PCG, or Eigen's).
/// On entry x holds an initial guess (iterative solvers start there).
typedef struct sb_linear_solver {
    const char *name;
    void *context;
    int (*solve)(void *context, const sb_block_matrix *A, const double *b, double *x,
                 double tol, int max_iterations, sb_solve_stats *stats);
} sb_linear_solver;

/// The core's PCG as an sb_linear_solver, using `workspace` for scratch.
sb_linear_solver sb_pcg_solver(sb_pcg_workspace *workspace);

#ifdef __cplusplus
}
#endif

#endif
