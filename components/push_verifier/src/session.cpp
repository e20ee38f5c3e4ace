#include <smx/push_verifier/session.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <random>
#include <thread>

namespace smx::push_verifier {

std::optional<TablePlane> estimateTablePlane(const RgbdCloud& cloud, uint32_t seed, float tolerance)
{
    std::vector<uint32_t> pts;
    const size_t step = std::max<size_t>(1, cloud.size() / 5000);
    for (size_t i = 0; i < cloud.size(); i += step) {
        if (cloud.valid(i)) pts.push_back(uint32_t(i));
    }
    if (pts.size() < 3) return std::nullopt;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
    TablePlane best;
    Eigen::Vector3f bestPoint = Eigen::Vector3f::Zero();
    for (int it = 0; it < 200; ++it) {
        const Eigen::Vector3f a = cloud.point(pts[pick(rng)]), b = cloud.point(pts[pick(rng)]),
                              c = cloud.point(pts[pick(rng)]);
        Eigen::Vector3f n = (b - a).cross(c - a);
        if (n.norm() < 1e-9f) continue;
        n.normalize();
        size_t inliers = 0;
        for (uint32_t i : pts) inliers += std::abs((cloud.point(i) - a).dot(n)) <= tolerance;
        if (inliers > best.inliers) {
            best.inliers = inliers;
            best.up = n;
            bestPoint = a;
        }
    }
    if (best.inliers == 0) return std::nullopt;
    // Toward the camera (at the origin of the cloud's frame): the camera looks down on the table.
    if (best.up.dot(-bestPoint) < 0) best.up = -best.up;
    // The optical axis (0, 0, t) meets the plane where (t e_z - a) . n = 0.
    const float nz = best.up.z();
    best.centre = std::abs(nz) > 1e-6f ? Eigen::Vector3f(0, 0, bestPoint.dot(best.up) / nz) : bestPoint;
    return best;
}

std::vector<Hypothesis> hypothesesFromLabels(const RgbdCloud& cloud, const std::vector<uint32_t>& labels,
                                             size_t minPoints)
{
    std::map<uint32_t, Hypothesis> byLabel;
    for (size_t i = 0; i < labels.size() && i < cloud.size(); ++i) {
        if (labels[i] == 0 || !cloud.valid(i)) continue;
        Hypothesis& h = byLabel[labels[i]];
        h.id = labels[i];
        h.points.push_back(uint32_t(i));
    }
    std::vector<Hypothesis> out;
    for (auto& [label, h] : byLabel) {
        if (h.points.size() >= minPoints) out.push_back(std::move(h));
    }
    return out;
}

std::optional<PushPlan> VerificationSession::start(RgbdCloud cloud, const std::vector<uint32_t>& labels)
{
    cloud_ = std::move(cloud);
    if (p_.estimateTable) {
        if (auto t = estimateTablePlane(cloud_)) table_ = *t;
        p_.selection.up = p_.push.up = table_.up;
        p_.selection.preferredPoint = p_.push.pushTarget = table_.centre;
        if (table_.inliers > 0) {
            p_.motion.tableUp = table_.up;
            p_.motion.tablePoint = table_.centre;
        }
    }
    p_.selection.minPoints = p_.minSegmentPoints;
    hypotheses_ = hypothesesFromLabels(cloud_, labels, p_.minSegmentPoints);
    return planNext();
}

std::optional<PushPlan> VerificationSession::planNext()
{
    if (tracked_) {
        pushed_ = tracked_;
    } else {
        auto k = chooseHypothesis(cloud_, hypotheses_, p_.selection, tried_);
        if (!k) {
            done_ = true;
            return std::nullopt;
        }
        pushed_ = hypotheses_[*k];
    }
    lastPush_ = planPush(cloud_, *pushed_, p_.push);
    return lastPush_;
}

std::vector<Eigen::Isometry3f> VerificationSession::pushGuesses() const
{
    // Section IV-A: "the necessary number of different initial positions can be reduced by taking
    // into account the direction of the push, which must not be done in a too restrictive manner".
    std::vector<Eigen::Isometry3f> guesses;
    for (float f : {0.25f, 0.5f, 0.75f, 1.0f}) {
        Eigen::Isometry3f g = Eigen::Isometry3f::Identity();
        g.translate(lastPush_.direction * (lastPush_.distance * f));
        guesses.push_back(g);
    }
    return guesses;
}

std::vector<Eigen::Isometry3f> VerificationSession::histogramGuesses(const Hypothesis& h, const RgbdCloud& after,
                                                                     const ChangeResult& change) const
{
    // Section IV-A: "image regions that resemble the hypothesis in terms of color histogram
    // similarity". A region against the push direction, or farther than the push went, is not where
    // the pushed object can be: an uncovered piece of table would match the table the object covers now.
    std::vector<Eigen::Isometry3f> guesses;
    for (const Eigen::Isometry3f& g : colourHistogramGuesses(cloud_, h, after, change, p_.histogram)) {
        const Eigen::Vector3f t = g.translation();
        if (t.dot(lastPush_.direction) >= -0.02f && t.norm() <= lastPush_.distance + 0.05f) guesses.push_back(g);
    }
    return guesses;
}

std::vector<Hypothesis> VerificationSession::candidates(const ChangeResult& change) const
{
    std::vector<Hypothesis> out;
    if (tracked_) {
        out.push_back(*tracked_);  // after the first push only the followed hypothesis goes on
        return out;
    }
    // Section III-C: hypotheses with more than half of their points in changed regions...
    for (const Hypothesis& h : hypotheses_) {
        if (changedFraction(h, change.changedBefore) > 0.5) out.push_back(h);
    }
    // ... plus new ones from the changed points, by x-means with 2-5 clusters.
    std::vector<Eigen::Vector3f> pts;
    std::vector<uint32_t> idx;
    for (size_t i = 0; i < change.changedBefore.size(); ++i) {
        if (change.changedBefore[i]) {
            pts.push_back(cloud_.point(i));
            idx.push_back(uint32_t(i));
        }
    }
    const perception::Clustering c = perception::xmeans(pts, p_.xmeans);
    for (int k = 0; k < c.k; ++k) {
        Hypothesis h;
        h.id = 100000 + uint32_t(k);
        for (size_t i = 0; i < idx.size(); ++i) {
            if (c.assignment[i] == k) h.points.push_back(idx[i]);
        }
        if (h.points.size() >= p_.minSegmentPoints / 2) out.push_back(std::move(h));
    }
    return out;
}

StepReport VerificationSession::afterPush(RgbdCloud cloud, std::optional<PushPlan>& next)
{
    StepReport r;
    next.reset();
    ++pushes_;
    r.push = pushes_;
    change_ = detectChange(cloud_, cloud, p_.change);
    const ChangeResult& change = change_;
    r.changedPoints = change.changedPointsBefore + change.changedPointsAfter;
    r.moved = change.anything();
    r.reason = "nothing changed";
    std::optional<Verification> best;
    if (r.moved) {
        r.reason = "no hypothesis could be verified";
        const MotionEstimator estimator(cloud, p_.motion);
        // The original pose and the push direction first. Only when no hypothesis is accepted so,
        // the regions of similar colour too: on unicoloured objects they also offer matches of the
        // object shifted onto itself, which must not outvote a motion the push explains.
        const std::vector<Eigen::Isometry3f> along = pushGuesses();
        const std::vector<Hypothesis> hyps = candidates(change);
        for (int round = 0; round < 2 && !best; ++round) {
            // The hypotheses are independent: verified on all cores, chosen in their order.
            std::vector<std::optional<Verification>> results(hyps.size());
            std::atomic<size_t> nextIndex{0};
            auto work = [&] {
                for (size_t k = nextIndex++; k < hyps.size(); k = nextIndex++) {
                    std::vector<Eigen::Isometry3f> guesses = along;
                    if (round == 1) {
                        guesses = histogramGuesses(hyps[k], cloud, change);
                        if (guesses.empty()) continue;
                        guesses.insert(guesses.end(), along.begin(), along.end());
                    }
                    results[k] = estimator.verify(cloud_, hyps[k], change, guesses);
                }
            };
            const size_t threads = std::min<size_t>(std::max(1u, std::thread::hardware_concurrency()), hyps.size());
            std::vector<std::thread> pool;
            for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
            work();
            for (std::thread& t : pool) t.join();
            for (size_t k = 0; k < hyps.size(); ++k) {
                if (!results[k]) continue;
                Verification& v = *results[k];
                if (!v.accepted && pushed_ && hyps[k].id == pushed_->id && round == 0) r.reason = v.reason;
                if (v.accepted && (!best || v.verified.size() > best->verified.size())) best = std::move(v);
            }
        }
    }
    cloud_ = std::move(cloud);
    if (best) {
        // Section IV-B: follow the hypothesis with most confirmed points.
        r.verified = true;
        r.reason = "";
        r.hypothesis = best->next.id;
        r.verifiedPoints = best->verified.size();
        r.candidatePoints = best->candidates.size();
        r.motion = best->motion.transform;
        tracked_ = best->next;
        ++verifiedPushes_;
    } else {
        if (pushed_) tried_.push_back(pushed_->id);
        if (!tracked_) {
            // A push that moved nothing: the next hypothesis is tried, on the new cloud's segments
            // (which are the old ones: nothing moved).
            if (++attempts_ >= p_.maxAttempts) done_ = true;
        } else {
            done_ = true;  // the followed object was lost
        }
    }
    if (verifiedPushes_ >= p_.maxPushes) done_ = true;
    if (!done_) next = planNext();
    return r;
}

}  // namespace smx::push_verifier
