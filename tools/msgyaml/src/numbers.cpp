#include "numbers.h"

#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace smx::msgyaml::detail {

namespace {

template <class T> std::string formatFloating(T v)
{
    if (std::isnan(v)) return ".nan";
    if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
    return fmt::format("{}", v); // shortest text that reads back as the same value
}

} // namespace

std::string formatReal(double v)
{
    return formatFloating(v);
}
std::string formatReal(float v)
{
    return formatFloating(v);
}

bool parseInteger(const std::string& s, bool& negative, uint64_t& magnitude)
{
    size_t i = 0;
    negative = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
    int base = 10;
    if (s.compare(i, 2, "0x") == 0 || s.compare(i, 2, "0X") == 0) base = 16, i += 2;
    if (i >= s.size()) return false;
    magnitude = 0;
    for (; i < s.size(); ++i) {
        const char c = char(std::tolower(static_cast<unsigned char>(s[i])));
        int d;
        if (c >= '0' && c <= '9')
            d = c - '0';
        else if (base == 16 && c >= 'a' && c <= 'f')
            d = c - 'a' + 10;
        else
            return false;
        if (magnitude > (UINT64_MAX - uint64_t(d)) / uint64_t(base)) return false;
        magnitude = magnitude * uint64_t(base) + uint64_t(d);
    }
    return true;
}

bool parseReal(const std::string& s, long double& v)
{
    if (s.empty()) return false;
    std::string t = s;
    const bool sign = t[0] == '+' || t[0] == '-';
    const std::string body = sign ? t.substr(1) : t;
    const long double one = (sign && t[0] == '-') ? -1.0L : 1.0L;
    if (body == ".nan" || body == ".NaN" || body == ".NAN" || body == "nan" || body == "NaN") {
        v = std::nanl("");
        return !sign;
    }
    if (body == ".inf" || body == ".Inf" || body == ".INF" || body == "inf" || body == "Inf") {
        v = one * HUGE_VALL;
        return true;
    }
    bool negative;
    uint64_t magnitude;
    if (parseInteger(s, negative, magnitude)) { // exact, also for the full 64 bits
        v = negative ? -static_cast<long double>(magnitude) : static_cast<long double>(magnitude);
        return true;
    }
    // Decimal only: strtold would also take hex floats, "infinity" and leading spaces.
    for (char c : body)
        if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-'))
            return false;
    if (body.empty() || !(std::isdigit(static_cast<unsigned char>(body[0])) || body[0] == '.')) return false;
    char* end = nullptr;
    errno = 0;
    v = std::strtold(s.c_str(), &end);
    return end == s.c_str() + s.size() && errno != ERANGE;
}

bool parseBool(const std::string& s, bool& v)
{
    if (s == "true" || s == "True" || s == "TRUE") return v = true, true;
    if (s == "false" || s == "False" || s == "FALSE") return v = false, true;
    return false;
}

} // namespace smx::msgyaml::detail
