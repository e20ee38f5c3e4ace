// smx eval sec-learning: section 4 of Aksoy, Tamosiunaite, Wörgötter (the deliverable's section 2.4) on
// the demonstration generator's recordings: one pass of unsupervised learning over the 120 training
// samples in random order, 100 independent orders, validation on the training set and testing on the
// chained sequences with the learned models as classes, and pouring as the novel manipulation.
#pragma once

#include <string>

namespace smx::eval {

struct SecLearningOptions
{
    unsigned seed = 1;            // of the recordings and of the orders
    int orders = 100;             // independent random orders (section 4.2)
    double noise = 1.0;           // the generator's noise level (2: doubled)
    double threshold = 72;        // the classifier's static threshold (section 4.3)
    unsigned threads = 2;         // the orders run side by side
    double chain_hand_leaves = 0; // generator: probability that the hand leaves the view between chained parts
    bool chains = false;          // also print every training sample's de-noised chain
    bool compare_doubled_noise = true; // run it again at twice the noise level and print both side by side
    std::string out = "eval_out/sec_learning";
};

// Prints the tables to stdout, progress to stderr, writes <out>/report.json and PNG plots.
int runSecLearning(const SecLearningOptions& o);

} // namespace smx::eval
