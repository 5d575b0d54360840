/* stepbench — Eigen's sparse solvers on the core's block matrices.
 *
 * A small C++ translation unit with a C interface, so the C core can solve
 * the very systems its PCG solves with Eigen's ConjugateGradient (Jacobi
 * preconditioner, the same tolerance semantics |r| <= tol |b|) or its
 * SimplicialLDLT, the reference the PCG is checked and timed against.
 */
#ifndef STEPBENCH_EIGEN_SOLVERS_H
#define STEPBENCH_EIGEN_SOLVERS_H

#include "stepbench/block_matrix.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sb_eigen_kind {
    SB_EIGEN_CG = 1,   ///< ConjugateGradient<Lower|Upper, DiagonalPreconditioner>
    SB_EIGEN_LDLT = 2  ///< SimplicialLDLT (direct)
} sb_eigen_kind;

/// A solver owning its Eigen objects; .solve is NULL when out of memory.
sb_linear_solver sb_eigen_solver_create(sb_eigen_kind kind);
void sb_eigen_solver_destroy(sb_linear_solver *solver);

/// Converts once and solves many times, for benchmarks comparing the
/// solve alone: an opaque Eigen copy of A.
typedef struct sb_eigen_matrix sb_eigen_matrix;
sb_eigen_matrix *sb_eigen_matrix_create(const sb_block_matrix *A);
void sb_eigen_matrix_destroy(sb_eigen_matrix *M);
/// CG on the converted matrix; returns 0 when converged.
int sb_eigen_matrix_cg(sb_eigen_matrix *M, const double *b, double *x, double tol, int max_iterations,
                       sb_solve_stats *stats);

#ifdef __cplusplus
}
#endif

#endif
