// Eigenvalues of small dense real matrices (spectral_radius.h).
#include "spectral_radius.h"

#include <Eigen/Eigenvalues>

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

extern "C" int sb_eigenvalues(const double *a, size_t n, double *re, double *im)
{
    try {
        const Eigen::Map<const RowMajor> m(a, (Eigen::Index)n, (Eigen::Index)n);
        Eigen::EigenSolver<Eigen::MatrixXd> solver(m, false);
        if (solver.info() != Eigen::Success)
            return -1;
        for (Eigen::Index i = 0; i < (Eigen::Index)n; ++i) {
            re[i] = solver.eigenvalues()[i].real();
            im[i] = solver.eigenvalues()[i].imag();
        }
        return 0;
    } catch (...) {
        return -1;
    }
}

extern "C" int sb_spectral_radius(const double *a, size_t n, double *radius)
{
    try {
        const Eigen::Map<const RowMajor> m(a, (Eigen::Index)n, (Eigen::Index)n);
        Eigen::EigenSolver<Eigen::MatrixXd> solver(m, false);
        if (solver.info() != Eigen::Success)
            return -1;
        *radius = solver.eigenvalues().cwiseAbs().maxCoeff();
        return 0;
    } catch (...) {
        return -1;
    }
}
