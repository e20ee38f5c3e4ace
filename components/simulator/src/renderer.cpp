#include <smx/simulator/renderer.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

namespace smx::simulator {

Eigen::Isometry3d Camera::lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target)
{
    const Eigen::Vector3d z = (target - eye).normalized();
    Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
    if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
    x.normalize();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear().col(0) = x;
    T.linear().col(1) = y;
    T.linear().col(2) = z;
    T.translation() = eye;
    return T;
}

Eigen::Isometry3d EgoMotion::pose(const Eigen::Isometry3d& base, double t) const
{
    const double w = 2 * M_PI * frequencyHz, a = amplitudeDeg * M_PI / 180.0, m = amplitudeMm * 1e-3;
    Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
    D.linear() = (Eigen::AngleAxisd(a * std::sin(w * t), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(0.6 * a * std::sin(0.7 * w * t + 1.0), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    D.translation() = Eigen::Vector3d(m * std::sin(w * t + 0.5), 0.5 * m * std::sin(0.9 * w * t), 0);
    return base * D;
}

size_t RenderedCloud::valid() const
{
    size_t n = 0;
    for (size_t i = 0; i < xyz.size(); i += 3)
        n += std::isfinite(xyz[i + 2]) ? 1 : 0;
    return n;
}

Renderer::Renderer(const Camera& camera, const NoiseOptions& noise) : camera_(camera), noise_(noise) {}

namespace {

// A shape in the camera frame, ready for ray tests: ray o + t·d (camera frame, d = (u', v', 1),
// so t is the depth z) mapped to the shape's frame: o_l = R^T (−p) = q, d_l = A·d.
struct Prepared
{
    ShapeType type;
    Eigen::Vector3f half; // box half extents; cylinder (r, r, h/2); sphere (r, r, r)
    Eigen::Matrix3f A;    // camera → local rotation
    Eigen::Vector3f q;    // camera origin in local coordinates
    Eigen::Matrix3f R;    // local → camera rotation (normals)
    Color color;
    Texture texture;
    uint32_t label;
    int u0, u1, v0, v1; // pixel rectangle it may cover
};

// Nearest hit t > 0 and the local normal, or false.
inline bool intersect(const Prepared& s, const Eigen::Vector3f& d, float& t, Eigen::Vector3f& n)
{
    const Eigen::Vector3f o = s.q;
    const Eigen::Vector3f dl = s.A * d;
    switch (s.type) {
    case ShapeType::Box: {
        float tmin = -std::numeric_limits<float>::infinity(), tmax = std::numeric_limits<float>::infinity();
        int axis = 0;
        float sign = 1;
        for (int i = 0; i < 3; ++i) {
            if (std::abs(dl[i]) < 1e-12f) {
                if (std::abs(o[i]) > s.half[i]) return false;
                continue;
            }
            const float inv = 1.0f / dl[i];
            float t0 = (-s.half[i] - o[i]) * inv, t1 = (s.half[i] - o[i]) * inv;
            float sg = -1; // entering through the −face
            if (t0 > t1) {
                std::swap(t0, t1);
                sg = 1;
            }
            if (t0 > tmin) {
                tmin = t0;
                axis = i;
                sign = sg;
            }
            tmax = std::min(tmax, t1);
            if (tmin > tmax) return false;
        }
        if (tmin <= 0) return false; // camera inside or behind
        t = tmin;
        n = Eigen::Vector3f::Zero();
        n[axis] = sign;
        return true;
    }
    case ShapeType::Sphere: { // in double: the quadratic loses float precision
        const Eigen::Vector3d od = o.cast<double>(), dd = dl.cast<double>();
        const double r = s.half.x();
        const double a = dd.squaredNorm(), b = od.dot(dd), c = od.squaredNorm() - r * r;
        const double disc = b * b - a * c;
        if (disc < 0) return false;
        const double td = (-b - std::sqrt(disc)) / a;
        if (td <= 0) return false;
        t = static_cast<float>(td);
        n = ((od + td * dd) / r).cast<float>();
        return true;
    }
    case ShapeType::Cylinder: {
        const float r = s.half.x(), h = s.half.z();
        float best = std::numeric_limits<float>::infinity();
        // Side: x² + y² = r², |z| ≤ h.
        const float a = dl.x() * dl.x() + dl.y() * dl.y();
        if (a > 1e-12f) {
            const double b = double(o.x()) * dl.x() + double(o.y()) * dl.y();
            const double c = double(o.x()) * o.x() + double(o.y()) * o.y() - double(r) * r;
            const double disc = b * b - double(a) * c;
            if (disc >= 0) {
                const float ts = static_cast<float>((-b - std::sqrt(disc)) / a);
                const float z = o.z() + ts * dl.z();
                if (ts > 0 && std::abs(z) <= h) {
                    best = ts;
                    n = Eigen::Vector3f((o.x() + ts * dl.x()) / r, (o.y() + ts * dl.y()) / r, 0);
                }
            }
        }
        // Caps: z = ±h, x² + y² ≤ r².
        if (std::abs(dl.z()) > 1e-12f) {
            for (float zc : {-h, h}) {
                const float tc = (zc - o.z()) / dl.z();
                if (tc <= 0 || tc >= best) continue;
                const float x = o.x() + tc * dl.x(), y = o.y() + tc * dl.y();
                if (x * x + y * y <= r * r) {
                    best = tc;
                    n = Eigen::Vector3f(0, 0, zc > 0 ? 1.f : -1.f);
                }
            }
        }
        if (!std::isfinite(best)) return false;
        t = best;
        return true;
    }
    }
    return false;
}

// Normal deviates from the raw output of mt19937_64 (fixed by the standard), Box–Muller.
class Gauss
{
  public:
    explicit Gauss(uint64_t seed) : g_(seed) {}
    float operator()()
    {
        if (hasSpare_) {
            hasSpare_ = false;
            return spare_;
        }
        const double u1 = (static_cast<double>(g_() >> 11) + 0.5) * 0x1.0p-53;
        const double u2 = static_cast<double>(g_() >> 11) * 0x1.0p-53;
        const double r = std::sqrt(-2.0 * std::log(u1));
        spare_ = static_cast<float>(r * std::sin(2 * M_PI * u2));
        hasSpare_ = true;
        return static_cast<float>(r * std::cos(2 * M_PI * u2));
    }

  private:
    std::mt19937_64 g_;
    bool hasSpare_ = false;
    float spare_ = 0;
};

// Prepares the shapes and the pixel rectangle each can cover (its local box's corners projected).
std::vector<Prepared> prepare(const Camera& c, const std::vector<WorldShape>& shapes)
{
    const int W = c.width, H = c.height;
    const Eigen::Isometry3d worldToCam = c.pose.inverse();
    std::vector<Prepared> prepared;
    for (const WorldShape& ws : shapes) {
        const Eigen::Isometry3d T = worldToCam * ws.shape.pose.isometry(); // local → camera
        Prepared p;
        p.type = ws.shape.type;
        p.half = ws.shape.halfExtents().cast<float>();
        p.R = T.linear().cast<float>();
        p.A = p.R.transpose();
        p.q = (-(T.linear().transpose() * T.translation())).cast<float>();
        p.color = ws.shape.color;
        p.texture = ws.shape.texture;
        p.label = ws.label;
        double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
        bool behind = false;
        for (int k = 0; k < 8; ++k) {
            const Eigen::Vector3d h = ws.shape.halfExtents();
            const Eigen::Vector3d corner(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z());
            const Eigen::Vector3d pc = T * corner;
            if (pc.z() < 1e-3) {
                behind = true;
                break;
            }
            const double u = c.fx * pc.x() / pc.z() + c.cx, v = c.fy * pc.y() / pc.z() + c.cy;
            u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
        }
        if (behind) {
            p.u0 = 0, p.u1 = W - 1, p.v0 = 0, p.v1 = H - 1;
        } else {
            p.u0 = std::max(0, static_cast<int>(std::floor(u0)));
            p.u1 = std::min(W - 1, static_cast<int>(std::ceil(u1)));
            p.v0 = std::max(0, static_cast<int>(std::floor(v0)));
            p.v1 = std::min(H - 1, static_cast<int>(std::ceil(v1)));
        }
        if (p.u0 <= p.u1 && p.v0 <= p.v1) prepared.push_back(p);
    }
    return prepared;
}

// The z-buffer of one frame: per pixel the nearest hit's depth, shape, incidence, shading, texture colour.
struct Hits
{
    std::vector<Prepared> prepared;
    std::vector<float> depth;
    std::vector<int32_t> hit; // index into prepared, -1: nothing
    std::vector<float> cosIncidence;
    std::vector<float> shade;
    std::vector<uint8_t> second; // the texture's second colour
};

// Z-buffer over shapes, each tested only over its rectangle; rows are split over `threads` threads
// (row v goes to thread v mod threads), which write disjoint pixels: the result is the same for any count.
Hits castRays(const Camera& c, const NoiseOptions& noise, const std::vector<WorldShape>& shapes, int threads)
{
    Hits h;
    h.prepared = prepare(c, shapes);
    const int W = c.width, H = c.height;
    const size_t N = static_cast<size_t>(W) * H;
    h.depth.assign(N, std::numeric_limits<float>::infinity());
    h.hit.assign(N, -1);
    h.cosIncidence.assign(N, 1);
    h.shade.assign(N, 1);
    h.second.assign(N, 0);
    const Eigen::Vector3f light = (c.pose.linear().transpose() * noise.light.normalized()).cast<float>();
    const float ambient = static_cast<float>(noise.ambient);
    const float ifx = static_cast<float>(1.0 / c.fx), ify = static_cast<float>(1.0 / c.fy);
    auto rows = [&](int first, int stride) {
        for (size_t si = 0; si < h.prepared.size(); ++si) {
            const Prepared& p = h.prepared[si];
            int v0 = p.v0 + ((first - p.v0) % stride + stride) % stride;
            for (int v = v0; v <= p.v1; v += stride) {
                const float dy = (static_cast<float>(v) - static_cast<float>(c.cy)) * ify;
                for (int u = p.u0; u <= p.u1; ++u) {
                    const Eigen::Vector3f d((static_cast<float>(u) - static_cast<float>(c.cx)) * ifx, dy, 1.f);
                    float t;
                    Eigen::Vector3f n;
                    const size_t i = static_cast<size_t>(v) * W + u;
                    if (intersect(p, d, t, n) && t < h.depth[i]) {
                        h.depth[i] = t;
                        h.hit[i] = static_cast<int32_t>(si);
                        const Eigen::Vector3f nc = p.R * n;
                        h.cosIncidence[i] = std::abs(nc.dot(d)) / d.norm();
                        h.shade[i] = noise.shading ? ambient + (1 - ambient) * std::max(0.f, nc.dot(light)) : 1.f;
                        h.second[i] = p.texture.type != Texture::Type::None && // the hit in the shape's frame
                                      p.texture.second((p.q + t * (p.A * d)).cast<double>());
                    }
                }
            }
        }
    };
    threads = std::max(1, std::min(threads, H));
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k)
        pool.emplace_back(rows, k, threads);
    rows(0, threads);
    for (auto& t : pool)
        t.join();
    return h;
}

} // namespace

void Renderer::setThreads(int threads)
{
    threads_ = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

RenderedImage Renderer::renderImage(const std::vector<WorldShape>& shapes, const Color& background) const
{
    const Camera& c = camera_;
    const Hits h = castRays(c, noise_, shapes, threads_);
    const size_t N = static_cast<size_t>(c.width) * c.height;
    RenderedImage out;
    out.width = static_cast<uint32_t>(c.width);
    out.height = static_cast<uint32_t>(c.height);
    out.rgb.resize(3 * N);
    out.labels.assign(N, 0);
    for (size_t i = 0; i < N; ++i) {
        if (h.hit[i] < 0) {
            for (int k = 0; k < 3; ++k)
                out.rgb[3 * i + k] = background[k];
            continue;
        }
        const Prepared& p = h.prepared[static_cast<size_t>(h.hit[i])];
        const Color& colour = h.second[i] ? p.texture.color : p.color;
        for (int k = 0; k < 3; ++k)
            out.rgb[3 * i + k] = static_cast<uint8_t>(std::lround(std::min(255.f, colour[k] * h.shade[i])));
        out.labels[i] = p.label;
    }
    return out;
}

RenderedCloud Renderer::render(const std::vector<WorldShape>& shapes)
{
    const Camera& c = camera_;
    const int W = c.width, H = c.height;
    const size_t N = static_cast<size_t>(W) * H;
    const Hits hits = castRays(c, noise_, shapes, threads_);
    const std::vector<Prepared>& prepared = hits.prepared;
    const std::vector<float>& depth = hits.depth;
    const std::vector<int32_t>& hit = hits.hit;
    const std::vector<float>& cosIncidence = hits.cosIncidence;
    const std::vector<float>& shade = hits.shade;
    const std::vector<uint8_t>& second = hits.second;
    const float ifx = static_cast<float>(1.0 / c.fx), ify = static_cast<float>(1.0 / c.fy);

    RenderedCloud out;
    out.width = static_cast<uint32_t>(W);
    out.height = static_cast<uint32_t>(H);
    out.xyz.assign(3 * N, std::numeric_limits<float>::quiet_NaN());
    out.rgb.assign(3 * N, 0);
    out.labels.assign(N, 0);
    const float cosMax = static_cast<float>(std::cos(noise_.maxIncidenceDeg * M_PI / 180.0));
    const double fb = c.fx * noise_.baseline * noise_.subpixel; // disparity steps · depth
    Gauss gauss(noise_.seed * 0x9E3779B97F4A7C15ull + (++frame_));
    for (size_t i = 0; i < N; ++i) {
        if (hit[i] < 0) continue;
        const Prepared& p = prepared[static_cast<size_t>(hit[i])];
        float z = depth[i];
        if (cosIncidence[i] < cosMax || z < noise_.minDepth || z > noise_.maxDepth) continue; // missing
        if (noise_.enabled) {
            z += static_cast<float>(axialSigma(z)) * gauss();
            const double disparity = std::max(1.0, std::round(fb / z)); // quantized in 1/subpixel px
            z = static_cast<float>(fb / disparity);
        }
        const int u = static_cast<int>(i % W), v = static_cast<int>(i / W);
        out.xyz[3 * i + 0] = (static_cast<float>(u) - static_cast<float>(c.cx)) * ifx * z;
        out.xyz[3 * i + 1] = (static_cast<float>(v) - static_cast<float>(c.cy)) * ify * z;
        out.xyz[3 * i + 2] = z;
        const Color& colour = second[i] ? p.texture.color : p.color;
        for (int k = 0; k < 3; ++k)
            out.rgb[3 * i + k] = static_cast<uint8_t>(std::lround(std::min(255.f, colour[k] * shade[i])));
        out.labels[i] = p.label;
    }
    return out;
}

} // namespace smx::simulator
