// Periodicity of a track's mean-motion-per-pixel signal (paper Sec. III-C): de-trend,
// Hann window, DFT, maximum normalised spectral component and its significance.
#pragma once
#include <string>
#include <vector>

namespace refdet {

enum class Detrend { Linear, Mean };
enum class Spectrum { Power, Magnitude };
enum class SignificanceTest { Fisher, ExpApprox };

struct PeriodicityOptions {
    Detrend detrend = Detrend::Linear;
    Spectrum spectrum = Spectrum::Power;
    SignificanceTest test = SignificanceTest::Fisher;
    bool cache_twiddles = true;  // false: cos/sin evaluated per term (the reference path)
};

struct PeriodicityResult {
    int k = 0;                 // index of the dominant component, 1 <= k <= N/2 - 1
    double frequency_hz = 0;   // k * fps / N: the signal's frequency
    double g = 0;              // A_M: max_k A_k / sum_k A_k over k in 1..N/2-1 (Eq. 4)
    double p_value = 1;        // probability of a g this large from white noise
};

// p-value of the maximum normalised component g of N samples.
// Fisher: m (1 - g)^(m - 1) with m = N/2 - 1 components (first term of Fisher's exact
// distribution, capped at 1). ExpApprox: 1 - (1 - exp(-(N - 1) g / 2))^(N / 2).
double significance_p_value(double g, int n, SignificanceTest test);

class PeriodicityAnalyser {
public:
    explicit PeriodicityAnalyser(const PeriodicityOptions& options) : options_(options) {}
    // `signal` holds N >= 8 samples taken at `fps`, oldest first.
    PeriodicityResult analyse(const std::vector<double>& signal, double fps);

private:
    void ensure_tables(int n);
    PeriodicityOptions options_;
    int table_n_ = 0;
    std::vector<double> hann_, cos_, sin_;  // cos_/sin_[(k * n) mod N]
};

}  // namespace refdet
