#include "kernel/model/compiled_loops.hpp"

namespace mcdem::model {

template bool select_with_overlap<InducedOverlap<Coupling::lagged, SumPrecision::mixed>>(
    const ModelChoice&, const MultiContactSettings&, bool, SelectedModel&);

} // namespace mcdem::model
