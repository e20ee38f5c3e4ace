// Section 3.4.1, "Computing the Threshold": the similarity matrix of the learned models (zeta_semantic,
// percent 0..100, symmetric) as a normalized histogram with bin size phi (eq. 2-4), Otsu's threshold k*
// on it (eq. 5-9) and tau, the mean of the similarities right of k* (eq. 10: the bins above k*). Each
// step is a function of its own so tests can check them one by one. The choices where the text leaves
// room are in components/sec/LEARNING.md, "Threshold".
#pragma once

#include <cstddef>
#include <vector>

namespace smx::sec {

// Square, symmetric, 0 <= phi_ij <= 100. Only the upper triangle with the diagonal (j >= i) is read.
using SimilarityMatrix = std::vector<std::vector<double>>;

struct ThresholdParams
{
    // Section 3.4.1: "lambda is the total number of bins each has a size of phi which is chosen as 10".
    double bin_size_phi = 10;
    // Fig. 4 (c): "tau is initiated with 100"; the tau of an empty matrix.
    double initial_tau = 100;
};

// lambda = ceil(100 / phi) bins, numbered 1..lambda as in the paper: bin k holds [(k-1) phi, k phi),
// and 100 is in bin lambda.
size_t binCount(double bin_size_phi);
size_t binOf(double similarity, double bin_size_phi);

// Eq. 2-4: h[k-1] = (number of phi_ij, j >= i, in bin k) / eta, eta = n (n + 1) / 2. Throws
// std::invalid_argument for a non-square matrix or a value outside [0, 100].
std::vector<double> similarityHistogram(const SimilarityMatrix& zeta, double bin_size_phi = 10);

// Eq. 9: the 1-based bin k* in [1, lambda) maximizing sigma_B^2 (eq. 8); the first of equal maxima.
// Bins where sigma_B^2 is undefined (omega(k) = 0 or 1) are skipped; when all are (every value in one
// bin), that bin is returned. Throws std::invalid_argument for an empty or all-zero histogram.
size_t otsuThreshold(const std::vector<double>& histogram);

// Eq. 8 at the 1-based bin k (0 where omega(k) is 0 or 1), exposed for tests.
double betweenClassVariance(const std::vector<double>& histogram, size_t k);

// Eq. 10: the mean of the similarities phi_ij (j >= i) right of bin k*, i.e. in bins k* + 1 .. lambda
// ("the right side of k*"; LEARNING.md); the mean of those in bin k* when no value is right of it.
double tauRightOf(const SimilarityMatrix& zeta, size_t k_star, double bin_size_phi = 10);

struct Threshold
{
    std::vector<double> histogram;
    size_t k_star = 0; // 1-based; 0 for an empty matrix
    double tau = 100;
};

// The three steps; an empty matrix gives params.initial_tau.
Threshold computeThreshold(const SimilarityMatrix& zeta, const ThresholdParams& params = {});

} // namespace smx::sec
