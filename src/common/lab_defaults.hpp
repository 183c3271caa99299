#pragma once
// The lab's defaults when a config leaves them out, in one place: the lab config, the procedure
// checks, the engine, the simulated world and the Earth-field bounds all start from these.
namespace helmcal {

// Nominal coil constant of each axis (uT/A): the diagonal of the coil matrix K. The simulated
// lab's coils have it, so a config without coils.matrix_ut_per_a matches the simulator.
inline constexpr double kDefaultCoilConstantUtPerA = 40.0;

// The largest ambient field the coils must be able to cancel (uT). The Earth's field is 25-65 uT
// at the surface, so a larger estimate is a fault (a magnet nearby, a wrong reference range).
inline constexpr double kDefaultEarthFieldMaxUt = 65.0;

}  // namespace helmcal
