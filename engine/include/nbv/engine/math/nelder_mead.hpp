#pragma once
// Derivative-free minimisation by the Nelder-Mead simplex method (Nelder and Mead, 1965), with the
// standard coefficients (reflection 1, expansion 2, contraction 0.5, shrink 0.5).
#include <Eigen/Core>
#include <functional>

namespace nbv {

struct NelderMeadParams {
    int max_evaluations = 1000;
    double value_tolerance = 1e-9;  ///< stop when the simplex's values differ less than this
};

struct NelderMeadResult {
    Eigen::VectorXd x;
    double value = 0.0;
    int evaluations = 0;
    bool converged = false;
};

/// Minimises f from x0 with an initial simplex of x0 + step_i * e_i.
NelderMeadResult nelder_mead(const std::function<double(const Eigen::VectorXd&)>& f,
                             const Eigen::VectorXd& x0, const Eigen::VectorXd& step,
                             const NelderMeadParams& params = {});

}  // namespace nbv
