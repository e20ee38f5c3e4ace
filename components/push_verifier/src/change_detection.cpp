#include <smx/push_verifier/change_detection.h>

#include "point_grid.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace smx::push_verifier {
namespace {

void checkCloud(const RgbdCloud& c, const char* which)
{
    const size_t n = size_t(c.width) * c.height;
    if (c.xyz.size() != 3 * n || c.rgb.size() != 3 * n) {
        throw std::invalid_argument(std::string("change detection: cloud ") + which + " is " + std::to_string(c.width) +
                                    "x" + std::to_string(c.height) + " but has " + std::to_string(c.xyz.size()) +
                                    " xyz values and " + std::to_string(c.rgb.size()) + " rgb values (expected " +
                                    std::to_string(3 * n) + " each)");
    }
}

// Whether point i of `a` and point j of `b` differ in depth or colour.
bool differs(const RgbdCloud& a, size_t i, const RgbdCloud& b, size_t j, const ChangeParams& p)
{
    const bool va = a.valid(i), vb = b.valid(j);
    if (!va && !vb) return false;
    if (va != vb) return true;
    const float za = a.xyz[3 * i + 2], zb = b.xyz[3 * j + 2];
    if (std::abs(za - zb) > std::max(p.depthThreshold, 3.0f * kinectSigma(std::max(za, zb)))) return true;
    const float ba = float(a.rgb[3 * i]) + a.rgb[3 * i + 1] + a.rgb[3 * i + 2];
    const float bb = float(b.rgb[3 * j]) + b.rgb[3 * j + 1] + b.rgb[3 * j + 2];
    if (ba < p.minBrightness || bb < p.minBrightness) return false;
    return (a.normalizedRgb(i) - b.normalizedRgb(j)).norm() > p.colorThreshold;
}

// Differences of pixel (x, y) of `before` against (x + dx, y + dy) of `after`, over a sparse grid.
size_t shiftCost(const RgbdCloud& before, const RgbdCloud& after, int dx, int dy, const ChangeParams& p, int step)
{
    size_t cost = 0;
    const int w = int(before.width), h = int(before.height);
    for (int y = std::max(0, -dy); y < std::min(h, h - dy); y += step) {
        for (int x = std::max(0, -dx); x < std::min(w, w - dx); x += step) {
            cost += differs(before, size_t(y) * w + x, after, size_t(y + dy) * w + (x + dx), p);
        }
    }
    return cost;
}

// Unchanged areas (4-connected, valid or not) that do not reach the image border and have at most
// maxPixels pixels: holes in the changed region. Returns a mask of them.
std::vector<uint8_t> enclosedHoles(const std::vector<uint8_t>& changed, int w, int h, size_t maxPixels)
{
    std::vector<uint8_t> hole(changed.size(), 0);
    if (maxPixels == 0) return hole;
    std::vector<uint8_t> seen(changed.size(), 0);
    std::vector<size_t> component, stack;
    for (size_t start = 0; start < changed.size(); ++start) {
        if (changed[start] || seen[start]) continue;
        component.clear();
        stack.assign(1, start);
        seen[start] = 1;
        bool border = false;
        while (!stack.empty()) {
            const size_t i = stack.back();
            stack.pop_back();
            component.push_back(i);
            const int x = int(i % size_t(w)), y = int(i / size_t(w));
            border = border || x == 0 || y == 0 || x == w - 1 || y == h - 1;
            const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
            for (int k = 0; k < 4; ++k) {
                if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
                const size_t j = size_t(ny[k]) * size_t(w) + size_t(nx[k]);
                if (changed[j] || seen[j]) continue;
                seen[j] = 1;
                stack.push_back(j);
            }
        }
        if (!border && component.size() <= maxPixels) {
            for (size_t i : component) hole[i] = 1;
        }
    }
    return hole;
}

ChangeResult organizedChange(const RgbdCloud& before, const RgbdCloud& after, const ChangeParams& p)
{
    ChangeResult r;
    size_t best = std::numeric_limits<size_t>::max();
    for (int dy = -p.maxShiftPx; dy <= p.maxShiftPx; ++dy) {
        for (int dx = -p.maxShiftPx; dx <= p.maxShiftPx; ++dx) {
            const size_t c = shiftCost(before, after, dx, dy, p, 4);
            // Ties keep the smaller shift: (0, 0) is tried before any shift of the same cost.
            if (c < best || (c == best && std::abs(dx) + std::abs(dy) < std::abs(r.shiftX) + std::abs(r.shiftY))) {
                best = c;
                r.shiftX = dx;
                r.shiftY = dy;
            }
        }
    }
    const int w = int(before.width), h = int(before.height);
    r.changedBefore.assign(before.size(), 0);
    r.changedAfter.assign(after.size(), 0);
    r.appearedAfter.assign(after.size(), 0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const int xs = x + r.shiftX, ys = y + r.shiftY;
            if (xs < 0 || ys < 0 || xs >= w || ys >= h) continue;  // outside the overlap: unknown, unchanged
            const size_t i = size_t(y) * w + x, j = size_t(ys) * w + xs;
            if (differs(before, i, after, j, p)) {
                r.changedBefore[i] = before.valid(i);
                r.changedAfter[j] = after.valid(j);
                r.appearedAfter[j] = after.valid(j) && (!before.valid(i) || after.xyz[3 * j + 2] <= before.xyz[3 * i + 2]);
            }
        }
    }
    // Section III-C: changed regions, their enclosed unchanged pixels included.
    const std::vector<uint8_t> holesBefore = enclosedHoles(r.changedBefore, w, h, p.maxHolePixels);
    const std::vector<uint8_t> holesAfter = enclosedHoles(r.changedAfter, w, h, p.maxHolePixels);
    for (size_t i = 0; i < before.size(); ++i) {
        if (holesBefore[i] && before.valid(i)) r.changedBefore[i] = 1;
        if (holesAfter[i] && after.valid(i)) r.changedAfter[i] = r.appearedAfter[i] = 1;
    }
    return r;
}

