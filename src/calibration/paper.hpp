#pragma once
// The figures Kliment et al. publish for the skCUBE HMC5883L (Acta Phys. Pol. A 131, 1129 (2017)),
// in one place: the report shows them beside a run's own, and the tests compare with them.
// Table I, the 12 constants themselves, is Constants::paper_table1() (constants.cpp).
namespace helmcal::calibration::paper {

// The normalised error of the field magnitude, delta = T - 1, and its spread in uT at F = 60 uT:
// "varies from -0.4267 to 0.4780 ... peak-to-peak 54.279 uT", std 15.342 uT before calibration.
inline constexpr double kBeforeDeltaMin = -0.4267;
inline constexpr double kBeforeDeltaMax = 0.4780;
inline constexpr double kBeforePpUt = 54.279;
inline constexpr double kBeforeStdUt = 15.342;

// The same after calibration with the Table I constants.
inline constexpr double kAfterDeltaMin = -0.0060;
inline constexpr double kAfterDeltaMax = 0.0045;
inline constexpr double kAfterPpUt = 0.630;
inline constexpr double kAfterStdUt = 0.103;

// The worst heading error the conclusions quote: raw, offsets only, all constants (deg).
inline constexpr double kHeadingRawDeg = 71.9;
inline constexpr double kHeadingOffsetsOnlyDeg = 6.0;
inline constexpr double kHeadingAllDeg = 2.9;

}  // namespace helmcal::calibration::paper
