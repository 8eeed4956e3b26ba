#include "kernel/model/compiled_loops.hpp"

namespace mcdem::model {

template bool select_with_overlap<GeometricOverlap>(const ModelChoice&, const MultiContactSettings&,
                                                    bool, SelectedModel&);

} // namespace mcdem::model
