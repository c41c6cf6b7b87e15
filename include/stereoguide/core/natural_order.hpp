#pragma once
// Natural order of file names: runs of digits compare as numbers, so l_2.png comes before l_10.png
// and 'left1..left12' pairs with 'right01..right12'. Cameras and tools rarely zero-pad; a plain
// string sort would put frames 10–19 between 1 and 2 (wrong velocities, mismatched stereo pairs).
#include <string_view>

namespace stereoguide {

// Strict weak order. Names equal up to leading zeros (l_1 / l_01) fall back to plain string order.
bool natural_less(std::string_view a, std::string_view b);

}  // namespace stereoguide
