// Test hook into SceneGround, kept out of its public header: the narrow-phase call
// behind sphere_contact can be made to fail, to check the fallback for libccd's EPA
// failures (rare and configuration-specific in FCL, so not reachable from geometry).
#pragma once

namespace bt::contact::detail {

using NarrowPhaseThrowHook = bool (*)(int object);  // true: pretend libccd threw
void set_libccd_throw_hook(NarrowPhaseThrowHook hook);

}  // namespace bt::contact::detail
