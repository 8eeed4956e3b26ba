#pragma once
// Distance from a grain's centre to its contact point: the middle of the overlap along the centre
// line, or the grain's own surface for a candidate that does not touch yet (docs/model.md §4).
#include <algorithm>

namespace mcdem {

inline double contact_lever(double radius, double geometric_overlap) {
  return radius - 0.5 * std::max(geometric_overlap, 0.0);
}

} // namespace mcdem
