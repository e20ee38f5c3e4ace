// Colours for label pictures (header only, no dependencies): HSV to RGB and the golden-ratio hue of a
// label, shared by the evaluator's pictures and the Foxglove views (their palettes differ in
// saturation and value only).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace smx::perception {

// RGB bytes of hue h in [0, 6) (sector 0 red, 2 green, 4 blue), saturation s and value v in [0, 1].
inline std::array<uint8_t, 3> hsvToRgb(double h, double s, double v)
{
    const int sector = static_cast<int>(h) % 6;
    const double f = h - std::floor(h);
    const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double r = v, g = t, b = p;
    switch (sector) {
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    case 5: r = v, g = p, b = q; break;
    default: break;
    }
    auto byte = [](double x) { return static_cast<uint8_t>(std::lround(x * 255.0)); };
    return {byte(r), byte(g), byte(b)};
}

// The hue of `label` in golden-ratio steps, in [0, 6): neighbouring labels get distant hues.
inline double labelHue(uint32_t label) { return std::fmod(double(label) * 0.6180339887498949, 1.0) * 6.0; }

}  // namespace smx::perception
