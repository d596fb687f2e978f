#include "quadrature.h"

namespace mc::grade {

double integrate1D(const std::function<double(double)>& f, double a, double b, int pieces) {
    // 10-point Gauss-Legendre nodes and weights on [-1, 1] (positive half; symmetric).
    static const double x[5] = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                                0.8650633666889845, 0.9739065285171717};
    static const double w[5] = {0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                                0.1494513491505806, 0.0666713443086881};
    double sum = 0.0, h = (b - a) / pieces;
    for (int p = 0; p < pieces; ++p) {
        double mid = a + (p + 0.5) * h, half = 0.5 * h;
        for (int k = 0; k < 5; ++k)
            sum += w[k] * half * (f(mid - half * x[k]) + f(mid + half * x[k]));
    }
    return sum;
}

} // namespace mc::grade