// Section III-C, the alternative for unorganized clouds: far from the nearest neighbour or another colour.
std::vector<uint8_t> unorganizedChange(const RgbdCloud& from, const RgbdCloud& to, const ChangeParams& p)
{
    PointGrid grid(to, p.neighbourRadius);
    std::vector<uint8_t> changed(from.size(), 0);
    for (size_t i = 0; i < from.size(); ++i) {
        if (!from.valid(i)) continue;
        float d = 0;
        const long j = grid.nearest(from.point(i), Eigen::Vector3f::Zero(), p.neighbourRadius, 0.0f, d);
        changed[i] = j < 0 || differs(from, i, to, size_t(j), p);
    }
    return changed;
}

}  // namespace

ChangeResult detectChange(const RgbdCloud& before, const RgbdCloud& after, const ChangeParams& params)
{
    checkCloud(before, "before");
    checkCloud(after, "after");
    ChangeResult r;
    if (before.organized() && after.organized()) {
        if (before.width != after.width || before.height != after.height) {
            throw std::invalid_argument("change detection: organized clouds of different sizes (" +
                                        std::to_string(before.width) + "x" + std::to_string(before.height) + " and " +
                                        std::to_string(after.width) + "x" + std::to_string(after.height) + ")");
        }
        r = organizedChange(before, after, params);
    } else {
        r.changedBefore = unorganizedChange(before, after, params);
        r.changedAfter = unorganizedChange(after, before, params);
    }
    r.changedPointsBefore = size_t(std::count(r.changedBefore.begin(), r.changedBefore.end(), 1));
    r.changedPointsAfter = size_t(std::count(r.changedAfter.begin(), r.changedAfter.end(), 1));
    return r;
}

Pinhole fitPinhole(const RgbdCloud& c)
{
    // u = fx (x / z) + cx and v = fy (y / z) + cy: two straight-line fits over a sample of pixels.
    Pinhole cam;
    if (!c.organized() || c.width < 2 || c.height < 2) return cam;
    double su = 0, sa = 0, saa = 0, sau = 0, sv = 0, sb = 0, sbb = 0, sbv = 0;
    size_t n = 0;
    const size_t step = std::max<size_t>(1, c.size() / 4000);
    for (size_t i = 0; i < c.size(); i += step) {
        if (!c.valid(i) || !(c.xyz[3 * i + 2] > 0)) continue;
        const double a = c.xyz[3 * i] / c.xyz[3 * i + 2], b = c.xyz[3 * i + 1] / c.xyz[3 * i + 2];
        const double u = double(i % c.width), v = double(i / c.width);
        su += u, sa += a, saa += a * a, sau += a * u;
        sv += v, sb += b, sbb += b * b, sbv += b * v;
        ++n;
    }
    const double da = double(n) * saa - sa * sa, db = double(n) * sbb - sb * sb;
    if (n < 10 || da <= 1e-12 || db <= 1e-12) return cam;
    cam.fx = (double(n) * sau - sa * su) / da;
    cam.cx = (su - cam.fx * sa) / double(n);
    cam.fy = (double(n) * sbv - sb * sv) / db;
    cam.cy = (sv - cam.fy * sb) / double(n);
    cam.ok = cam.fx > 0 && cam.fy > 0;
    return cam;
}

double changedFraction(const Hypothesis& h, const std::vector<uint8_t>& changed)
{
    if (h.points.empty()) return 0;
    size_t n = 0;
    for (uint32_t i : h.points) n += i < changed.size() && changed[i];
    return double(n) / double(h.points.size());
}

}  // namespace smx::push_verifier
