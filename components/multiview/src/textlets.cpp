#include <smx/multiview/textlets.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

namespace smx::multiview {

std::vector<Textlet> extractTextlets(const std::vector<ColoredPoint>& points, const Eigen::Vector3f& viewpoint,
                                     const TextletParams& p)
{
    if (!(p.patch_size > 0))
        throw std::invalid_argument("textlet patch_size " + std::to_string(p.patch_size) + " m is not positive");
    struct Cell
    {
        int n = 0;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero(), color = Eigen::Vector3d::Zero();
        Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    };
    std::map<std::tuple<int, int, int>, Cell> cells; // ordered: the textlets come in a fixed order
    for (const ColoredPoint& q : points) {
        if (!q.position.allFinite()) continue;
        const Eigen::Vector3f c = q.position / p.patch_size;
        Cell& cell = cells[{static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y())),
                            static_cast<int>(std::floor(c.z()))}];
        const Eigen::Vector3d x = q.position.cast<double>();
        ++cell.n;
        cell.sum += x;
        cell.outer += x * x.transpose();
        cell.color += q.color.cast<double>();
    }
    std::vector<Textlet> out;
    for (const auto& [key, cell] : cells) {
        if (cell.n < p.min_points) continue;
        const Eigen::Vector3d mean = cell.sum / cell.n;
        const Eigen::Matrix3d scatter = cell.outer / cell.n - mean * mean.transpose();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
        const double total = eig.eigenvalues().sum();
        if (!(total > 0) || eig.eigenvalues()(0) / total > p.max_flatness) continue; // not a flat patch
        Textlet t;
        t.position = mean.cast<float>();
        t.normal = eig.eigenvectors().col(0).cast<float>().normalized(); // the plane fit's normal
        if (t.normal.dot(viewpoint - t.position) < 0) t.normal = -t.normal;
        t.color = (cell.color / cell.n).cast<float>();
        out.push_back(t);
    }
    return out;
}

std::vector<Textlet> transformed(const std::vector<Textlet>& textlets, const Eigen::Isometry3f& pose)
{
    std::vector<Textlet> out = textlets;
    for (Textlet& t : out) {
        t.position = pose * t.position;
        t.normal = pose.linear() * t.normal;
    }
    return out;
}

} // namespace smx::multiview
