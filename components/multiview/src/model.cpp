#include <smx/multiview/model.h>

#include <opencv2/core.hpp>

#include <stdexcept>

namespace smx::multiview {

namespace {

constexpr const char* kFormat = "smx multiview model 1";

cv::Mat textletRows(const std::vector<Textlet>& t)
{
    cv::Mat m(static_cast<int>(t.size()), 9, CV_32F);
    for (size_t i = 0; i < t.size(); ++i) {
        float* r = m.ptr<float>(static_cast<int>(i));
        for (int k = 0; k < 3; ++k)
            r[k] = t[i].position[k], r[3 + k] = t[i].normal[k], r[6 + k] = t[i].color[k];
    }
    return m;
}

std::vector<float> floats(const cv::FileNode& n)
{
    std::vector<float> v;
    n >> v;
    return v;
}

} // namespace

void saveModel(const std::string& path, const RecognitionModel& m)
{
    if (!m.forest.trained()) throw std::logic_error("multiview model: the forest is not trained");
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw std::runtime_error(path + ": cannot be written");
    fs << "format" << kFormat << "provenance" << m.provenance << "cue" << cueName(m.cue);
    fs << "objects" << m.objects;
    std::vector<float> centres;
    for (const Eigen::Vector3f& c : m.centres)
        centres.insert(centres.end(), {c.x(), c.y(), c.z()});
    fs << "centres" << centres;
    fs << "instances" << "[";
    for (const Instance& i : m.instances) {
        const Eigen::Matrix4f pose = i.object_pose.matrix();
        fs << "{" << "object" << i.object << "textlet_count" << i.signature.textlets;
        fs << "pose" << std::vector<float>(pose.data(), pose.data() + 16);
        fs << "shape" << i.signature.shape << "color" << i.signature.color << "textlets" << textletRows(i.textlets) << "}";
    }
    fs << "]";
    fs << "forest" << "{";
    m.forest.write(fs);
    fs << "}";
}

RecognitionModel loadModel(const std::string& path)
{
    RecognitionModel m;
    try {
        cv::FileStorage fs(path, cv::FileStorage::READ);
        if (!fs.isOpened()) throw std::runtime_error("cannot be read (no such file, or not an OpenCV YAML/XML file)");
        std::string format;
        fs["format"] >> format;
        if (format != kFormat) throw std::runtime_error("not a multi-view model (format '" + format + "', expected '" + kFormat + "')");
        fs["provenance"] >> m.provenance;
        std::string cue;
        fs["cue"] >> cue;
        if (cue == cueName(Cue::Shape)) m.cue = Cue::Shape;
        else if (cue == cueName(Cue::Color)) m.cue = Cue::Color;
        else if (cue == cueName(Cue::Combined)) m.cue = Cue::Combined;
        else throw std::runtime_error("cue '" + cue + "' is none of shape, colour, combined");
        fs["objects"] >> m.objects;
        if (m.objects.size() < 2) throw std::runtime_error(std::to_string(m.objects.size()) + " objects (two at least)");
        const std::vector<float> centres = floats(fs["centres"]);
        if (!centres.empty() && centres.size() != 3 * m.objects.size())
            throw std::runtime_error(std::to_string(centres.size()) + " numbers in centres, 3 x " + std::to_string(m.objects.size()) + " objects expected");
        for (size_t i = 0; i + 2 < centres.size(); i += 3)
            m.centres.emplace_back(centres[i], centres[i + 1], centres[i + 2]);
        for (const cv::FileNode& n : fs["instances"]) {
            Instance i;
            n["object"] >> i.object;
            if (i.object < 0 || static_cast<size_t>(i.object) >= m.objects.size())
                throw std::runtime_error("instance " + std::to_string(m.instances.size()) + ": object " + std::to_string(i.object) +
                                         " not among the " + std::to_string(m.objects.size()) + " objects");
            n["textlet_count"] >> i.signature.textlets;
            const std::vector<float> pose = floats(n["pose"]);
            if (pose.size() != 16) throw std::runtime_error("instance " + std::to_string(m.instances.size()) + ": pose of " + std::to_string(pose.size()) + " numbers, not 16");
            i.object_pose.matrix() = Eigen::Map<const Eigen::Matrix4f>(pose.data());
            i.signature.shape = floats(n["shape"]);
            i.signature.color = floats(n["color"]);
            cv::Mat t;
            n["textlets"] >> t;
            if (t.cols != 9 || t.type() != CV_32F)
                throw std::runtime_error("instance " + std::to_string(m.instances.size()) + ": textlets not rows of 9 floats");
            for (int r = 0; r < t.rows; ++r) {
                const float* v = t.ptr<float>(r);
                Textlet x;
                x.position = {v[0], v[1], v[2]}, x.normal = {v[3], v[4], v[5]}, x.color = {v[6], v[7], v[8]};
                i.textlets.push_back(x);
            }
            m.instances.push_back(std::move(i));
        }
        m.forest.read(fs["forest"]);
        const size_t features = m.instances.empty() ? 0 : m.instances.front().signature.features(m.cue).size();
        if (features && static_cast<int>(features) != m.forest.featureCount())
            throw std::runtime_error("the forest takes " + std::to_string(m.forest.featureCount()) + " features, the instances' signatures have " +
                                     std::to_string(features));
    } catch (const cv::Exception& e) {
        throw std::runtime_error(path + ": not a multi-view model (OpenCV: " + e.err + ")");
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(path + ": " + e.what());
    }
    return m;
}

} // namespace smx::multiview
