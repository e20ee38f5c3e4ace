#include <smx/hand_tracker/hand_tracker.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace smx::hand_tracker {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Rotation by a rotation vector (angle-axis with the angle as its length).
Eigen::Quaterniond expRotation(const Eigen::Vector3d& w)
{
    const double a = w.norm();
    if (a < 1e-12) return Eigen::Quaterniond::Identity();
    return Eigen::Quaterniond(Eigen::AngleAxisd(a, w / a));
}

// The image of a sphere of radius R whose centre is at distance D along a ray θ off the optical axis is an
// ellipse of area π f² sin²α cos α / (cos²θ − sin²α)^(3/2), sin α = R/D (larger than the disc f·R/z off-axis,
// 6 % at 20°). Its equivalent radius sqrt(area/π) in px, for sin α and cos θ:
double sphereImageRadius(double f, double sinAlpha, double cosTheta)
{
    const double s2 = sinAlpha * sinAlpha, d = cosTheta * cosTheta - s2;
    if (d <= 1e-9) return 1e9;
    return f * std::sqrt(s2 * std::sqrt(1.0 - s2) / (d * std::sqrt(d)));
}

// The inverse in sin α (bisection: the radius grows with α).
double sphereSinAlpha(double f, double radiusPx, double cosTheta)
{
    double lo = 0, hi = cosTheta;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (sphereImageRadius(f, mid, cosTheta) < radiusPx ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

} // namespace

double sphereRadiusPx(const Intrinsics& K, const Eigen::Vector3d& centre, double radius)
{
    const double D = centre.norm();
    if (D <= radius || centre.z() <= 0) return 0;
    return sphereImageRadius(0.5 * (K.fx + K.fy), radius / D, centre.z() / D);
}

Eigen::Isometry3d HandParticle::palm() const
{
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = orientation.toRotationMatrix();
    T.translation() = position;
    return T;
}

// The image prepared once per image (III-A cues are then sparse look-ups): colour masks and Sobel gradients.
struct HandTracker::Frame
{
    cv::Mat tipMask;    // CV_8U, 1 where the fingertip colour (blue) is
    cv::Mat markerMask; // CV_8U, 1 where the marker colour (red) is
    cv::Mat gx, gy;     // CV_16S Sobel of the grey image
    MarkerBlob marker;
    double referenceArea = 1; // Σ projected fingertip disc areas of the FK configuration (q2's unit), px²
    int tipsInView = 0;
};

HandTracker::HandTracker(const HandTrackerParams& params, const perception::HandGeometry& hand) : hand_(hand)
{
    setParams(params);
}

void HandTracker::setParams(const HandTrackerParams& p)
{
    if (p.particles < 1) throw std::invalid_argument("HandTracker: particles must be at least 1");
    if (p.annealing_iterations < 1) throw std::invalid_argument("HandTracker: annealing_iterations must be at least 1");
    params_ = p;
    // Inside-disc samples: the centre and two rings (6 at 0.45 r, 12 at 0.85 r): 19 per fingertip.
    discPattern_.assign(1, Eigen::Vector2d::Zero());
    for (int k = 0; k < 6; ++k)
        discPattern_.emplace_back(0.45 * std::cos(k * kPi / 3), 0.45 * std::sin(k * kPi / 3));
    for (int k = 0; k < 12; ++k)
        discPattern_.emplace_back(0.85 * std::cos((k + 0.5) * kPi / 6), 0.85 * std::sin((k + 0.5) * kPi / 6));
    reset();
}

void HandTracker::reset()
{
    rng_.seed(params_.seed);
    particles_.clear();
    weights_.clear();
    haveParticles_ = false;
}

std::vector<Eigen::Vector3d> HandTracker::fingertips(const Eigen::Isometry3d& palm,
                                                     const std::array<double, 2>& fingers) const
{
    // The reduced finger configuration (2 DoF): the thumb (−y) and the fingers (+y) flex about H's z axis
    // through their roots on the palm face (x = 0), their tips towards the other side of the hand.
    std::vector<Eigen::Vector3d> tips = hand_.fingertips();
    for (size_t i = 0; i < tips.size(); ++i) {
        const double a = i == 0 ? fingers[0] : fingers[1];
        const double towards = i == 0 ? 1.0 : -1.0; // +y for the thumb, −y for the fingers
        const double length = tips[i].x();
        tips[i] =
            palm * Eigen::Vector3d(length * std::cos(a), tips[i].y() + towards * length * std::sin(a), tips[i].z());
    }
    return tips;
}

void HandTracker::prepare(const cv::Mat& bgr, const Eigen::Isometry3d& fk, Frame& f) const
{
    if (bgr.type() != CV_8UC3) throw std::invalid_argument("HandTracker: a BGR CV_8UC3 image expected");
    // Colour masks by chromaticity (III-A: the blue fingertips and the red marker).
    f.tipMask.create(bgr.size(), CV_8U);
    f.markerMask.create(bgr.size(), CV_8U);
    const int minSum = 3 * params_.min_intensity;
    const double tipC = params_.tip_chromaticity, markerC = params_.marker_chromaticity;
    for (int y = 0; y < bgr.rows; ++y) {
        const uint8_t* p = bgr.ptr<uint8_t>(y);
        uint8_t* t = f.tipMask.ptr<uint8_t>(y);
        uint8_t* m = f.markerMask.ptr<uint8_t>(y);
        for (int x = 0; x < bgr.cols; ++x, p += 3) {
            const int sum = p[0] + p[1] + p[2];
            const bool bright = sum >= minSum;
            t[x] = bright && p[0] >= tipC * sum;
            m[x] = bright && p[2] >= markerC * sum;
        }
    }
    cv::Mat grey;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    cv::Sobel(grey, f.gx, CV_16S, 1, 0, 3);
    cv::Sobel(grey, f.gy, CV_16S, 0, 1, 3);

    f.referenceArea = 0;
    f.tipsInView = 0;
    const Intrinsics& K = params_.intrinsics;
    for (const Eigen::Vector3d& tip : fingertips(fk, fk_.fingers)) {
        Eigen::Vector2d c;
        if (!K.project(tip, c)) continue;
        const double r = K.fx * hand_.tipRadius / tip.z();
        f.referenceArea += kPi * r * r;
        if (c.x() >= 0 && c.y() >= 0 && c.x() < bgr.cols && c.y() < bgr.rows) ++f.tipsInView;
    }
    f.referenceArea = std::max(f.referenceArea, 1.0);
    f.marker = findMarker(f, fk);
}

MarkerBlob HandTracker::findMarker(const Frame& f, const Eigen::Isometry3d& fk) const
{
    // III-A: "the localization of the spherical marker" [6]: the largest red connected component near the
    // FK-predicted marker (the window: the interval around FK, projected, plus marker_search_px).
    MarkerBlob b;
    const Intrinsics& K = params_.intrinsics;
    const Eigen::Vector3d m = hand_.markerCentre(fk);
    Eigen::Vector2d c;
    if (!K.project(m, c)) return b;
    const double reach =
        params_.interval_position + (m - fk.translation()).norm() * std::sin(params_.interval_rotation_deg * kDeg);
    const double half = K.fx * (reach + hand_.markerRadius) / std::max(0.05, m.z() - params_.interval_position) +
                        params_.marker_search_px;
    const cv::Rect window =
        cv::Rect(cvFloor(c.x() - half), cvFloor(c.y() - half), cvCeil(2 * half) + 1, cvCeil(2 * half) + 1) &
        cv::Rect(0, 0, f.markerMask.cols, f.markerMask.rows);
    if (window.area() <= 0) return b;
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(f.markerMask(window), labels, stats, centroids, 8, CV_32S);
    int best = -1, bestArea = params_.marker_min_area_px - 1;
    for (int i = 1; i < n; ++i) {
        const int area = stats.at<int>(i, cv::CC_STAT_AREA);
        if (area > bestArea) best = i, bestArea = area;
    }
    if (best < 0) return b;
    b.found = true;
    b.area_px = bestArea;
    b.centroid = {centroids.at<double>(best, 0) + window.x, centroids.at<double>(best, 1) + window.y};
    b.radius_px = std::sqrt(bestArea / kPi);
    // Mono: the distance from the apparent size of a sphere of known radius R (the off-axis ellipse's area,
    // sphereImageRadius), D = R / sin α, along the ray through the centroid.
    const Eigen::Vector3d ray =
        Eigen::Vector3d((b.centroid.x() - K.cx) / K.fx, (b.centroid.y() - K.cy) / K.fy, 1.0).normalized();
    const double sinAlpha = sphereSinAlpha(0.5 * (K.fx + K.fy), std::max(b.radius_px, 0.5), ray.z());
    b.position = hand_.markerRadius / std::max(sinAlpha, 1e-6) * ray;
    return b;
}

CueValues HandTracker::cues(const Frame& f, const HandParticle& s) const
{
    CueValues v;
    const Intrinsics& K = params_.intrinsics;
    const Eigen::Isometry3d palm = s.palm();
    const int W = f.tipMask.cols, H = f.tipMask.rows;

    // III-A, q1 = 1/d: d between the model's marker (projected) and the marker found in the image.
    if (f.marker.found) {
        const Eigen::Vector3d m = hand_.markerCentre(palm);
        Eigen::Vector2d c;
        if (K.project(m, c)) {
            const double r = sphereRadiusPx(K, m, hand_.markerRadius);
            const double dr = params_.marker_radius_weight * (r - f.marker.radius_px);
            const double d = std::sqrt((c - f.marker.centroid).squaredNorm() + dr * dr);
            v.q[0] = params_.marker_min_distance_px / std::max(d, params_.marker_min_distance_px);
        }
    }

    // III-A, q2..q5: the blue fingertips projected into the image (a sphere: a disc of radius f·R/z).
    double colouredArea = 0, fractionSum = 0, edgeSum = 0, directionSum = 0;
    int tips = 0, contourCount = 0;
    const int nc = std::max(params_.contour_samples, 1);
    for (const Eigen::Vector3d& tip : fingertips(palm, s.fingers)) {
        ++tips;
        Eigen::Vector2d c;
        if (!K.project(tip, c)) continue;
        const double r = K.fx * hand_.tipRadius / tip.z();
        int coloured = 0;
        for (const Eigen::Vector2d& o : discPattern_) {
            const int x = int(std::lround(c.x() + r * o.x())), y = int(std::lround(c.y() + r * o.y()));
            if (x >= 0 && y >= 0 && x < W && y < H) coloured += f.tipMask.at<uint8_t>(y, x);
        }
        const double fraction = double(coloured) / double(discPattern_.size());
        colouredArea += fraction * kPi * r * r; // III-A, q2: the number of fingertip-coloured pixels in the disc
        fractionSum += fraction;                // III-A, q3: the fraction of the disc with the right colour
        for (int k = 0; k < nc; ++k) {
            const double a = 2 * kPi * k / nc;
            const double nx = std::cos(a), ny = std::sin(a);
            const int x = int(std::lround(c.x() + r * nx)), y = int(std::lround(c.y() + r * ny));
            ++contourCount;
            if (x < 0 || y < 0 || x >= W || y >= H) continue;
            const double gx = f.gx.at<int16_t>(y, x), gy = f.gy.at<int16_t>(y, x);
            const double g = std::hypot(gx, gy);
            edgeSum += std::min(1.0, g / params_.edge_saturation); // III-A, q4: intensity edges on the contour
            if (g >= params_.edge_min) directionSum += std::abs(gx * nx + gy * ny) / g; // III-A, q5: their direction
        }
    }
    v.q[1] = std::min(1.0, colouredArea / f.referenceArea);
    v.q[2] = tips ? fractionSum / tips : 0.0;
    v.q[3] = contourCount ? edgeSum / contourCount : 0.0;
    v.q[4] = contourCount ? directionSum / contourCount : 0.0;
    // III-A: p(z|s_i) = θ exp(Σ_j ω_j q_j(s_i)); the exponent here, θ by normalisation.
    for (int j = 0; j < 5; ++j)
        v.exponent += params_.weights[size_t(j)] * v.q[size_t(j)];
    return v;
}

void HandTracker::perturb(HandParticle& s, double sp, double sr, double sf, double depthScale)
{
    // III-A: "the particles are perturbed by adding random Gaussian noise" (its part along the viewing ray
    // scaled by depthScale).
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Vector3d dp = sp * Eigen::Vector3d(n(rng_), n(rng_), n(rng_));
    if (depthScale != 1.0 && s.position.norm() > 1e-6) {
        const Eigen::Vector3d ray = s.position.normalized();
        dp += (depthScale - 1.0) * dp.dot(ray) * ray;
    }
    s.position += dp;
    s.orientation = (expRotation(sr * Eigen::Vector3d(n(rng_), n(rng_), n(rng_))) * s.orientation).normalized();
    s.fingers[0] += sf * n(rng_);
    s.fingers[1] += sf * n(rng_);
}

void HandTracker::clampToInterval(HandParticle& s) const
{
    // III-A: "only allowing particle configurations that are within an empirically determined interval
    // around the configuration obtained from forward kinematics and joint value sensor readings".
    const double ip = params_.interval_position;
    for (int i = 0; i < 3; ++i)
        s.position[i] = std::clamp(s.position[i], fk_.position[i] - ip, fk_.position[i] + ip);
    Eigen::AngleAxisd d(s.orientation * fk_.orientation.inverse());
    const double maxAngle = params_.interval_rotation_deg * kDeg;
    if (d.angle() > maxAngle) s.orientation = (Eigen::AngleAxisd(maxAngle, d.axis()) * fk_.orientation).normalized();
    const double iF = params_.interval_finger_deg * kDeg;
    for (int i = 0; i < 2; ++i)
        s.fingers[size_t(i)] =
            std::clamp(s.fingers[size_t(i)], fk_.fingers[size_t(i)] - iF, fk_.fingers[size_t(i)] + iF);
}

void HandTracker::resample()
{
    // III-A: "particles are redrawn with a probability proportional to their rating" (systematic resampling).
    const size_t n = particles_.size();
    std::vector<HandParticle> next;
    next.reserve(n);
    std::uniform_real_distribution<double> u(0.0, 1.0 / double(n));
    double target = u(rng_), cumulative = weights_[0];
    size_t i = 0;
    for (size_t k = 0; k < n; ++k) {
        while (cumulative < target && i + 1 < n)
            cumulative += weights_[++i];
        next.push_back(particles_[i]);
        target += 1.0 / double(n);
    }
    particles_.swap(next);
    std::fill(weights_.begin(), weights_.end(), 1.0 / double(n));
}

HandParticle HandTracker::weightedMean() const
{
    // III-A: "the average of all particles weighted with their probability" (quaternions sign-aligned to FK).
    HandParticle m;
    m.position.setZero();
    m.fingers = {0, 0};
    Eigen::Vector4d q = Eigen::Vector4d::Zero();
    for (size_t i = 0; i < particles_.size(); ++i) {
        const double w = weights_[i];
        const HandParticle& s = particles_[i];
        m.position += w * s.position;
        m.fingers[0] += w * s.fingers[0];
        m.fingers[1] += w * s.fingers[1];
        Eigen::Vector4d c = s.orientation.coeffs();
        if (c.dot(fk_.orientation.coeffs()) < 0) c = -c;
        q += w * c;
    }
    m.orientation = Eigen::Quaterniond(q.normalized());
    return m;
}

TrackedHand HandTracker::track(const cv::Mat& bgr, const Eigen::Isometry3d& fkPalmInCamera,
                               const std::array<double, 2>& measuredFingers)
{
    const Clock::time_point t0 = Clock::now();
    TrackedHand out;
    fk_.position = fkPalmInCamera.translation();
    fk_.orientation = Eigen::Quaterniond(fkPalmInCamera.linear()).normalized();
    fk_.fingers = measuredFingers;

    Frame f;
    prepare(bgr, fkPalmInCamera, f);
    out.marker = f.marker;
    out.tips_in_view = f.tipsInView;
    out.preprocess_ms = msSince(t0);
    const Clock::time_point t1 = Clock::now();

    if (!f.marker.found && f.tipsInView == 0) {
        // Nothing to track: FK's configuration, and the particles are initialised again when the hand is back.
        haveParticles_ = false;
        out.palm = fkPalmInCamera;
        out.fingers = measuredFingers;
        out.fingertips = fingertips(fkPalmInCamera, measuredFingers);
        lastFk_ = fkPalmInCamera;
        out.filter_ms = msSince(t1);
        out.ms = msSince(t0);
        return out;
    }
    out.tracked = true;

    const size_t n = size_t(params_.particles);
    const double sp = params_.sigma_position, sr = params_.sigma_rotation_deg * kDeg,
                 sf = params_.sigma_finger_deg * kDeg;
    if (!haveParticles_ || particles_.size() != n) {
        // III-A: "initialized with the position from the localization of the spherical marker, the orientation
        // from forward kinematics, and the measured finger joint angles".
        HandParticle init = fk_;
        if (f.marker.found) init.position = f.marker.position - fk_.orientation * hand_.marker;
        particles_.assign(n, init);
        weights_.assign(n, 1.0 / double(n));
        for (HandParticle& s : particles_) {
            perturb(s, params_.init_sigma_position, params_.init_sigma_rotation_deg * kDeg,
                    params_.init_sigma_finger_deg * kDeg);
            clampToInterval(s);
        }
        out.initialized = true;
        haveParticles_ = true;
    } else {
        // III-A: "the relative hand motion since the last iteration is applied to them" (from FK, camera frame,
        // and the change of the measured finger angles).
        const Eigen::Isometry3d delta = fkPalmInCamera * lastFk_.inverse();
        const Eigen::Quaterniond dq(delta.linear());
        for (HandParticle& s : particles_) {
            s.position = delta * s.position;
            s.orientation = (dq * s.orientation).normalized();
            for (size_t j = 0; j < 2; ++j)
                s.fingers[j] += measuredFingers[j] - lastFingers_[j];
        }
    }
    lastFk_ = fkPalmInCamera;
    lastFingers_ = measuredFingers;

    // III-A: "two iterations of simulated annealing" per image: resample, perturb, rate. Mono: without the
    // marker nothing in the image fixes the depth; its noise is scaled down so that it does not random-walk.
    const double depthScale = f.marker.found ? 1.0 : params_.depth_noise_without_marker;
    const int M = params_.annealing_iterations;
    std::vector<double> exponents(n);
    for (int m = 0; m < M; ++m) {
        if (!(out.initialized && m == 0)) resample();
        const double scale = std::pow(params_.annealing_noise, m);
        if (!(out.initialized && m == 0))
            for (HandParticle& s : particles_) {
                perturb(s, scale * sp, scale * sr, scale * sf, depthScale);
                clampToInterval(s);
            }
        double best = -1e300;
        for (size_t i = 0; i < n; ++i) {
            exponents[i] = cues(f, particles_[i]).exponent;
            best = std::max(best, exponents[i]);
        }
        const double beta = std::pow(params_.annealing_beta, M - 1 - m);
        double sum = 0;
        for (size_t i = 0; i < n; ++i)
            sum += weights_[i] = std::exp(beta * (exponents[i] - best));
        for (double& w : weights_)
            w /= sum;
        out.best_exponent = best;
    }
    double mean = 0, sq = 0;
    for (size_t i = 0; i < n; ++i) {
        mean += weights_[i] * exponents[i];
        sq += weights_[i] * weights_[i];
    }
    out.mean_exponent = mean;
    out.effective_particles = 1.0 / sq;

    const HandParticle est = weightedMean();
    out.palm = est.palm();
    out.fingers = est.fingers;
    out.fingertips = fingertips(out.palm, est.fingers);
    out.filter_ms = msSince(t1);
    out.ms = msSince(t0);
    return out;
}

CueValues HandTracker::rate(const cv::Mat& bgr, const HandParticle& s, const Eigen::Isometry3d& fkPalmInCamera)
{
    fk_.position = fkPalmInCamera.translation();
    fk_.orientation = Eigen::Quaterniond(fkPalmInCamera.linear()).normalized();
    fk_.fingers = s.fingers;
    Frame f;
    prepare(bgr, fkPalmInCamera, f);
    return cues(f, s);
}

} // namespace smx::hand_tracker
