// Small synthetic organized scenes for the push tests: a table plane seen from above, with boxes.
#pragma once

#include <smx/push_verifier/rgbd_cloud.h>

#include <limits>

namespace smx::push_verifier::testing {

struct Box
{
    int x0, y0, x1, y1;  // pixel rectangle
    float height;        // m above the table
    uint8_t r, g, b;
};

// Camera looking straight down at a table 1 m away; pinhole f = 100 px; y up is -z in the camera.
inline RgbdCloud tableScene(int w, int h, const std::vector<Box>& boxes)
{
    RgbdCloud c;
    c.width = uint32_t(w);
    c.height = uint32_t(h);
    c.xyz.resize(size_t(w) * h * 3);
    c.rgb.resize(size_t(w) * h * 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            float z = 1.0f;
            uint8_t r = 120, g = 110, b = 100;
            for (const Box& bx : boxes) {
                if (x >= bx.x0 && x < bx.x1 && y >= bx.y0 && y < bx.y1) {
                    z = 1.0f - bx.height;
                    r = bx.r;
                    g = bx.g;
                    b = bx.b;
                }
            }
            const size_t i = size_t(y) * w + x;
            c.xyz[3 * i] = (x - w / 2.0f) * z / 100.0f;
            c.xyz[3 * i + 1] = (y - h / 2.0f) * z / 100.0f;
            c.xyz[3 * i + 2] = z;
            c.rgb[3 * i] = r;
            c.rgb[3 * i + 1] = g;
            c.rgb[3 * i + 2] = b;
        }
    }
    return c;
}

inline Hypothesis pixels(const RgbdCloud& c, uint32_t id, int x0, int y0, int x1, int y1)
{
    Hypothesis hyp;
    hyp.id = id;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) hyp.points.push_back(uint32_t(y) * c.width + uint32_t(x));
    return hyp;
}

// The camera looks along +z at the table, so "up" (against gravity) is -z.
inline const Eigen::Vector3f kUp{0.0f, 0.0f, -1.0f};

}  // namespace smx::push_verifier::testing
