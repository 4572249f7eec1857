// A deliberate break of the floors: kb/ may not include sim/.
#include "sim/world.hpp"
