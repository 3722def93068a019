#include "periodicity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace refdet {
namespace {

constexpr double kPi = 3.14159265358979323846;

double angle(long long index, int n) { return 2.0 * kPi * static_cast<double>(index % n) / n; }

std::vector<double> detrended(const std::vector<double>& x, Detrend mode) {
    const int n = static_cast<int>(x.size());
    double mean_t = (n - 1) / 2.0, mean_x = 0;
    for (double v : x) mean_x += v;
    mean_x /= n;
    double slope = 0;
    if (mode == Detrend::Linear) {
        double sxy = 0, sxx = 0;
        for (int i = 0; i < n; ++i) {
            sxy += (i - mean_t) * (x[i] - mean_x);
            sxx += (i - mean_t) * (i - mean_t);
        }
        slope = sxy / sxx;
    }
    std::vector<double> out(n);
    for (int i = 0; i < n; ++i) out[i] = x[i] - mean_x - slope * (i - mean_t);
    return out;
}

}  // namespace

double significance_p_value(double g, int n, SignificanceTest test) {
    if (test == SignificanceTest::Fisher) {
        const int m = n / 2 - 1;
        if (g >= 1.0) return 0.0;
        return std::min(1.0, m * std::pow(1.0 - g, m - 1));
    }
    return 1.0 - std::pow(1.0 - std::exp(-(n - 1) * g / 2.0), n / 2);
}

void PeriodicityAnalyser::ensure_tables(int n) {
    if (table_n_ == n) return;
    table_n_ = n;
    hann_.resize(n);
    cos_.resize(n);
    sin_.resize(n);
    for (int i = 0; i < n; ++i) {
        hann_[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * i / (n - 1));
        cos_[i] = std::cos(angle(i, n));
        sin_[i] = std::sin(angle(i, n));
    }
}

PeriodicityResult PeriodicityAnalyser::analyse(const std::vector<double>& signal, double fps) {
    const int n = static_cast<int>(signal.size());
    if (n < 8) throw std::invalid_argument("periodicity: need at least 8 samples");
    ensure_tables(n);
    std::vector<double> x = detrended(signal, options_.detrend);
    for (int i = 0; i < n; ++i) x[i] *= hann_[i];

    PeriodicityResult best;
    double total = 0, peak = -1;
    for (int k = 1; k <= n / 2 - 1; ++k) {
        double re = 0, im = 0;
        for (int i = 0; i < n; ++i) {
            const long long idx = static_cast<long long>(k) * i;
            const double c = options_.cache_twiddles ? cos_[idx % n] : std::cos(angle(idx, n));
            const double s = options_.cache_twiddles ? sin_[idx % n] : std::sin(angle(idx, n));
            re += x[i] * c;
            im -= x[i] * s;
        }
        const double power = re * re + im * im;
        const double a = options_.spectrum == Spectrum::Power ? power : std::sqrt(power);
        total += a;
        if (a > peak) {
            peak = a;
            best.k = k;
        }
    }
    best.frequency_hz = best.k * fps / n;
    best.g = total > 0 ? peak / total : 0.0;
    best.p_value = total > 0 ? significance_p_value(best.g, n, options_.test) : 1.0;
    return best;
}

}  // namespace refdet
