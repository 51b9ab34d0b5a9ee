#include "nbv/engine/math/nelder_mead.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

namespace nbv {

NelderMeadResult nelder_mead(const std::function<double(const Eigen::VectorXd&)>& f,
                             const Eigen::VectorXd& x0, const Eigen::VectorXd& step,
                             const NelderMeadParams& params) {
    const int n = static_cast<int>(x0.size());
    std::vector<Eigen::VectorXd> simplex(n + 1, x0);
    std::vector<double> value(n + 1);
    int evaluations = 0;
    auto eval = [&](const Eigen::VectorXd& x) {
        ++evaluations;
        return f(x);
    };
    for (int i = 0; i < n; ++i) simplex[i + 1][i] += step[i];
    for (int i = 0; i <= n; ++i) value[i] = eval(simplex[i]);

    std::vector<int> order(n + 1);
    bool converged = false;
    while (evaluations < params.max_evaluations) {
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](int a, int b) { return value[a] < value[b]; });
        const int best = order.front(), worst = order.back(), second = order[n - 1];
        if (value[worst] - value[best] < params.value_tolerance) {
            converged = true;
            break;
        }
        Eigen::VectorXd centroid = Eigen::VectorXd::Zero(n);
        for (int i = 0; i < n; ++i) centroid += simplex[order[i]];
        centroid /= n;

        const Eigen::VectorXd reflected = centroid + (centroid - simplex[worst]);
        const double f_reflected = eval(reflected);
        if (f_reflected < value[best]) {
            const Eigen::VectorXd expanded = centroid + 2.0 * (centroid - simplex[worst]);
            const double f_expanded = eval(expanded);
            if (f_expanded < f_reflected) {
                simplex[worst] = expanded, value[worst] = f_expanded;
            } else {
                simplex[worst] = reflected, value[worst] = f_reflected;
            }
            continue;
        }
        if (f_reflected < value[second]) {
            simplex[worst] = reflected, value[worst] = f_reflected;
            continue;
        }
        const bool outside = f_reflected < value[worst];
        const Eigen::VectorXd contracted =
            outside ? Eigen::VectorXd(centroid + 0.5 * (reflected - centroid))
                    : Eigen::VectorXd(centroid + 0.5 * (simplex[worst] - centroid));
        const double f_contracted = eval(contracted);
        if (f_contracted < std::min(f_reflected, value[worst])) {
            simplex[worst] = contracted, value[worst] = f_contracted;
            continue;
        }
        for (int i = 0; i <= n; ++i) {  // shrink toward the best vertex
            if (i == best) continue;
            simplex[i] = simplex[best] + 0.5 * (simplex[i] - simplex[best]);
            value[i] = eval(simplex[i]);
        }
    }
    const int best = static_cast<int>(std::min_element(value.begin(), value.end()) - value.begin());
    return {simplex[best], value[best], evaluations, converged};
}

}  // namespace nbv
