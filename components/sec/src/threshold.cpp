#include <smx/sec/threshold.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace smx::sec {

namespace {

// omega(k) within this of 0 or 1 counts as 0 or 1: sigma_B^2 is undefined there (eq. 8).
constexpr double kOmegaEpsilon = 1e-12;

void checkMatrix(const SimilarityMatrix& zeta)
{
    for (size_t i = 0; i < zeta.size(); ++i) {
        if (zeta[i].size() != zeta.size())
            throw std::invalid_argument("similarity matrix row " + std::to_string(i) + " has " +
                                        std::to_string(zeta[i].size()) + " values, expected " +
                                        std::to_string(zeta.size()));
        for (size_t j = i; j < zeta.size(); ++j)
            if (!(zeta[i][j] >= 0 && zeta[i][j] <= 100))
                throw std::invalid_argument("similarity (" + std::to_string(i) + ", " + std::to_string(j) +
                                            ") = " + std::to_string(zeta[i][j]) + " is outside [0, 100]");
    }
}

} // namespace

size_t binCount(double bin_size_phi)
{
    if (!(bin_size_phi > 0 && bin_size_phi <= 100))
        throw std::invalid_argument("bin size phi " + std::to_string(bin_size_phi) + " is not in (0, 100]");
    return static_cast<size_t>(std::ceil(100.0 / bin_size_phi - 1e-9));
}

size_t binOf(double similarity, double bin_size_phi)
{
    // Eq. 4: "phi_ij / phi is at bin k"; bin k covers [(k-1) phi, k phi), 100 joins the last bin.
    const size_t lambda = binCount(bin_size_phi);
    const size_t k = static_cast<size_t>(std::floor(similarity / bin_size_phi)) + 1;
    return k > lambda ? lambda : (k < 1 ? 1 : k);
}

std::vector<double> similarityHistogram(const SimilarityMatrix& zeta, double bin_size_phi)
{
    checkMatrix(zeta);
    std::vector<double> h(binCount(bin_size_phi), 0.0);
    const size_t n = zeta.size();
    if (n == 0) return h;
    const double eta = n * (n + 1) / 2.0;
    for (size_t i = 0; i < n; ++i)
        for (size_t j = i; j < n; ++j)
            h[binOf(zeta[i][j], bin_size_phi) - 1] += 1.0 / eta; // eq. 3 with eta = n (n + 1) / 2
    return h;
}

double betweenClassVariance(const std::vector<double>& h, size_t k)
{
    double mu_t = 0;
    for (size_t i = 1; i <= h.size(); ++i)
        mu_t += i * h[i - 1]; // eq. 7
    double omega = 0, mu = 0;
    for (size_t i = 1; i <= k && i <= h.size(); ++i) {
        omega += h[i - 1];  // eq. 5
        mu += i * h[i - 1]; // eq. 6
    }
    if (omega < kOmegaEpsilon || omega > 1 - kOmegaEpsilon) return 0;
    const double d = mu_t * omega - mu;
    return d * d / (omega * (1 - omega)); // eq. 8
}

size_t otsuThreshold(const std::vector<double>& h)
{
    double total = 0;
    for (double x : h)
        total += x;
    if (h.empty() || total <= 0) throw std::invalid_argument("Otsu threshold of an empty histogram");
    size_t best = 0;
    double best_variance = 0;
    double omega = 0;
    for (size_t k = 1; k < h.size(); ++k) {
        omega += h[k - 1];
        if (omega < kOmegaEpsilon || omega > 1 - kOmegaEpsilon) continue;
        const double v = betweenClassVariance(h, k);
        if (best == 0 || v > best_variance) { // eq. 9, the first of equal maxima
            best = k;
            best_variance = v;
        }
    }
    if (best != 0) return best;
    for (size_t k = 1; k <= h.size(); ++k) // every value in one bin: that bin
        if (h[k - 1] > 0) return k;
    return h.size();
}

double tauRightOf(const SimilarityMatrix& zeta, size_t k_star, double bin_size_phi)
{
    checkMatrix(zeta);
    // Eq. 10 as the text reads it: "the average of the similarities falling into the right side of k*",
    // eta_r "the total number of similarity values on the right side of k*" -- the bins above k*, since
    // k* is the last bin of the low class (omega(k) of eq. 5 sums the bins up to k). When no value is
    // right of k* (every value in one bin), the values in bin k*.
    for (const size_t from : {k_star + 1, k_star}) {
        double sum = 0;
        size_t eta_r = 0;
        for (size_t i = 0; i < zeta.size(); ++i)
            for (size_t j = i; j < zeta.size(); ++j)
                if (binOf(zeta[i][j], bin_size_phi) >= from) {
                    sum += zeta[i][j];
                    ++eta_r;
                }
        if (eta_r > 0) return sum / eta_r;
    }
    throw std::invalid_argument("no similarity at or right of bin " + std::to_string(k_star));
}

Threshold computeThreshold(const SimilarityMatrix& zeta, const ThresholdParams& params)
{
    Threshold t;
    t.histogram = similarityHistogram(zeta, params.bin_size_phi);
    if (zeta.empty()) {
        t.tau = params.initial_tau;
        return t;
    }
    t.k_star = otsuThreshold(t.histogram);
    t.tau = tauRightOf(zeta, t.k_star, params.bin_size_phi);
    return t;
}

} // namespace smx::sec
