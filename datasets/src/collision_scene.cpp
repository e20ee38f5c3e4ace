#include <smx/datasets/collision_scene.h>

#include <opencv2/imgproc.hpp>

namespace smx::datasets {

using collision::HandState;

cv::Mat syntheticTexture(cv::Size size, uint32_t seed, int channels)
{
    cv::RNG rng(seed);
    cv::Mat out(size, CV_32FC(channels), cv::Scalar::all(0));
    // Noise at three scales, smoothly interpolated: texture at every scale Farneback's pyramid looks at.
    const float weights[] = {0.5f, 0.3f, 0.2f};
    const int cells[] = {24, 8, 3};
    for (int i = 0; i < 3; ++i) {
        cv::Mat small(size.height / cells[i] + 2, size.width / cells[i] + 2, CV_32FC(channels));
        rng.fill(small, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(255));
        cv::Mat big;
        cv::resize(small, big, cv::Size(small.cols * cells[i], small.rows * cells[i]), 0, 0, cv::INTER_CUBIC);
        out += weights[i] * big(cv::Rect(0, 0, size.width, size.height));
    }
    cv::Mat u8;
    out.convertTo(u8, CV_8U);
    return u8;
}

namespace {

cv::Mat shifted(const cv::Mat& texture, const cv::Matx23f& warp)
{
    cv::Mat out;
    cv::warpAffine(texture, out, warp, texture.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    return out;
}

// The hand's discs (palm, fingertips) filled with 255 (a mask) or, with `depth`, their depths.
void handDiscs(cv::Mat& image, const HandState& hand, const SyntheticSpec& s, bool depth)
{
    const auto disc = [&](const Eigen::Vector3f& c, float r) {
        cv::Point2f q;
        if (!s.intrinsics.project(c, q)) return;
        cv::circle(image, cv::Point(cvRound(q.x), cvRound(q.y)), cvRound(s.intrinsics.fx * r / c.z()),
                   depth ? double(c.z()) : 255.0, cv::FILLED);
    };
    disc(hand.palm, s.palm_radius);
    for (const auto& f : hand.fingertips)
        disc(f, s.fingertip_radius);
}

void makeDepth(const SyntheticSpec& s, SyntheticPair& out)
{
    cv::Mat plane(s.size, CV_32FC1);
    for (int y = 0; y < plane.rows; ++y)
        plane.row(y).setTo(s.background_depth - s.depth_slope * float(y - plane.rows / 2));
    out.depth_first = plane.clone();
    cv::warpAffine(plane, out.depth_second, s.ego, s.size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    const cv::Rect all(0, 0, s.size.width, s.size.height);
    for (const SyntheticPatch& patch : s.patches) {
        const float z = patch.depth > 0 ? patch.depth : s.background_depth - 0.05f;
        out.depth_first(patch.rect & all).setTo(z);
        const cv::Rect r1(patch.rect.x + cvRound(patch.motion.x), patch.rect.y + cvRound(patch.motion.y),
                          patch.rect.width, patch.rect.height);
        out.depth_second(r1 & all).setTo(z + patch.depth_change);
    }
    if (s.draw_hand) {
        handDiscs(out.depth_first, s.hand0, s, true);
        handDiscs(out.depth_second, s.hand1, s, true);
    }
    cv::RNG rng(s.seed + 77);
    for (cv::Mat* d : {&out.depth_first, &out.depth_second}) {
        cv::Mat noise(s.size, CV_32FC1);
        rng.fill(noise, cv::RNG::NORMAL, 0.0, double(s.depth_noise));
        *d += noise;
    }
}

void drawHand(cv::Mat& frame, const cv::Mat& texture, const HandState& hand, const HandState& hand0,
              const SyntheticSpec& s)
{
    cv::Point2f p0, p;
    if (!s.intrinsics.project(hand0.palm, p0) || !s.intrinsics.project(hand.palm, p)) return;
    const cv::Mat moved = shifted(texture, cv::Matx23f(1, 0, p.x - p0.x, 0, 1, p.y - p0.y));
    cv::Mat mask = cv::Mat::zeros(frame.size(), CV_8U);
    handDiscs(mask, hand, s, false);
    moved.copyTo(frame, mask);
}

} // namespace

SyntheticPair makeSyntheticPair(const SyntheticSpec& s)
{
    const cv::Mat bg = syntheticTexture(s.size, s.seed);
    const cv::Mat hand = syntheticTexture(s.size, s.seed + 1000);
    SyntheticPair out;
    out.first = bg.clone();
    out.second = shifted(bg, s.ego);
    for (const SyntheticPatch& patch : s.patches) {
        const cv::Mat tex = syntheticTexture(s.size, patch.seed);
        const cv::Rect r0 = patch.rect & cv::Rect(0, 0, s.size.width, s.size.height);
        tex(r0).copyTo(out.first(r0));
        const cv::Mat moved = shifted(tex, cv::Matx23f(1, 0, patch.motion.x, 0, 1, patch.motion.y));
        // The patch's outline moves with it; sub-pixel motions shift the texture, the outline rounds.
        const cv::Rect r1 = cv::Rect(patch.rect.x + cvRound(patch.motion.x), patch.rect.y + cvRound(patch.motion.y),
                                     patch.rect.width, patch.rect.height) &
                            cv::Rect(0, 0, s.size.width, s.size.height);
        moved(r1).copyTo(out.second(r1));
    }
    if (s.draw_hand) {
        drawHand(out.first, hand, s.hand0, s.hand0, s);
        drawHand(out.second, hand, s.hand1, s.hand0, s);
    }
    makeDepth(s, out);
    return out;
}

HandState syntheticHand(const Eigen::Vector3f& palm, const Eigen::Vector3f& approach)
{
    HandState h;
    h.palm = palm;
    h.approach = approach.normalized();
    h.fingertips = {palm + 0.08f * h.approach + Eigen::Vector3f(0, -0.04f, 0),
                    palm + 0.08f * h.approach + Eigen::Vector3f(0, 0.04f, 0)};
    return h;
}

SyntheticSpec syntheticHandScene()
{
    SyntheticSpec s;
    s.hand0 = syntheticHand({0.0f, 0.0f, 0.6f});
    s.hand1 = syntheticHand({0.005f, 0.0f, 0.6f});
    return s;
}

} // namespace smx::datasets
