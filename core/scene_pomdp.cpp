// Being written: see scene_pomdp.hpp.
#include "core/scene_pomdp.hpp"
