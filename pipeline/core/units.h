// Angle units, declared once. Artefacts and the code hold radians; experiments, logs and the
// report speak degrees at their edges (docs/design.md §3).
#pragma once

namespace msk {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;        // exact: a power-of-two multiple
constexpr double kRadPerDeg = kPi / 180.0;  // deg → rad: x_deg * kRadPerDeg
constexpr double kDegPerRad = 180.0 / kPi;  // rad → deg: x_rad * kDegPerRad
static_assert(kDegPerRad == 57.29577951308232, "the literal every stored figure was printed with");

}  // namespace msk
