// ColorCalibrator: the colorimetric calibration of one camera (Mustafa et al., section III-C) behind
// ports: the checker's patches measured where the work cell has it (checker.h), eq. 1-2 (color.h), every
// colour of the view mapped. A view whose checker is not found is passed on as seen, saying why.
#include <smx/component.h>

#include <smx/msg/types.h>
#include <smx/multiview/checker.h>
#include <smx/multiview/color.h>

#include "camera_view.h"

#include <fmt/format.h>

#include <cmath>
#include <optional>

namespace smx::multiview {

namespace {

// What the component's properties set (besides the required `checker`): the checker's patch geometry
// (checker.h) and the calibration's parameters (color.h, the paper's m).
struct Settings
{
    CheckerPlacement placement; // centre and yaw from `checker`
    CalibrationParams calibration;
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind<float>("patch_pitch", [](Settings& s) -> float& { return s.placement.pitch; })
            .unit("m")
            .range(0.001, 1)
            .description("patch centre to patch centre");
        b.bind<float>("patch_size", [](Settings& s) -> float& { return s.placement.patch; })
            .unit("m")
            .range(0.001, 1)
            .description("a patch's edge");
        b.bind<float>("margin", [](Settings& s) -> float& { return s.calibration.margin; })
            .range(0, 100)
            .description("eq. 1: m (section III-C: 10)");
        b.bind<float>("min_contrast", [](Settings& s) -> float& { return s.calibration.min_contrast; })
            .range(0, 255)
            .description("the seen white and black at least this far apart in grey");
    });
}

} // namespace

class ColorCalibratorComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Colorimetric calibration of one camera against a 24-patch colour checker (Mustafa et al., "
                      "section III-C): normalization into [m, 255 - m] by the seen white and black (eq. 1), then the "
                      "3 x 3 least-squares colour transform onto the reference patches (eq. 2), applied to the view");
        m.input<msg::CameraView>("view").description("the camera's view, colours as seen");
        m.output<msg::CameraView>("calibrated").description(
            "the same view with calibrated colours (calibration 'calibrated'), or as seen with 'no checker: <why>'");
        m.required<std::vector<double>>("checker").description(
            "where the checker lies on the table, world frame: [x, y, yaw_deg] (yaw: its rows' direction toward "
            "the camera)");
        bindings().declare(m);
    }

    void onInit() override
    {
        out_.emplace(output<msg::CameraView>("calibrated"));
        const auto c = property<std::vector<double>>("checker");
        if (c.size() != 3) throw std::invalid_argument(fmt::format("property checker: {} numbers, expected [x, y, yaw_deg]", c.size()));
        applyProperties(bindings(), settings_);
        CheckerPlacement& placement = settings_.placement;
        placement.centre = Eigen::Vector2f(float(c[0]), float(c[1]));
        placement.yaw = float(c[2] * M_PI / 180);
        if (placement.patch > placement.pitch)
            throw std::invalid_argument(fmt::format("property patch_size: {} m is more than patch_pitch {} m",
                                                    placement.patch, placement.pitch));
        input<msg::CameraView>("view").onMessage([this](const msg::CameraView& m) { process(m); });
    }

  private:
    void process(const msg::CameraView& in)
    {
        try {
            checkView(in);
        } catch (const std::invalid_argument& e) {
            setMetric("malformed", std::to_string(++malformed_));
            log().warn("camera {} shot {}: malformed view dropped ({})", in.camera(), in.shot(), e.what());
            return;
        }
        msg::CameraView out = in;
        out.header().seq(0);
        out.header().stamp_ns(in.header().stamp_ns());
        const CheckerMeasurement seen = measureChecker(viewPoints(in), cameraPose(in), settings_.placement);
        std::string why = seen.reason;
        if (seen.found) {
            try {
                const ColorCalibration cal =
                    calibrate(seen.patches, checkerReference(), settings_.calibration); // eq. 1-2
                for (size_t i = 0; i < out.rgb().size(); i += 3) {
                    const Rgb c = cal.apply(Rgb(out.rgb()[i], out.rgb()[i + 1], out.rgb()[i + 2]));
                    for (size_t k = 0; k < 3; ++k)
                        out.rgb()[i + k] = uint8_t(std::lround(c[Eigen::Index(k)]));
                }
                out.calibration("calibrated");
                out.calibration_residual(cal.residual);
                setMetric("calibrated", std::to_string(++calibrated_));
                setMetric("residual", fmt::format("{:.1f}", cal.residual));
                log().info("camera {} shot {}: calibrated (white seen at {:.0f}, black at {:.0f}; residual {:.1f})", in.camera(),
                           in.shot(), seen.patches[kCheckerWhite].mean(), seen.patches[kCheckerBlack].mean(), cal.residual);
                out_->publish(out);
                return;
            } catch (const std::invalid_argument& e) {
                why = e.what();
            }
        }
        out.calibration("no checker: " + why);
        out.calibration_residual(-1);
        setMetric("no_checker", std::to_string(++missed_));
        log().warn("camera {} shot {}: checker not found at ({:.3f}, {:.3f}): {}; colours passed on as seen",
                   in.camera(), in.shot(), settings_.placement.centre.x(), settings_.placement.centre.y(), why);
        out_->publish(out);
    }

    std::optional<Output<msg::CameraView>> out_;
    Settings settings_;
    uint64_t calibrated_ = 0, missed_ = 0, malformed_ = 0;
};

} // namespace smx::multiview

SMX_REGISTER_COMPONENT(smx::multiview::ColorCalibratorComponent, "ColorCalibrator")
