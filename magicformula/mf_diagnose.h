// Why a steady-state evaluation is not finite: the stage and quantity where the first
// non-finite value appears, and the inputs and coefficients that make it so (the
// evaluation turns finite when that one value is replaced by a neutral one).
#pragma once

#include <string>

#include "magicformula/mf_model.h"

namespace bt::mf {

// A one-line explanation, e.g. "stage 'overturning and rolling moments' gave My = inf;
// finite with [ROLLING_COEFFICIENTS] QSY1 = 1e+308 at its default 0". Meant for an
// evaluation known to be non-finite; costs one evaluation per coefficient.
std::string explain_non_finite(const MfModel& m, const MfInput& in, const MfOptions& opt);

}  // namespace bt::mf
