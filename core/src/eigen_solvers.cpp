// Eigen's ConjugateGradient and SimplicialLDLT behind the core's C solver
// interface. Nothing throws across it: every entry point catches.
#include "stepbench/eigen_solvers.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cstdio>
#include <new>
#include <vector>

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Vector = Eigen::Map<const Eigen::VectorXd>;

// The full symmetric matrix (both triangles) from the block form.
void to_eigen(const sb_block_matrix *A, SparseMatrix &out)
{
    const int d = A->dim;
    const Eigen::Index N = (Eigen::Index)A->n * d;
    std::vector<Eigen::Triplet<double>> t;
    t.reserve((A->n + 2 * A->m) * (size_t)(d * d));
    for (size_t i = 0; i < A->n; ++i)
        for (int r = 0; r < d; ++r)
            for (int c = 0; c < d; ++c) {
                const double v = A->diag[i * (size_t)(d * d) + (size_t)(r * d + c)];
                if (v != 0.0)
                    t.emplace_back((Eigen::Index)i * d + r, (Eigen::Index)i * d + c, v);
            }
    for (size_t k = 0; k < A->m; ++k) {
        const Eigen::Index a = (Eigen::Index)A->row[k] * d, b = (Eigen::Index)A->col[k] * d;
        for (int r = 0; r < d; ++r)
            for (int c = 0; c < d; ++c) {
                const double v = A->off[k * (size_t)(d * d) + (size_t)(r * d + c)];
                if (v != 0.0) {
                    t.emplace_back(a + r, b + c, v);
                    t.emplace_back(b + c, a + r, v);
                }
            }
    }
    out.resize(N, N);
    out.setFromTriplets(t.begin(), t.end());
}

using CG = Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                                    Eigen::DiagonalPreconditioner<double>>;

struct EigenSolver {
    sb_eigen_kind kind;
    SparseMatrix matrix;
    CG cg;
    Eigen::SimplicialLDLT<SparseMatrix> ldlt;
};

int run_cg(CG &cg, const SparseMatrix &M, const double *b, double *x, double tol, int max_iterations,
           sb_solve_stats *st)
{
    const Eigen::Index N = M.rows();
    cg.setTolerance(tol);
    cg.setMaxIterations(max_iterations);
    cg.compute(M);
    Eigen::Map<Eigen::VectorXd> xs(x, N);
    const Eigen::VectorXd guess = xs;
    xs = cg.solveWithGuess(Vector(b, N), guess);
    st->iterations = (int)cg.iterations();
    st->relative_residual = cg.error();
    st->converged = cg.info() == Eigen::Success;
    if (!st->converged) {
        std::snprintf(st->message, sizeof st->message,
                      "Eigen CG did not converge in %d iterations (relative residual %.3g > %.3g)",
                      max_iterations, st->relative_residual, tol);
        return -1;
    }
    return 0;
}

int solve(void *context, const sb_block_matrix *A, const double *b, double *x, double tol,
          int max_iterations, sb_solve_stats *st)
{
    *st = sb_solve_stats{};
    try {
        auto *s = static_cast<EigenSolver *>(context);
        to_eigen(A, s->matrix);
        const Eigen::Index N = s->matrix.rows();
        if (s->kind == SB_EIGEN_CG)
            return run_cg(s->cg, s->matrix, b, x, tol, max_iterations, st);
        s->ldlt.compute(s->matrix);
        if (s->ldlt.info() != Eigen::Success) {
            std::snprintf(st->message, sizeof st->message, "Eigen SimplicialLDLT factorisation failed");
            return -1;
        }
        Eigen::Map<Eigen::VectorXd> xs(x, N);
        xs = s->ldlt.solve(Vector(b, N));
        const double bn = Vector(b, N).norm();
        st->relative_residual = bn > 0 ? (s->matrix * xs - Vector(b, N)).norm() / bn : 0.0;
        st->converged = 1;
        return 0;
    } catch (const std::bad_alloc &) {
        std::snprintf(st->message, sizeof st->message, "out of memory in Eigen");
    } catch (...) {
        std::snprintf(st->message, sizeof st->message, "Eigen raised an exception");
    }
    return -1;
}

}  // namespace

struct sb_eigen_matrix {
    SparseMatrix matrix;
    CG cg;
};

extern "C" sb_linear_solver sb_eigen_solver_create(sb_eigen_kind kind)
{
    sb_linear_solver s{kind == SB_EIGEN_CG ? "eigen_cg" : "eigen_ldlt", nullptr, nullptr};
    try {
        auto *e = new EigenSolver();
        e->kind = kind;
        s.context = e;
        s.solve = solve;
    } catch (...) {
    }
    return s;
}

extern "C" void sb_eigen_solver_destroy(sb_linear_solver *solver)
{
    delete static_cast<EigenSolver *>(solver->context);
    solver->context = nullptr;
    solver->solve = nullptr;
}

extern "C" sb_eigen_matrix *sb_eigen_matrix_create(const sb_block_matrix *A)
{
    try {
        auto *m = new sb_eigen_matrix();
        to_eigen(A, m->matrix);
        return m;
    } catch (...) {
        return nullptr;
    }
}

extern "C" void sb_eigen_matrix_destroy(sb_eigen_matrix *M) { delete M; }

extern "C" int sb_eigen_matrix_cg(sb_eigen_matrix *M, const double *b, double *x, double tol,
                                  int max_iterations, sb_solve_stats *st)
{
    *st = sb_solve_stats{};
    try {
        return run_cg(M->cg, M->matrix, b, x, tol, max_iterations, st);
    } catch (...) {
        std::snprintf(st->message, sizeof st->message, "Eigen raised an exception");
        return -1;
    }
}
