// Numbers as YAML text and back: shortest round-trip floats, YAML's .nan/.inf, range-checked integers.
#pragma once

#include <cstdint>
#include <string>

namespace smx::msgyaml::detail {

std::string formatReal(double v);
std::string formatReal(float v);

// Decimal or 0x hexadecimal, optional sign; false for anything else (also for overflow of 64 bits).
bool parseInteger(const std::string& s, bool& negative, uint64_t& magnitude);
// Any number: integers, decimals with exponent, .nan, .inf, -.inf (also nan, inf).
bool parseReal(const std::string& s, long double& v);
// Booleans as YAML 1.2 writes them: true/false, True/False, TRUE/FALSE.
bool parseBool(const std::string& s, bool& v);

} // namespace smx::msgyaml::detail
