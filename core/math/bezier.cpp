#include "math/bezier.hpp"

namespace kestrel::math {

// Instantiated once here so every member is compiled (and warning-checked) with the core flags.
template class BezierCurve<1>;
template class BezierCurve<3>;

}  // namespace kestrel::math
